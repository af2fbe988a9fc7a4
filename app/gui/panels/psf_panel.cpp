#include <algorithm>

#include <imgui.h>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panel_util.h"
#include "app/gui/panels/panels.h"
#include "render/psf/presets.h"
#include "render/scene/scene_schema.h"

namespace fluorosim::app {

namespace {
void psfModelCombo(SceneDocument& doc, UiState& ui, const std::string& model) {
  const bool open = ImGui::BeginCombo("model", model.c_str());
  schemaTooltipOnHover(sceneSchemaObject("psf.generated").key("model"));
  if (!open) return;
  for (const auto& m : sceneSchemaObject("psf.generated").key("model").choices)
    if (ImGui::Selectable(m.c_str(), m == model)) {
      applyEdit(doc, ui, "PSF model " + m, [&](Json& j) {
        Json p = j.contains("psf") ? j["psf"] : Json::object();
        p["model"] = m;
        // Drop keys the new model does not take.
        const SchemaObject keys = schemaView("psf", p);
        for (auto it = p.begin(); it != p.end();) {
          if (!keys.find(it.key()))
            it = p.erase(it);
          else
            ++it;
        }
        j["psf"] = p;
      });
    }
  ImGui::EndCombo();
}

// The objective preset (psf.objective, render/psf/presets.h): choosing one removes the keys it sets (na, ni, ni0,
// ti0_um) so it takes effect; "custom" removes it and keeps its values as explicit keys.
void objectiveCombo(SceneDocument& doc, UiState& ui, const Json& spec) {
  const std::string current = spec.value("objective", std::string());
  const bool open = ImGui::BeginCombo("objective", current.empty() ? "custom" : current.c_str());
  schemaTooltipOnHover(sceneSchemaObject("psf.generated").key("objective"));
  if (!open) return;
  if (ImGui::Selectable("custom", current.empty()) && !current.empty())
    applyEdit(doc, ui, "objective custom", [&](Json& j) {
      Json p = j["psf"];
      p.erase("objective");
      const ObjectivePreset* o = findObjectivePreset(current);
      if (o && !p.contains("file")) {
        // Without an objective ni0 follows ni; ti0_um is a key of the models with stratified media only.
        if (!p.contains("na")) p["na"] = o->na;
        if (!p.contains("ni")) p["ni"] = o->ni;
        if (!p.contains("ti0_um") && schemaView("psf", p).find("ti0_um")) p["ti0_um"] = o->workingDistanceUm;
      }
      j["psf"] = p;
    });
  for (const ObjectivePreset& o : objectivePresets()) {
    if (ImGui::Selectable(o.id, current == o.id))
      applyEdit(doc, ui, std::string("objective ") + o.id, [&](Json& j) {
        Json p = j.contains("psf") ? j["psf"] : Json::object();
        p["objective"] = o.id;
        for (const char* key : {"na", "ni", "ni0", "ti0_um"}) p.erase(key);
        j["psf"] = p;
      });
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s: %gx, NA %g, %s (n = %g), working distance %g mm", o.source, o.magnification, o.na,
                        o.immersion, o.ni, o.workingDistanceUm / 1000);
  }
  ImGui::EndCombo();
}

// The scene's fluorophore preset (render/psf/presets.h): choosing one removes the PSF's wavelength keys so it sets
// them; "custom" removes it and keeps its emission peak as psf.wavelength_nm (and excitation_nm for confocal).
void fluorophoreCombo(SceneDocument& doc, UiState& ui, const Json& spec) {
  const std::string current = doc.json().value("fluorophore", std::string());
  const FluorophorePreset* now = findFluorophorePreset(current);
  const bool open = ImGui::BeginCombo("fluorophore", now ? now->name : "custom");
  schemaTooltipOnHover(sceneSchemaObject("scene").key("fluorophore"));
  if (!open) return;
  if (ImGui::Selectable("custom", !now) && now)
    applyEdit(doc, ui, "fluorophore custom", [&](Json& j) {
      j.erase("fluorophore");
      if (spec.contains("file")) return;  // a measured PSF has no wavelength key
      Json p = j.contains("psf") ? j["psf"] : Json::object();
      if (!p.contains("wavelength_nm")) p["wavelength_nm"] = now->emissionNm;
      if (p.value("model", std::string()) == "confocal" && !p.contains("excitation_nm") && !p.contains("excitation"))
        p["excitation_nm"] = now->excitationNm;
      j["psf"] = p;
    });
  for (const FluorophorePreset& f : fluorophorePresets()) {
    if (ImGui::Selectable(f.name, now == &f))
      applyEdit(doc, ui, std::string("fluorophore ") + f.id, [&](Json& j) {
        j["fluorophore"] = f.id;
        if (!j.contains("psf")) return;
        Json& p = j["psf"];
        p.erase("wavelength_nm");
        p.erase("excitation_nm");
        for (const char* sub : {"emission", "excitation"})
          if (p.contains(sub) && p[sub].is_object()) p[sub].erase("wavelength_nm");
      });
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s: excitation %g nm, emission %g nm (%s)", f.id, f.excitationNm, f.emissionNm, f.source);
  }
  ImGui::EndCombo();
}
}  // namespace

