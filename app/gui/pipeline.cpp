#include "app/gui/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "render/camera.h"
#include "render/limits.h"
#include "render/pipeline.h"
#include "sampling/error.h"

namespace fluorosim::app {

namespace {
double nowMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
std::string geometryKey(const ImageGeometry& g) {
  char b[160];
  std::snprintf(b, sizeof b, "%d,%d,%.17g,%.17g,%.17g", g.width, g.height, g.pixelUm, g.originXUm, g.originYUm);
  return b;
}
}  // namespace

const std::vector<std::string>& autoBackendOrder() {
  static const std::vector<std::string> order{"cuda", "gl", "cpu"};
  return order;
}

Pipeline::Pipeline(EngineFactory factory, std::function<void()> threadInit)
    : factory_(std::move(factory)), threadInit_(std::move(threadInit)) {
  thread_ = std::thread([this] { run(); });
}

Pipeline::~Pipeline() {
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
    cancelExport_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

uint64_t Pipeline::submit(PipelineJob job) {
  std::lock_guard<std::mutex> lock(m_);
  pending_ = std::move(job);
  pendingId_ = nextId_++;
  cv_.notify_all();
  return pendingId_;
}

std::shared_ptr<const PipelineResult> Pipeline::latest() const {
  std::lock_guard<std::mutex> lock(m_);
  return latest_;
}

bool Pipeline::busy() const {
  std::lock_guard<std::mutex> lock(m_);
  return running_ || pending_.has_value() || pendingExport_.has_value();
}

void Pipeline::waitIdle() {
  std::unique_lock<std::mutex> lock(m_);
  cv_.wait(lock, [&] { return !running_ && !pending_ && !pendingExport_; });
}

PipelineCounters Pipeline::counters() const {
  std::lock_guard<std::mutex> lock(m_);
  return counters_;
}

void Pipeline::exportStack(StackExport e) {
  std::lock_guard<std::mutex> lock(m_);
  if (exporting_) return;
  exporting_ = true;
  cancelExport_ = false;
  exportProgress_ = 0;
  exportMessage_.clear();
  pendingExport_ = std::move(e);
  cv_.notify_all();
}

std::string Pipeline::exportMessage() const {
  std::lock_guard<std::mutex> lock(m_);
  return exportMessage_;
}

Engine& Pipeline::engineFor(const std::string& algorithm, const std::string& backend, std::string& notes) {
  std::string key = algorithm + "/" + backend;
  if (engine_ && engineKey_ == key) {
    notes = engineNotes_;
    return *engine_;
  }
  engine_.reset();
  engineKey_.clear();
  engineNotes_.clear();
  fallback_.clear();
  if (backend != "auto") {
    engine_ = factory_(algorithm, backend);
  } else {
    std::string why;
    for (const auto& b : autoBackendOrder()) {
      try {
        engine_ = factory_(algorithm, b);
        break;
      } catch (const std::exception& e) {
        why += (why.empty() ? "" : "; ") + b + ": " + e.what();
      }
    }
    if (!engine_) throw Error("no backend can run '" + algorithm + "' (" + why + ")");
    engineNotes_ = why;
  }
  engineKey_ = key;
  notes = engineNotes_;
  return *engine_;
}

namespace {
bool isCpuEngine(const Engine& e) {
  const std::string name = e.name();
  return name.size() >= 4 && name.compare(name.size() - 4, 4, "/cpu") == 0;
}
}  // namespace

template <class Fn>
std::invoke_result_t<Fn&, Engine&> Pipeline::withCpuFallback(const PipelineJob& job, std::string& notes, Fn&& fn) {
  Engine& engine = engineFor(job.algorithm, job.backend, notes);
  const std::string name = engine.name();
  if (isCpuEngine(engine)) return fn(engine);
  try {
    return fn(engine);
  } catch (const std::exception& e) {
    const std::string why = name + " failed (" + e.what() + "); the CPU renders instead";
    // The CPU engine runs the same job; if it fails too (bad input both share), its error is the
    // job's and the GPU engine stays chosen.
    std::unique_ptr<Engine> cpu = factory_(job.algorithm, "cpu");
    auto result = fn(*cpu);
    engine_ = std::move(cpu);  // releases the GPU engine
    fallback_ = why;
    engineNotes_ = engineNotes_.empty() ? why : engineNotes_ + "; " + why;
    notes = engineNotes_;
    return result;
  }
}

namespace {
// The camera a job shows: the scene's with noise on; the noise-free expectation in photons
// (photons_per_fluorophore x value + background) with noise off.
CameraSpec shownCamera(const PipelineJob& job) {
  CameraSpec c = job.scene.camera;
  if (!job.noise) {
    c.units = "photons";
    c.gaussianSigma = 0;
    c.gaussianMean = 0;
  }
  return c;
}
bool identityCamera(const CameraSpec& c) {
  return c.units == "photons" && c.photonsPerFluorophore == 1 && c.backgroundPhotons == 0 && c.gaussianSigma == 0 &&
         c.gaussianMean == 0;
}
}  // namespace

void Pipeline::runJob(uint64_t id, PipelineJob& job) {
  double t0 = nowMs();
  work_.jobId = id;
  work_.error.clear();
  try {
    ScopedResourceLimits limits(job.scene.limits);  // the scene's "limits" for loaders, sampling, a PSF's import
    checkSceneLimits(job.scene, job.scene.limits);
    if (!work_.fluorophores || sampledRev_ != job.revisions.sampling) {
      work_.fluorophores = std::make_shared<const Fluorophores>(sampleScene(job.scene));
      sampledRev_ = job.revisions.sampling;
      std::lock_guard<std::mutex> lock(m_);
      counters_.sampled++;
    }
    if (!work_.psf || psfRev_ != job.revisions.psf) {
      work_.psf = std::make_shared<const Psf>(makePsf(job.scene.psf));
      psfRev_ = job.revisions.psf;
      std::lock_guard<std::mutex> lock(m_);
      counters_.psfMade++;
    }
    std::string shownKey = std::to_string(sampledRev_) + ":";
    for (int s : job.shownSpecimens) shownKey += std::to_string(s) + ",";
    if (!work_.rendered || shownKey != shownKey_) {
      if (job.shownSpecimens.empty()) {
        work_.rendered = work_.fluorophores;
      } else {
        Fluorophores sub;
        const Fluorophores& all = *work_.fluorophores;
        for (size_t n = 0; n < all.size(); ++n)
          if (std::find(job.shownSpecimens.begin(), job.shownSpecimens.end(), all.specimen[n]) != job.shownSpecimens.end())
            sub.push(all.x[n], all.y[n], all.z[n], all.brightness[n], all.specimen[n]);
        work_.rendered = std::make_shared<const Fluorophores>(std::move(sub));
      }
      shownKey_ = shownKey;
    }
    char z[40];
    std::snprintf(z, sizeof z, "%.17g", job.focusZUm);
    std::string renderKey = shownKey_ + "|" + std::to_string(psfRev_) + "|" +
                            geometryKey(job.scene.image) + "|" + z + "|" + job.algorithm + "/" + job.backend;
    if (!work_.expected || renderKey != renderKey_) {
      renderKey_.clear();
      std::string notes;
      RenderRequest rq;
      rq.fluorophores = work_.rendered.get();
      rq.psf = work_.psf.get();
      rq.geometry = job.scene.image;
      rq.focalZUm = {job.focusZUm};
      RenderResult r = withCpuFallback(job, notes, [&](Engine& engine) { return engine.render(rq); });
      if (r.stack.planes.empty()) throw Error("the engine returned no image");
      work_.expected = std::make_shared<const Image>(std::move(r.stack.planes[0]));
      work_.report = r.report;
      work_.engineName = engine_->name();
      work_.backendNotes = notes;
      work_.focusZUm = job.focusZUm;
      renderKey_ = renderKey;
      cameraKey_.clear();
      std::lock_guard<std::mutex> lock(m_);
      counters_.rendered++;
    }
    std::string cameraKey = renderKey_ + "|" + std::to_string(job.revisions.camera) + (job.noise ? "|n" : "|-") + "|" +
                            std::to_string(job.noiseFrame);
    if (!work_.shown || cameraKey != cameraKey_) {
      const CameraSpec cam = shownCamera(job);
      if (identityCamera(cam)) {
        work_.shown = work_.expected;
      } else {
        std::string notes;
        std::vector<Image> planes{*work_.expected};
        Engine& engine = engineFor(job.algorithm, job.backend, notes);
        try {
          applyCameraToPlanes(engine, planes, cam, job.scene.seed, job.noiseFrame);
        } catch (const std::exception& e) {
          if (isCpuEngine(engine)) throw;
          // The camera alone falls back: the GPU engine keeps rendering.
          fallback_ = engine.name() + " camera failed (" + e.what() + "); the CPU applies it";
          planes = {*work_.expected};
          applyCameraToPlanes(*factory_("reference", "cpu"), planes, cam, job.scene.seed, job.noiseFrame);
        }
        work_.shown = std::make_shared<const Image>(std::move(planes[0]));
        std::lock_guard<std::mutex> lock(m_);
        counters_.cameraApplied++;
      }
      cameraKey_ = cameraKey;
    }
  } catch (const std::exception& e) {
    work_.error = e.what();
  }
  work_.fallback = fallback_;
  work_.stageMs = nowMs() - t0;
}

void Pipeline::runExport(StackExport& e) {
  std::string message;
  try {
    std::string notes;
    ScopedResourceLimits limits(e.job.scene.limits);
    checkSceneLimits(e.job.scene, e.job.scene.limits);
    Fluorophores all = sampleScene(e.job.scene), f;
    for (size_t n = 0; n < all.size(); ++n)
      if (e.job.shownSpecimens.empty() ||
          std::find(e.job.shownSpecimens.begin(), e.job.shownSpecimens.end(), all.specimen[n]) != e.job.shownSpecimens.end())
        f.push(all.x[n], all.y[n], all.z[n], all.brightness[n], all.specimen[n]);
    Psf psf = makePsf(e.job.scene.psf);
    std::vector<Image> planes;
    for (size_t p = 0; p < e.planesUm.size(); ++p) {
      if (cancelExport_) throw Error("cancelled");
      RenderRequest rq;
      rq.fluorophores = &f;
      rq.psf = &psf;
      rq.geometry = e.job.scene.image;
      rq.focalZUm = {e.planesUm[p]};
      std::vector<Image> plane = withCpuFallback(e.job, notes, [&](Engine& engine) {
        std::vector<Image> one{std::move(engine.render(rq).stack.planes.at(0))};
        const CameraSpec cam = shownCamera(e.job);
        if (!identityCamera(cam)) applyCameraToPlanes(engine, one, cam, e.job.scene.seed, static_cast<uint32_t>(p));
        return one;
      });
      planes.push_back(std::move(plane[0]));
      exportProgress_ = static_cast<float>(p + 1) / static_cast<float>(e.planesUm.size() + 1);
    }
    double step = e.planesUm.size() > 1 ? e.planesUm[1] - e.planesUm[0] : 0;
    writeImageTiff(e.path, planes, step, e.format);
    exportProgress_ = 1;
  } catch (const std::exception& ex) {
    message = ex.what();
  }
  std::lock_guard<std::mutex> lock(m_);
  exportMessage_ = message;
  exporting_ = false;
}

void Pipeline::run() {
  if (threadInit_) {
    try {
      threadInit_();
    } catch (const std::exception& e) {
      work_.error = e.what();
    }
  }
  std::unique_lock<std::mutex> lock(m_);
  for (;;) {
    cv_.wait(lock, [&] { return stop_ || pending_ || pendingExport_; });
    if (stop_) {
      lock.unlock();
      engine_.reset();  // on the thread whose context owns its GL objects
      return;
    }
    running_ = true;
    if (pendingExport_) {
      StackExport e = std::move(*pendingExport_);
      pendingExport_.reset();
      lock.unlock();
      runExport(e);
      lock.lock();
    } else {
      PipelineJob job = std::move(*pending_);
      uint64_t id = pendingId_;
      pending_.reset();
      lock.unlock();
      runJob(id, job);
      auto result = std::make_shared<const PipelineResult>(work_);
      lock.lock();
      latest_ = std::move(result);
    }
    running_ = false;
    cv_.notify_all();
  }
}

}  // namespace fluorosim::app
