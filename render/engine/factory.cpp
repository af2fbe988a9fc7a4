// The engine factory: the one place that decides where work runs.
#include "render/engine/factory.h"

#include <functional>
#include <memory>

#include "render/base/error.h"
#include "render/cpu/cpu_engines.h"
#ifdef FLUOROSIM_WITH_CUDA
#include "render/cuda/cuda_engines.h"
#endif
#ifdef FLUOROSIM_WITH_GL
#include "render/gl/gl_engines.h"
#endif

namespace fluorosim {

const std::vector<std::string>& algorithmNames() {
  static const std::vector<std::string> names{"reference", "gather", "splat", "fourier", "fourier-paper", "auto"};
  return names;
}

const std::vector<std::string>& backendNames() {
  static const std::vector<std::string> names{"cpu", "cuda", "gl", "auto"};
  return names;
}

namespace {
using MakeEngine = std::function<std::unique_ptr<Engine>(Algorithm, Backend)>;

// backend "auto": the chosen engine, with the choice written into every report. A request in an image
// model the chosen engine does not compute goes to the next backend (gl, then cpu) that does, made once.
class AutoBackendEngine : public Engine {
 public:
  AutoBackendEngine(std::unique_ptr<Engine> inner, std::string why, Algorithm algorithm, Backend chosen,
                    MakeEngine make)
      : inner_(std::move(inner)), why_(std::move(why)), algorithm_(algorithm), chosen_(chosen), make_(std::move(make)) {}
  // The engine that rendered last (the chosen one until a model sends a request elsewhere).
  std::string name() const override { return last_ ? last_->name() : inner_->name(); }
  RenderResult render(const RenderRequest& rq) override {
    if (!inner_->computes(rq.imageModel)) return renderElsewhere(rq);
    last_ = inner_.get();
    RenderResult r = inner_->render(rq);
    r.report.notes = why_ + (r.report.notes.empty() ? "" : "; " + r.report.notes);
    return r;
  }
  void applyCamera(Image& image, const CameraKernelParams& params, int threads) override {
    inner_->applyCamera(image, params, threads);
  }
  const std::string& why() const { return why_; }

 private:
  RenderResult renderElsewhere(const RenderRequest& rq) {
    if (!other_) {
      std::string tried;
      for (Backend b : {Backend::Gl, Backend::Cpu}) {
        if (b == chosen_ || (b == Backend::Gl && chosen_ == Backend::Cpu)) continue;
        try {
          std::unique_ptr<Engine> e = make_(algorithm_, b);
          if (!e->computes(rq.imageModel)) continue;
          other_ = std::move(e);
          otherWhy_ = std::string("backend auto chose ") + backendName(b) + " for the " + imageModelName(rq.imageModel) +
                      " model (" + backendName(chosen_) + " does not compute it yet" +
                      (tried.empty() ? "" : "; " + tried.substr(0, tried.size() - 2)) + ")";
          break;
        } catch (const std::exception& e) {
          if (b == Backend::Cpu) throw;
          tried += std::string(backendName(b)) + " unavailable: " + e.what() + "; ";
        }
      }
      if (!other_) throw Error(inner_->name() + ": no backend computes the " + imageModelName(rq.imageModel) + " model");
    }
    last_ = other_.get();
    RenderResult r = other_->render(rq);
    r.report.notes = otherWhy_ + (r.report.notes.empty() ? "" : "; " + r.report.notes);
    return r;
  }

  std::unique_ptr<Engine> inner_, other_;
  Engine* last_ = nullptr;
  std::string why_, otherWhy_;
  Algorithm algorithm_;
  Backend chosen_;
  MakeEngine make_;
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
  return makeEngine(algorithm, backend, EngineFactoryOptions{});
}

std::unique_ptr<Engine> makeEngine(Algorithm algorithm, Backend backend,
                                   [[maybe_unused]] const EngineFactoryOptions& options) {
  if (backend == Backend::Cuda) {
#ifdef FLUOROSIM_WITH_CUDA
    return makeCudaEngine(algorithm);  // throws when no device is present
#else
    throw Error("backend 'cuda' is not available: this build has no CUDA engines");
#endif
  }
  if (backend == Backend::Gl) {
#ifdef FLUOROSIM_WITH_GL
    GlEngineOptions gl;
    gl.useCurrentContext = options.glUseCurrentContext;
    return makeGlEngine(algorithm, gl);  // throws when no OpenGL context can be made
#else
    throw Error("backend 'gl' is not available: this build has no OpenGL engines");
#endif
  }
  if (backend == Backend::Cpu) return makeCpuEngine(algorithm);
  // The options by value: the auto engine may make another backend's engine later (an image model its first
  // choice does not compute).
  return makeAutoBackendEngine(algorithm, [options](Algorithm a, Backend b) { return makeEngine(a, b, options); });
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
      return std::make_unique<AutoBackendEngine>(std::move(e),
                                                 std::string("backend auto chose ") + backendName(b) + " (" + why + ")",
                                                 algorithm, b, make);
    } catch (const std::exception& e) {
      tried += std::string(backendName(b)) + " unavailable: " + e.what() + "; ";
    }
  }
  tried.resize(tried.size() - 2);
  return std::make_unique<AutoBackendEngine>(make(algorithm, Backend::Cpu), "backend auto chose cpu (" + tried + ")",
                                             algorithm, Backend::Cpu, make);
}

}  // namespace fluorosim
