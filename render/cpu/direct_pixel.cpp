// gather/cpu and splat/cpu under the pixel-integrated model (docs/accuracy.md): every (pixel, emitter) pair
// within reach evaluates the tabulated pixel-integrated PSF (render/psf/pixel_table.h: 6-point Lagrange in
// u, v and w, 216 taps). gather walks 16 x 16 pixel tiles, each with the emitters binned to it; splat walks
// the emitters in blocks and adds each to the pixels it reaches. In both, every pixel sums its emitters in
// input order in double, so the result does not depend on the thread count.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "render/cpu/cpu_engines.h"
#include "render/psf/pixel_table.h"

namespace fluorosim {

namespace {

constexpr int kTile = 16;
constexpr size_t kBlock = 256;

struct Axial {
  int k0 = -1;
  double a[6];
};

}  // namespace

RenderResult renderDirectPixelIntegrated(const RenderRequest& rq, const std::string& engine, bool pixelMajor) {
  auto t0 = std::chrono::steady_clock::now();
  validateRequest(rq);
  RenderResult out = blackResult(rq, engine);
  const Fluorophores& f = *rq.fluorophores;
  const PsfField& field = *rq.field;
  const ImageGeometry& g = rq.geometry;
  const int threads = out.report.threads;
  std::shared_ptr<PixelTable> table = pixelTableFor(*rq.field, g.pixelUm, rq.threads);
  const double reach = table->reachUm();
  std::vector<Axial> ax(f.size());
  std::vector<double> acc(g.pixelCount());
  for (size_t plane = 0; plane < rq.focalZUm.size(); ++plane) {
    const double zf = rq.focalZUm[plane];
    int kLo = field.offsets(), kHi = -1;
    for (size_t n = 0; n < f.size(); ++n) {
      ax[n].k0 = -1;
      if (field.axialWeights(zf - f.z[n], ax[n].k0, ax[n].a)) kLo = std::min(kLo, ax[n].k0), kHi = std::max(kHi, ax[n].k0 + 5);
      else ax[n].k0 = -1;
    }
    if (kHi < kLo) continue;
    table->prepare(kLo, kHi - kLo + 1);
    std::fill(acc.begin(), acc.end(), 0.0);
    // Pixel columns [i0, i1] of row j whose centres lie within the reach of emitter n.
    auto span = [&](size_t n, int j, int& i0, int& i1) {
      const double v = g.pixelCentreY(j) - f.y[n];
      if (!(std::fabs(v) < reach)) return false;
      const double s = std::sqrt(reach * reach - v * v);
      i0 = std::max(0, static_cast<int>(std::floor((f.x[n] - s - g.originXUm) / g.pixelUm)));
      i1 = std::min(g.width - 1, static_cast<int>(std::ceil((f.x[n] + s - g.originXUm) / g.pixelUm)));
      return i0 <= i1;
    };
    auto add = [&](size_t n, int i, int j) {
      acc[static_cast<size_t>(j) * g.width + i] +=
          f.brightness[n] * table->value(g.pixelCentreX(i) - f.x[n], g.pixelCentreY(j) - f.y[n], ax[n].k0, ax[n].a);
    };
    if (pixelMajor) {
      // gather: bin emitters (in order) into the tiles their reach touches; each tile sums its bins.
      const int tilesX = (g.width + kTile - 1) / kTile, tilesY = (g.height + kTile - 1) / kTile;
      std::vector<std::vector<uint32_t>> bins(static_cast<size_t>(tilesX) * tilesY);
      for (size_t n = 0; n < f.size(); ++n) {
        if (ax[n].k0 < 0) continue;
        const double x0 = (f.x[n] - reach - g.originXUm) / g.pixelUm, x1 = (f.x[n] + reach - g.originXUm) / g.pixelUm;
        const double y0 = (f.y[n] - reach - g.originYUm) / g.pixelUm, y1 = (f.y[n] + reach - g.originYUm) / g.pixelUm;
        if (x1 < 0 || y1 < 0 || x0 > g.width || y0 > g.height) continue;
        const int tx0 = std::max(0, static_cast<int>(x0)) / kTile, tx1 = std::min(g.width - 1, static_cast<int>(x1)) / kTile;
        const int ty0 = std::max(0, static_cast<int>(y0)) / kTile, ty1 = std::min(g.height - 1, static_cast<int>(y1)) / kTile;
        for (int ty = ty0; ty <= ty1; ++ty)
          for (int tx = tx0; tx <= tx1; ++tx) bins[static_cast<size_t>(ty) * tilesX + tx].push_back(static_cast<uint32_t>(n));
      }
      parallelFor(threads, bins.size(), [&](size_t b0, size_t b1) {
        for (size_t b = b0; b < b1; ++b) {
          const int tx = static_cast<int>(b % tilesX), ty = static_cast<int>(b / tilesX);
          const int ia = tx * kTile, ib = std::min(g.width, ia + kTile) - 1;
          for (int j = ty * kTile; j < std::min(g.height, (ty + 1) * kTile); ++j)
            for (uint32_t n : bins[b]) {
              int i0, i1;
              if (!span(n, j, i0, i1)) continue;
              for (int i = std::max(i0, ia); i <= std::min(i1, ib); ++i) add(n, i, j);
            }
        }
      });
    } else {
      // splat: emitters in blocks; within a block every row adds the block's emitters in order.
      for (size_t e0 = 0; e0 < f.size(); e0 += kBlock) {
        const size_t e1 = std::min(f.size(), e0 + kBlock);
        parallelFor(threads, static_cast<size_t>(g.height), [&](size_t j0, size_t j1) {
          for (size_t n = e0; n < e1; ++n) {
            if (ax[n].k0 < 0) continue;
            for (size_t j = j0; j < j1; ++j) {
              int i0, i1;
              if (!span(n, static_cast<int>(j), i0, i1)) continue;
              for (int i = i0; i <= i1; ++i) add(n, i, static_cast<int>(j));
            }
          }
        });
      }
    }
    Image& img = out.stack.planes[plane];
    for (size_t p = 0; p < acc.size(); ++p) img.pixels[p] = static_cast<float>(acc[p]);
  }
  std::ostringstream notes;
  notes << "pixel-integrated: table at pixel/" << table->refinement() << ", 6x6x6 Lagrange taps, reach "
        << std::round(reach * 100) / 100 << " um";
  out.report.notes = notes.str();
  out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace fluorosim
