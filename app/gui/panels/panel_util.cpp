#include "app/gui/panels/panel_util.h"

#include <cstdio>

#include "app/gui/gui_widgets.h"

namespace fluorosim::app {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string baseName(const std::string& p) {
  auto s = p.find_last_of('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

void applyEdit(SceneDocument& doc, UiState& ui, const std::string& label, const std::function<void(Json&)>& fn,
               const std::string& mergeKey) {
  ui.editError = doc.edit(label, fn, mergeKey);
}

void endMergeIfDeactivated(SceneDocument& doc) {
  if (ImGui::IsItemDeactivated()) doc.endMerge();
}

void analysisButton(BackgroundJob<std::string>& job, const char* label, const char* busyLabel, const char* tip,
                    const PipelineResult* result, std::string (*report)(const AnalysisInputs&, fluorosim::Pipeline&)) {
  job.poll();
  bool can = result && analysisInputsOf(*result).complete() && !job.running();
  if (ImGui::Button(job.running() ? busyLabel : label) && can) {
    AnalysisInputs in = analysisInputsOf(*result);
    job.start([in, report](fluorosim::Pipeline& p) { return report(in, p); });
  }
  tooltip(can || job.running() ? tip : std::string(tip) + " (needs a finished image)");
  if (job.value() && !job.value()->empty()) ImGui::TextWrapped("%s", job.value()->c_str());
}

}  // namespace fluorosim::app
