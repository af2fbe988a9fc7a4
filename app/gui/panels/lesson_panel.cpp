#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panels.h"

namespace fluorosim::app {

namespace {
const ImVec4 kYellow(1, 0.85f, 0.4f, 1), kGreen(0.45f, 0.9f, 0.45f, 1), kRed(1, 0.45f, 0.4f, 1);

void checksReadout(const LessonSession& ls, bool measuring) {
  ImGui::TextDisabled(measuring ? "measuring..." : "%zu checks", ls.checks.size());
  if (!ls.checks.empty() && ImGui::IsItemHovered()) {
    std::string all;
    for (const auto& c : ls.checks) all += c + "\n";
    ImGui::SetTooltip("%s", all.c_str());
  }
}

// The task with its live tick (disabled: the app ticks it when the state meets the condition).
void taskView(const LessonSession& ls, const std::string& text) {
  ImGui::Separator();
  ImGui::TextColored(kYellow, "Task:");
  ImGui::SameLine();
  ImGui::TextWrapped("%s", text.c_str());
  bool met = ls.task.met;
  ImGui::BeginDisabled();
  ImGui::Checkbox("done", &met);
  ImGui::EndDisabled();
  tooltip("ticked by the app once the scene meets the task");
  ImGui::SameLine();
  if (ls.task.measuring)
    ImGui::TextDisabled("measuring...");
  else if (met)
    ImGui::TextColored(kGreen, "well done");
  else if (ls.progress.tasksDone.count(static_cast<int>(ls.step)))
    ImGui::TextDisabled("(done earlier)");
  else
    ImGui::TextDisabled("not yet");
  if (!ls.task.report.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", ls.task.report.c_str());
  if (!ls.task.error.empty()) ImGui::TextColored(kRed, "%s", ls.task.error.c_str());
}

// Radio choices or a text field, a Check button, the verdict once answered.
void answerWidgets(LessonSession& ls, const LessonAnswer& a) {
  if (a.kind == LessonAnswer::Kind::Choice) {
    for (size_t i = 0; i < a.choices.size(); ++i) {
      ImGui::RadioButton(a.choices[i].c_str(), &ls.chosen, static_cast<int>(i));
      tooltip("choose this answer, then Check");
    }
    ImGui::BeginDisabled(ls.chosen < 0);
    if (ImGui::Button("Check")) submitLessonAnswer(ls, std::to_string(ls.chosen));
    ImGui::EndDisabled();
    tooltip(ls.chosen < 0 ? "choose an answer first" : "check the chosen answer");
  } else {
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.6f);
    const char* hint = a.kind == LessonAnswer::Kind::Number ? "a number" : "your answer";
    bool enter = ImGui::InputTextWithHint("##answer", hint, &ls.typed, ImGuiInputTextFlags_EnterReturnsTrue);
    tooltip(a.kind == LessonAnswer::Kind::Number ? "type a number, then Enter or Check"
                                                 : "type your answer, then Enter or Check");
    ImGui::SameLine();
    const bool check = ImGui::Button("Check");
    tooltip("check the typed answer");
    if ((check || enter) && !ls.typed.empty()) submitLessonAnswer(ls, ls.typed);
  }
  if (const std::string* given = lessonAnswerGiven(ls)) {
    if (!a.numberName.empty() && !ls.values.count(a.numberName))
      ImGui::TextDisabled("checked once the lesson is measured...");
    else if (answerIsRight(a, *given, ls.values))
      ImGui::TextColored(kGreen, "Right.");
    else
      ImGui::TextColored(kRed, "Not quite: the answer is %s.", answerShown(a, ls.values).c_str());
  }
}
}  // namespace

LessonActions lessonPanel(LessonSession& ls, bool measuring, float x, float y, float w, float h) {
  LessonActions a;
  if (!ls.lesson) return a;
  auto fill = [&](const std::string& t) { return fillLessonTextOrMeasuring(t, ls.values, measuring); };
  const Lesson& lesson = *ls.lesson;
  const LessonStep& st = lesson.steps[ls.step];
  ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Always);
  ImGui::Begin("Lesson", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::TextWrapped("%s", lesson.title.c_str());
  ImGui::TextDisabled("step %zu of %zu", ls.step + 1, lesson.steps.size());
  if (!st.title.empty()) ImGui::TextColored(kYellow, "%s", st.title.c_str());
  ImGui::Separator();
  ImGui::TextWrapped("%s", fill(st.text).c_str());
  if (st.task) taskView(ls, fill(st.task->text));
  if (!st.question.empty()) {
    ImGui::Separator();
    ImGui::TextColored(kYellow, "Q:");
    ImGui::SameLine();
    ImGui::TextWrapped("%s", fill(st.question).c_str());
    if (st.answer.kind != LessonAnswer::Kind::None) answerWidgets(ls, st.answer);
    if (!st.reveal.empty() || st.answer.kind != LessonAnswer::Kind::None) {
      if (lessonRevealShown(ls)) {
        if (st.answer.kind != LessonAnswer::Kind::None && !lessonAnswerGiven(ls))
          ImGui::TextColored(kGreen, "Answer: %s", answerShown(st.answer, ls.values).c_str());
        if (!st.reveal.empty()) ImGui::TextWrapped("%s", fill(st.reveal).c_str());
      } else {
        if (ImGui::SmallButton("Show answer")) ls.progress.revealed.insert(static_cast<int>(ls.step));
        tooltip("show the answer and its explanation");
      }
    }
  }
  ImGui::Separator();
  if (ImGui::Button("< Previous") && ls.step > 0) a.goToStep = static_cast<int>(ls.step) - 1;
  tooltip("the previous step");
  ImGui::SameLine();
  if (ImGui::Button("Next >") && ls.step + 1 < lesson.steps.size()) a.goToStep = static_cast<int>(ls.step) + 1;
  tooltip("the next step");
  if (ImGui::Button("Restart lesson")) a.restart = true;
  tooltip("start again at step 1 (clears this lesson's answers and ticks)");
  ImGui::SameLine();
  if (ImGui::Button("Close lesson")) a.close = true;
  tooltip("leave the lesson");
  checksReadout(ls, measuring);
  ImGui::End();
  return a;
}

}  // namespace fluorosim::app
