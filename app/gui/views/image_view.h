#pragma once
// The image view window: the simulated image (and the experiment beside, blended or
// differenced) with zoom, pan, scale bar, cursor readout, the line profile tool and its plot.
#include <GL/glew.h>

#include "app/gui/render_worker.h"
#include "app/gui/state/display_state.h"
#include "app/gui/state/experiment_state.h"
#include "app/gui/state/profile_state.h"
#include "app/gui/state/ui_state.h"

namespace fluorosim::app {

// What the image view shows (read only).
struct ImageViewInputs {
  const PipelineResult* result = nullptr;  // on screen (null before the first)
  const CameraSpec* camera = nullptr;      // the scene's
  bool noise = true;                       // the noise setting (units of the readout)
  bool busy = false;                       // the worker is rendering
  GLuint imageTex = 0, experimentTex = 0;
};

// Draws the image view at (x, y, w, h) (logical pixels); edits the display and the profile,
// sets ui.rects.image / imageDrawn and opens the profile CSV dialog.
void imageViewPanel(DisplayState& display, ProfileState& profile, const ExperimentState& experiment,
                    const ImageViewInputs& in, UiState& ui, float x, float y, float w, float h);

}  // namespace fluorosim::app
