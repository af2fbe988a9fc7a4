#include "app/gui/analysis_jobs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/analysis/sampling_noise.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"

namespace fluorosim::app {

AnalysisInputs analysisInputsOf(const PipelineResult& r) {
  AnalysisInputs in;
  in.fluorophores = r.rendered;
  in.psf = r.psf;
  in.expected = r.expected;
  in.focusZUm = r.focusZUm;
  in.algorithm = r.engineName.substr(0, r.engineName.find('/'));
  return in;
}

std::string referenceErrorReport(const AnalysisInputs& in) {
  try {
    RenderRequest rq;
    rq.fluorophores = in.fluorophores.get();
    rq.psf = in.psf.get();
    rq.geometry = in.expected->geometry;
    rq.focalZUm = {in.focusZUm};
    RenderResult r = makeEngine("reference", "cpu")->render(rq);
    const auto& ref = r.stack.planes.at(0).pixels;
    const auto& e = in.expected->pixels;
    double num = 0, den = 0, maxErr = 0, peak = 0;
    for (size_t k = 0; k < ref.size(); ++k) {
      double d = static_cast<double>(e[k]) - ref[k];
      num += d * d, den += static_cast<double>(ref[k]) * ref[k];
      maxErr = std::max(maxErr, std::fabs(d)), peak = std::max(peak, std::fabs(static_cast<double>(ref[k])));
    }
    char b[160];
    std::snprintf(b, sizeof b, "vs reference: rel L2 %.2e, max/peak %.2e (reference %.0f ms)",
                  den > 0 ? std::sqrt(num / den) : 0.0, peak > 0 ? maxErr / peak : 0.0, r.report.ms);
    return b;
  } catch (const std::exception& ex) {
    return std::string("reference: ") + ex.what();
  }
}

std::string samplingNoiseReport(const AnalysisInputs& in) {
  try {
    // The fast engine of the last frame when it is a CPU one; the reference otherwise.
    const std::string& a = in.algorithm;
    std::string alg = (a == "gather" || a == "splat" || a == "fourier") ? a : "reference";
    SamplingNoise n =
        estimateSamplingNoise(*in.fluorophores, *in.psf, in.expected->geometry, {in.focusZUm}, alg, "cpu");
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
  lessonRun.restart([copy]() {
    LessonRunOptions o;
    o.keepImages = false;
    return runLesson(copy, o);
  });
}

}  // namespace fluorosim::app
