#include "app/gui/views/view3d_panel.h"

#include <algorithm>

#include <imgui.h>

#include "app/gui/panels/panel_util.h"

namespace fluorosim::app {

namespace {
void drawLabels(const View3d& view, ImVec2 pos, ImVec2 avail, int pw, int ph, float fb, double focusZUm,
                const PipelineResult* result, const double* coverslip) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    glm::vec3 e(0);
    e[a] = view.axisLengthUm * 1.08f;
    glm::vec2 p;
    if (view.project(e, pw, ph, p))
      dl->AddText(ImVec2(pos.x + p.x / fb, pos.y + p.y / fb), IM_COL32(230, 230, 230, 255), names[a]);
  }
  glm::vec3 t(view.tickUm, 0, 0);
  glm::vec2 p;
  if (view.project(t, pw, ph, p)) {
    std::string lab = fmt("%g µm", view.tickUm);
    dl->AddText(ImVec2(pos.x + p.x / fb, pos.y + p.y / fb + 4), IM_COL32(200, 200, 200, 255), lab.c_str());
  }
  std::string info = fmt("focal plane z = %.3f µm", focusZUm);
  if (coverslip) info += fmt("   coverslip z = %.3f µm", *coverslip);
  if (result && result->fluorophores) info += "   " + std::to_string(result->fluorophores->size()) + " fluorophores";
  dl->AddText(ImVec2(pos.x + 8, pos.y + avail.y - ImGui::GetTextLineHeight() - 6), IM_COL32(220, 220, 220, 255),
              info.c_str());
  dl->AddText(ImVec2(pos.x + 8, pos.y + 6), IM_COL32(160, 160, 160, 255),
              "drag: orbit  right-drag: pan  wheel: zoom  R: reset");
}
}  // namespace

bool view3dPanel(View3d& view, View3dScene& drawn, const Scene& sc, double focusZUm, const PipelineResult* result,
                 UiState& ui, float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::Begin("3D view", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImVec2 pos = ImGui::GetCursorScreenPos(), avail = ImGui::GetContentRegionAvail();
  const float fb = static_cast<float>(ui.fbScale);
  int pw = std::max(1, static_cast<int>(avail.x * ui.fbScale)),
      ph = std::max(1, static_cast<int>(avail.y * ui.fbScale));
  drawn.selected = ui.selected;
  drawn.fovX0 = sc.image.originXUm, drawn.fovY0 = sc.image.originYUm;
  drawn.fovX1 = sc.image.originXUm + sc.image.width * sc.image.pixelUm;
  drawn.fovY1 = sc.image.originYUm + sc.image.height * sc.image.pixelUm;
  drawn.focusZUm = focusZUm;
  drawn.showCoverslip = sc.psf.depthVariant || sc.psf.coverslipGiven;
  drawn.coverslipZUm = coverslipZ(sc.psf);
  if (result && result->psf) drawn.psfMinZUm = result->psf->minZUm(), drawn.psfMaxZUm = result->psf->maxZUm();
  GLuint tex = view.draw(pw, ph, drawn);
  // The framebuffer texture is bottom-up: flip v.
  ImGui::Image(texId(tex), avail, ImVec2(0, 1), ImVec2(1, 0));
  ui.rects.view3d = {pos.x * fb, pos.y * fb, avail.x * fb, avail.y * fb};
  ImGuiIO& io = ImGui::GetIO();
  bool reset = false;
  if (ImGui::IsItemHovered()) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) view.orbit(io.MouseDelta.x, io.MouseDelta.y);
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle))
      view.pan(io.MouseDelta.x, io.MouseDelta.y, static_cast<int>(avail.y));
    if (io.MouseWheel != 0) view.zoom(io.MouseWheel);
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) reset = true;
  }
  drawLabels(view, pos, avail, pw, ph, fb, focusZUm, result, drawn.showCoverslip ? &drawn.coverslipZUm : nullptr);
  ImGui::End();
  ImGui::PopStyleVar();
  return reset;
}

}  // namespace fluorosim::app
