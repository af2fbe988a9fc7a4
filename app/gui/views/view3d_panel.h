#pragma once
// The 3D view window: the View3d image, mouse orbit/pan/zoom, axis labels and the focal plane line.
#include "app/gui/render_worker.h"
#include "app/gui/state/ui_state.h"
#include "app/gui/views/view3d.h"

namespace fluorosim::app {

// Draws the 3D view at (x, y, w, h) (logical pixels) with the scene's field of view and the
// focal plane at focusZUm; sets ui.rects.view3d; returns true when a reset of the camera was asked.
bool view3dPanel(View3d& view, View3dScene& drawn, const Scene& scene, double focusZUm, const PipelineResult* result,
                 UiState& ui, float x, float y, float w, float h);

}  // namespace fluorosim::app
