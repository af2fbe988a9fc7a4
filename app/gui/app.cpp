#include "app/gui/app.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>

#include <imgui.h>

#include "app/gui/panels/panel_util.h"
#include "app/gui/panels/panels.h"
#include "app/gui/views/image_view.h"
#include "app/gui/views/view3d_panel.h"
#include "render/camera/camera.h"
#include "render/engine/factory.h"

namespace fluorosim::app {

App::App(GLFWwindow* window, GLFWwindow* workerContext, const AppOptions& options)
    : window_(window), options_(options) {
  view3d_.init();
  if (!options.scenePath.empty()) doc_.load(options.scenePath);
  if (!options.headless && autosave_.pending()) ui_.offerRestore = true;
  // A screenshot shows one reproducible noise draw (the scene's frame), not a timing-dependent one.
  if (options.headless) render_.freezeNoise = true;
  GLFWwindow* worker = workerContext;
  EngineFactoryOptions engineOptions;
  engineOptions.glUseCurrentContext = worker != nullptr;  // the worker's context, shared with the window's
  NamedEngineFactory factory = [engineOptions](const std::string& alg, const std::string& backend) {
    return makeEngine(parseAlgorithm(alg), parseBackend(backend), engineOptions);
  };
  pipeline_ = std::make_unique<RenderWorker>(factory, [worker] {
    if (worker) glfwMakeContextCurrent(worker);
  });
  jobs_.bind(pipeline_.get());
  hypotheses_.open = options.compareHypotheses;
  resetFocalPlane(focus_, doc_.scene());
  focus_.stepUm = doc_.scene().psf.voxelUm[2];
  resetView();
  if (!options.headless) loadAppSettings();
  startDesktop();
  lesson_.dir = findLessonsDir();
  if (!lesson_.dir.empty()) lesson_.names = listLessons(lesson_.dir);
  if (!options.lesson.empty()) openLesson(options.lesson, options.lessonStep);
  if (options.restoreAutosave && autosave_.pending()) {
    ui_.offerRestore = false;
    restoreAutosave();
  }
  if (!options.applyPatch.empty()) {
    Json patch = parseJsonText(options.applyPatch, "--apply");
    applyEdit(doc_, ui_, "--apply", [&](Json& j) { j.merge_patch(patch); });
    if (!ui_.editError.empty()) showError(ui_, "--apply: " + ui_.editError);
  }
}

Json App::documentReport() const {
  return Json{{"modified", doc_.modified()},
              {"scene", doc_.json()},
              {"lesson", lesson_.lesson ? Json(lesson_.lesson->name) : Json(nullptr)},
              {"lesson_step", lesson_.lesson ? static_cast<int>(lesson_.step) : -1}};
}

App::~App() { pipeline_.reset(); }

void App::cleanExit() {
  if (options_.headless) return;
  autosave_.discard();
  ImGui::GetIO().WantSaveIniSettings = true;  // the layout as it is at exit
  syncSettings();
}

bool App::requestClose() {
  if (!doc_.modified() || options_.headless || ui_.quitNow) return true;
  ui_.confirmQuit = true;
  return false;
}

bool App::settled() const {
  return result_ && !pipeline_->busy() && result_->jobId == shownJobId_ &&
         submitter_.submittedChange() == doc_.changeCount() && !ui_.nativeDialogOpen;
}

void App::drop(const std::vector<std::string>& paths) { dropped_.insert(dropped_.end(), paths.begin(), paths.end()); }

void App::frame() {
  ImGuiIO& io = ImGui::GetIO();
  ui_.fbScale = io.DisplayFramebufferScale.x > 0 ? io.DisplayFramebufferScale.x : 1;
  double now = glfwGetTime();
  double dt = lastTimeS_ > 0 ? now - lastTimeS_ : 0;
  lastTimeS_ = now;
  try {
    advance(now, dt);
    handleMenu();
    drawPanels();
    handleDialogs();
    refreshTextures();
  } catch (const std::exception& e) {
    showError(ui_, e.what());
  }
  // Crash insurance runs whatever failed above.
  if (!options_.headless) {
    try {
      autosave_.setLesson(lesson_.lesson ? lesson_.lesson->file : "", lesson_.step);
      autosave_.update(doc_, now, options_.autosaveS);
      syncSettings();
    } catch (const std::exception& e) {
      showError(ui_, std::string("autosave: ") + e.what());
    }
  }
}

// Everything that happens before drawing: files, the sweep, keys, results, live noise, the job.
void App::advance(double now, double dt) {
  handleDropped();
  // The sweep advances only once the last plane is on screen, so every plane is seen.
  if (focus_.playing) {
    double z = sweepFocalPlane(focus_, meshes_.focusRange(focus_.zUm), dt);
    if (!pipeline_->busy()) focus_.zUm = z;
  }
  handleKeys();
  updateMeshes();
  pollResults();
  // Live mode: a new noise draw once the last one is on screen (at most 60 per second).
  if (render_.noise && !render_.freezeNoise && cameraDrawsNoise(doc_.scene().camera) && result_ &&
      result_->error.empty() && !pipeline_->busy() && now - render_.lastNoiseDrawS >= 1.0 / 60) {
    ++render_.noiseFrame;
    render_.lastNoiseDrawS = now;
  }
  submitter_.submitIfChanged(*pipeline_, doc_, focus_.zUm, render_);
}

void App::pollResults() {
  auto r = pipeline_->latest();
  if (!r || r->jobId == shownJobId_) return;
  result_ = r;
  shownJobId_ = r->jobId;
  if (!r->error.empty())
    ui_.status = r->error;
  else if (!r->fallback.empty())
    ui_.status = r->fallback;
  if (r->rendered && r->rendered.get() != shownFluorophores_) {
    view3d_.setFluorophores(*r->rendered);
    shownFluorophores_ = r->rendered.get();
  }
  if (r->psf && r->psf.get() != shownPsf_) {
    shownPsf_ = r->psf.get();
    display_.psfStale = true;
  }
  display_.imageStale = true;
  refreshTextures();
}

// Re-maps the textures the panels or a new result made stale, and the profile along with the image.
void App::refreshTextures() {
  if (display_.psfStale && result_ && result_->psf) textures_.updatePsf(*result_->psf, display_.psfLog);
  display_.psfStale = false;
  if (!display_.imageStale) return;
  display_.imageStale = false;
  if (!result_ || !result_->shown) return;
  const auto t0 = std::chrono::steady_clock::now();
  textures_.updateImage(*result_, doc_.scene().camera, display_, experiment_);
  display_.displayMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  computeProfile(profile_, result_->shown.get(), experiment_.shown() ? &experiment_.plane : nullptr);
}

void App::drawPanels() {
  ImGuiIO& io = ImGui::GetIO();
  float top = ImGui::GetFrameHeight();
  float W = io.DisplaySize.x, H = io.DisplaySize.y - top;
  float side = std::clamp(W * 0.27f, 300.0f * io.FontGlobalScale, 460.0f * io.FontGlobalScale);
  // An open lesson docks as a column on the left; the views make room for it.
  float lessonW = lesson_.lesson ? std::clamp(W * 0.22f, 280.0f * io.FontGlobalScale, 420.0f * io.FontGlobalScale) : 0;
  float viewW = (W - side - lessonW) * 0.5f;
  const PipelineResult* r = result_.get();
  if (view3dPanel(view3d_, view3dScene_, doc_.scene(), focus_.zUm, r, ui_, lessonW, top, viewW, H)) resetView();
  ImageViewInputs in{r, &doc_.scene().camera, render_.noise, pipeline_->busy(), textures_.image, textures_.experiment};
  imageViewPanel(display_, profile_, experiment_, in, ui_, lessonW + viewW, top, viewW, H);
  drawControls(lessonW + 2 * viewW, top, side, H);
  drawLesson(0, top, lessonW, H);
}

void App::drawControls(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Controls", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::PushItemWidth(w * 0.52f);
  const PipelineResult* r = result_.get();
  renderPanel(render_, r, jobs_, *pipeline_);
  focalPlanePanel(focus_, meshes_.focusRange(focus_.zUm));
  specimensPanel(doc_, ui_);
  psfPanel(doc_, ui_, r ? r->psf.get() : nullptr, textures_.psfXy, textures_.psfXz, display_,
           r ? r->fluorophores.get() : nullptr);
  cameraPanel(doc_, ui_, render_, display_, snr_, r, jobs_);
  imageGeometryPanel(doc_, ui_);
  experimentPanel(experiment_, ui_, display_);
  hypothesisPanel(doc_, hypotheses_, jobs_, focus_.zUm, render_, textures_.hypotheses);
  ImGui::PopItemWidth();
  const ImVec4 red(1, 0.45f, 0.4f, 1);
  if (!ui_.editError.empty()) {
    ImGui::Separator();
    ImGui::PushStyleColor(ImGuiCol_Text, red);
    ImGui::TextWrapped("%s", ui_.editError.c_str());
    ImGui::PopStyleColor();
  }
  if (r && !r->error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, red);
    ImGui::TextWrapped("render: %s", r->error.c_str());
    ImGui::PopStyleColor();
  }
  if (!meshes_.error().empty()) ImGui::TextWrapped("mesh: %s", meshes_.error().c_str());
  if (!ui_.status.empty()) ImGui::TextDisabled("%s", ui_.status.c_str());
  if (r) {
    const PipelineResult::StageTimes& st = r->stages;
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%.0f fps; stages (ms): sample %.1f, PSF %.1f, render %.1f, camera %.1f, display %.1f",
                       ImGui::GetIO().Framerate, st.sampleMs, st.psfMs, st.renderMs, st.cameraMs, display_.displayMs);
    ImGui::PopStyleColor();
  }
  ImGui::End();
}

