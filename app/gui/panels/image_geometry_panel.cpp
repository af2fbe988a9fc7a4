#include <algorithm>

#include <imgui.h>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panel_util.h"
#include "app/gui/panels/panels.h"
#include "app/gui/schema_controls.h"
#include "render/scene/scene_schema.h"

namespace fluorosim::app {

void imageGeometryPanel(SceneDocument& doc, UiState& ui) {
  if (!ImGui::CollapsingHeader("Image")) return;
  const ImageGeometry& g = doc.scene().image;
  int size[2] = {g.width, g.height};
  const bool resized = ImGui::InputInt2("size (px)", size, ImGuiInputTextFlags_EnterReturnsTrue);
  tooltip(schemaTooltip(sceneSchemaObject("image").key("width")) + "\n\n" +
          schemaTooltip(sceneSchemaObject("image").key("height")) + "\n(Enter applies)");
  if (resized) {
    applyEdit(doc, ui, "image size", [&](Json& j) {
      j["image"]["width"] = std::clamp(size[0], 1, 16384);
      j["image"]["height"] = std::clamp(size[1], 1, 16384);
    });
  }
  double px = g.pixelUm;
  const bool pxChanged = ImGui::DragScalar("pixel (µm)", ImGuiDataType_Double, &px, 0.001f, nullptr, nullptr, "%.4f");
  schemaTooltipOnHover(sceneSchemaObject("image").key("pixel_um"));
  if (pxChanged && px > 0)
    applyEdit(
        doc, ui, "pixel size", [&](Json& j) { j["image"]["pixel_um"] = px; }, "pixel");
  endMergeIfDeactivated(doc);
  // The image model (docs/conventions.md): the physical pixel integral, or the paper's lookup at the centre.
  int model = doc.scene().imageModel == ImageModel::PixelIntegrated ? 0 : 1;
  if (ImGui::Combo("model", &model, "pixel-integrated (physical)\0point-lookup (the paper's)\0"))
    applyEdit(doc, ui, "image model", [&](Json& j) {
      j["image"]["model"] = imageModelName(model == 0 ? ImageModel::PixelIntegrated : ImageModel::PointLookup);
    });
  tooltip(schemaTooltip(sceneSchemaObject("image").key("model")) +
          "\npixel-integrated: each pixel integrates the continuous PSF over its area (exact)\n"
          "point-lookup: the PSF grid looked up at the pixel centre (1-15% from the physical image)");
  bool centred = !doc.json().contains("image") || !doc.json()["image"].contains("origin_um");
  ImGui::TextDisabled(centred ? "field of view centred on x = y = 0" : "origin (%.3f, %.3f) µm", g.originXUm,
                      g.originYUm);
  if (centred) return;
  if (ImGui::SmallButton("centre it"))
    applyEdit(doc, ui, "centre image", [](Json& j) { j["image"].erase("origin_um"); });
  tooltip("centre the field of view on x = y = 0: removes this key\n\n" +
          schemaTooltip(sceneSchemaObject("image").key("origin_um")));
}

}  // namespace fluorosim::app