void psfPanel(SceneDocument& doc, UiState& ui, const Psf* psf, GLuint xyTex, GLuint xzTex, DisplayState& display,
              const Fluorophores* fluorophores) {
  if (!ImGui::CollapsingHeader("PSF", ImGuiTreeNodeFlags_DefaultOpen)) return;
  Json spec = doc.json().contains("psf") ? doc.json()["psf"] : Json::object();
  if (!spec.contains("file"))
    psfModelCombo(doc, ui, spec.value("model", std::string("gaussian")));
  else
    ImGui::TextWrapped("measured PSF: %s", spec["file"].get<std::string>().c_str());
  objectiveCombo(doc, ui, spec);
  fluorophoreCombo(doc, ui, spec);
  if (!spec.contains("file")) {
    // Depth variance (docs/psf.md): each fluorophore sees the PSF of its own depth below the coverslip.
    bool dv = spec.value("depth_variant", false);
    if (ImGui::Checkbox("depth-variant PSF", &dv))
      applyEdit(doc, ui, dv ? "depth-variant PSF on" : "depth-variant PSF off", [&](Json& j) {
        // A scene that places no coverslip gets it under its lowest fluorophore (shown in the editor below).
        j["psf"] = psfWithDepthVariance(j.contains("psf") ? j["psf"] : Json::object(), dv, fluorophores);
      });
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("each fluorophore sees the PSF of its depth z - coverslip_z_um (or the coverslip at "
                        "z = -depth_um); the preview shows the current focal plane's PSF (xz: how it changes with "
                        "the emitter's depth)");
  }
  bool active = false;
  if (editJsonObject("psf", spec, schemaView("psf", spec), {"model", "file", "depth_variant", "objective"}, &active))
    applyEdit(
        doc, ui, "edit PSF", [&](Json& j) { j["psf"] = spec; }, active ? "psf" : "");
  if (!active) doc.endMerge();
  if (!xyTex || !psf) return;
  const Psf& p = *psf;
  float w = ImGui::GetContentRegionAvail().x * 0.48f;
  float hxy = w * static_cast<float>(p.ny * p.dyUm / (p.nx * p.dxUm));
  float hxz = w * static_cast<float>(p.nz * p.dzUm / (p.nx * p.dxUm));
  ImGui::Image(texId(xyTex), ImVec2(w, hxy));
  ImGui::SameLine();
  ImGui::Image(texId(xzTex), ImVec2(w, std::min(hxz, w * 3)));
  ImGui::TextDisabled("xy (in focus) | xz (z up); %dx%dx%d, %.3g x %.3g x %.3g µm", p.nx, p.ny, p.nz, p.dxUm, p.dyUm,
                      p.dzUm);
  if (ImGui::Checkbox("log scale", &display.psfLog)) display.psfStale = true;
  tooltip("show the PSF previews on a logarithmic intensity scale (the faint rings and lobes)");
}

}  // namespace fluorosim::app
