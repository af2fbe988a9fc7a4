// The lesson runner and checker: renders each step through the one pipeline (render/pipeline/pipeline.h;
// the step's scene, sampled, its PSF, the render and camera stages), measures the images with the
// measure registry (render/lesson_measures.h) and evaluates the expectations.
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "lessons/lesson.h"
#include "lessons/lesson_measures.h"
#include "render/base/error.h"
#include "render/pipeline/pipeline.h"
#include "render/scene/scene_limits.h"

namespace fluorosim {

bool LessonRun::passed() const {
  int run = 0;
  for (const auto& s : steps)
    for (const auto& c : s.checks) {
      if (!c.passed) return false;
      ++run;
    }
  return run > 0 && missingFeatures.empty();
}

bool LessonRun::incomplete() const {
  if (!missingFeatures.empty()) return true;
  for (const auto& s : steps)
    if (!s.skipped.empty()) return true;
  return false;
}

int LessonRun::checksRun() const {
  int n = 0;
  for (const auto& s : steps) n += static_cast<int>(s.checks.size());
  return n;
}

namespace {

// One expectation of a step against the values measured so far.
CheckResult evaluateExpect(const LessonExpect& e, const std::map<std::string, double>& values) {
  CheckResult c;
  c.why = e.why;
  auto get = [&](const std::string& n) {
    auto it = values.find(n);
    return it == values.end() ? NAN : it->second;
  };
  double v = get(e.value);
  char buf[256];
  std::string cond;
  bool ok = std::isfinite(v) || (v == INFINITY && (e.min || !e.greaterThan.empty()));
  auto fmt = [&](double d) {
    std::snprintf(buf, sizeof buf, "%.4g", d);
    return std::string(buf);
  };
  if (e.min) {
    ok = ok && v >= *e.min;
    cond += " >= " + fmt(*e.min);
  }
  if (e.max) {
    ok = ok && v <= *e.max;
    cond += (cond.empty() ? "" : " and") + std::string(" <= ") + fmt(*e.max);
  }
  if (e.equals) {
    ok = ok && std::fabs(v - *e.equals) <= e.tolerance;
    cond += " = " + fmt(*e.equals) + (e.tolerance > 0 ? " ± " + fmt(e.tolerance) : "");
  }
  auto scaled = [&](const std::string& other) {
    return (e.factor != 1 ? fmt(e.factor) + " × " : "") + other + " (" + fmt(e.factor * get(other)) + ")";
  };
  if (!e.lessThan.empty()) {
    ok = ok && v < e.factor * get(e.lessThan);
    cond += " < " + scaled(e.lessThan);
  }
  if (!e.greaterThan.empty()) {
    ok = ok && v > e.factor * get(e.greaterThan);
    cond += " > " + scaled(e.greaterThan);
  }
  c.passed = ok;
  c.description = e.value + " = " + fmt(v) + " (expected" + cond + ")";
  return c;
}

struct LessonRunner {
  const Lesson& L;
  const LessonRunOptions& options;
  LessonRun& run;
  Pipeline& pipeline;
  bool anySkipped = false;
  std::vector<std::string> needed;

  // The features step k needs that this build lacks (empty: it can run); state is its state.
  std::vector<std::string> missingFor(size_t k, std::optional<LessonState>& state) {
    const LessonStep& step = L.steps[k];
    needed.insert(needed.end(), step.requiredFeatures.begin(), step.requiredFeatures.end());
    std::vector<std::string> missing;
    for (const auto& f : run.missingFeatures.empty() ? step.requiredFeatures : L.requiredFeatures)
      if (!lessonFeatureAvailable(f)) missing.push_back(f);
    if (missing.empty()) {
      try {
        state = lessonStateAt(L, k);
        if (options.imageModel) {
          state->scene.imageModel = *options.imageModel;
          state->sceneJson["image"]["model"] = imageModelName(*options.imageModel);  // for measures that re-parse it
        }
      } catch (const Error&) {
        for (const auto& f : needed)
          if (!lessonFeatureAvailable(f)) missing.push_back(f);
        if (missing.empty()) throw;
      }
    }
    return missing;
  }

