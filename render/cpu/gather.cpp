// gather/cpu: per pixel, the sum over fluorophores of the trilinear PSF lookup (the
// paper's gather), in float lookups with double partial sums, skipping pixels outside
// every specimen's screen-space rectangle (dilated by the PSF reach) and, within them,
// fluorophores whose PSF footprint misses the pixel's 16x16 tile.
#include <chrono>

#include "render/cpu/cpu_engines.h"
#include "render/engine/engine.h"

namespace fluorosim {

namespace {
constexpr int kTile = 16;

class GatherEngine : public Engine {
 public:
  std::string name() const override { return "gather/cpu"; }
  RenderResult render(const RenderRequest& rq) override {
    if (rq.imageModel == ImageModel::PixelIntegrated) return renderDirectPixelIntegrated(rq, name(), true);
    auto t0 = std::chrono::steady_clock::now();
    PreparedPsf prep;
    RenderResult out = beginRender(rq, name(), prep);
    const Fluorophores& f = *rq.fluorophores;
    const ImageGeometry& g = rq.geometry;
    if (!prep.empty()) {
      const Psf& p = prep.psf;
      std::vector<PixelRect> rects = specimenRects(f, p, g);
      const int tilesX = (g.width + kTile - 1) / kTile, tilesY = (g.height + kTile - 1) / kTile;
      std::vector<char> tileLive(static_cast<size_t>(tilesX) * tilesY, 0);
      size_t livePixels = 0;
      for (const PixelRect& r : rects)
        for (int ty = r.y0 / kTile; ty <= r.y1 / kTile; ++ty)
          for (int tx = r.x0 / kTile; tx <= r.x1 / kTile; ++tx) tileLive[ty * tilesX + tx] = 1;
      for (char c : tileLive) livePixels += c ? kTile * kTile : 0;
      const double rx = std::max(p.cx, p.nx - 1 - p.cx) * p.dxUm, ry = std::max(p.cy, p.ny - 1 - p.cy) * p.dyUm;
      for (size_t plane = 0; plane < rq.focalZUm.size(); ++plane) {
        const double zf = rq.focalZUm[plane];
        // Bin fluorophores (in order) into the tiles their footprint reaches.
        std::vector<std::vector<uint32_t>> bins(tileLive.size());
        std::vector<int> slice(f.size());
        std::vector<float> sliceW(f.size());
        for (size_t n = 0; n < f.size(); ++n) {
          int k;
          double wz;
          if (!axialTaps(prep, zf, f.z[n], k, wz)) continue;
          slice[n] = k;
          sliceW[n] = static_cast<float>(wz);
          double x0 = std::floor((f.x[n] - rx - g.originXUm) / g.pixelUm - 0.5) - 1;
          double x1 = std::ceil((f.x[n] + rx - g.originXUm) / g.pixelUm - 0.5) + 1;
          double y0 = std::floor((f.y[n] - ry - g.originYUm) / g.pixelUm - 0.5) - 1;
          double y1 = std::ceil((f.y[n] + ry - g.originYUm) / g.pixelUm - 0.5) + 1;
          if (x1 < 0 || y1 < 0 || x0 > g.width - 1 || y0 > g.height - 1) continue;
          int tx0 = static_cast<int>(std::max(0.0, x0)) / kTile, tx1 = static_cast<int>(std::min(g.width - 1.0, x1)) / kTile;
          int ty0 = static_cast<int>(std::max(0.0, y0)) / kTile, ty1 = static_cast<int>(std::min(g.height - 1.0, y1)) / kTile;
          for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx)
              if (tileLive[ty * tilesX + tx]) bins[ty * tilesX + tx].push_back(static_cast<uint32_t>(n));
        }
        Image& img = out.stack.planes[plane];
        // Each pixel sums its fluorophores in order: independent of the thread count.
        parallelFor(out.report.threads, bins.size(), [&](size_t b0, size_t b1) {
          for (size_t b = b0; b < b1; ++b) {
            if (bins[b].empty()) continue;
            int tx = static_cast<int>(b % tilesX), ty = static_cast<int>(b / tilesX);
            for (int j = ty * kTile; j < std::min(g.height, (ty + 1) * kTile); ++j) {
              double py = g.pixelCentreY(j);
              for (int i = tx * kTile; i < std::min(g.width, (tx + 1) * kTile); ++i) {
                double px = g.pixelCentreX(i), sum = 0;
                for (uint32_t n : bins[b]) {
                  int ix, iy;
                  double wx, wy;
                  if (!axisWeights((px - f.x[n]) / p.dxUm + p.cx, p.nx, ix, wx)) continue;
                  if (!axisWeights((py - f.y[n]) / p.dyUm + p.cy, p.ny, iy, wy)) continue;
                  const int k = slice[n], k1 = std::min(k + 1, p.nz - 1);
                  int ix1 = std::min(ix + 1, p.nx - 1), iy1 = std::min(iy + 1, p.ny - 1);
                  float fx = static_cast<float>(wx), fy = static_cast<float>(wy), fz = sliceW[n];
                  auto bil = [&](int kk) {
                    float a = p.at(ix, iy, kk) + fx * (p.at(ix1, iy, kk) - p.at(ix, iy, kk));
                    float c = p.at(ix, iy1, kk) + fx * (p.at(ix1, iy1, kk) - p.at(ix, iy1, kk));
                    return a + fy * (c - a);
                  };
                  float v0 = bil(k), v = fz == 0 ? v0 : v0 + fz * (bil(k1) - v0);
                  sum += static_cast<double>(f.brightness[n] * v);
                }
                img.at(i, j) = static_cast<float>(sum);
              }
            }
          }
        });
      }
      out.report.notes = std::to_string(rects.size()) + " specimen rectangle" + (rects.size() == 1 ? "" : "s") +
                         " cover " + std::to_string(std::min(livePixels, g.pixelCount()) * 100 / g.pixelCount()) +
                         "% of the pixels";
    }
    out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
};
}  // namespace

std::unique_ptr<Engine> makeGatherEngine() { return std::make_unique<GatherEngine>(); }

}  // namespace fluorosim
