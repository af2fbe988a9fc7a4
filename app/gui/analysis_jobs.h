#pragma once
// The app's background analyses (window-less). Each runs on the render worker's thread, with its
// pipeline (RenderWorker::post), through BackgroundJob, polled once per frame:
//  - referenceErrorReport: the shown result rendered again with reference/cpu by the pipeline; the
//    accuracy metric of render/analysis/accuracy_metric.h.
//  - samplingNoiseReport: "density high enough?" (render/analysis/sampling_noise.h).
//  - runLesson (lessons/lesson.h): the open lesson measured once, on the worker's pipeline, so its
//    text can quote values.
#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>

#include "app/gui/render_worker.h"
#include "app/gui/state/hypothesis_state.h"
#include "lessons/lesson.h"
#include "render/base/image.h"
#include "render/psf/psf.h"
#include "sampling/fluorophores.h"

namespace fluorosim::app {

// The inputs of the shown image that the analyses re-render (shared with the worker's result).
struct AnalysisInputs {
  std::shared_ptr<const Fluorophores> fluorophores;  // those rendered
  std::shared_ptr<const Psf> psf;
  PsfSpec psfSpec;  // the continuous model of the pixel-integrated image model
  ImageModel imageModel = ImageModel::PixelIntegrated;
  std::shared_ptr<const Image> expected;  // the engine's expected photons
  double focusZUm = 0;
  std::string algorithm;  // of the engine that rendered ("gather", "splat", ...)
  bool complete() const { return fluorophores && psf && expected; }
};

// The inputs of a worker result (its rendered fluorophores, PSF, expected image, plane, algorithm).
AnalysisInputs analysisInputsOf(const PipelineResult& result);
// One line: the relative L2 and max/peak error of inputs.expected against reference/cpu, rendered
// by the pipeline (errors as text).
std::string referenceErrorReport(const AnalysisInputs& inputs, fluorosim::Pipeline& pipeline);
// One line: the sampling noise of the image and the density factor for 1 % (errors as text).
std::string samplingNoiseReport(const AnalysisInputs& inputs, fluorosim::Pipeline& pipeline);

// One computation at a time on the render worker; poll() collects its value when it is done.
template <class T>
class BackgroundJob {
 public:
  using Fn = std::function<T(fluorosim::Pipeline&)>;
  explicit BackgroundJob(RenderWorker* worker = nullptr) : worker_(worker) {}
  void bind(RenderWorker* worker) { worker_ = worker; }
  // Posts fn to the worker unless one is running; returns false when one was.
  bool start(Fn fn) {
    if (future_.valid()) return false;
    future_ = worker_->post<T>(std::move(fn));
    return true;
  }
  // Posts fn; the value of one still running is dropped (its future is replaced).
  void restart(Fn fn) { future_ = worker_->post<T>(std::move(fn)); }
  // Moves a finished value into value(); true when one arrived this call. Rethrows fn's exception.
  bool poll() {
    if (!future_.valid() || future_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
    value_ = future_.get();
    return true;
  }
  bool running() const { return future_.valid(); }
  const std::optional<T>& value() const { return value_; }

 private:
  RenderWorker* worker_;
  std::future<T> future_;
  std::optional<T> value_;
};

// The analyses of the app.
struct AnalysisJobs {
  explicit AnalysisJobs(RenderWorker* worker = nullptr) { bind(worker); }
  void bind(RenderWorker* worker) {
    referenceError.bind(worker);
    samplingNoise.bind(worker);
    lessonRun.bind(worker);
    lessonTask.bind(worker);
    hypotheses.bind(worker);
  }
  BackgroundJob<std::string> referenceError;                // referenceErrorReport
  BackgroundJob<std::string> samplingNoise;                 // samplingNoiseReport
  BackgroundJob<LessonRun> lessonRun;                       // runLesson(lesson, keepImages = false)
  BackgroundJob<std::map<std::string, double>> lessonTask;  // measureStepLive: the task's values on the image
  BackgroundJob<HypothesisSummary> hypotheses;              // compareHypotheses (the Compare hypotheses panel)

  // Measures lesson; a run still in flight is waited for and dropped.
  void startLessonRun(const Lesson& lesson);
};

}  // namespace fluorosim::app
