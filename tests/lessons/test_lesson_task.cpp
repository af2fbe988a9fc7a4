// Lesson tasks and answers (issue 23): the file format with key-path errors, conditions evaluated on hand-made
// states, the checker on tasks that can and cannot be done, and answers chosen or typed.
#include <catch2/catch.hpp>

#include <cmath>

#include "lessons/lesson.h"
#include "render/base/error.h"
#include "tests/lessons/two_emitters.h"

using namespace fluorosim;

namespace {

std::string withStep(const std::string& keys) { return test::twoEmittersLesson(keys); }

Lesson lessonWith(const std::string& keys) {
  return parseLesson(parseJsonText(withStep(keys), "t.json"), "t.json", ".");
}

std::string parseError(const std::string& keys) {
  try {
    lessonWith(keys);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A task whose condition is cond and whose solution applies set.
std::string task(const std::string& cond, const std::string& set = R"({"seed": 2})") {
  return R"("task": {"text": "do it", "condition": )" + cond + R"(, "solution": {"set": )" + set + "}}";
}

const char* kMoveRightTo50nm = R"({"specimens": {"right": {"position_um": [-0.1, 0, 0]}}})";

}  // namespace

TEST_CASE("lesson tasks and answers: the file format", "[lessons]") {
  Lesson l = lessonWith(
      task(R"({"all": [{"value": "peaks", "equals": 1}, {"scene": "focus.z_um", "max": 1}]})", kMoveRightTo50nm) +
      R"(, "question": "q", "choices": ["one", "two"], "answer": 1,
                              "because": {"value": "peaks", "equals": 2})");
  const LessonStep& st = l.steps[0];
  REQUIRE(st.task);
  CHECK(st.task->text == "do it");
  CHECK_FALSE(st.task->stack);
  REQUIRE(st.task->condition.kind == LessonCondition::Kind::All);
  REQUIRE(st.task->condition.parts.size() == 2);
  CHECK(st.task->condition.parts[0].expect.value == "peaks");
  CHECK(st.task->condition.parts[1].key == "focus.z_um");
  CHECK(*st.task->condition.parts[1].max == 1);
  CHECK(st.task->solutionSet["specimens"]["right"]["position_um"][0] == -0.1);
  CHECK(st.answer.kind == LessonAnswer::Kind::Choice);
  CHECK(st.answer.choice == 1);
  REQUIRE(st.answer.because);
  CHECK(conditionValues(st.task->condition) == std::vector<std::string>{"peaks"});

  Lesson n = lessonWith(R"("question": "q", "answer_number": {"value": "peaks", "tolerance": 0.5})");
  CHECK(n.steps[0].answer.kind == LessonAnswer::Kind::Number);
  CHECK(n.steps[0].answer.numberName == "peaks");
  Lesson t = lessonWith(R"("question": "q", "answer_text": ["one", "a single tube"])");
  CHECK(t.steps[0].answer.texts.size() == 2);
}

TEST_CASE("lesson tasks and answers: bad JSON names the key path", "[lessons]") {
  CHECK(parseError(R"("task": {"text": "x", "condition": {"value": "peaks", "min": 1}})") ==
        "t.json: steps[0].task.solution: missing required key");
  CHECK_THAT(parseError(task(R"({"value": "peaks", "min": 1})") + R"(, "hint": 1)"),
             Catch::Contains("t.json: steps[0].hint: unknown key"));
  CHECK(parseError(R"("task": {"text": "x", "hint": "y", "condition": {"value": "peaks", "min": 1},
                               "solution": {"set": {}}})")
            .rfind("t.json: steps[0].task.hint: unknown key", 0) == 0);
  CHECK(parseError(task(R"({"focus": 1})")) ==
        "t.json: steps[0].task.condition: a condition needs one of all, any, scene, display or value");
  CHECK(parseError(task(R"({"value": "nothing", "min": 1})")) ==
        "t.json: steps[0].task.condition.value: \"nothing\" is not measured by this or an earlier step");
  CHECK(parseError(task(R"({"any": [{"scene": "psf.na", "tolerance": 0.1, "max": 2}]})")) ==
        "t.json: steps[0].task.condition.any[0].tolerance: tolerance goes with equals");
  CHECK(parseError(task(R"({"any": []})")) == "t.json: steps[0].task.condition.any: give at least one condition");
  CHECK(parseError(task(R"({"scene": "psf.na"})")) ==
        "t.json: steps[0].task.condition: a condition needs min, max or equals");
  CHECK_THAT(parseError(task(R"({"display": "zoom", "equals": 1})")),
             Catch::StartsWith("t.json: steps[0].task.condition.display: "));
  CHECK(parseError(task(R"({"display": "algorithm", "equals": "fastest"})")) ==
        "t.json: steps[0].task.condition.equals: expected an algorithm name, got \"fastest\"");
  CHECK_THAT(parseError(task(R"({"value": "peaks", "min": 1})", R"({"zoom": 2})")),
             Catch::StartsWith("t.json: steps[0].task.solution.set.zoom: unknown key"));
  CHECK(parseError(task(R"({"value": "peaks", "min": 1})", R"({"specimens": {"middle": {"brightness": 2}}})")) ==
        "t.json: steps[0].task.solution.set.specimens.middle: no specimen named \"middle\" in the scene");
  CHECK_THAT(parseError(task(R"({"value": "peaks", "min": 1})", R"({"camera": {"modle": "none"}})")),
             Catch::Contains("the student's scene") && Catch::Contains("camera.modle: unknown key"));
  CHECK(parseError(R"("answer_text": "one")") == "t.json: steps[0]: an answer needs a question");
  CHECK(parseError(R"("question": "q", "choices": ["a", "b"], "answer": 2)") ==
        "t.json: steps[0].answer: expected the index of the right choice, from 0 to 1, got 2");
  CHECK(parseError(R"("question": "q", "choices": ["a", "b"])") == "t.json: steps[0].answer: missing required key");
  CHECK(parseError(R"("question": "q", "choices": ["a", "b"], "answer": 0, "answer_text": "a")") ==
        "t.json: steps[0]: give one answer: choices with answer, answer_number or answer_text");
  CHECK(parseError(R"("question": "q", "answer_text": "a", "because": {"scene": "psf.na", "min": 1})") ==
        "t.json: steps[0].because: because reads measured values only (value conditions)");
  CHECK(parseError(R"("question": "q", "because": {"value": "peaks", "min": 1})") ==
        "t.json: steps[0].because: because goes with an answer (answer, answer_number or answer_text)");
  CHECK(parseError(R"("question": "q", "answer_number": {"value": "sigma", "tolerance": 1})") ==
        "t.json: steps[0].answer_number.value: \"sigma\" is not measured by this or an earlier step");
}

TEST_CASE("lesson tasks: conditions on hand-made states", "[lessons]") {
  // Each condition is parsed from a lesson file, then evaluated on a state written out by hand.
  auto cond = [](const std::string& c) { return lessonWith(task(c)).steps[0].task->condition; };
  TaskState st;
  st.sceneJson = parseJsonText(R"({"focus": {"z_um": 1.5}, "psf": {"pinhole_au": 2},
                                   "specimens": [{"labeling": {"density_per_um2": 300}}]})",
                               "s.json");
  st.algorithm = "gather";
  st.noise = true;
  st.densityScale = 30;
  st.values = {{"peaks", 2}, {"peaks_separation_um", 0.26}};
  std::string report;
  // |1.5 - 1.25| = 0.25 (exact in binary): inside a tolerance of 0.25, outside one of 0.125.
  CHECK(conditionMet(cond(R"({"scene": "focus.z_um", "equals": 1.25, "tolerance": 0.25})"), st, &report));
  CHECK(report == "focus.z_um = 1.5 (expected = 1.25 ± 0.25)");
  CHECK_FALSE(conditionMet(cond(R"({"scene": "focus.z_um", "equals": 1.25, "tolerance": 0.125})"), st));
  CHECK(conditionMet(cond(R"({"scene": "specimens[0].labeling.density_per_um2", "min": 300, "max": 300})"), st));
  CHECK_FALSE(conditionMet(cond(R"({"scene": "psf.pinhole_au", "max": 1.99})"), st));
  // A key the state lacks is not met, and the report says so.
  CHECK_FALSE(conditionMet(cond(R"({"scene": "psf.na", "min": 0})"), st, &report));
  CHECK_THAT(report, Catch::StartsWith("psf.na = absent"));
  // Display settings.
  CHECK(conditionMet(cond(R"({"display": "noise", "equals": true})"), st));
  CHECK_FALSE(conditionMet(cond(R"({"display": "algorithm", "equals": "splat"})"), st));
  CHECK(conditionMet(cond(R"({"display": "density_scale", "min": 29.5, "max": 30.5})"), st));
  // Measured values, with the comparisons of an expectation: 2 > 5 × 0.26 = 1.3, 2 < 7 × 0.26 = 1.82 is false.
  CHECK(conditionMet(cond(R"({"value": "peaks", "greater_than": "peaks_separation_um", "factor": 5})"), st));
  CHECK_FALSE(conditionMet(cond(R"({"value": "peaks", "less_than": "peaks_separation_um", "factor": 7})"), st));
  // all / any.
  const std::string yes = R"({"value": "peaks", "equals": 2})", no = R"({"scene": "focus.z_um", "min": 2})";
  CHECK(conditionMet(cond("{\"all\": [" + yes + ", " + yes + "]}"), st));
  CHECK_FALSE(conditionMet(cond("{\"all\": [" + yes + ", " + no + "]}"), st, &report));
  CHECK(report == "(peaks = 2 (expected = 2); and focus.z_um = 1.5 (expected >= 2))");
  CHECK(conditionMet(cond("{\"any\": [" + no + ", " + yes + "]}"), st));
  CHECK_FALSE(conditionMet(cond("{\"any\": [" + no + ", " + no + "]}"), st));
  // A value not measured (NaN) never meets a condition.
  st.values.erase("peaks");
  CHECK_FALSE(conditionMet(cond(yes), st));
}

