#pragma once
// The interactive app's coordinator: it holds the view state (state/), the scene document, the
// render worker and the background analyses, and calls the panels (panels/) and the drawn views
// (views/) each frame. main.cpp owns the window and the loop; App draws one frame.
#include <GL/glew.h>

#include <memory>
#include <string>
#include <vector>

#include "app/gui/analysis_jobs.h"
#include "app/gui/figure.h"
#include "app/gui/native_dialog.h"
#include "app/gui/render_worker.h"
#include "app/gui/scene_document.h"
#include "app/gui/state/display_state.h"
#include "app/gui/state/experiment_state.h"
#include "app/gui/state/focal_plane.h"
#include "app/gui/state/help.h"
#include "app/gui/state/lesson_session.h"
#include "app/gui/state/mesh_cache.h"
#include "app/gui/state/mesh_dialog.h"
#include "app/gui/state/pending_action.h"
#include "app/gui/state/profile_state.h"
#include "app/gui/state/render_controls.h"
#include "app/gui/state/settings.h"
#include "app/gui/state/ui_state.h"
#include "app/gui/views/image_textures.h"
#include "app/gui/views/view3d.h"

struct GLFWwindow;

namespace fluorosim::app {

struct AppOptions {
  std::string scenePath;
  std::string lesson;              // a lesson to open (name or .json path), at lessonStep
  int lessonStep = -1;             // -1: the step the student reached (the settings' progress), else 0
  bool headless = false;           // screenshot mode: no autosave prompt, no autosave file
  bool compareHypotheses = false;  // open the Compare hypotheses panel
  double autosaveS = 10;           // seconds between autosaves of unsaved edits
  bool restoreAutosave = false;    // answer the restore prompt at start with Restore (scripts, tests)
  std::string applyPatch;          // a JSON merge patch applied at start as one edit, as a panel would
  bool nativeDialog = true;        // the desktop's file dialog where there is one (native_dialog.h)
  std::string colormap;            // the image's colormap at start (a colormapNames() entry; "": the setting's)
  std::string show;     // a window open at start: "shortcuts", "primer", "save-figure", "open" (Open scene) (--show)
  std::string addMesh;  // a mesh file to open the Add mesh dialog on at start (--add-mesh)
};

class App {
 public:
  App(GLFWwindow* window, GLFWwindow* workerContext, const AppOptions& options);
  ~App();
  // Builds and draws one frame of UI (between ImGui::NewFrame and ImGui::Render).
  void frame();
  // Files dropped on the window (GLFW callback; handled next frame).
  void drop(const std::vector<std::string>& paths);
  // True once a result for the current document is on screen and nothing is pending (no desktop file dialog open).
  bool settled() const;
  // True when the window may close now (false: asks about unsaved changes first).
  bool requestClose();
  const PanelRects& rects() const { return ui_.rects; }
  const std::string& lastError() const { return ui_.shownError; }
  // The document as the user would find it: {"modified", "scene", "lesson" (file or null), "lesson_step"}.
  Json documentReport() const;
  void cleanExit();
  // File > Save figure (figure.h): the image panel as shown at options' width, written as PNG; throws Error.
  void saveFigure(const std::string& path, const FigureOptions& options);
  // File > Save window: the path to write the whole window to, once the frame now drawn no longer shows the menu
  // or the dialog that asked ("" : none due); main.cpp reads the back buffer and calls windowSaved.
  std::string windowSaveDue();
  // The file dialog open now: {"title", "by": "zenity" | "kdialog" | "imgui"}, or null (screenshots, tests).
  Json dialogReport() const;
  void windowSaved(const std::string& path, const std::string& error);

 private:
  // Frame steps (app.cpp).
  void advance(double nowS, double dtS);
  void pollResults();
  void drawPanels();
  void drawControls(float x, float y, float w, float h);
  void drawLesson(float x, float y, float w, float h);
  void updateLessonTask();
  void refreshTextures();
  // Actions (app_actions.cpp).
  void handleKeys();
  void handleMenu();
  void handleDialogs();
  void handleDropped();
  void finishDialog(const std::string& path);
  void documentReplaced(bool resetStep);
  void newScene();
  void openScene(const std::string& path);
  void saveScene(const std::string& path);
  void saveSceneOrAsk();
  // Replacing the document (New, Open, a dropped scene, a lesson): asks first while there are unsaved edits.
  void requestReplace(const ReplaceAction& a);
  void runReplace(const ReplaceAction& a);
  void finishReplace(const PendingAction::Outcome& o);
  void answerReplace(int answer);
  void saveAsChosen(const std::string& path);  // from the Save-as dialog: asks before replacing a file
  void writeSaveAs(const std::string& path);
  void loadExperiment(const std::string& path);
  void exportImage(const std::string& path);
  void exportStack(const std::string& path);
  void openStackDialog();
  void deleteSelected();
  void updateMeshes();
  void resetView();
  void openLesson(const std::string& nameOrPath, int step);
  void applyLessonStep(size_t step);
  void restoreAutosave();
  // Desktop habits (app_desktop.cpp): the native file dialog, Save figure / window, Help, the Add mesh dialog.
  void startDesktop();  // the file dialog program and the colormap of AppOptions
  void runNativeDialog();
  void drawDesktopWindows();
  FigureContent figureContent() const;
  // A path chosen for an export (image, z-stack, fluorophore CSV, profile CSV), Save figure or Save window
  // (purpose): asks before replacing a file, then writeChosen.
  void saveChosen(const std::string& path, int purpose);
  void writeChosen(const std::string& path, int purpose);  // "" : nothing (the replace prompt was cancelled)
  void writeExport(const std::string& path, int purpose);  // image, z-stack, fluorophore or profile CSV
  void addMeshSpecimen(const Json& specimen);
  // Settings kept across runs (app_settings.cpp).
  void loadAppSettings();
  void syncSettings();

  GLFWwindow* window_;
  AppOptions options_;
  SceneDocument doc_;
  Autosave autosave_;
  std::unique_ptr<RenderWorker> pipeline_;
  JobSubmitter submitter_;
  AnalysisJobs jobs_;
  View3d view3d_;
  View3dScene view3dScene_;
  MeshCache meshes_;
  ImageTextures textures_;

  FocalPlane focus_;
  RenderControls render_;
  DisplayState display_;
  SnrState snr_;
  ProfileState profile_;
  ExperimentState experiment_;
  LessonSession lesson_;
  HypothesisPanelState hypotheses_;
  UiState ui_;
  PendingAction pending_;
  OverwriteCheck overwrite_;
  AppSettings settings_;
  std::string settingsPath_, iniPath_, lastDocPath_;  // settingsPath_ "": not kept (screenshot mode)

  std::shared_ptr<const PipelineResult> result_;  // on screen
  uint64_t shownJobId_ = 0;
  const Fluorophores* shownFluorophores_ = nullptr;
  const Psf* shownPsf_ = nullptr;
  NativeDialog native_;
  NativeDialogTool nativeTool_ = NativeDialogTool::None;
  FigureOptions figure_;
  bool figureOpen_ = false, shortcutsOpen_ = false, primerOpen_ = false;
  bool imguiDialogOpen_ = false;  // the ImGui file dialog's popup was open this frame
  Primer primer_;
  MeshDialogState meshDialog_;
  int overwritePurpose_ = kSaveScene;  // what the "Replace file?" prompt is for
  std::string windowSavePath_;
  int windowSaveFrames_ = 0;  // frames to draw before the window is saved
  std::vector<std::string> dropped_;
  double lastTimeS_ = 0;
};

}  // namespace fluorosim::app
