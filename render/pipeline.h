#pragma once
// The whole image pipeline of one scene, as the CLI, batch mode and lessons run
// it: sample → PSF → engine → camera. Each stage is a plain value.
#include <string>

#include "render/engine.h"
#include "render/scene.h"
#include "render/tiff_io.h"

namespace fluorosim {

struct PipelineResult {
  Fluorophores fluorophores;
  ImageStack stack;  // expected photons, or the camera's units when noise was applied
  RenderReport report;
};

// Renders every focal plane of the scene with the engine; fluorophores come from
// the scene's specimens unless given. The camera is applied per plane with
// frame = camera.frame + plane index when applyCameraModel is set.
// Applies the scene's camera to rendered planes on the engine's backend: plane p with
// frame = camera.frame + frameOffset + p (a new noise draw per plane).
void applyCameraToPlanes(Engine& engine, std::vector<Image>& planes, const CameraSpec& camera, uint64_t seed,
                         uint32_t frameOffset = 0, int threads = 0);

// The uint16 TIFF format for images from this camera: the counts themselves (UInt16Counts) when the
// camera was applied with units adu and an ADC of 1-16 bits, so every value is already an integer
// in 0-65535; otherwise rescaled to the maximum (UInt16).
TiffFormat tiff16FormatFor(const CameraSpec& camera, bool cameraApplied);

PipelineResult runPipeline(const Scene& scene, Engine& engine, bool applyCameraModel, int threads = 0,
                           const Fluorophores* given = nullptr);

}  // namespace fluorosim