TEST_CASE("lesson answers: chosen, typed numbers and typed text", "[lessons]") {
  const std::map<std::string, double> values{{"peaks", 2}};
  LessonAnswer c = lessonWith(R"("question": "q", "choices": ["one", "two"], "answer": 1)").steps[0].answer;
  CHECK(answerIsRight(c, "1", values));
  CHECK_FALSE(answerIsRight(c, "0", values));
  CHECK(answerShown(c, values) == "two");
  LessonAnswer n =
      lessonWith(R"("question": "q", "answer_number": {"value": "peaks", "tolerance": 0.5})").steps[0].answer;
  CHECK(answerIsRight(n, "2", values));
  CHECK(answerIsRight(n, " 2.4 peaks", values));  // a unit or word after the number is ignored
  CHECK_FALSE(answerIsRight(n, "2.6", values));
  CHECK_FALSE(answerIsRight(n, "two", values));
  CHECK_FALSE(answerIsRight(n, "2", {}));  // the value it quotes was not measured
  CHECK(answerShown(n, values) == "2 ± 0.500");
  LessonAnswer l = lessonWith(R"("question": "q", "answer_number": {"value": 0.25, "tolerance": 0})").steps[0].answer;
  CHECK(answerIsRight(l, "0.25", values));
  CHECK_FALSE(answerIsRight(l, "0.26", values));
  LessonAnswer t = lessonWith(R"("question": "q", "answer_text": ["One", "a single tube"])").steps[0].answer;
  CHECK(answerIsRight(t, "  one ", values));
  CHECK(answerIsRight(t, "A Single Tube", values));
  CHECK_FALSE(answerIsRight(t, "two", values));
  CHECK(answerShown(t, values) == "One");
}

