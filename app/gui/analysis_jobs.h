#pragma once
// The app's background analyses beside the render worker (window-less), gathered here so they
// can later run on the worker: each is a pure function of plain values (callable on any thread)
// and runs off the UI thread through BackgroundJob (std::async), polled once per frame.
//  - referenceErrorReport: the shown result rendered again with reference/cpu; rel. L2 and max error.
//  - samplingNoiseReport: "density high enough?" (render/sampling_noise.h estimateSamplingNoise).
//  - runLesson (render/lesson.h): the open lesson measured once so its text can quote values.
#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>

#include "app/gui/render_worker.h"
#include "lessons/lesson.h"
#include "render/base/image.h"
#include "render/psf/psf.h"
#include "sampling/fluorophores.h"

namespace fluorosim::app {

// The inputs of the shown image that the analyses re-render (shared with the worker's result).
struct AnalysisInputs {
  std::shared_ptr<const Fluorophores> fluorophores;  // those rendered
  std::shared_ptr<const Psf> psf;
  std::shared_ptr<const Image> expected;  // the engine's expected photons
  double focusZUm = 0;
  std::string algorithm;  // of the engine that rendered ("gather", "splat", ...)
  bool complete() const { return fluorophores && psf && expected; }
};

// The inputs of a worker result (its rendered fluorophores, PSF, expected image, plane, algorithm).
AnalysisInputs analysisInputsOf(const PipelineResult& result);
// One line: the relative L2 and max/peak error of inputs.expected against reference/cpu (errors as text).
std::string referenceErrorReport(const AnalysisInputs& inputs);
// One line: the sampling noise of the image and the density factor for 1 % (errors as text).
std::string samplingNoiseReport(const AnalysisInputs& inputs);

// One computation at a time off the UI thread; poll() collects its value when it is done.
template <class T>
class BackgroundJob {
 public:
  // Starts fn unless one is running; returns false when one was.
  bool start(std::function<T()> fn) {
    if (future_.valid()) return false;
    future_ = std::async(std::launch::async, std::move(fn));
    return true;
  }
  // Starts fn; one still running is waited for first and its value dropped.
  void restart(std::function<T()> fn) { future_ = std::async(std::launch::async, std::move(fn)); }
  // Moves a finished value into value(); true when one arrived this call. Rethrows fn's exception.
  bool poll() {
    if (!future_.valid() || future_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
    value_ = future_.get();
    return true;
  }
  bool running() const { return future_.valid(); }
  const std::optional<T>& value() const { return value_; }

 private:
  std::future<T> future_;
  std::optional<T> value_;
};

// The three analyses of the app.
struct AnalysisJobs {
  BackgroundJob<std::string> referenceError;  // referenceErrorReport
  BackgroundJob<std::string> samplingNoise;   // samplingNoiseReport
  BackgroundJob<LessonRun> lessonRun;         // runLesson(lesson, keepImages = false)

  // Measures lesson; a run still in flight is waited for and dropped.
  void startLessonRun(const Lesson& lesson);
};

}  // namespace fluorosim::app
