#include <imgui.h>

#include "app/gui/gui_widgets.h"

#include "app/gui/panels/panel_util.h"
#include "app/gui/panels/panels.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"

namespace fluorosim::app {

namespace {
const char* backendLabel(const std::string& b) { return b == "auto" ? "auto (CUDA > GL > CPU)" : b.c_str(); }
}  // namespace

void renderPanel(RenderControls& rs, const PipelineResult* result, AnalysisJobs& jobs, RenderWorker& pipeline) {
  if (!ImGui::CollapsingHeader("Rendering", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const bool algorithmOpen = ImGui::BeginCombo("algorithm", rs.algorithm.c_str());
  tooltip("how the image is computed from the fluorophores and the PSF");
  if (algorithmOpen) {
    for (const auto& a : algorithmNames())
      if (ImGui::Selectable(a.c_str(), a == rs.algorithm)) rs.algorithm = a;
    ImGui::EndCombo();
  }
  const bool backendOpen = ImGui::BeginCombo("backend", backendLabel(rs.backend));
  tooltip("where the algorithm runs: CUDA, OpenGL or the CPU (auto: the first that works)");
  if (backendOpen) {
    for (const auto& b : backendNames())
      if (ImGui::Selectable(backendLabel(b), b == rs.backend)) rs.backend = b;
    ImGui::EndCombo();
  }
  if (result) {
    ImGui::Text("engine: %s, last frame %.1f ms", result->engineName.empty() ? "-" : result->engineName.c_str(),
                result->report.ms);
    if (!result->backendNotes.empty() && ImGui::IsItemHovered())
      ImGui::SetTooltip("auto skipped: %s", result->backendNotes.c_str());
    if (!result->report.psfCrop.empty()) ImGui::TextDisabled("%s", result->report.psfCrop.c_str());
  }
  analysisButton(jobs.referenceError, "Error vs reference", "computing...",
                 "render this image again with the reference CPU algorithm and report the error against it", result,
                 referenceErrorReport);
  if (pipeline.exporting()) {
    ImGui::ProgressBar(pipeline.exportProgress(), ImVec2(ImGui::GetContentRegionAvail().x * 0.7f, 0), "z-stack");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) pipeline.cancelExport();
    tooltip("stop writing the z-stack");
  } else if (!pipeline.exportMessage().empty()) {
    ImGui::TextDisabled("z-stack: %s", pipeline.exportMessage().c_str());
  }
}

}  // namespace fluorosim::app
