#include <algorithm>

#include <imgui.h>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panel_util.h"
#include "app/gui/panels/panels.h"
#include "app/gui/schema_probe.h"

namespace fluorosim::app {

namespace {
void psfModelCombo(SceneDocument& doc, UiState& ui, const std::string& model) {
  if (!ImGui::BeginCombo("model", model.c_str())) return;
  for (const auto& m : probeChoices(psfParser(), Json::object(), "model"))
    if (ImGui::Selectable(m.c_str(), m == model)) {
      applyEdit(doc, ui, "PSF model " + m, [&](Json& j) {
        Json p = j.contains("psf") ? j["psf"] : Json::object();
        p["model"] = m;
        // Drop keys the new model does not take.
        auto keys = probeKeys(psfParser(), p);
        for (auto it = p.begin(); it != p.end();) {
          if (!keys.empty() && std::find(keys.begin(), keys.end(), it.key()) == keys.end())
            it = p.erase(it);
          else
            ++it;
        }
        j["psf"] = p;
      });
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
  if (editJsonObject("psf", spec, psfParser(), {"model", "file", "depth_variant"}, &active))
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
}

}  // namespace fluorosim::app
