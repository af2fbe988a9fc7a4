#include <algorithm>

#include <imgui.h>

#include "app/gui/panels/panels.h"

namespace fluorosim::app {

void focalPlanePanel(FocalPlane& focus, const std::array<double, 2>& rangeUm) {
  if (!ImGui::CollapsingHeader("Focal plane", ImGuiTreeNodeFlags_DefaultOpen)) return;
  auto r = rangeUm;
  double z = focus.zUm;
  if (ImGui::SliderScalar("z (µm)", ImGuiDataType_Double, &z, &r[0], &r[1], "%.3f")) focus.zUm = z;
  if (ImGui::Button("-")) focus.zUm -= focus.stepUm;
  ImGui::SameLine();
  if (ImGui::Button("+")) focus.zUm += focus.stepUm;
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.3f);
  ImGui::InputDouble("step", &focus.stepUm, 0, 0, "%.3f");
  focus.stepUm = std::max(focus.stepUm, 1e-4);
  ImGui::Checkbox("play z sweep", &focus.playing);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
  ImGui::DragFloat("µm/s", &focus.playSpeedUmPerS, 0.05f, 0.05f, 20, "%.2f");
  ImGui::TextDisabled("keys: W/PgUp up, S/PgDn down, Space play");
}

}  // namespace fluorosim::app