TEST_CASE("lesson checker: a task that can be done passes, one that cannot fails", "[lessons]") {
  // Moving the right emitter to 50 nm from the left one (0.6 PSF sigmas) merges the two peaks into one.
  LessonRun can = runLesson(lessonWith(task(R"({"value": "peaks", "equals": 1})", kMoveRightTo50nm)));
  REQUIRE(can.steps[0].checks.size() == 2);
  CHECK(can.steps[0].checks[0].description == "task not met at the step's start: peaks = 2 (expected = 1)");
  CHECK(can.steps[0].checks[1].description == "task met by its solution: peaks = 1 (expected = 1)");
  CHECK(can.passed());
  CHECK(can.steps[0].task == "do it");
  CHECK(can.values.at("peaks") == 2);  // the run's value: the solution is measured apart

  // No move of the right emitter gives three peaks; a task already met at the start fails too.
  LessonRun cannot = runLesson(lessonWith(task(R"({"value": "peaks", "equals": 3})", kMoveRightTo50nm)));
  CHECK(cannot.steps[0].checks[0].passed);
  CHECK_FALSE(cannot.steps[0].checks[1].passed);
  CHECK_FALSE(cannot.passed());
  LessonRun already = runLesson(lessonWith(task(R"({"value": "peaks", "equals": 2})")));  // solution: another seed
  CHECK_FALSE(already.steps[0].checks[0].passed);
  CHECK(already.steps[0].checks[1].passed);

  // A scene task: the solution moves the right emitter to x = -0.1.
  LessonRun scene =
      runLesson(lessonWith(task(R"({"scene": "specimens[1].position_um[0]", "max": 0})", kMoveRightTo50nm)));
  CHECK(scene.passed());
}

