#include "app/gui/panels/desktop_panels.h"

#include <algorithm>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panel_util.h"
#include "render/scene/scene_schema.h"

namespace fluorosim::app {

bool figureWindow(FigureOptions& o, bool& open, bool haveImage, bool haveProfile) {
  if (!open) return false;
  bool save = false;
  ImGui::SetNextWindowPos(ImVec2(80, 80), ImGuiCond_Appearing);
  if (ImGui::Begin("Save figure", &open, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextDisabled("The image as shown (colormap, contrast), the whole field of view, as PNG.");
    ImGui::SetNextItemWidth(160);
    ImGui::InputInt("width (pixels)", &o.widthPx, 100, 500);
    tooltip("the figure's width in pixels (16 to 16384); the height follows the field of view");
    o.widthPx = std::clamp(o.widthPx, 16, 16384);
    ImGui::Checkbox("scale bar", &o.scaleBar);
    tooltip("draw a scale bar in the image's corner");
    if (o.scaleBar) {
      ImGui::SameLine();
      ImGui::SetNextItemWidth(120);
      ImGui::InputDouble("length (µm, 0: auto)", &o.scaleBarUm, 0, 0, "%.3g");
      tooltip("the scale bar's length in µm (0: a round length chosen for the field of view)");
      o.scaleBarUm = std::max(o.scaleBarUm, 0.0);
    }
    ImGui::BeginDisabled(!haveProfile);
    ImGui::Checkbox("line profile and its plot", &o.profile);
    ImGui::EndDisabled();
    tooltip(haveProfile ? "draw the line profile on the image and its intensity plot under it"
                        : "draw a line profile on the image first (tick profile above it)");
    ImGui::Checkbox("title and annotation (focal plane, NA, wavelength, pixel size)", &o.annotations);
    tooltip("write a title and the imaging conditions above the image");
    if (o.annotations) {
      ImGui::SetNextItemWidth(320);
      ImGui::InputTextWithHint("title", "the scene's name", &o.title);
      tooltip("the figure's title (empty: the scene's name)");
    }
    ImGui::BeginDisabled(!haveImage);
    if (ImGui::Button("Save as PNG...")) save = true;
    tooltip(haveImage ? "choose the PNG file and save the figure" : "no image yet: wait for the render");
    ImGui::EndDisabled();
  }
  ImGui::End();
  return save;
}

void shortcutsWindow(bool& open) {
  if (!open) return;
  ImGui::SetNextWindowSize(ImVec2(640, 440), ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(120, 80), ImGuiCond_Appearing);
  if (ImGui::Begin("Keyboard shortcuts", &open) &&
      ImGui::BeginTable("keys", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders | ImGuiTableFlags_Resizable)) {
    ImGui::TableSetupColumn("keys or mouse");
    ImGui::TableSetupColumn("does");
    ImGui::TableSetupColumn("where");
    ImGui::TableHeadersRow();
    for (const Shortcut& s : keyboardShortcuts()) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn(), ImGui::TextUnformatted(s.keys.c_str());
      ImGui::TableNextColumn(), ImGui::TextWrapped("%s", s.action.c_str());
      ImGui::TableNextColumn(), ImGui::TextDisabled("%s", s.where.c_str());
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

std::string primerWindow(bool& open, const Primer& p, const std::vector<std::string>& lessons) {
  if (!open) return "";
  std::string chosen;
  ImGui::SetNextWindowSize(ImVec2(680, 620), ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(100, 60), ImGuiCond_Appearing);
  if (ImGui::Begin("Primer", &open)) {
    ImGui::TextUnformatted(p.title.c_str());
    ImGui::Separator();
    for (size_t k = 0; k < p.sections.size(); ++k) {
      const PrimerSection& s = p.sections[k];
      ImGui::PushID(static_cast<int>(k));
      if (!s.title.empty() && !ImGui::CollapsingHeader(s.title.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::PopID();
        continue;
      }
      for (const auto& para : s.paragraphs) ImGui::TextWrapped("%s", para.c_str());
      for (const PrimerLesson& l : s.lessons) {
        const bool there = std::find(lessons.begin(), lessons.end(), l.name) != lessons.end();
        ImGui::BeginDisabled(!there);
        if (ImGui::Button(("Open lesson: " + l.text + "##" + l.name).c_str())) chosen = l.name;
        ImGui::EndDisabled();
        if (!there && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
          ImGui::SetTooltip("lessons/%s.json is not in the lessons folder", l.name.c_str());
      }
      ImGui::Spacing();
      ImGui::PopID();
    }
  }
  ImGui::End();
  return chosen;
}

namespace {
void meshFacts(const MeshInspection& m) {
  const Vec3 e = m.extent();
  ImGui::Text("%zu triangles, %zu vertices", m.triangles, m.vertices);
  ImGui::Text("extent %.4g x %.4g x %.4g (file units)", e[0], e[1], e[2]);
  ImGui::TextDisabled("from (%.4g, %.4g, %.4g) to (%.4g, %.4g, %.4g)", m.bounds[0][0], m.bounds[0][1], m.bounds[0][2],
                      m.bounds[1][0], m.bounds[1][1], m.bounds[1][2]);
  const EdgeReport& r = m.edges;
  if (r.closedManifold())
    ImGui::Text("closed and manifold (%zu edges, each shared by two triangles)%s", r.edges,
                r.misorientedEdges ? fmt(", %g edges misoriented", static_cast<double>(r.misorientedEdges)).c_str()
                                   : ", consistently oriented");
  else
    ImGui::Text("not closed: %zu boundary edges, %zu non-manifold edges", r.boundaryEdges, r.nonManifoldEdges);
  if (m.selfIntersectingPairs) ImGui::Text("intersects itself: %zu crossing triangle pairs", m.selfIntersectingPairs);
  const ImVec4 ok(0.5f, 0.9f, 0.5f, 1), no(1, 0.6f, 0.4f, 1);
  ImGui::TextColored(m.volumeLabellingPossible() ? ok : no, "%s",
                     m.volumeLabellingPossible() ? "volume labelling possible"
                                                 : "surface labelling only (volume labelling needs a closed, "
                                                   "manifold surface that does not intersect itself)");
}
}  // namespace

bool meshDialogWindow(MeshDialogState& d) {
  if (!d.open) return false;
  pollMeshDialog(d);
  bool add = false;
  ImGui::SetNextWindowPos(ImVec2(140, 100), ImGuiCond_Appearing);
  if (ImGui::Begin("Add mesh", &d.open, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted(d.path.c_str());
    if (!d.checked) {
      ImGui::TextDisabled("reading and checking the mesh...");
    } else if (!d.mesh.read()) {
      ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40);
      ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", d.mesh.error.c_str());
      ImGui::PopTextWrapPos();
    } else {
      meshFacts(d.mesh);
      ImGui::Separator();
      ImGui::SetNextItemWidth(240);
      ImGui::InputText("name", &d.name);
      tooltip("the new specimen's name");
      ImGui::RadioButton("scale", &d.sizing, MeshDialogState::Scale);
      tooltip("size the mesh by a factor: µm per file unit");
      ImGui::SameLine();
      ImGui::SetNextItemWidth(120);
      ImGui::InputDouble("µm per file unit", &d.scale, 0, 0, "%.4g");
      tooltip("the mesh's scale: µm per file unit");
      ImGui::RadioButton("fit to", &d.sizing, MeshDialogState::FitUm);
      tooltip("size the mesh so that its largest side has a length in µm");
      ImGui::SameLine();
      ImGui::SetNextItemWidth(120);
      ImGui::InputDouble("µm (largest side; geometry.fit_um)", &d.fitUm, 0, 0, "%.4g");
      schemaTooltipOnHover(sceneSchemaObject("geometry.mesh").key("fit_um"));
      ImGui::Text("largest side in the scene: %.4g µm", meshDialogLargestUm(d));
      ImGui::BeginDisabled(!d.mesh.volumeLabellingPossible());
      ImGui::Checkbox("label the volume (else the surface)", &d.volume);
      tooltip(d.mesh.volumeLabellingPossible() ? "fluorophores fill the mesh's volume (off: on its surface)"
                                               : "volume labelling needs a closed, manifold mesh");
      ImGui::EndDisabled();
    }
    const std::string problem = d.checked && d.mesh.read() ? meshDialogProblem(d) : "";
    if (!problem.empty()) ImGui::TextColored(ImVec4(1, 0.6f, 0.4f, 1), "%s", problem.c_str());
    ImGui::BeginDisabled(!meshDialogProblem(d).empty());
    if (ImGui::Button("Add")) add = true, d.open = false;
    tooltip("add the mesh to the scene as a new specimen");
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) d.open = false;
    tooltip("close without adding the mesh");
  }
  ImGui::End();
  return add;
}

}  // namespace fluorosim::app