void App::drawLesson(float x, float y, float w, float h) {
  if (!lesson_.lesson) return;
  try {
    if (jobs_.lessonRun.poll()) {
      const LessonRun& run = *jobs_.lessonRun.value();
      lesson_.values = run.values;
      for (const auto& sr : run.steps)
        for (const auto& c : sr.checks) lesson_.checks.push_back((c.passed ? "ok: " : "FAILED: ") + c.description);
    }
  } catch (const std::exception& e) {
    lesson_.checks.push_back(std::string("lesson run: ") + e.what());
  }
  updateLessonTask();
  LessonActions a = lessonPanel(lesson_, jobs_.lessonRun.running(), x, y, w, h);
  if (a.restart) lesson_.progress = LessonProgress{}, a.goToStep = 0;
  if (a.goToStep >= 0) applyLessonStep(static_cast<size_t>(a.goToStep));
  if (a.close) lesson_.lesson.reset(), render_.shownSpecimens.clear();
}

// The open step's task on the student's state: scene and display conditions every frame, measured values
// re-evaluated on the worker whenever the state changed (once the lesson's own run has given the values it reads).
void App::updateLessonTask() {
  const LessonStep& step = lesson_.lesson->steps[lesson_.step];
  if (!step.task) return;
  const LessonTask& t = *step.task;
  std::optional<LineSpec> line;
  if (profile_.has) line = LineSpec{{profile_.p0[0], profile_.p0[1]}, {profile_.p1[0], profile_.p1[1]}};
  Json scene = doc_.json();
  if (!t.stack) scene["focus"] = Json{{"z_um", focus_.zUm}};
  TaskState ts{scene, render_.algorithm, render_.noise, lesson_.stepDensityScale, lesson_.values};
  const auto names = conditionValues(t.condition);
  LessonTaskView& view = lesson_.task;
  if (!names.empty()) {
    try {
      // A result measured for an earlier step (its view since reset) is dropped.
      if (jobs_.lessonTask.poll() && view.measuring)
        view.liveValues = *jobs_.lessonTask.value(), view.measuring = false;
    } catch (const std::exception& e) {
      view.measuring = false;
      view.liveValues.clear();
      view.error = std::string("task: ") + e.what();
    }
    Json keyJson{scene, render_.algorithm, render_.noise, render_.shownSpecimens,
                 line ? Json{line->fromUm, line->toUm} : Json(nullptr)};
    const std::string key = keyJson.dump() + std::to_string(lesson_.step);
    if (key != view.liveKey && !jobs_.lessonTask.running() && !jobs_.lessonRun.running()) {
      view.liveKey = key;
      view.measuring = true;
      view.error.clear();
      Lesson copy = *lesson_.lesson;
      LessonState st = studentLessonState(copy, doc_.json(), focus_.zUm, t.stack, render_.algorithm, render_.noise,
                                          render_.shownSpecimens, line);
      const size_t k = lesson_.step;
      const auto prior = lesson_.values;
      jobs_.lessonTask.restart([copy, st, k, names, prior](fluorosim::Pipeline& pipeline) {
        LessonRunOptions o;
        o.keepImages = false;
        o.pipeline = &pipeline;
        return measureStepLive(copy, k, st, names, prior, o);
      });
    }
    for (const auto& [n, v] : view.liveValues) ts.values[n] = v;
    if (view.liveValues.empty() || view.measuring) {
      view.met = false;
      view.report = view.error.empty() ? "measuring..." : view.error;  // a failed measure stays said
      return;
    }
  }
  std::string report;
  const bool met = conditionMet(t.condition, ts, &report);
  noteLessonTask(lesson_, met, report);
}

