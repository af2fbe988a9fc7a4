// The lesson runner and checker: renders each step through the one pipeline (render/pipeline/pipeline.h;
// the step's scene, sampled, its PSF, the render and camera stages), measures the images with the
// measure registry (render/lesson_measures.h) and evaluates the expectations.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "lessons/lesson.h"
#include "lessons/lesson_measures.h"
#include "lessons/lesson_parse.h"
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

using lesson_detail::evaluateExpect;

// The step's measures that give names, with the earlier measures of the step that derived ones read, in order.
std::vector<const LessonMeasure*> measuresGiving(const LessonStep& step, std::vector<std::string> names) {
  std::vector<const LessonMeasure*> out;
  for (size_t i = step.measures.size(); i-- > 0;) {
    const LessonMeasure& m = step.measures[i];
    bool needed = false;
    for (const auto& o : measureOutputs(m)) needed = needed || std::find(names.begin(), names.end(), o) != names.end();
    if (!needed) continue;
    out.insert(out.begin(), &m);
    for (const char* k : {"of", "to", "minus"})
      if (m.params.contains(k)) names.push_back(m.params[k].get<std::string>());
  }
  return out;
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

  // Renders the step (the pipeline's render and camera stages) and runs the measures given (null: all of the step).
  void measure(const LessonStep& step, const LessonState& st, StepRun& sr,
               const std::vector<const LessonMeasure*>* only = nullptr) {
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
    if (only)
      for (const LessonMeasure* m : *only) findMeasureType(m->type)->run(context, *m);
    else
      for (const LessonMeasure& m : step.measures) findMeasureType(m.type)->run(context, m);
  }

  // The task's condition at a lesson state, as the app evaluates it on the student's image.
  bool taskMet(size_t k, const LessonState& st, std::string& report) {
    const LessonTask& t = *L.steps[k].task;
    LessonState student = taskStudentState(L, st, t.stack);
    checkSceneLimits(student.scene, student.scene.limits);
    TaskState ts{student.sceneJson, st.algorithm, st.noise, st.densityScale, run.values};
    const auto names = conditionValues(t.condition);
    if (!names.empty()) ts.values = measureStepLive(L, k, student, names, run.values, withPipeline());
    return conditionMet(t.condition, ts, &report);
  }

  LessonRunOptions withPipeline() const {
    LessonRunOptions o = options;
    o.pipeline = &pipeline;
    o.keepImages = false;
    return o;
  }

  // A task is not met at the step's start and is met once its solution is applied.
  void checkTask(size_t k, const LessonState& st, StepRun& sr) {
    const LessonTask& t = *L.steps[k].task;
    CheckResult start, solved;
    std::string report;
    start.passed = !taskMet(k, st, report);
    start.description = "task not met at the step's start: " + report;
    start.why = "the student has something to do";
    LessonState sol = st;
    lesson_detail::applySet(sol, JsonNode(t.solutionSet, L.file, t.path + ".solution.set"));
    solved.passed = taskMet(k, sol, report);
    solved.description = "task met by its solution: " + report;
    solved.why = "the task can be done";
    sr.checks.push_back(start);
    sr.checks.push_back(solved);
  }

  // The answer agrees with the measured values: a quoted value was measured, a because condition holds.
  void checkAnswer(const LessonAnswer& a, StepRun& sr) {
    if (!a.numberName.empty()) {
      CheckResult c;
      auto it = run.values.find(a.numberName);
      c.passed = it != run.values.end() && std::isfinite(it->second);
      c.description = "answer quotes " + a.numberName + " = " + (it == run.values.end() ? "nan" : fmtValue(it->second));
      c.why = "the typed answer is a measured value";
      sr.checks.push_back(c);
    }
    if (a.because) {
      CheckResult c;
      std::string report;
      c.passed = conditionMet(*a.because, TaskState{Json::object(), "", false, 1, run.values}, &report);
      c.description = "answer because " + report;
      c.why = "the right answer follows from the measured values";
      sr.checks.push_back(c);
    }
  }

  static std::string fmtValue(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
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
    if (step.task) sr.task = fillLessonText(step.task->text, shownValues);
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
    if (step.task) checkTask(k, *state, sr);
    checkAnswer(step.answer, sr);
    fillText(step, sr);
    if (!options.keepImages) {
      sr.expected = ImageStack{};
      sr.shown = ImageStack{};
    }
    run.steps.push_back(std::move(sr));
  }
};

}  // namespace

std::map<std::string, double> measureStepLive(const Lesson& L, size_t k, const LessonState& student,
                                              const std::vector<std::string>& names,
                                              const std::map<std::string, double>& prior,
                                              const LessonRunOptions& options) {
  LessonRun run;
  run.values = prior;
  Pipeline own;
  LessonRunner runner{L, options, run, options.pipeline ? *options.pipeline : own, false, {}};
  const auto only = measuresGiving(L.steps.at(k), names);
  StepRun sr;
  runner.measure(L.steps[k], student, sr, &only);
  return run.values;
}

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
