#include "render/pipeline.h"

#include "render/limits.h"

namespace fluorosim {

void applyCameraToPlanes(Engine& engine, std::vector<Image>& planes, const CameraSpec& camera, uint64_t seed,
                         uint32_t frameOffset, int threads) {
  const CameraKernelParams base = cameraKernelParams(camera, seed);
  for (size_t p = 0; p < planes.size(); ++p) {
    CameraKernelParams params = base;
    params.frame += frameOffset + static_cast<uint32_t>(p);
    engine.applyCamera(planes[p], params, threads);
  }
}

TiffFormat tiff16FormatFor(const CameraSpec& camera, bool cameraApplied) {
  return cameraApplied && camera.units == "adu" && camera.bits >= 1 && camera.bits <= 16
             ? TiffFormat::UInt16Counts
             : TiffFormat::UInt16;
}

PipelineResult runPipeline(const Scene& scene, Engine& engine, bool applyCameraModel, int threads,
                           const Fluorophores* given) {
  PipelineResult out;
  const ResourceLimits& limits = scene.limits;  // the scene's "limits" (CLI flags applied over them)
  ScopedResourceLimits scope(limits);          // for the loaders, sampling and a measured PSF's import
  checkSceneLimits(scene, limits);             // image, stack and PSF sizes before anything is allocated
  out.fluorophores = given ? *given : sampleScene(scene);
  checkFluorophores(out.fluorophores.size(), scene.file.empty() ? "scene" : scene.file, "specimens", limits);
  Psf psf = makePsf(scene.psf);
  RenderRequest rq;
  rq.fluorophores = &out.fluorophores;
  rq.psf = &psf;
  rq.geometry = scene.image;
  rq.focalZUm = scene.focusZUm;
  rq.threads = threads;
  RenderResult r = engine.render(rq);
  out.stack = std::move(r.stack);
  out.report = r.report;
  if (applyCameraModel) applyCameraToPlanes(engine, out.stack.planes, scene.camera, scene.seed, 0, threads);
  return out;
}

}  // namespace fluorosim