void App::updateMeshes() {
  if (meshes_.update(doc_, render_.shownSpecimens)) view3d_.setMeshes(meshes_.meshes(render_.shownSpecimens));
}

void App::resetView() {
  updateMeshes();
  const auto& g = doc_.scene().image;
  const double z = focus_.zUm;
  std::array<double, 3> lo{g.originXUm, g.originYUm, z - 1};
  std::array<double, 3> hi{g.originXUm + g.width * g.pixelUm, g.originYUm + g.height * g.pixelUm, z + 1};
  meshes_.growBounds(lo, hi);
  view3d_.frame(glm::vec3(lo[0], lo[1], lo[2]), glm::vec3(hi[0], hi[1], hi[2]));
}

void App::openLesson(const std::string& nameOrPath, int step) {
  try {
    lesson_.lesson = loadLessonAt(nameOrPath, lesson_.dir, std::max(step, 0));
    lesson_.values.clear();
    lesson_.checks.clear();
    // The progress kept for this lesson file; with no step asked for, the lesson opens where the student left it.
    auto kept = settings_.lessonProgress.find(absolutePath(lesson_.lesson->file));
    lesson_.progress = kept == settings_.lessonProgress.end() ? LessonProgress{} : kept->second;
    if (step < 0)
      step = lesson_.progress.step < static_cast<int>(lesson_.lesson->steps.size()) ? lesson_.progress.step : 0;
    applyLessonStep(static_cast<size_t>(step));
    // Measure the lesson in the background so its text can quote the values.
    jobs_.startLessonRun(*lesson_.lesson);
  } catch (const std::exception& e) {
    showError(ui_, e.what());
  }
}