  // Renders the step (the pipeline's render and camera stages) and measures it.
  void measure(const LessonStep& step, const LessonState& st, StepRun& sr) {
    const Scene& scene = st.scene;
    RenderSettings settings;
    settings.algorithm = parseAlgorithm(options.algorithm.empty() ? st.algorithm : options.algorithm);
    settings.backend = Backend::Cpu;
    settings.threads = options.threads;
    Expected e = pipeline.expected(scene, settings, {}, st.shownSpecimens);
    sr.expected = *e.stack;
    sr.engine = e.report.engine + (e.report.notes.empty() ? "" : " (" + e.report.notes + ")");
    sr.shown = st.noise ? *pipeline.frame(e, scene.camera, scene.seed, 0) : sr.expected;
    if (st.profile) sr.profile = lineProfile(sr.shown.planes[0], *st.profile, scene.image.pixelUm);
    MeasureContext context{L, options, pipeline, st, settings, e, sr, run.values};
    for (const LessonMeasure& m : step.measures) findMeasureType(m.type)->run(context, m);
  }

  void check(const LessonStep& step, StepRun& sr) {
    for (const LessonExpect& e : step.expects) {
      std::string absent;
      for (const auto& n : {e.value, e.lessThan, e.greaterThan})
        if (!n.empty() && !run.values.count(n)) absent = n;
      if (!absent.empty() && anySkipped) {
        sr.skipped += (sr.skipped.empty() ? "" : "; ") + std::string("check on ") + e.value + " not run: " + absent +
                      " comes from a step that needs a missing feature";
        continue;
      }
      sr.checks.push_back(evaluateExpect(e, run.values));
    }
  }

  void fillText(const LessonStep& step, StepRun& sr) {
    std::map<std::string, double> shownValues = run.values;
    if (anySkipped)  // values of skipped steps read "nan"
      for (const char* t : {step.text.c_str(), step.question.c_str(), step.reveal.c_str()})
        for (const auto& n : lessonTextPlaceholders(t)) shownValues.emplace(n, NAN);
    sr.text = fillLessonText(step.text, shownValues);
    sr.question = fillLessonText(step.question, shownValues);
    sr.reveal = fillLessonText(step.reveal, shownValues);
  }

  void runStep(size_t k) {
    const LessonStep& step = L.steps[k];
    StepRun sr;
    sr.title = step.title;
    sr.text = step.text;
    sr.question = step.question;
    sr.reveal = step.reveal;
    std::optional<LessonState> state;
    std::vector<std::string> missing = missingFor(k, state);
    if (!missing.empty()) {
      for (const auto& f : missing) sr.skipped += (sr.skipped.empty() ? "needs " : ", ") + f;
      sr.skipped += ", which this build lacks";
      anySkipped = true;
      run.steps.push_back(std::move(sr));
      return;
    }
    checkSceneLimits(state->scene, state->scene.limits);  // every step: its image, stack and PSF sizes
    measure(step, *state, sr);
    check(step, sr);
    fillText(step, sr);
    if (!options.keepImages) {
      sr.expected = ImageStack{};
      sr.shown = ImageStack{};
    }
    run.steps.push_back(std::move(sr));
  }
};

}  // namespace

LessonRun runLesson(const Lesson& L, const LessonRunOptions& options) {
  LessonRun run;
  run.name = L.name;
  run.title = L.title;
  run.goal = L.goal;
  for (const auto& f : L.requiredFeatures)
    if (!lessonFeatureAvailable(f)) run.missingFeatures.push_back(f);
  Pipeline own;
  LessonRunner runner{L, options, run, options.pipeline ? *options.pipeline : own, false, L.requiredFeatures};
  for (size_t k = 0; k < L.steps.size(); ++k) runner.runStep(k);
  return run;
}

}  // namespace fluorosim
