// The engine interface's shared pieces: the CPU camera default, request checks, the per-specimen
// pixel rectangles and the start of every render (the factory is render/engine/factory.cpp).
#include "render/engine/engine.h"

#include <algorithm>
#include <cmath>

#include "render/base/error.h"
#include "render/camera/camera.h"
#include "render/cpu/cpu_engines.h"

namespace fluorosim {

void Engine::applyCamera(Image& image, const CameraKernelParams& params, int threads) {
  fluorosim::applyCamera(image, params, threads);
}

void validateRequest(const RenderRequest& rq) {
  if (rq.imageModel == ImageModel::PixelIntegrated) {
    if (!rq.fluorophores || !rq.field) throw Error("render: missing fluorophores or continuous PSF");
  } else {
    if (!rq.fluorophores || !rq.psf) throw Error("render: missing fluorophores or PSF");
    const Psf& p = *rq.psf;
    if (p.nx < 1 || p.ny < 1 || p.nz < 1 || p.data.size() != static_cast<size_t>(p.nx) * p.ny * p.nz)
      throw Error("render: the PSF is empty or inconsistent");
    if (!(p.dxUm > 0 && p.dyUm > 0 && p.dzUm > 0)) throw Error("render: the PSF voxel size must be positive");
  }
  const ImageGeometry& g = rq.geometry;
  if (g.width < 1 || g.height < 1 || !(g.pixelUm > 0) || !std::isfinite(g.originXUm) || !std::isfinite(g.originYUm))
    throw Error("render: invalid image geometry (size and pixel size must be positive)");
  if (rq.focalZUm.empty()) throw Error("render: no focal plane");
  for (double z : rq.focalZUm)
    if (!std::isfinite(z)) throw Error("render: non-finite focal plane z");
  const Fluorophores& f = *rq.fluorophores;
  if (f.y.size() != f.size() || f.z.size() != f.size() || f.brightness.size() != f.size() ||
      (!f.specimen.empty() && f.specimen.size() != f.size()))
    throw Error("render: fluorophore arrays of different lengths");
  if (f.size() > 0xffffffffull) throw Error("render: more than 2^32 - 1 fluorophores");
  if (!(rq.psfKeepEnergy > 0 && rq.psfKeepEnergy <= 1)) throw Error("render: psfKeepEnergy must be in (0, 1]");
  validateFluorophores(f);
}

void requirePointLookup(const RenderRequest& rq, const std::string& engine) {
  if (rq.imageModel == ImageModel::PixelIntegrated)
    throw Error(engine + ": the pixel-integrated image model is not implemented on this engine yet (the CPU's "
                         "engines render it; --image-model point-lookup renders the paper's model here)");
}

std::vector<PixelRect> specimenRects(const Fluorophores& f, const Psf& psf, const ImageGeometry& g) {
  struct Box {
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  };
  std::vector<Box> boxes;
  std::vector<int32_t> ids;
  for (size_t n = 0; n < f.size(); ++n) {
    int32_t s = f.specimen.empty() ? -1 : f.specimen[n];
    size_t b = 0;
    while (b < ids.size() && ids[b] != s) ++b;  // a scene has few specimens
    if (b == ids.size()) {
      ids.push_back(s);
      boxes.emplace_back();
    }
    Box& box = boxes[b];
    box.x0 = std::min<double>(box.x0, f.x[n]);
    box.x1 = std::max<double>(box.x1, f.x[n]);
    box.y0 = std::min<double>(box.y0, f.y[n]);
    box.y1 = std::max<double>(box.y1, f.y[n]);
  }
  std::vector<PixelRect> rects;
  double rx = std::max(psf.cx, psf.nx - 1 - psf.cx) * psf.dxUm, ry = std::max(psf.cy, psf.ny - 1 - psf.cy) * psf.dyUm;
  for (const Box& b : boxes) {
    // Pixel i is reached when its centre is within the reach of some emitter (one pixel of margin).
    double x0 = std::floor((b.x0 - rx - g.originXUm) / g.pixelUm - 0.5) - 1;
    double x1 = std::ceil((b.x1 + rx - g.originXUm) / g.pixelUm - 0.5) + 1;
    double y0 = std::floor((b.y0 - ry - g.originYUm) / g.pixelUm - 0.5) - 1;
    double y1 = std::ceil((b.y1 + ry - g.originYUm) / g.pixelUm - 0.5) + 1;
    PixelRect r{static_cast<int>(std::max(0.0, x0)), static_cast<int>(std::min(g.width - 1.0, x1)),
                static_cast<int>(std::max(0.0, y0)), static_cast<int>(std::min(g.height - 1.0, y1))};
    if (x1 >= 0 && y1 >= 0 && x0 <= g.width - 1 && y0 <= g.height - 1 && r.x0 <= r.x1 && r.y0 <= r.y1)
      rects.push_back(r);
  }
  return rects;
}

RenderResult blackResult(const RenderRequest& rq, const std::string& engine) {
  RenderResult out;
  out.report.engine = engine;
  out.report.threads = resolveThreads(rq.threads);
  for (double z : rq.focalZUm) {
    out.stack.planes.emplace_back(rq.geometry);
    out.stack.zUm.push_back(z);
  }
  return out;
}

RenderResult beginRender(const RenderRequest& rq, const std::string& engine, PreparedPsf& prep) {
  validateRequest(rq);
  prep = preparePsf(*rq.psf, *rq.fluorophores, rq.geometry, rq.focalZUm, rq.psfKeepEnergy);
  RenderResult out = blackResult(rq, engine);
  out.report.psfCrop = prep.report;
  return out;
}

}  // namespace fluorosim
