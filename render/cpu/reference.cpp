// reference/cpu: float64 gather with no shortcuts; the ground truth of docs/accuracy.md.
#include <chrono>

#include "render/cpu/cpu_engines.h"
#include "render/engine/engine.h"

namespace fluorosim {

namespace {
class ReferenceEngine : public Engine {
 public:
  std::string name() const override { return "reference/cpu"; }
  RenderResult render(const RenderRequest& rq) override {
    validateRequest(rq);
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
};
}  // namespace

std::unique_ptr<Engine> makeReferenceEngine() { return std::make_unique<ReferenceEngine>(); }

}  // namespace fluorosim
