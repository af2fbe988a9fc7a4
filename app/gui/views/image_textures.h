#pragma once
// The GL textures of the image view and the PSF views, mapped from the shown result with the
// display state (contrast, colormap, compare mode).
#include <GL/glew.h>

#include <cstdint>
#include <vector>

#include "app/gui/render_worker.h"
#include "app/gui/state/display_state.h"
#include "app/gui/state/experiment_state.h"

namespace fluorosim::app {

// Uploads an image to a texture (made on first use) through a colormap, with contrast from its 0.5-99.5 percentiles.
void uploadImageTexture(GLuint& tex, const Image& image, int colormap);

class ImageTextures {
 public:
  ImageTextures() = default;
  ImageTextures(const ImageTextures&) = delete;
  ImageTextures& operator=(const ImageTextures&) = delete;
  ~ImageTextures();
  // Maps the result's image (or SNR map) to the image texture (and the experiment's, side by
  // side); picks the experimental plane and, with auto contrast, sets display's limits.
  void updateImage(const PipelineResult& result, const CameraSpec& camera, DisplayState& display,
                   ExperimentState& experiment);
  // The PSF's in-focus xy slice and its xz section (z up), log or linear.
  void updatePsf(const Psf& psf, bool logScale);
  GLuint image = 0, experiment = 0, psfXy = 0, psfXz = 0;
  GLuint hypotheses[3] = {0, 0, 0};  // Compare hypotheses: A, B, the evidence map
  // The image texture's RGBA as last uploaded (top row first), for Save figure.
  std::vector<uint8_t> imageRgba;
  int imageWidth = 0, imageHeight = 0;
};

}  // namespace fluorosim::app
