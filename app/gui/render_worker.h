#pragma once
// The app's worker thread (window-less, no GL of its own) in front of the one pipeline of
// render/pipeline.h: sample -> PSF -> render the focal plane -> camera, each stage re-run only
// when the inputs it reads changed. The UI submits jobs and shows the latest finished result, so
// a slow render never freezes the window.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "app/gui/scene_document.h"
#include "render/engine/engine.h"
#include "render/io/tiff_io.h"
#include "render/pipeline/pipeline.h"

namespace fluorosim::app {

// Creates an engine for (algorithm, backend); throws Error when unavailable.
using NamedEngineFactory = std::function<std::unique_ptr<Engine>(const std::string&, const std::string&)>;

// What to render: a parsed scene, one focal plane (view state, not part of the document) and the engine.
struct PipelineJob {
  Scene scene;
  StageRevisions revisions;  // not read by the worker: its stages key on the inputs themselves
  double focusZUm = 0;
  std::string algorithm = "reference";
  std::string backend = "auto";     // "auto": cuda, else gl, else cpu
  bool noise = true;                // off: the noise-free expectation in photons
  uint32_t noiseFrame = 0;          // added to the camera's frame: a new noise draw per live frame
  std::vector<int> shownSpecimens;  // render only these specimens' fluorophores (empty: all)
};

struct PipelineResult {
  uint64_t jobId = 0;
  std::shared_ptr<const Fluorophores> fluorophores;  // every specimen's
  std::shared_ptr<const Fluorophores> rendered;      // those of the shown specimens
  std::shared_ptr<const Psf> psf;
  PsfSpec psfSpec;                                              // the scene's PSF (its continuous model)
  ImageModel imageModel = ImageModel::PixelIntegrated;          // the model the render used
  std::shared_ptr<const Image> expected;                        // expected photons (before the camera)
  std::shared_ptr<const Image> shown;                           // after the camera (same as expected with noise off)
  std::shared_ptr<const ImageStack> expectedStack, shownStack;  // the pipeline's results they came from
  RenderReport report;                                          // of the last render (report.ms: engine work)
  std::string engineName;                                       // "algorithm/backend" actually used
  std::string backendNotes;                                     // why auto skipped a backend
  double focusZUm = 0;
  double stageMs = 0;    // wall time of the stages this job re-ran
  // The same per stage (ms; a stage whose inputs did not change costs ~0): sampling (every specimen's and the
  // shown ones), the PSF (the grid of the preview and, for the pixel-integrated model of a generated PSF, the
  // continuous field), the render, the camera. The app adds the display time (colour map and texture upload).
  struct StageTimes {
    double sampleMs = 0, psfMs = 0, renderMs = 0, cameraMs = 0;
  } stages;
  std::string error;     // one line; the other fields keep the last good values
  std::string fallback;  // set when a GPU engine failed and the CPU took over: why
};

// How many times each stage ran (for tests of the dirty flags).
struct PipelineCounters {
  int sampled = 0, psfMade = 0, rendered = 0, cameraApplied = 0;
};

// A z-stack export: planes rendered one by one (camera frame + plane index), then written.
struct StackExport {
  PipelineJob job;
  std::vector<double> planesUm;
  std::string path;
  TiffFormat format = TiffFormat::Float32;
};

class RenderWorker {
 public:
  // threadInit runs first on the worker thread (e.g. makes a GL context current).
  explicit RenderWorker(NamedEngineFactory factory, std::function<void()> threadInit = {});
  ~RenderWorker();
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  // Queues a job, replacing any job not yet started; returns its id.
  uint64_t submit(PipelineJob job);
  // The latest finished result (null before the first).
  std::shared_ptr<const PipelineResult> latest() const;
  // True while a job is queued or running.
  bool busy() const;
  // Blocks until no job is queued or running.
  void waitIdle();
  PipelineCounters counters() const;

  // Starts a z-stack export (one at a time); progress in [0, 1]; cancel stops between planes.
  void exportStack(StackExport e);
  bool exporting() const { return exporting_; }
  float exportProgress() const { return exportProgress_; }
  void cancelExport() { cancelExport_ = true; }
  // "" while running or after success; the error or "cancelled" otherwise.
  std::string exportMessage() const;

  // Runs fn on the worker thread, with the worker's pipeline (its memoised stages and engines):
  // the app's background analyses go through the same worker as rendering, taking turns with the
  // jobs (one analysis, then one job, while both wait). The future holds fn's value or its exception.
  template <class T>
  std::future<T> post(std::function<T(fluorosim::Pipeline&)> fn) {
    auto task = std::make_shared<std::packaged_task<T()>>([this, fn = std::move(fn)] { return fn(stages_); });
    std::future<T> out = task->get_future();
    {
      std::lock_guard<std::mutex> lock(m_);
      tasks_.push_back([task] { (*task)(); });
    }
    cv_.notify_all();
    return out;
  }

 private:
  void run();
  void runJob(uint64_t id, PipelineJob& job);
  void runExport(StackExport& e);

  std::function<void()> threadInit_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::optional<PipelineJob> pending_;
  std::optional<StackExport> pendingExport_;
  std::deque<std::function<void()>> tasks_;  // posted analyses
  uint64_t nextId_ = 1, pendingId_ = 0;
  bool running_ = false, stop_ = false;
  std::shared_ptr<const PipelineResult> latest_;
  PipelineCounters counters_;
  std::atomic<bool> exporting_{false}, cancelExport_{false};
  std::atomic<float> exportProgress_{0};
  std::string exportMessage_;

  // Used on the worker thread only: the stages and their memoised results, the engines.
  fluorosim::Pipeline stages_;
  std::string fallback_;
  PipelineResult work_;
  std::thread thread_;
};

}  // namespace fluorosim::app
