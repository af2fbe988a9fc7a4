#include <algorithm>

#include <imgui.h>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panels.h"
#include "render/scene/scene_schema.h"

namespace fluorosim::app {

void focalPlanePanel(FocalPlane& focus, const std::array<double, 2>& rangeUm) {
  if (!ImGui::CollapsingHeader("Focal plane", ImGuiTreeNodeFlags_DefaultOpen)) return;
  auto r = rangeUm;
  double z = focus.zUm;
  if (ImGui::SliderScalar("z (µm)", ImGuiDataType_Double, &z, &r[0], &r[1], "%.3f")) focus.zUm = z;
  schemaTooltipOnHover(sceneSchemaObject("focus").key("z_um"));
  if (ImGui::Button("-")) focus.zUm -= focus.stepUm;
  tooltip("move the focal plane down by one step (S or PgDn)");
  ImGui::SameLine();
  if (ImGui::Button("+")) focus.zUm += focus.stepUm;
  tooltip("move the focal plane up by one step (W or PgUp)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.3f);
  ImGui::InputDouble("step", &focus.stepUm, 0, 0, "%.3f");
  tooltip("how far - and + (and the keys) move the focal plane, in µm");
  focus.stepUm = std::max(focus.stepUm, 1e-4);
  ImGui::Checkbox("play z sweep", &focus.playing);
  tooltip("sweep the focal plane through the scene's z range (Space)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
  ImGui::DragFloat("µm/s", &focus.playSpeedUmPerS, 0.05f, 0.05f, 20, "%.2f");
  tooltip("z-sweep speed, in µm per second");
  ImGui::TextDisabled("keys: W/PgUp up, S/PgDn down, Space play");
}

}  // namespace fluorosim::app
