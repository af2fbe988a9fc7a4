// splat/cpu (the paper's billboard): per fluorophore, add its trilinearly interpolated
// PSF slice over the pixels it reaches, into double accumulators. Threads own bands of
// rows and every pixel receives its fluorophores in order, so the result does not
// depend on the thread count, and matches gather to rounding.
#include <chrono>

#include "render/cpu/cpu_engines.h"
#include "render/engine/engine.h"

namespace fluorosim {

namespace {
class SplatEngine : public Engine {
 public:
  std::string name() const override { return "splat/cpu"; }
  RenderResult render(const RenderRequest& rq) override {
    if (rq.imageModel == ImageModel::PixelIntegrated) return renderDirectPixelIntegrated(rq, name(), false);
    auto t0 = std::chrono::steady_clock::now();
    PreparedPsf prep;
    RenderResult out = beginRender(rq, name(), prep);
    const Fluorophores& f = *rq.fluorophores;
    const ImageGeometry& g = rq.geometry;
    if (!prep.empty()) {
      const Psf& p = prep.psf;
      const size_t sliceSize = static_cast<size_t>(p.nx) * p.ny;
      std::vector<double> acc(g.pixelCount());
      for (size_t plane = 0; plane < rq.focalZUm.size(); ++plane) {
        const double zf = rq.focalZUm[plane];
        std::fill(acc.begin(), acc.end(), 0.0);
        const int bands = out.report.threads;
        parallelFor(bands, static_cast<size_t>(bands), [&](size_t b0, size_t b1) {
          AxisSpan sx, sy;
          for (size_t band = b0; band < b1; ++band) {
            const int r0 = static_cast<int>(band * g.height / bands), r1 = static_cast<int>((band + 1) * g.height / bands);
            for (size_t n = 0; n < f.size(); ++n) {
              int k;
              double wz;
              if (!axialTaps(prep, zf, f.z[n], k, wz)) continue;
              // Rows first: most fluorophores miss a band.
              axisSpan(g.originYUm, g.pixelUm, g.height, f.y[n], p.dyUm, p.cy, p.ny, sy);
              if (!sy.count || sy.first >= r1 || sy.first + sy.count <= r0) continue;
              axisSpan(g.originXUm, g.pixelUm, g.width, f.x[n], p.dxUm, p.cx, p.nx, sx);
              if (!sx.count) continue;
              const float fz = static_cast<float>(wz), b = f.brightness[n];
              const float* s0 = &p.data[k * sliceSize];
              const float* s1 = &p.data[std::min(k + 1, p.nz - 1) * sliceSize];
              const int ja = std::max(r0, sy.first), jb = std::min(r1, sy.first + sy.count);
              for (int j = ja; j < jb; ++j) {
                const int t = j - sy.first;
                const float fy = sy.w[t];
                const float *a0 = s0 + sy.i0[t] * p.nx, *c0 = s0 + sy.i1[t] * p.nx;
                const float *a1 = s1 + sy.i0[t] * p.nx, *c1 = s1 + sy.i1[t] * p.nx;
                double* row = &acc[static_cast<size_t>(j) * g.width + sx.first];
                for (int q = 0; q < sx.count; ++q) {
                  const int x0 = sx.i0[q], x1 = sx.i1[q];
                  const float fx = sx.w[q];
                  float a = a0[x0] + fx * (a0[x1] - a0[x0]), c = c0[x0] + fx * (c0[x1] - c0[x0]);
                  float v = a + fy * (c - a);
                  if (fz != 0) {
                    float a2 = a1[x0] + fx * (a1[x1] - a1[x0]), c2 = c1[x0] + fx * (c1[x1] - c1[x0]);
                    v += fz * (a2 + fy * (c2 - a2) - v);
                  }
                  row[q] += static_cast<double>(b * v);
                }
              }
            }
          }
        });
        Image& img = out.stack.planes[plane];
        for (size_t i = 0; i < acc.size(); ++i) img.pixels[i] = static_cast<float>(acc[i]);
      }
    }
    out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
};
}  // namespace

std::unique_ptr<Engine> makeSplatEngine() { return std::make_unique<SplatEngine>(); }

}  // namespace fluorosim
