#pragma once
// The open lesson (lessons/lesson.h): the lesson, its step, the values and checks measured by running it, the
// lessons folder, the student's progress (answers, tasks done) and the open step's task view. Window-less.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/state/settings.h"
#include "lessons/lesson.h"
#include "render/base/json_util.h"

namespace fluorosim::app {

// The open step's task as the app last evaluated it on the student's state.
struct LessonTaskView {
  bool met = false;        // the state meets the condition now (the live "done" tick)
  bool measuring = false;  // its measured values are being re-evaluated on the current image
  std::string report;      // what each part of the condition read
  std::string liveKey;     // the state the live values were measured for
  std::string error;       // why the live measures failed for that state ("" : they did not)
  std::map<std::string, double> liveValues;
};

struct LessonSession {
  std::unique_ptr<Lesson> lesson;  // null: none open
  size_t step = 0;
  std::map<std::string, double> values;  // measured by runLesson ({name} placeholders)
  std::vector<std::string> checks;       // "ok: ..." / "FAILED: ..."
  std::string dir;                       // the lessons folder ("" when none was found)
  std::vector<std::string> names;        // the lessons in it
  LessonProgress progress;               // the open lesson's (kept in the settings by its file)
  double stepDensityScale = 1;           // the step's density scale (the display setting tasks read)
  LessonTaskView task;
  std::string typed;  // the answer field of this step
  int chosen = -1;    // the choice picked (not yet checked)
};

// Moves to a step: remembers it in the progress and clears the step's answer widgets and task view.
void enterLessonStep(LessonSession& ls, size_t step);
// Records the answer given at the current step (a choice's index as text, or what was typed).
void submitLessonAnswer(LessonSession& ls, const std::string& given);
// The answer given at the current step, or null.
const std::string* lessonAnswerGiven(const LessonSession& ls);
// Whether the reveal shows: after an answer (right or wrong) or a Show answer click.
bool lessonRevealShown(const LessonSession& ls);
// Notes the task's state this frame; a met task joins the progress's tasks done.
void noteLessonTask(LessonSession& ls, bool met, const std::string& report);
// The student's state for a task condition and its measures: the document's scene with the focus at the plane on
// screen (the step's planes for a stack task), the display settings and the line profile; densities as the
// document holds them (density scale 1).
LessonState studentLessonState(const Lesson& lesson, const Json& docJson, double focusZUm, bool stack,
                               const std::string& algorithm, bool noise, const std::vector<int>& shownSpecimens,
                               const std::optional<LineSpec>& profile);

// Loads a lesson and checks that it has step (throws Error naming the file).
std::unique_ptr<Lesson> loadLessonAt(const std::string& nameOrPath, const std::string& lessonsDir, int step);
// The step's text with measured values filled in ({name} and {name:N}, as lessons/lesson.h fillLessonText); a
// placeholder whose value is not there yet reads "measuring..." while the lesson is being measured and
// "(not measured)" after, never the raw placeholder.
std::string fillLessonTextOrMeasuring(const std::string& text, const std::map<std::string, double>& values,
                                      bool measuring);

}  // namespace fluorosim::app
