// reference/cpu: float64, no shortcuts; the ground truth of docs/accuracy.md. Point-lookup: the
// trilinear lookup of the PSF grid at each pixel centre. Pixel-integrated: the continuous PSF at the
// emitter's exact offset integrated over each pixel by the field's Gauss-Legendre rule.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "render/cpu/cpu_engines.h"
#include "render/engine/engine.h"

namespace fluorosim {

namespace {
class ReferenceEngine : public Engine {
 public:
  std::string name() const override { return "reference/cpu"; }
  RenderResult render(const RenderRequest& rq) override {
    validateRequest(rq);
    if (rq.imageModel == ImageModel::PixelIntegrated) return renderPixelIntegrated(rq);
    auto t0 = std::chrono::steady_clock::now();
    const Fluorophores& f = *rq.fluorophores;
    const Psf& psf = *rq.psf;
    const ImageGeometry& g = rq.geometry;
    RenderResult out;
    out.report.engine = name();
    out.report.threads = resolveThreads(rq.threads);
    for (double zf : rq.focalZUm) {
      Image img(g);
      // Each pixel is summed in fluorophore order by one thread: the result
      // does not depend on the thread count.
      parallelFor(out.report.threads, static_cast<size_t>(g.height), [&](size_t j0, size_t j1) {
        for (size_t j = j0; j < j1; ++j) {
          double py = g.pixelCentreY(static_cast<int>(j));
          for (int i = 0; i < g.width; ++i) {
            double px = g.pixelCentreX(i);
            double sum = 0;
            for (size_t n = 0; n < f.size(); ++n)
              sum += static_cast<double>(f.brightness[n]) * psf.sample(px - f.x[n], py - f.y[n], zf - f.z[n]);
            img.at(i, static_cast<int>(j)) = static_cast<float>(sum);
          }
        }
      });
      out.stack.planes.push_back(std::move(img));
      out.stack.zUm.push_back(zf);
    }
    out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }

 private:
  // Emitters in blocks of kBlock: the block's radial rows (one per emitter, at its exact offset) are made in
  // parallel, then every pixel adds the block's emitters in input order, so the sum per pixel runs in
  // fluorophore order and the result does not depend on the thread count.
  RenderResult renderPixelIntegrated(const RenderRequest& rq) const {
    constexpr size_t kBlock = 64;
    auto t0 = std::chrono::steady_clock::now();
    const Fluorophores& f = *rq.fluorophores;
    const PsfField& field = *rq.field;
    const ImageGeometry& g = rq.geometry;
    const PixelRule rule = field.pixelRule(g.pixelUm);
    RenderResult out = blackResult(rq, name());
    const int threads = out.report.threads;
    const double half = g.pixelUm * std::sqrt(0.5);  // a pixel's corners from its centre
    // A measured field's rows are whole planes: fewer at a time.
    const size_t block = field.radial() ? kBlock : std::max<size_t>(1, std::min<size_t>(kBlock, (size_t(1) << 24) / (size_t(field.planeSize()) * field.planeSize())));
    std::vector<std::vector<double>> rows(block);
    std::vector<double> acc(g.pixelCount());
    for (size_t plane = 0; plane < rq.focalZUm.size(); ++plane) {
      const double zf = rq.focalZUm[plane];
      std::fill(acc.begin(), acc.end(), 0.0);
      for (size_t b0 = 0; b0 < f.size(); b0 += block) {
        const size_t nb = std::min(block, f.size() - b0);
        parallelFor(threads, nb, [&](size_t a, size_t b) {
          for (size_t q = a; q < b; ++q) field.row(zf - f.z[b0 + q], rows[q]);
        });
        parallelFor(threads, static_cast<size_t>(g.height), [&](size_t j0, size_t j1) {
          for (size_t q = 0; q < nb; ++q) {
            const size_t n = b0 + q;
            const double w = zf - f.z[n], reach = field.reachUm() + half;
            if (!(w >= field.minOffsetUm() && w <= field.maxOffsetUm())) continue;
            const double bright = f.brightness[n];
            for (size_t j = j0; j < j1; ++j) {
              const double v = g.pixelCentreY(static_cast<int>(j)) - f.y[n];
              if (std::fabs(v) > reach) continue;
              const double span = std::sqrt(reach * reach - v * v);
              int i0 = std::max(0, static_cast<int>(std::floor((f.x[n] - span - g.originXUm) / g.pixelUm)));
              int i1 = std::min(g.width - 1, static_cast<int>(std::ceil((f.x[n] + span - g.originXUm) / g.pixelUm)));
              for (int i = i0; i <= i1; ++i)
                acc[j * g.width + i] += bright * field.pixelIntegral(rows[q], g.pixelCentreX(i) - f.x[n], v, rule);
            }
          }
        });
      }
      Image& img = out.stack.planes[plane];
      for (size_t p = 0; p < acc.size(); ++p) img.pixels[p] = static_cast<float>(acc[p]);
    }
    out.report.notes = "pixel-integrated: " + std::to_string(rule.x.size()) + "x" + std::to_string(rule.x.size()) +
                       " Gauss-Legendre nodes per pixel, reach " + std::to_string(field.reachUm()).substr(0, 5) + " um";
    out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
};
}  // namespace

std::unique_ptr<Engine> makeReferenceEngine() { return std::make_unique<ReferenceEngine>(); }

}  // namespace fluorosim
