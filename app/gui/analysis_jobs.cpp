#include "app/gui/analysis_jobs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/analysis/accuracy_metric.h"
#include "render/analysis/sampling_noise.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"

namespace fluorosim::app {

AnalysisInputs analysisInputsOf(const PipelineResult& r) {
  AnalysisInputs in;
  in.fluorophores = r.rendered;
  in.psf = r.psf;
  in.psfSpec = r.psfSpec;
  in.imageModel = r.imageModel;
  in.expected = r.expected;
  in.focusZUm = r.focusZUm;
  in.algorithm = r.engineName.substr(0, r.engineName.find('/'));
  return in;
}

std::string referenceErrorReport(const AnalysisInputs& in, fluorosim::Pipeline& pipeline) {
  try {
    RenderSettings reference;  // reference/cpu, in the model the frame was rendered in
    reference.imageModel = in.imageModel;
    Expected r =
        pipeline.expected(in.fluorophores, in.psf, in.expected->geometry, {in.focusZUm}, reference, &in.psfSpec);
    const ImageError e = imageError(*in.expected, r.stack->planes.at(0));
    char b[160];
    std::snprintf(b, sizeof b, "vs reference: rel L2 %.2e, max/peak %.2e (reference %.0f ms)", e.relL2, e.maxOverPeak,
                  r.report.ms);
    return b;
  } catch (const std::exception& ex) {
    return std::string("reference: ") + ex.what();
  }
}

std::string samplingNoiseReport(const AnalysisInputs& in, fluorosim::Pipeline& pipeline) {
  try {
    // The fast engine of the last frame when it is a CPU one; the reference otherwise.
    const std::string& a = in.algorithm;
    RenderSettings rs;
    rs.algorithm = parseAlgorithm((a == "gather" || a == "splat" || a == "fourier") ? a : "reference");
    rs.imageModel = in.imageModel;
    SamplingNoise n = estimateSamplingNoise(*in.fluorophores, [&](const Fluorophores& half) {
      auto h = std::make_shared<const Fluorophores>(half);
      return *pipeline.expected(h, in.psf, in.expected->geometry, {in.focusZUm}, rs, &in.psfSpec).stack;
    });
    char b[200];
    std::snprintf(b, sizeof b, "sampling noise %.3g%% of the image (halves differ %.3g%%); %s",
                  100 * n.imageRelativeNoise, 100 * n.halvesRelativeL2,
                  n.imageRelativeNoise <= 0.01
                      ? "density is high enough for 1%"
                      : ("x" + std::to_string(n.densityFactorFor(0.01)).substr(0, 5) + " density for 1%").c_str());
    return b;
  } catch (const std::exception& ex) {
    return std::string("sampling noise: ") + ex.what();
  }
}

void AnalysisJobs::startLessonRun(const Lesson& lesson) {
  Lesson copy = lesson;
  lessonRun.restart([copy](fluorosim::Pipeline& pipeline) {
    LessonRunOptions o;
    o.keepImages = false;
    o.pipeline = &pipeline;
    return runLesson(copy, o);
  });
}

}  // namespace fluorosim::app