void App::applyLessonStep(size_t step) {
  if (!lesson_.lesson || step >= lesson_.lesson->steps.size()) return;
  LessonState st = lessonStateAt(*lesson_.lesson, step);
  // No file of its own: Save asks for one rather than writing the scene over the lesson file.
  doc_.loadJson(lessonStepSceneJson(st), "", lesson_.lesson->baseDir);
  enterLessonStep(lesson_, step);
  lesson_.stepDensityScale = st.densityScale;
  render_.algorithm = st.algorithm;
  render_.noise = st.noise;
  render_.shownSpecimens = st.shownSpecimens;
  profile_.has = st.profile.has_value();
  if (st.profile) {
    profile_.p0[0] = st.profile->fromUm[0], profile_.p0[1] = st.profile->fromUm[1];
    profile_.p1[0] = st.profile->toUm[0], profile_.p1[1] = st.profile->toUm[1];
  }
  documentReplaced(false);
  view3d_.camera.azimuthDeg = static_cast<float>(st.view.azimuthDeg);
  view3d_.camera.elevationDeg = static_cast<float>(st.view.elevationDeg);
  if (st.view.distanceUm > 0) view3d_.camera.distanceUm = static_cast<float>(st.view.distanceUm);
}

}  // namespace fluorosim::app
