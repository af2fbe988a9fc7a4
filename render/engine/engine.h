#pragma once
// The one renderer interface (docs/conventions.md, docs/accuracy.md): fluorophores,
// a PSF, an image geometry and focal planes in, expected-photon float images out.
// Engines are chosen by (algorithm, backend) through the factory (render/engine/factory.h) only.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/base/image.h"
#include "render/base/parallel.h"
#include "render/camera/camera_kernel.h"
#include "render/engine/engine_types.h"
#include "render/psf/psf.h"
#include "render/psf/psf_field.h"
#include "sampling/fluorophores.h"

namespace fluorosim {

struct RenderRequest {
  const Fluorophores* fluorophores = nullptr;
  const Psf* psf = nullptr;
  ImageGeometry geometry;
  std::vector<double> focalZUm;  // one plane or a z-stack
  int threads = 0;               // 0: all hardware threads
  // Lateral PSF crop: fraction of each slice's energy kept. 1 (default) crops only
  // all-zero borders, which changes nothing; below 1 is a documented approximation.
  double psfKeepEnergy = 1.0;
  // For algorithm "auto": the relative L2 error (vs reference) the choice must meet.
  double accuracyTarget = 1e-5;
  // The image model (docs/conventions.md). PointLookup evaluates the grid `psf`; PixelIntegrated
  // integrates the continuous `field` over each pixel (then `psf` is not read and may be null).
  ImageModel imageModel = ImageModel::PointLookup;
  const PsfField* field = nullptr;
};

// What an engine did, for the CLI's report and the app's status line.
struct RenderReport {
  std::string engine;   // "reference/cpu", ...
  double ms = 0;        // engine work only
  int threads = 1;
  long long slabsConvolved = 0, slabsSkipped = 0;
  std::string psfCrop;  // e.g. "psf 150x150x41 -> 96x96x23 for this scene"
  std::string notes;     // what else it did (slabs, resampling, auto's choice...)
};

struct RenderResult {
  ImageStack stack;
  RenderReport report;
};

class Engine {
 public:
  virtual ~Engine() = default;
  // "algorithm/backend".
  virtual std::string name() const = 0;
  // Renders every focal plane; throws Error on bad input (NaN coordinates...).
  virtual RenderResult render(const RenderRequest& request) = 0;
  // Applies the camera transform (cameraPixel of render/camera_kernel.h) in place to an
  // image of pixel values, on this engine's backend. Every backend gives the CPU's image
  // bit for bit except in the astronomically rare pixel where a device's log/exp/cos rounding
  // flips a draw (docs/camera.md). The default runs on the CPU with `threads` threads (0: all).
  virtual void applyCamera(Image& image, const CameraKernelParams& params, int threads = 0);
  // Whether this engine computes the image model (the CUDA engines: point-lookup only, for now). Backend
  // auto renders a model its chosen engine does not compute on the next backend that does.
  virtual bool computes(ImageModel) const { return true; }
};

// Checks a request before any work (finite inputs, a usable PSF); throws Error.
void validateRequest(const RenderRequest& request);

// For engines that compute the point-lookup model only: throws Error "<engine>: the pixel-integrated image
// model is not implemented on this engine yet ..." for a pixel-integrated request (the pipeline then
// renders on the CPU and says why).
void requirePointLookup(const RenderRequest& request, const std::string& engine);

}  // namespace fluorosim
