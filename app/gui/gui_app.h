#pragma once
// The interactive app: the scene document, the render pipeline and the panels (3D view,
// image view, controls). main.cpp owns the window and the loop; App draws one frame.
#include <GL/glew.h>

#include <array>
#include <future>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/gui/analysis.h"
#include "app/gui/gui_view3d.h"
#include "app/gui/gui_widgets.h"
#include "app/gui/pipeline.h"
#include "app/gui/scene_document.h"
#include "render/camera.h"
#include "render/lesson.h"

struct GLFWwindow;

namespace fluorosim::app {

// Where the panels were drawn in the last frame, in framebuffer pixels (top-left origin).
struct PanelRects {
  std::array<float, 4> view3d{}, image{}, imageDrawn{};  // x, y, w, h; imageDrawn: the image itself
};

struct AppOptions {
  std::string scenePath;
  std::string lesson;  // a lesson to open (name or .json path), at lessonStep
  int lessonStep = 0;
  bool headless = false;  // screenshot mode: no autosave prompt, no autosave file
};

class App {
 public:
  App(GLFWwindow* window, GLFWwindow* workerContext, const AppOptions& options);
  ~App();
  // Builds and draws one frame of UI (between ImGui::NewFrame and ImGui::Render).
  void frame();
  // Files dropped on the window (GLFW callback; handled next frame).
  void drop(const std::vector<std::string>& paths);
  // True once a result for the current document is on screen and nothing is pending.
  bool settled() const;
  // True when the window may close now (false: asks about unsaved changes first).
  bool requestClose();
  const PanelRects& rects() const { return rects_; }
  const std::string& lastError() const { return shownError_; }
  void cleanExit();

 private:
  void pollResults();
  void submitIfChanged();
  void handleKeys();
  void drawMenu();
  void draw3d(float x, float y, float w, float h);
  void drawImage(float x, float y, float w, float h);
  void drawControls(float x, float y, float w, float h);
  void controlsRender();
  void controlsFocus();
  void controlsImage();
  void controlsSpecimens();
  void controlsPsf();
  void controlsCamera();
  void controlsSamplingNoise();
  void controlsSnr();
  void controlsExperiment();
  void drawDialogs();
  void drawImageLayer(const char* id, GLuint tex, float x, float y, float w, float h, bool interactive);
  void applyEdit(const std::string& label, const std::function<void(Json&)>& fn, const std::string& mergeKey = "");
  void openScene(const std::string& path);
  void saveScene(const std::string& path);
  void addMeshSpecimen(const std::string& path);
  void loadExperiment(const std::string& path);
  void exportImage(const std::string& path);
  void updateMeshes();
  void updateImageTexture();
  void updatePsfTextures();
  void resetView();
  double focusZ() const;
  void setFocusZ(double z);
  std::array<double, 2> focusRange() const;
  void showError(const std::string& message);
  void computeProfile();
  void openLesson(const std::string& nameOrPath, int step);
  void applyLessonStep(size_t step);
  void drawLesson(float x, float y, float w, float h);

  GLFWwindow* window_;
  GLFWwindow* workerContext_;
  AppOptions options_;
  SceneDocument doc_;
  Autosave autosave_;
  bool offerRestore_ = false;
  std::unique_ptr<Pipeline> pipeline_;
  View3d view3d_;
  View3dScene view3dScene_;

  // Engine choice and view state (not part of the scene).
  std::string algorithm_ = "auto", backend_ = "auto";
  bool noise_ = true;
  bool freezeNoise_ = false;  // off: a new noise draw for every frame shown (live mode)
  uint32_t noiseFrame_ = 0;   // added to the camera's frame
  double lastNoiseDrawS_ = 0;
  int imageView_ = 0;         // 0: the camera image, 1: the model's per-pixel SNR map
  int snrRadiusPx_ = 3;       // region SNR: disc of this radius around the brightest pixel
  std::string snrKey_;        // what snr_ was computed for
  SnrSummary snr_;
  double stackViewZUm_ = 0;  // focal plane shown when the scene is a z-stack
  double focusStepUm_ = 0.1;
  bool playing_ = false;
  float playSpeedUmPerS_ = 1;
  int playDirection_ = 1;
  int selected_ = -1;
  std::string submittedKey_;
  uint64_t submittedChange_ = 0;

  // Results on screen.
  std::shared_ptr<const PipelineResult> result_;
  uint64_t shownJobId_ = 0;
  const Fluorophores* shownFluorophores_ = nullptr;
  const Psf* shownPsf_ = nullptr;
  GLuint imageTex_ = 0, expTex_ = 0, psfXyTex_ = 0, psfXzTex_ = 0;
  std::map<std::string, Mesh> meshCache_;
  std::vector<std::string> meshKeys_;
  std::string meshShown_;
  std::string meshError_;

  // Image display.
  float lo_ = 0, hi_ = 1;
  bool autoContrast_ = true;
  int colormap_ = 0;
  float zoom_ = 1;  // relative to fit
  float panX_ = 0, panY_ = 0;  // logical pixels
  bool psfLog_ = true;
  std::string hover_;

  // Line profile (µm endpoints on the image plane).
  bool profileTool_ = false, hasProfile_ = false, draggingProfile_ = false;
  double p0_[2] = {0, 0}, p1_[2] = {0, 0};
  Profile profile_, profileExp_;
  GaussianFit fit_, fitExp_;

  // Experimental comparison.
  TiffVolume exp_;
  std::string expPath_;
  double expPixelUm_ = 0.065, expSpacingUm_ = 0.1, expFirstZUm_ = 0;
  int compareMode_ = 0;  // 0 off, 1 side by side, 2 blend, 3 difference
  float blend_ = 0.5f;
  bool rescale_ = true;
  Image expPlane_;
  int expPlaneIndex_ = 0;
  double ncc_ = 0;
  std::string expKey_;

  // Error against the reference, on demand.
  std::future<std::string> refFuture_;
  std::future<std::string> noiseFuture_;  // the sampling-noise estimate in flight
  std::string noiseReport_;
  std::string refReport_;

  // Z-stack export dialog.
  double stackFrom_ = -1, stackTo_ = 1, stackStep_ = 0.1;
  bool stackUint16_ = false;

  // Lessons (render/lesson.h): the open lesson, its step, values measured by running it.
  std::unique_ptr<Lesson> lesson_;
  size_t lessonStep_ = 0;
  bool lessonReveal_ = false;
  std::vector<int> shownSpecimens_;  // empty: all
  std::future<LessonRun> lessonRun_;
  std::map<std::string, double> lessonValues_;
  std::vector<std::string> lessonChecks_;
  std::string lessonsDir_;
  std::vector<std::string> lessonNames_;

  FileDialog dialog_;
  std::string shownError_, editError_, status_;
  bool errorPopup_ = false, confirmQuit_ = false, quitNow_ = false;
  std::vector<std::string> dropped_;
  PanelRects rects_;
  double fbScale_ = 1;
  double lastTimeS_ = 0;
  bool viewInitialised_ = false;
};

}  // namespace fluorosim::app
