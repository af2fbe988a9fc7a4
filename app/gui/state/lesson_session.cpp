#include "app/gui/state/lesson_session.h"

#include <cmath>
#include <cstdlib>

#include "render/base/error.h"

namespace fluorosim::app {

std::unique_ptr<Lesson> loadLessonAt(const std::string& nameOrPath, const std::string& lessonsDir, int step) {
  auto l = std::make_unique<Lesson>(loadLesson(nameOrPath, lessonsDir));
  if (l->steps.empty()) throw Error(l->file + ": the lesson has no steps");
  if (step < 0 || static_cast<size_t>(step) >= l->steps.size())
    throw Error(l->file + ": no step " + std::to_string(step) + " (steps 0 to " + std::to_string(l->steps.size() - 1) +
                ")");
  return l;
}

void enterLessonStep(LessonSession& ls, size_t step) {
  ls.step = step;
  ls.progress.step = static_cast<int>(step);
  ls.task = LessonTaskView{};
  ls.typed.clear();
  ls.chosen = -1;
  if (const std::string* given = lessonAnswerGiven(ls)) {
    ls.typed = *given;
    if (ls.lesson && ls.lesson->steps[step].answer.kind == LessonAnswer::Kind::Choice)
      ls.chosen = std::atoi(given->c_str());
  }
}

void submitLessonAnswer(LessonSession& ls, const std::string& given) {
  ls.progress.answers[static_cast<int>(ls.step)] = given;
}

const std::string* lessonAnswerGiven(const LessonSession& ls) {
  auto it = ls.progress.answers.find(static_cast<int>(ls.step));
  return it == ls.progress.answers.end() ? nullptr : &it->second;
}

bool lessonRevealShown(const LessonSession& ls) {
  return lessonAnswerGiven(ls) || ls.progress.revealed.count(static_cast<int>(ls.step));
}

void noteLessonTask(LessonSession& ls, bool met, const std::string& report) {
  ls.task.met = met;
  ls.task.report = report;
  if (met) ls.progress.tasksDone.insert(static_cast<int>(ls.step));
}

LessonState studentLessonState(const Lesson& lesson, const Json& docJson, double focusZUm, bool stack,
                               const std::string& algorithm, bool noise, const std::vector<int>& shownSpecimens,
                               const std::optional<LineSpec>& profile) {
  LessonState st;
  st.sceneJson = docJson;
  if (!stack) st.sceneJson["focus"] = Json{{"z_um", focusZUm}};
  st.scene = parseScene(st.sceneJson, lesson.file + " (the student's scene)", lesson.baseDir);
  st.algorithm = algorithm;
  st.noise = noise;
  st.shownSpecimens = shownSpecimens;
  st.profile = profile;
  return st;
}

std::string fillLessonTextOrMeasuring(const std::string& text, const std::map<std::string, double>& values,
                                      bool measuring) {
  // The placeholders with no value yet become the word, then the lesson library fills the rest.
  const std::string word = measuring ? "measuring..." : "(not measured)";
  std::string t = text;
  for (const std::string& name : lessonTextPlaceholders(text)) {
    if (values.count(name)) continue;
    const std::string open = "{" + name;
    for (size_t p = t.find(open); p != std::string::npos; p = t.find(open, p)) {
      const size_t after = p + open.size(), e = t.find('}', p);
      if (after < t.size() && (t[after] == '}' || t[after] == ':') && e != std::string::npos) {
        t.replace(p, e - p + 1, word);
        p += word.size();
      } else {
        ++p;
      }
    }
  }
  return fillLessonText(t, values);
}

}  // namespace fluorosim::app
