#include <algorithm>
#include <cmath>
#include <map>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panel_util.h"
#include "app/gui/panels/panels.h"
#include "render/scene/scene_schema.h"

namespace fluorosim::app {

namespace {
// Default parameters offered for a new primitive of each known type; types added later
// start from {"type": t} and the editor shows what is missing.
Json primitiveDefaults(const std::string& type) {
  static const std::map<std::string, Json> d{
      {"sphere", {{"radius_um", 1.0}}},
      {"ellipsoid", {{"radii_um", {1.5, 1.0, 0.7}}}},
      {"box", {{"size_um", {2.0, 1.5, 1.0}}}},
      {"tube", {{"radius_um", 0.3}, {"length_um", 4.0}}},
      {"curve_tube",
       {{"points_um", {{-2.0, -1.0, 0.0}, {0.0, 1.0, 0.0}, {2.0, -1.0, 0.5}}}, {"radius_um", 0.25}, {"smooth", true}}},
      {"helix", {{"helix_radius_um", 1.0}, {"pitch_um", 1.5}, {"turns", 2.0}, {"radius_um", 0.2}}},
      {"torus", {{"major_radius_um", 1.5}, {"minor_radius_um", 0.3}}},
      {"fiber_branch", {{"radius_um", 0.2}, {"length_um", 3.0}, {"angle_deg", 40.0}}},
      {"fiber_pair", {{"radius_um", 0.2}, {"length_um", 3.0}, {"angle_deg", 20.0}}},
  };
  Json j = Json::object();
  auto it = d.find(type);
  if (it != d.end()) j = it->second;
  j["type"] = type;
  return j;
}

void specimenList(const Scene& sc, UiState& ui) {
  ImGui::BeginChild(
      "speclist",
      ImVec2(0, ImGui::GetTextLineHeightWithSpacing() * std::clamp<float>(sc.specimens.size() + 0.5f, 1.5f, 5.5f)),
      true);
  for (size_t s = 0; s < sc.specimens.size(); ++s) {
    glm::vec3 c = specimenColour(static_cast<int>(s));
    ImGui::ColorButton(("##c" + std::to_string(s)).c_str(), ImVec4(c.r, c.g, c.b, 1), ImGuiColorEditFlags_NoTooltip,
                       ImVec2(ImGui::GetTextLineHeight(), ImGui::GetTextLineHeight()));
    ImGui::SameLine();
    const SpecimenSpec& sp = sc.specimens[s];
    std::string label = (sp.name.empty() ? sp.geometry.type : sp.name) + "##" + std::to_string(s);
    const int si = static_cast<int>(s);
    if (ImGui::Selectable(label.c_str(), ui.selected == si)) ui.selected = ui.selected == si ? -1 : si;
  }
  ImGui::EndChild();
}

// Add a primitive, a mesh file, resample.
void addRow(SceneDocument& doc, UiState& ui) {
  static std::string addType = "sphere";
  const std::vector<std::string>& types = sceneSchemaObject("geometry").key("type").choices;
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.4f);
  const bool open = ImGui::BeginCombo("##addtype", addType.c_str());
  tooltip("the shape Add adds: " + sceneSchemaObject("geometry." + addType).description);
  if (open) {
    for (const auto& t : types) {
      if (t == "mesh") continue;
      if (ImGui::Selectable(t.c_str(), t == addType)) addType = t;
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", sceneSchemaObject("geometry." + t).description.c_str());
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  const bool add = ImGui::Button("Add");
  tooltip("add a " + addType + " specimen with default sizes");
  if (add) {
    std::string t = addType;
    applyEdit(doc, ui, "add " + t, [&](Json& j) {
      if (!j.contains("specimens")) j["specimens"] = Json::array();
      j["specimens"].push_back(Json{{"name", t}, {"geometry", primitiveDefaults(t)}});
    });
    if (ui.editError.empty()) ui.selected = static_cast<int>(doc.scene().specimens.size()) - 1;
  }
  ImGui::SameLine();
  if (ImGui::Button("Mesh file..."))
    openFileDialog(ui.dialog, "Add mesh", kAddMesh, false, {"obj", "ply", "vtk", "stl", "off", "vtp"});
  tooltip("add a specimen from a mesh file (.obj, .ply, .vtk, .stl, .off, .vtp)");
  if (ImGui::Button("Resample")) {
    applyEdit(doc, ui, "resample", [](Json& j) { j["seed"] = j.value("seed", 0) + 1; });
  }
  tooltip("draw new fluorophore positions (the scene seed + 1)");
  ImGui::SameLine();
  ImGui::TextDisabled("seed %llu", static_cast<unsigned long long>(doc.scene().seed));
}

void labelingModeCombo(SceneDocument& doc, UiState& ui, size_t s, const std::string& mode) {
  const bool open = ImGui::BeginCombo("labeling", mode.c_str());
  schemaTooltipOnHover(sceneSchemaObject("labeling").key("mode"));
  if (!open) return;
  for (const auto& m : sceneSchemaObject("labeling").key("mode").choices)
    if (ImGui::Selectable(m.c_str(), m == mode)) {
      applyEdit(doc, ui, "labeling " + m, [&](Json& j) {
        Json& l = j["specimens"][s]["labeling"];
        if (!l.is_object()) l = Json::object();
        l["mode"] = m;
        // Keep the amount meaningful: a surface density becomes a volume one and back.
        if (m == "volume" && l.contains("density_per_um2"))
          l["density_per_um3"] = l["density_per_um2"], l.erase("density_per_um2");
        if (m == "surface" && l.contains("density_per_um3"))
          l["density_per_um2"] = l["density_per_um3"], l.erase("density_per_um3");
        if (!l.contains("density_per_um2") && !l.contains("density_per_um3") && !l.contains("count"))
          l[m == "volume" ? "density_per_um3" : "density_per_um2"] = 1000;
      });
    }
  ImGui::EndCombo();
}

// Labeling: mode, one amount (a density or a count), exact count.
void labelingEditor(SceneDocument& doc, UiState& ui, size_t s, const LabelingSpec& lab) {
  const std::string ids = std::to_string(s);
  std::string mode = lab.mode == LabelingSpec::Mode::Surface ? "surface" : "volume";
  labelingModeCombo(doc, ui, s, mode);
  const char* amountKeys[3] = {"density_per_um2", "density_per_um3", "count"};
  int amount = static_cast<int>(lab.amount);
  double value = lab.value;
  bool exact = lab.exactCount;
  auto resetAmount = [&](Json& j) -> Json& {
    Json& l = j["specimens"][s]["labeling"];
    if (!l.is_object()) l = Json::object();
    for (const char* k : amountKeys) l.erase(k);
    return l;
  };
  const bool changed = ImGui::DragScalar(amountKeys[amount], ImGuiDataType_Double, &value,
                                         static_cast<float>(std::max(value * 0.01, 0.1)), nullptr, nullptr,
                                         amount == 2 ? "%.0f" : "%.4g");
  schemaTooltipOnHover(sceneSchemaObject("labeling").key(amountKeys[amount]));
  if (changed && value >= 0) {
    applyEdit(
        doc, ui, "density",
        [&](Json& j) {
          Json& l = resetAmount(j);
          if (amount == 2)
            l["count"] = static_cast<long long>(std::llround(value));
          else
            l[amountKeys[amount]] = value;
        },
        "density" + ids);
  }
  endMergeIfDeactivated(doc);
  const bool swap = ImGui::SmallButton(amount == 2 ? "use a density" : "use a count");
  tooltip(amount == 2 ? "give the labeling as a density (1000 per µm² or µm³)" : "give the labeling as a count (1000)");
  if (swap) {
    applyEdit(doc, ui, "labeling amount", [&](Json& j) {
      Json& l = resetAmount(j);
      if (amount == 2)
        l[mode == "volume" ? "density_per_um3" : "density_per_um2"] = 1000;
      else
        l["count"] = 1000;
    });
  }
  ImGui::SameLine();
  if (ImGui::Checkbox("exact count", &exact))
    applyEdit(doc, ui, "exact count", [&](Json& j) { j["specimens"][s]["labeling"]["exact_count"] = exact; });
  schemaTooltipOnHover(sceneSchemaObject("labeling").key("exact_count"));
}

// Name, transform, brightness, labeling, geometry keys, delete and duplicate of specimen s.
void specimenEditor(SceneDocument& doc, UiState& ui, size_t s) {
  const SpecimenSpec sp = doc.scene().specimens[s];  // a copy: edits replace the scene
  const std::string ids = std::to_string(s);
  ImGui::PushID(static_cast<int>(s));
  ImGui::Separator();
  std::string name = sp.name;
  if (ImGui::InputText("name", &name, ImGuiInputTextFlags_EnterReturnsTrue))
    applyEdit(doc, ui, "rename", [&](Json& j) { j["specimens"][s]["name"] = name; });
  schemaTooltipOnHover(sceneSchemaObject("specimen").key("name"));
  auto vecEdit = [&](const char* label, const char* key, Vec3 v, float speed, const char* what) {
    double a[3] = {v[0], v[1], v[2]};
    const bool moved = ImGui::DragScalarN(label, ImGuiDataType_Double, a, 3, speed, nullptr, nullptr, "%.3f");
    schemaTooltipOnHover(sceneSchemaObject("specimen").key(key));
    if (moved)
      applyEdit(
          doc, ui, what,
          [&](Json& j) {
            j["specimens"][s][key] = Json::array({a[0], a[1], a[2]});
          },
          std::string(key) + ids);
    endMergeIfDeactivated(doc);
  };
  vecEdit("position (µm)", "position_um", sp.transform.translationUm, 0.02f, "move");
  vecEdit("rotation (deg)", "rotation_deg", sp.transform.rotationDeg, 0.5f, "rotate");
  vecEdit("scale", "scale", sp.transform.scale, 0.01f, "scale");
  double br = sp.brightness;
  const bool brighter = ImGui::DragScalar("brightness", ImGuiDataType_Double, &br, 0.01f, nullptr, nullptr, "%.3g");
  schemaTooltipOnHover(sceneSchemaObject("specimen").key("brightness"));
  if (brighter && br >= 0)
    applyEdit(
        doc, ui, "brightness", [&](Json& j) { j["specimens"][s]["brightness"] = br; }, "bright" + ids);
  endMergeIfDeactivated(doc);
  labelingEditor(doc, ui, s, sp.labeling);
  if (ImGui::TreeNode("geometry", "geometry: %s", sp.geometry.type.c_str())) {
    Json geo = doc.json()["specimens"][s]["geometry"];
    bool active = false;
    if (editJsonObject("geo", geo, schemaView("geometry", geo), {"type"}, &active))
      applyEdit(
          doc, ui, "edit geometry", [&](Json& j) { j["specimens"][s]["geometry"] = geo; }, active ? "geo" + ids : "");
    if (!active) doc.endMerge();
    ImGui::TreePop();
  }
  if (ImGui::Button("Delete specimen")) {
    applyEdit(doc, ui, "delete specimen", [&](Json& j) { j["specimens"].erase(s); });
    ui.selected = -1;
  }
  tooltip("remove this specimen from the scene (Ctrl+Z undoes it)");
  ImGui::SameLine();
  const bool duplicate = ImGui::Button("Duplicate");
  tooltip("add a copy of this specimen at the same place");
  if (duplicate) {
    applyEdit(doc, ui, "duplicate specimen", [&](Json& j) {
      Json c = j["specimens"][s];
      j["specimens"].push_back(c);
    });
  }
  ImGui::PopID();
}
}  // namespace

void specimensPanel(SceneDocument& doc, UiState& ui) {
  if (!ImGui::CollapsingHeader("Specimens", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (ui.selected >= static_cast<int>(doc.scene().specimens.size())) ui.selected = -1;
  specimenList(doc.scene(), ui);
  addRow(doc, ui);
  if (ui.selected < 0) {
    ImGui::TextDisabled("select a specimen to edit it");
    return;
  }
  specimenEditor(doc, ui, static_cast<size_t>(ui.selected));
}

}  // namespace fluorosim::app