TEST_CASE("lesson checker: answers agree with the measured values", "[lessons]") {
  LessonRun ok = runLesson(lessonWith(R"("question": "q", "answer_number": {"value": "peaks", "tolerance": 0})"));
  REQUIRE(ok.steps[0].checks.size() == 1);
  CHECK(ok.steps[0].checks[0].description == "answer quotes peaks = 2");
  CHECK(ok.passed());
  LessonRun wrong = runLesson(lessonWith(
      R"("question": "q", "choices": ["one", "two"], "answer": 0, "because": {"value": "peaks", "max": 1})"));
  REQUIRE(wrong.steps[0].checks.size() == 1);
  CHECK(wrong.steps[0].checks[0].description == "answer because peaks = 2 (expected <= 1)");
  CHECK_FALSE(wrong.passed());
}

TEST_CASE("lesson tasks: the step's measures re-evaluated on a student's state", "[lessons]") {
  Lesson l = lessonWith(task(R"({"value": "peaks", "equals": 1})", kMoveRightTo50nm));
  LessonState st = lessonStateAt(l, 0);
  // The student's plane: the first of the focus; the densities written into the scene.
  LessonState student = taskStudentState(l, st, false);
  CHECK(student.sceneJson["focus"] == Json{{"z_um", 0.0}});
  CHECK(student.densityScale == 1);
  const std::map<std::string, double> prior{{"other", 7}};
  auto v = measureStepLive(l, 0, student, {"peaks"}, prior);
  CHECK(v.at("peaks") == 2);  // 300 nm apart: resolved
  CHECK(v.at("other") == 7);  // the run's values stay
  student.sceneJson["specimens"][1]["position_um"][0] = -0.1;
  student.scene = parseScene(student.sceneJson, "t.json", ".");
  CHECK(measureStepLive(l, 0, student, {"peaks"}, prior).at("peaks") == 1);  // 50 nm apart: one peak
  // Only the measures the names need run: a name no measure gives leaves the values as they were.
  CHECK(measureStepLive(l, 0, student, {"nothing"}, prior) == prior);
}
