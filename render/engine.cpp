// The engine factory: the one place that decides where work runs.
#include "render/engine.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>

#include "render/camera.h"
#include "render/engines_cpu.h"
#ifdef FLUOROSIM_WITH_CUDA
#include "render/cuda/cuda_engines.h"
#endif
#ifdef FLUOROSIM_WITH_GL
#include "render/gl/gl_engines.h"
#endif
#include "sampling/error.h"

namespace fluorosim {

const std::vector<std::string>& algorithmNames() {
  static const std::vector<std::string> names{"reference", "gather", "splat", "fourier", "fourier-paper", "auto"};
  return names;
}

const std::vector<std::string>& backendNames() {
  static const std::vector<std::string> names{"cpu", "cuda", "gl", "auto"};
  return names;
}

void Engine::applyCamera(Image& image, const CameraKernelParams& params, int threads) {
  fluorosim::applyCamera(image, params, threads);
}

int resolveThreads(int requested) {
  if (requested > 0) return requested;
  unsigned h = std::thread::hardware_concurrency();
  return h ? static_cast<int>(h) : 1;
}

void parallelFor(int threads, size_t n, const std::function<void(size_t, size_t)>& fn) {
  threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<size_t>(n, 1))));
  if (threads == 1 || n < 2) {
    fn(0, n);
    return;
  }
  std::vector<std::thread> pool;
  size_t chunk = (n + threads - 1) / threads;
  std::exception_ptr error;
  std::mutex m;
  for (int t = 0; t < threads; ++t) {
    size_t b = t * chunk, e = std::min(n, b + chunk);
    if (b >= e) break;
    pool.emplace_back([&, b, e] {
      try {
        fn(b, e);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

void validateRequest(const RenderRequest& rq) {
  if (!rq.fluorophores || !rq.psf) throw Error("render: missing fluorophores or PSF");
  const Psf& p = *rq.psf;
  if (p.nx < 1 || p.ny < 1 || p.nz < 1 || p.data.size() != static_cast<size_t>(p.nx) * p.ny * p.nz)
    throw Error("render: the PSF is empty or inconsistent");
  if (!(p.dxUm > 0 && p.dyUm > 0 && p.dzUm > 0)) throw Error("render: the PSF voxel size must be positive");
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

namespace {
// backend "auto": the chosen engine, with the choice written into every report.
class AutoBackendEngine : public Engine {
 public:
  AutoBackendEngine(std::unique_ptr<Engine> inner, std::string why) : inner_(std::move(inner)), why_(std::move(why)) {}
  std::string name() const override { return inner_->name(); }
  RenderResult render(const RenderRequest& rq) override {
    RenderResult r = inner_->render(rq);
    r.report.notes = why_ + (r.report.notes.empty() ? "" : "; " + r.report.notes);
    return r;
  }
  void applyCamera(Image& image, const CameraKernelParams& params, int threads) override {
    inner_->applyCamera(image, params, threads);
  }
  const std::string& why() const { return why_; }

 private:
  std::unique_ptr<Engine> inner_;
  std::string why_;
};

std::unique_ptr<Engine> makeCpuEngine(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::Reference: return makeReferenceEngine();
    case Algorithm::Gather: return makeGatherEngine();
    case Algorithm::Splat: return makeSplatEngine();
    case Algorithm::Fourier: return makeFourierEngine(false);
    case Algorithm::FourierPaper: return makeFourierEngine(true);
    case Algorithm::Auto: break;
  }
  return makeAutoEngine();
}
}  // namespace

std::unique_ptr<Engine> makeEngine(const std::string& algorithm, const std::string& backend) {
  return makeEngine(parseAlgorithm(algorithm), parseBackend(backend));
}

std::unique_ptr<Engine> makeEngine(Algorithm algorithm, Backend backend) {
  [[maybe_unused]] const std::string name = algorithmName(algorithm);
  if (backend == Backend::Cuda) {
#ifdef FLUOROSIM_WITH_CUDA
    return makeCudaEngine(name);  // throws when no device is present
#else
    throw Error("backend 'cuda' is not available: this build has no CUDA engines");
#endif
  }
  if (backend == Backend::Gl) {
#ifdef FLUOROSIM_WITH_GL
    return makeGlEngine(name);  // throws when no OpenGL context can be made
#else
    throw Error("backend 'gl' is not available: this build has no OpenGL engines");
#endif
  }
  if (backend == Backend::Cpu) return makeCpuEngine(algorithm);
  return makeAutoBackendEngine(algorithm, [](Algorithm a, Backend b) { return makeEngine(a, b); });
}

std::string autoBackendChoice(const Engine& engine) {
  const auto* a = dynamic_cast<const AutoBackendEngine*>(&engine);
  return a ? a->why() : std::string();
}

std::unique_ptr<Engine> makeAutoBackendEngine(Algorithm algorithm,
                                              const std::function<std::unique_ptr<Engine>(Algorithm, Backend)>& make) {
  // The first of cuda, gl, cpu that this build and machine have; the CPU's failure is the caller's.
  std::string tried;
  for (Backend b : {Backend::Cuda, Backend::Gl}) {
    try {
      std::unique_ptr<Engine> e = make(algorithm, b);
      const std::string why = b == Backend::Cuda ? "a CUDA device is present" : tried + "an OpenGL context works";
      return std::make_unique<AutoBackendEngine>(std::move(e), std::string("backend auto chose ") + backendName(b) +
                                                                   " (" + why + ")");
    } catch (const std::exception& e) {
      tried += std::string(backendName(b)) + " unavailable: " + e.what() + "; ";
    }
  }
  tried.resize(tried.size() - 2);
  return std::make_unique<AutoBackendEngine>(make(algorithm, Backend::Cpu), "backend auto chose cpu (" + tried + ")");
}

}  // namespace fluorosim
