#pragma once
// Small helpers shared by the panels and views: number formatting, texture ids, file names,
// and the one way a panel edits the document.
#include <GL/glew.h>

#include <cstdint>
#include <functional>
#include <string>

#include <imgui.h>

#include "app/gui/analysis_jobs.h"
#include "app/gui/scene_document.h"
#include "app/gui/state/ui_state.h"

namespace fluorosim::app {

// printf of one number.
std::string fmt(const char* f, double v);
// ImGui's id of a GL texture.
inline ImTextureID texId(GLuint t) { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(t)); }
// The file name of a path.
std::string baseName(const std::string& path);
// Applies a document edit (one undo step, merged by mergeKey); its error goes to ui.editError.
void applyEdit(SceneDocument& doc, UiState& ui, const std::string& label, const std::function<void(Json&)>& fn,
               const std::string& mergeKey = "");
// Ends the document's merge run when the last item stopped being dragged/typed.
void endMergeIfDeactivated(SceneDocument& doc);

// A button that runs report on the result's inputs off the UI thread (when the result is complete
// and none runs) and the last report under it.
// tip: the button's tooltip (what the report tells).
void analysisButton(BackgroundJob<std::string>& job, const char* label, const char* busyLabel, const char* tip,
                    const PipelineResult* result, std::string (*report)(const AnalysisInputs&, fluorosim::Pipeline&));

}  // namespace fluorosim::app
