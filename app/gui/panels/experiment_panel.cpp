#include <algorithm>

#include <imgui.h>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panel_util.h"
#include "app/gui/panels/panels.h"

namespace fluorosim::app {

void experimentPanel(ExperimentState& e, UiState& ui, DisplayState& display) {
  if (!ImGui::CollapsingHeader("Experimental image")) return;
  if (ImGui::Button("Load TIFF stack..."))
    openFileDialog(ui.dialog, "Load experiment", kLoadExp, false, {"tif", "tiff"});
  tooltip("load a measured TIFF stack to compare with the simulated image (its voxel size from ImageJ metadata)");
  if (!e.loaded()) {
    ImGui::TextDisabled("none loaded (or drop a .tif on the window)");
    return;
  }
  ImGui::TextWrapped("%s: %dx%dx%d", baseName(e.path).c_str(), e.stack.width, e.stack.height, e.stack.depth);
  bool ch = false;
  ch |= ImGui::InputDouble("pixel (µm)", &e.pixelUm, 0, 0, "%.4f");
  tooltip("the experiment's pixel size in the sample, in µm");
  ch |= ImGui::InputDouble("z spacing (µm)", &e.spacingUm, 0, 0, "%.4f");
  tooltip("the distance between the experiment's planes, in µm");
  ch |= ImGui::InputDouble("plane 0 z (µm)", &e.firstZUm, 0, 0, "%.4f");
  tooltip("the z of the experiment's first plane, in µm (the plane nearest the focal plane is compared)");
  ch |= ImGui::Combo("show", &e.compareMode, kCompareModes, 4);
  tooltip("how the image view shows the experiment: off, side by side, blended or their difference");
  if (e.compareMode == 2) {
    ch |= ImGui::SliderFloat("blend", &e.blend, 0, 1);
    tooltip("0: the simulated image only, 1: the experiment only");
  }
  ch |= ImGui::Checkbox("rescale simulated to experiment range", &e.rescale);
  tooltip("map the simulated image's range onto the experiment's before comparing");
  e.pixelUm = std::max(e.pixelUm, 1e-6);
  if (ch) {
    e.key.clear();
    display.imageStale = true;
  }
  ImGui::Text("plane %d; NCC %.4f", e.planeIndex, e.ncc);
}

}  // namespace fluorosim::app
