#pragma once
// The app's panels: each a function of the state it draws and edits (ImGui style), one file
// each. Document edits go through applyEdit (panel_util.h): one undo step each, errors shown
// under the controls. View state (focal plane, contrast, settings) is edited in place.
#include <GL/glew.h>

#include <array>
#include <string>
#include <vector>

#include "app/gui/analysis_jobs.h"
#include "app/gui/render_worker.h"
#include "app/gui/scene_document.h"
#include "app/gui/state/display_state.h"
#include "app/gui/state/experiment_state.h"
#include "app/gui/state/focal_plane.h"
#include "app/gui/state/lesson_session.h"
#include "app/gui/state/render_controls.h"
#include "app/gui/state/settings.h"
#include "app/gui/state/ui_state.h"
#include "app/gui/views/view3d.h"

namespace fluorosim::app {

// Rendering: algorithm and backend, the engine that ran, error vs reference, z-stack progress.
void renderPanel(RenderControls& settings, const PipelineResult* result, AnalysisJobs& jobs, RenderWorker& pipeline);
// Focal plane: slider over rangeUm, -/+ and step, the z sweep.
void focalPlanePanel(FocalPlane& focus, const std::array<double, 2>& rangeUm);
// Specimens: the list, add, resample, and the selected one's editor (ui.selected).
void specimensPanel(SceneDocument& doc, UiState& ui);
// PSF: model and keys, and the xy / xz views of the PSF used (psf may be null).
// fluorophores (the last render's, may be null): where turning depth variance on puts the coverslip when the
// scene does not place it.
void psfPanel(SceneDocument& doc, UiState& ui, const Psf* psf, GLuint xyTex, GLuint xzTex, DisplayState& display,
              const Fluorophores* fluorophores = nullptr);
// Camera and noise: noise settings, the camera model and keys, model SNR, "density high enough?".
void cameraPanel(SceneDocument& doc, UiState& ui, RenderControls& settings, DisplayState& display, SnrState& snr,
                 const PipelineResult* result, AnalysisJobs& jobs);
// Image: size and pixel size, the field of view's origin.
void imageGeometryPanel(SceneDocument& doc, UiState& ui);
// Experimental image: load, voxel size and z placement, compare mode.
void experimentPanel(ExperimentState& experiment, UiState& ui, DisplayState& display);

// Compare hypotheses: B from the open scene (a specimen moved or hidden) or a scene file; the planner's numbers,
// A's and B's expected images and the evidence map at the focal plane (tex: their textures).
void hypothesisPanel(const SceneDocument& doc, HypothesisPanelState& state, AnalysisJobs& jobs, double focusZUm,
                     const RenderControls& settings, GLuint (&tex)[3]);

// What the user asked for in the menu bar this frame (the app carries it out).
struct MenuActions {
  bool newScene = false, save = false, undo = false, redo = false, resetView = false, exportStack = false;
  bool quit = false;
  std::string lesson;         // a lesson to open
  std::string openRecent;     // File > Recent: a scene file to open
  bool resumeLesson = false;  // Lessons > Resume: the last lesson at its step
  bool saveFigure = false, saveWindow = false;  // File > Save figure / Save window
  bool shortcuts = false, primer = false;       // Help > Keyboard shortcuts / Primer
};
MenuActions menuBar(const SceneDocument& doc, UiState& ui, View3dScene& view3d, DisplayState& display,
                    const LessonSession& lessons, const AppSettings& settings, bool exporting, bool haveFluorophores);

// What the lesson panel asked for this frame.
struct LessonActions {
  int goToStep = -1;  // -1: stay
  bool close = false;
  bool restart = false;  // Restart lesson: its progress cleared, back to the first step
};
LessonActions lessonPanel(LessonSession& session, bool measuring, float x, float y, float w, float h);

// What the modal popups asked for this frame.
struct PopupActions {
  bool restoreAutosave = false, discardAutosave = false, quit = false, cancelQuit = false;
  int replaceAnswer = -1;    // the unsaved-changes prompt: 0 Save, 1 Discard, 2 Cancel (PendingAction::Answer)
  int overwriteAnswer = -1;  // Save-as over an existing file: 1 Replace, 0 Cancel
};
// The z-stack range window, the autosave, error, unsaved-changes (quit; replacing the scene) and overwrite popups.
PopupActions popups(UiState& ui, const std::string& autosavePath);

}  // namespace fluorosim::app
