// Lesson progress (issue 23): answers, reveals and tasks done kept per lesson in the settings file and read back,
// a damaged entry ignored with a warning; the session's answer and reveal rules; the student's state for a task.
#include <catch2/catch.hpp>

#include "app/gui/state/lesson_session.h"
#include "app/gui/state/settings.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;
using namespace fluorosim::app;

namespace {
const std::string kLessonsDir = FLUOROSIM_SOURCE_DIR "/lessons";
}

TEST_CASE("lesson progress: kept per lesson in the settings file and read back", "[appstate]") {
  test::TempDir dir;
  const std::string path = dir.file("fluorosim/settings.json");
  AppSettings s;
  LessonProgress a;
  a.step = 2;
  a.tasksDone = {0, 2};
  a.answers = {{0, "4.2 um"}, {1, "1"}};
  a.revealed = {3};
  s.lessonProgress["/l/bead-top.json"] = a;
  s.lessonProgress["/l/other.json"].step = 1;
  saveSettings(s, path);
  std::string warning;
  AppSettings back = loadSettings(path, &warning);
  CHECK(warning.empty());
  REQUIRE(back.lessonProgress.size() == 2);
  const LessonProgress& b = back.lessonProgress["/l/bead-top.json"];
  CHECK(b.step == 2);
  CHECK(b.tasksDone == std::set<int>{0, 2});
  CHECK(b.answers == std::map<int, std::string>{{0, "4.2 um"}, {1, "1"}});
  CHECK(b.revealed == std::set<int>{3});
  CHECK(back.lessonProgress["/l/other.json"].step == 1);
  CHECK(back == s);
  // The file as written: answers keyed by the step's index.
  CHECK_THAT(test::readText(path), Catch::Contains("\"answers\": {\n        \"0\": \"4.2 um\""));
}

TEST_CASE("lesson progress: a damaged entry keeps what reads well and warns", "[appstate]") {
  test::TempDir dir;
  const std::string path = dir.file("settings.json");
  test::writeText(path, R"({"lesson_progress": {"/a.json": {"step": 3, "tasks_done": "all", "answers": {"x": "1"}},
                                                "/b.json": 7}})");
  std::string warning;
  AppSettings s = loadSettings(path, &warning);
  CHECK(s.lessonProgress["/a.json"].step == 3);
  CHECK(s.lessonProgress["/a.json"].tasksDone.empty());
  CHECK(s.lessonProgress["/a.json"].answers.empty());
  CHECK(warning == path +
                       ": ignored lesson_progress./a.json.tasks_done, lesson_progress./a.json.answers, "
                       "lesson_progress./b.json (wrong type)");
  test::writeText(path, R"({"lesson_progress": [1]})");
  warning.clear();
  CHECK(loadSettings(path, &warning).lessonProgress.empty());
  CHECK(warning == path + ": ignored lesson_progress (wrong type)");
}

TEST_CASE("lesson session: answers, reveals and tasks done go into the progress", "[appstate]") {
  LessonSession ls;
  ls.lesson = loadLessonAt("enough-fluorophores", kLessonsDir, 0);
  enterLessonStep(ls, 2);  // the choice question (answer: 1)
  CHECK(ls.progress.step == 2);
  CHECK_FALSE(lessonRevealShown(ls));
  CHECK(lessonAnswerGiven(ls) == nullptr);
  submitLessonAnswer(ls, "0");  // a wrong answer shows the reveal too
  REQUIRE(lessonAnswerGiven(ls));
  CHECK(*lessonAnswerGiven(ls) == "0");
  CHECK(lessonRevealShown(ls));
  CHECK_FALSE(answerIsRight(ls.lesson->steps[2].answer, *lessonAnswerGiven(ls), ls.values));
  enterLessonStep(ls, 1);
  CHECK_FALSE(lessonRevealShown(ls));
  ls.progress.revealed.insert(1);  // Show answer
  CHECK(lessonRevealShown(ls));
  // Back at step 2 the answer given is chosen again.
  enterLessonStep(ls, 2);
  CHECK(ls.chosen == 0);
  // A task met once stays done when the state moves away again.
  enterLessonStep(ls, 3);
  noteLessonTask(ls, false, "r");
  CHECK(ls.progress.tasksDone.empty());
  noteLessonTask(ls, true, "r");
  noteLessonTask(ls, false, "r");
  CHECK_FALSE(ls.task.met);
  CHECK(ls.progress.tasksDone == std::set<int>{3});
}

TEST_CASE("lesson session: the student's state puts the focus at the plane on screen", "[appstate]") {
  Lesson l = loadLesson("bead-top", kLessonsDir);
  LessonState step = lessonStateAt(l, 0);
  Json doc = lessonStepSceneJson(step);
  LessonState plane = studentLessonState(l, doc, 4, false, "gather", true, {}, std::nullopt);
  CHECK(plane.sceneJson["focus"] == Json{{"z_um", 4.0}});
  CHECK(plane.scene.focusZUm == std::vector<double>{4.0});
  CHECK(plane.algorithm == "gather");
  CHECK(plane.noise);
  LessonState stack = studentLessonState(l, doc, 4, true, "auto", false, {}, std::nullopt);
  CHECK(stack.scene.focusZUm == std::vector<double>{0, 2, 4, 6, 8});  // the step's planes, 2 µm apart
}
