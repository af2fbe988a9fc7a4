#include "app/gui/gui_app.h"
#include "render/sampling_noise.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/gui/colormap.h"
#include "render/atomic_file.h"
#include "render/camera.h"
#include "render/limits.h"
#include "render/pipeline.h"
#include "render/png_io.h"
#include "sampling/error.h"
#ifdef FLUOROSIM_WITH_GL
#include "render/gl/gl_engines.h"
#endif

namespace fluorosim::app {

namespace {
enum DialogPurpose { kOpenScene = 1, kSaveScene, kAddMesh, kExportImage, kExportStack, kSaveCsv, kLoadExp, kSaveProfile };

const char* kCompareModes[] = {"off", "side by side", "blend", "difference"};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

float niceLength(float x) {
  if (!(x > 0)) return 1;
  float p = std::pow(10.0f, std::floor(std::log10(x)));
  float m = x / p;
  return (m < 2 ? 1 : m < 5 ? 2 : 5) * p;
}

void uploadRgba(GLuint& tex, int w, int h, const std::vector<uint8_t>& rgba) {
  if (!tex) glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
}

ImTextureID texId(GLuint t) { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(t)); }

std::string baseName(const std::string& p) {
  auto s = p.find_last_of('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

// Default parameters offered for a new primitive of each known type; types added later
// start from {"type": t} and the editor shows what is missing.
Json primitiveDefaults(const std::string& type) {
  static const std::map<std::string, Json> d{
      {"sphere", {{"radius_um", 1.0}}},
      {"ellipsoid", {{"radii_um", {1.5, 1.0, 0.7}}}},
      {"box", {{"size_um", {2.0, 1.5, 1.0}}}},
      {"tube", {{"radius_um", 0.3}, {"length_um", 4.0}}},
      {"curve_tube", {{"points_um", {{-2.0, -1.0, 0.0}, {0.0, 1.0, 0.0}, {2.0, -1.0, 0.5}}}, {"radius_um", 0.25}, {"smooth", true}}},
      {"helix", {{"helix_radius_um", 1.0}, {"pitch_um", 1.5}, {"turns", 2.0}, {"radius_um", 0.2}}},
      {"torus", {{"major_radius_um", 1.5}, {"minor_radius_um", 0.3}}},
      {"fiber_branch", {{"radius_um", 0.2}, {"length_um", 3.0}, {"angle_deg", 40.0}}},
      {"fiber_pair", {{"radius_um", 0.2}, {"length_um", 3.0}, {"angle_deg", 20.0}}},
  };
  Json j = Json::object();
  auto it = d.find(type);
  if (it != d.end()) j = it->second;
  j["type"] = type;
  return j;
}
}  // namespace

App::App(GLFWwindow* window, GLFWwindow* workerContext, const AppOptions& options)
    : window_(window), workerContext_(workerContext), options_(options) {
  view3d_.init();
  if (!options.scenePath.empty()) doc_.load(options.scenePath);
  if (!options.headless && autosave_.pending()) offerRestore_ = true;
  // A screenshot shows one reproducible noise draw (the scene's frame), not a timing-dependent one.
  if (options.headless) freezeNoise_ = true;
  GLFWwindow* worker = workerContext_;
  EngineFactory factory = [worker](const std::string& alg, const std::string& backend) -> std::unique_ptr<Engine> {
#ifdef FLUOROSIM_WITH_GL
    if (backend == "gl" && worker) {
      GlEngineOptions o;
      o.useCurrentContext = true;  // the worker's context, shared with the window's
      return makeGlEngine(alg, o);
    }
#endif
    return makeEngine(alg, backend);
  };
  pipeline_ = std::make_unique<Pipeline>(factory, [worker] {
    if (worker) glfwMakeContextCurrent(worker);
  });
  if (doc_.scene().isStack) stackViewZUm_ = doc_.scene().focusZUm.front();
  focusStepUm_ = doc_.scene().psf.voxelUm[2];
  resetView();
  lessonsDir_ = findLessonsDir();
  if (!lessonsDir_.empty()) lessonNames_ = listLessons(lessonsDir_);
  if (!options.lesson.empty()) openLesson(options.lesson, options.lessonStep);
}

void App::openLesson(const std::string& nameOrPath, int step) {
  try {
    auto l = std::make_unique<Lesson>(loadLesson(nameOrPath, lessonsDir_));
    if (l->steps.empty()) throw Error(l->file + ": the lesson has no steps");
    if (step < 0 || static_cast<size_t>(step) >= l->steps.size())
      throw Error(l->file + ": no step " + std::to_string(step) + " (steps 0 to " + std::to_string(l->steps.size() - 1) + ")");
    lesson_ = std::move(l);
    lessonValues_.clear();
    lessonChecks_.clear();
    applyLessonStep(static_cast<size_t>(step));
    // Measure the lesson in the background so its text can quote the values.
    Lesson copy = *lesson_;
    lessonRun_ = std::async(std::launch::async, [copy]() {
      LessonRunOptions o;
      o.keepImages = false;
      return runLesson(copy, o);
    });
  } catch (const std::exception& e) {
    showError(e.what());
  }
}

void App::applyLessonStep(size_t step) {
  if (!lesson_ || step >= lesson_->steps.size()) return;
  LessonState st = lessonStateAt(*lesson_, step);
  Json j = st.sceneJson;
  if (st.densityScale != 1 && j.contains("specimens"))
    for (auto& sp : j["specimens"]) {
      if (!sp.contains("labeling")) sp["labeling"] = Json{{"density_per_um2", 1000}};
      Json& l = sp["labeling"];
      for (const char* k : {"density_per_um2", "density_per_um3"})
        if (l.contains(k)) l[k] = l[k].get<double>() * st.densityScale;
      if (l.contains("count")) l["count"] = static_cast<long long>(std::llround(l["count"].get<double>() * st.densityScale));
    }
  doc_.loadJson(j, lesson_->file, lesson_->baseDir);
  lessonStep_ = step;
  lessonReveal_ = false;
  algorithm_ = st.algorithm;
  noise_ = st.noise;
  shownSpecimens_ = st.shownSpecimens;
  hasProfile_ = st.profile.has_value();
  if (st.profile) {
    p0_[0] = st.profile->fromUm[0], p0_[1] = st.profile->fromUm[1];
    p1_[0] = st.profile->toUm[0], p1_[1] = st.profile->toUm[1];
  }
  if (doc_.scene().isStack) stackViewZUm_ = doc_.scene().focusZUm.front();
  selected_ = -1;
  updateMeshes();
  resetView();
  view3d_.camera.azimuthDeg = static_cast<float>(st.view.azimuthDeg);
  view3d_.camera.elevationDeg = static_cast<float>(st.view.elevationDeg);
  if (st.view.distanceUm > 0) view3d_.camera.distanceUm = static_cast<float>(st.view.distanceUm);
}

void App::drawLesson(float x, float y, float w, float h) {
  if (!lesson_) return;
  if (lessonRun_.valid() && lessonRun_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    try {
      LessonRun run = lessonRun_.get();
      lessonValues_ = run.values;
      for (const auto& sr : run.steps)
        for (const auto& c : sr.checks) lessonChecks_.push_back((c.passed ? "ok: " : "FAILED: ") + c.description);
    } catch (const std::exception& e) {
      lessonChecks_.push_back(std::string("lesson run: ") + e.what());
    }
  }
  auto fill = [&](const std::string& t) {
    try {
      return fillLessonText(t, lessonValues_);
    } catch (const std::exception&) {
      return t;  // values not measured yet: placeholders stay
    }
  };
  const LessonStep& st = lesson_->steps[lessonStep_];
  ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(ImVec2(w, 0), ImVec2(w, h));
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("Lesson", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::TextWrapped("%s: step %zu of %zu, %s", lesson_->title.c_str(), lessonStep_ + 1, lesson_->steps.size(), st.title.c_str());
  ImGui::Separator();
  ImGui::TextWrapped("%s", fill(st.text).c_str());
  if (!st.question.empty()) {
    ImGui::TextColored(ImVec4(1, 0.85f, 0.4f, 1), "Q:");
    ImGui::SameLine();
    ImGui::TextWrapped("%s", fill(st.question).c_str());
    if (!st.reveal.empty()) {
      if (lessonReveal_) ImGui::TextWrapped("%s", fill(st.reveal).c_str());
      else if (ImGui::SmallButton("Reveal")) lessonReveal_ = true;
    }
  }
  if (ImGui::Button("< Previous") && lessonStep_ > 0) applyLessonStep(lessonStep_ - 1);
  ImGui::SameLine();
  if (ImGui::Button("Next >") && lessonStep_ + 1 < lesson_->steps.size()) applyLessonStep(lessonStep_ + 1);
  ImGui::SameLine();
  if (ImGui::Button("Close lesson")) lesson_.reset(), shownSpecimens_.clear();
  ImGui::SameLine();
  ImGui::TextDisabled(lessonRun_.valid() ? "measuring..." : "%zu checks", lessonChecks_.size());
  if (!lessonChecks_.empty() && ImGui::IsItemHovered()) {
    std::string all;
    for (const auto& c : lessonChecks_) all += c + "\n";
    ImGui::SetTooltip("%s", all.c_str());
  }
  ImGui::End();
}

App::~App() {
  pipeline_.reset();
  for (GLuint t : {imageTex_, expTex_, psfXyTex_, psfXzTex_})
    if (t) glDeleteTextures(1, &t);
}

void App::cleanExit() {
  if (!options_.headless) autosave_.discard();
}

bool App::requestClose() {
  if (!doc_.modified() || options_.headless || quitNow_) return true;
  confirmQuit_ = true;
  return false;
}

bool App::settled() const {
  return result_ && !pipeline_->busy() && result_->jobId == shownJobId_ && submittedChange_ == doc_.changeCount();
}

void App::drop(const std::vector<std::string>& paths) { dropped_.insert(dropped_.end(), paths.begin(), paths.end()); }

void App::showError(const std::string& m) {
  shownError_ = m;
  errorPopup_ = true;
}

void App::applyEdit(const std::string& label, const std::function<void(Json&)>& fn, const std::string& mergeKey) {
  std::string e = doc_.edit(label, fn, mergeKey);
  editError_ = e;
}

double App::focusZ() const {
  const Scene& s = doc_.scene();
  return s.isStack ? stackViewZUm_ : (s.focusZUm.empty() ? 0 : s.focusZUm.front());
}

void App::setFocusZ(double z) {
  if (doc_.scene().isStack) {
    stackViewZUm_ = z;
  } else {
    applyEdit("move focal plane", [z](Json& j) { j["focus"] = Json{{"z_um", z}}; }, "focus");
  }
}

std::array<double, 2> App::focusRange() const {
  double lo = 1e300, hi = -1e300;
  for (const auto& [key, m] : meshCache_) {
    (void)key;
    if (m.vertices.empty()) continue;
    auto b = bounds(m);
    lo = std::min(lo, b[0][2]), hi = std::max(hi, b[1][2]);
  }
  if (lo > hi) lo = -2, hi = 2;
  double z = focusZ();
  return {std::min(lo - 2, z), std::max(hi + 2, z)};
}

void App::resetView() {
  updateMeshes();
  const auto& g = doc_.scene().image;
  glm::vec3 lo(g.originXUm, g.originYUm, focusZ() - 1), hi(g.originXUm + g.width * g.pixelUm, g.originYUm + g.height * g.pixelUm, focusZ() + 1);
  for (const auto& k : meshKeys_) {
    auto it = meshCache_.find(k);
    if (it == meshCache_.end() || it->second.vertices.empty()) continue;
    auto b = bounds(it->second);
    lo = glm::min(lo, glm::vec3(b[0][0], b[0][1], b[0][2]));
    hi = glm::max(hi, glm::vec3(b[1][0], b[1][1], b[1][2]));
  }
  view3d_.frame(lo, hi);
}

void App::updateMeshes() {
  const Scene& sc = doc_.scene();
  std::vector<std::string> keys;
  std::map<std::string, Mesh> next;
  meshError_.clear();
  const Json& specs = doc_.json().contains("specimens") ? doc_.json()["specimens"] : Json::array();
  for (size_t s = 0; s < sc.specimens.size(); ++s) {
    Json k = specs.at(s);
    k.erase("labeling"), k.erase("brightness"), k.erase("name");
    std::string key = k.dump();
    keys.push_back(key);
    if (next.count(key)) continue;
    auto it = meshCache_.find(key);
    if (it != meshCache_.end()) {
      next[key] = std::move(it->second);
      continue;
    }
    try {
      ScopedResourceLimits limits(sc.limits);
      next[key] = specimenMesh(sc, s);
    } catch (const std::exception& e) {
      next[key] = Mesh{};
      meshError_ = e.what();
    }
  }
  static const Mesh kHidden;
  std::string shown;
  for (int s : shownSpecimens_) shown += std::to_string(s) + ",";
  bool changed = keys != meshKeys_ || shown != meshShown_;
  meshCache_ = std::move(next);
  meshKeys_ = keys;
  meshShown_ = shown;
  if (changed) {
    std::vector<const Mesh*> ptrs;
    for (size_t s = 0; s < meshKeys_.size(); ++s) {
      bool visible = shownSpecimens_.empty() ||
                     std::find(shownSpecimens_.begin(), shownSpecimens_.end(), static_cast<int>(s)) != shownSpecimens_.end();
      ptrs.push_back(visible ? &meshCache_[meshKeys_[s]] : &kHidden);
    }
    view3d_.setMeshes(ptrs);
  }
}

void App::submitIfChanged() {
  char key[256];
  std::string shown;
  for (int s : shownSpecimens_) shown += std::to_string(s) + ",";
  std::snprintf(key, sizeof key, "%llu|%.17g|%s|%s|%d|%u|%s", static_cast<unsigned long long>(doc_.changeCount()),
                focusZ(), algorithm_.c_str(), backend_.c_str(), noise_ ? 1 : 0, noiseFrame_, shown.c_str());
  if (key == submittedKey_) return;
  submittedKey_ = key;
  submittedChange_ = doc_.changeCount();
  PipelineJob job;
  job.scene = doc_.scene();
  job.revisions = doc_.revisions();
  job.focusZUm = focusZ();
  job.algorithm = algorithm_;
  job.backend = backend_;
  job.noise = noise_;
  job.noiseFrame = noiseFrame_;
  job.shownSpecimens = shownSpecimens_;
  pipeline_->submit(std::move(job));
}

void App::updateImageTexture() {
  if (!result_ || !result_->shown) return;
  const Image& im = *result_->shown;
  Image sim = imageView_ == 1 && result_->expected ? cameraSnrMap(*result_->expected, doc_.scene().camera) : im;
  for (float& v : sim.pixels)
    if (std::isinf(v)) v = 0;  // no noise in the model: shown as 0, said in the panel
  bool haveExp = !exp_.data.empty() && compareMode_ > 0;
  if (haveExp) {
    std::string key = std::to_string(result_->jobId) + "|" + expPath_ + fmt("|%.9g", expPixelUm_) +
                      fmt("|%.9g", expSpacingUm_) + fmt("|%.9g", expFirstZUm_) + (rescale_ ? "r" : "-");
    if (key != expKey_) {
      expKey_ = key;
      expPlane_ = experimentPlane(exp_, expPixelUm_, expSpacingUm_, expFirstZUm_, result_->focusZUm, im.geometry, &expPlaneIndex_);
      ncc_ = normalizedCrossCorrelation(sim.pixels, expPlane_.pixels);
    }
    if (rescale_) rescaleToRange(sim.pixels, expPlane_.pixels);
  }
  if (autoContrast_) {
    std::vector<float> all = sim.pixels;
    if (haveExp) all.insert(all.end(), expPlane_.pixels.begin(), expPlane_.pixels.end());
    autoContrast(all, 0, 100, lo_, hi_);
  }
  const int w = im.geometry.width, h = im.geometry.height;
  if (haveExp && compareMode_ == 2) {
    auto a = mapToRgba(sim.pixels, lo_, hi_, colormap_), b = mapToRgba(expPlane_.pixels, lo_, hi_, colormap_);
    for (size_t k = 0; k < a.size(); ++k) a[k] = static_cast<uint8_t>((1 - blend_) * a[k] + blend_ * b[k] + 0.5f);
    uploadRgba(imageTex_, w, h, a);
  } else if (haveExp && compareMode_ == 3) {
    std::vector<float> d(sim.pixels.size());
    float m = 0;
    for (size_t k = 0; k < d.size(); ++k) {
      d[k] = sim.pixels[k] - expPlane_.pixels[k];
      if (std::isfinite(d[k])) m = std::max(m, std::fabs(d[k]));
    }
    uploadRgba(imageTex_, w, h, mapToRgba(d, -std::max(m, 1e-12f), std::max(m, 1e-12f), 4));
  } else {
    uploadRgba(imageTex_, w, h, mapToRgba(sim.pixels, lo_, hi_, colormap_));
    if (haveExp) uploadRgba(expTex_, w, h, mapToRgba(expPlane_.pixels, lo_, hi_, colormap_));
  }
  computeProfile();
}

void App::updatePsfTextures() {
  if (!result_ || !result_->psf) return;
  const Psf& p = *result_->psf;
  int kc = std::clamp(static_cast<int>(std::lround(p.cz)), 0, p.nz - 1);
  int jc = std::clamp(static_cast<int>(std::lround(p.cy)), 0, p.ny - 1);
  std::vector<float> xy(static_cast<size_t>(p.nx) * p.ny), xz(static_cast<size_t>(p.nx) * p.nz);
  for (int j = 0; j < p.ny; ++j)
    for (int i = 0; i < p.nx; ++i) xy[static_cast<size_t>(j) * p.nx + i] = p.at(i, j, kc);
  // xz view: z up (row 0 = the largest k).
  for (int k = 0; k < p.nz; ++k)
    for (int i = 0; i < p.nx; ++i) xz[static_cast<size_t>(p.nz - 1 - k) * p.nx + i] = p.at(i, jc, k);
  auto show = [&](std::vector<float>& v, GLuint& tex, int w, int h) {
    float m = 0;
    for (float x : v) m = std::max(m, x);
    for (float& x : v) x = psfLog_ ? (x > m * 1e-4f ? std::log10(x / m) + 4 : 0) : x;
    float lo, hi;
    autoContrast(v, 0, 100, lo, hi);
    uploadRgba(tex, w, h, mapToRgba(v, lo, hi, 3));
  };
  show(xy, psfXyTex_, p.nx, p.ny);
  show(xz, psfXzTex_, p.nx, p.nz);
}

void App::pollResults() {
  auto r = pipeline_->latest();
  if (!r || r->jobId == shownJobId_) return;
  result_ = r;
  shownJobId_ = r->jobId;
  if (!r->error.empty()) status_ = r->error;
  else if (!r->fallback.empty()) status_ = r->fallback;
  if (r->rendered && r->rendered.get() != shownFluorophores_) {
    view3d_.setFluorophores(*r->rendered);
    shownFluorophores_ = r->rendered.get();
  }
  if (r->psf && r->psf.get() != shownPsf_) {
    shownPsf_ = r->psf.get();
    updatePsfTextures();
  }
  updateImageTexture();
}

void App::computeProfile() {
  profile_ = {}, profileExp_ = {}, fit_ = {}, fitExp_ = {};
  if (!hasProfile_ || !result_ || !result_->shown) return;
  LineSpec line{{p0_[0], p0_[1]}, {p1_[0], p1_[1]}};
  double spacing = result_->shown->geometry.pixelUm;
  if (std::hypot(p1_[0] - p0_[0], p1_[1] - p0_[1]) < spacing) return;  // a click, not a line yet
  auto fit = [](const Profile& p) {
    try {
      return fitGaussian(p.positionUm, p.value);
    } catch (const std::exception&) {
      return GaussianFit{};
    }
  };
  profile_ = lineProfile(*result_->shown, line, spacing);
  fit_ = fit(profile_);
  if (!exp_.data.empty() && compareMode_ > 0 && !expPlane_.pixels.empty()) {
    profileExp_ = lineProfile(expPlane_, line, spacing);
    fitExp_ = fit(profileExp_);
  }
}

void App::openScene(const std::string& path) {
  try {
    doc_.load(path);
    selected_ = -1;
    if (doc_.scene().isStack) stackViewZUm_ = doc_.scene().focusZUm.front();
    focusStepUm_ = doc_.scene().psf.voxelUm[2];
    updateMeshes();
    resetView();
    status_ = "opened " + path;
  } catch (const std::exception& e) {
    showError(e.what());
  }
}

void App::saveScene(const std::string& path) {
  try {
    doc_.save(path);
    status_ = "saved " + path;
  } catch (const std::exception& e) {
    showError(e.what());
  }
}

void App::addMeshSpecimen(const std::string& path) {
  std::string name = baseName(path);
  applyEdit("add " + name, [&](Json& j) {
    if (!j.contains("specimens")) j["specimens"] = Json::array();
    j["specimens"].push_back(Json{{"name", name}, {"geometry", {{"type", "mesh"}, {"file", path}}}});
  });
  if (!editError_.empty()) showError(editError_);
  else selected_ = static_cast<int>(doc_.scene().specimens.size()) - 1;
}

void App::loadExperiment(const std::string& path) {
  try {
    exp_ = readTiff(path);
    expPath_ = path;
    if (exp_.pixelXUm > 0) expPixelUm_ = exp_.pixelXUm;
    if (exp_.spacingZUm > 0) expSpacingUm_ = exp_.spacingZUm;
    expFirstZUm_ = -0.5 * (exp_.depth - 1) * expSpacingUm_;
    if (compareMode_ == 0) compareMode_ = 1;
    expKey_.clear();
    updateImageTexture();
    status_ = "loaded " + path + " (" + std::to_string(exp_.width) + "x" + std::to_string(exp_.height) + "x" +
              std::to_string(exp_.depth) + ")";
  } catch (const std::exception& e) {
    showError(e.what());
  }
}

void App::exportImage(const std::string& path) {
  if (!result_ || !result_->shown) return showError("no image to export yet");
  try {
    std::string ext = fileExtension(path);
    if (ext == "png") {
      writePng(path, *result_->shown);
    } else {
      writeImageTiff(path, {*result_->shown}, 0, TiffFormat::Float32);
    }
    status_ = "exported " + path;
  } catch (const std::exception& e) {
    showError(e.what());
  }
}

void App::handleKeys() {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  bool ctrl = io.KeyCtrl;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) {
    if (io.KeyShift) doc_.redo();
    else doc_.undo();
  }
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Y, false)) doc_.redo();
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) {
    if (doc_.path().empty()) openFileDialog(dialog_, "Save scene", kSaveScene, true, {"json"}, "scene.json");
    else saveScene(doc_.path());
  }
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_O, false)) openFileDialog(dialog_, "Open scene", kOpenScene, false, {"json"});
  if (ctrl) return;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_PageUp)) || ImGui::IsKeyPressed(GLFW_KEY_W))
    setFocusZ(focusZ() + focusStepUm_);
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_PageDown)) || ImGui::IsKeyPressed(GLFW_KEY_S))
    setFocusZ(focusZ() - focusStepUm_);
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space), false)) playing_ = !playing_;
  if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) resetView();
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Delete), false) && selected_ >= 0 &&
      selected_ < static_cast<int>(doc_.scene().specimens.size())) {
    int s = selected_;
    applyEdit("delete specimen", [s](Json& j) { j["specimens"].erase(static_cast<size_t>(s)); });
    selected_ = -1;
  }
}

void App::frame() {
  ImGuiIO& io = ImGui::GetIO();
  fbScale_ = io.DisplayFramebufferScale.x > 0 ? io.DisplayFramebufferScale.x : 1;
  double now = glfwGetTime();
  double dt = lastTimeS_ > 0 ? now - lastTimeS_ : 0;
  lastTimeS_ = now;
  try {
    for (const auto& p : dropped_) {
      std::string ext = fileExtension(p);
      if (ext == "json") openScene(p);
      else if (ext == "obj" || ext == "ply" || ext == "vtk" || ext == "stl") addMeshSpecimen(p);
      else if (ext == "tif" || ext == "tiff") loadExperiment(p);
      else showError(p + ": drop a scene (.json), a mesh (.obj .ply .vtk .stl) or a TIFF stack");
    }
    dropped_.clear();
    if (playing_) {
      auto r = focusRange();
      double z = focusZ() + playDirection_ * playSpeedUmPerS_ * dt;
      if (z > r[1]) z = r[1], playDirection_ = -1;
      if (z < r[0]) z = r[0], playDirection_ = 1;
      // Advance only once the last plane is on screen, so every plane is seen.
      if (!pipeline_->busy()) setFocusZ(z);
    }
    handleKeys();
    updateMeshes();
    pollResults();
    // Live mode: a new noise draw once the last one is on screen (at most 60 per second).
    if (noise_ && !freezeNoise_ && cameraDrawsNoise(doc_.scene().camera) && result_ && result_->error.empty() &&
        !pipeline_->busy() &&
        now - lastNoiseDrawS_ >= 1.0 / 60) {
      ++noiseFrame_;
      lastNoiseDrawS_ = now;
    }
    submitIfChanged();
    if (!options_.headless) autosave_.update(doc_, now, 10);

    drawMenu();
    float top = ImGui::GetFrameHeight();
    float W = io.DisplaySize.x, H = io.DisplaySize.y - top;
    float side = std::clamp(W * 0.27f, 300.0f * io.FontGlobalScale, 460.0f * io.FontGlobalScale);
    float viewW = (W - side) * 0.5f;
    draw3d(0, top, viewW, H);
    drawImage(viewW, top, viewW, H);
    drawControls(2 * viewW, top, side, H);
    drawLesson(8, top + H * 0.55f, viewW - 16, H * 0.45f - 8);
    drawDialogs();
  } catch (const std::exception& e) {
    showError(e.what());
  }
}

void App::drawMenu() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("New scene")) {
      doc_.loadJson(defaultSceneJson(), "", ".");
      resetView();
    }
    if (ImGui::MenuItem("Open scene...", "Ctrl+O")) openFileDialog(dialog_, "Open scene", kOpenScene, false, {"json"});
    if (ImGui::MenuItem("Save scene", "Ctrl+S")) {
      if (doc_.path().empty()) openFileDialog(dialog_, "Save scene", kSaveScene, true, {"json"}, "scene.json");
      else saveScene(doc_.path());
    }
    if (ImGui::MenuItem("Save scene as...")) openFileDialog(dialog_, "Save scene", kSaveScene, true, {"json"}, "scene.json");
    ImGui::Separator();
    if (ImGui::MenuItem("Add mesh file...")) openFileDialog(dialog_, "Add mesh", kAddMesh, false, {"obj", "ply", "vtk", "stl"});
    if (ImGui::MenuItem("Load experimental TIFF...")) openFileDialog(dialog_, "Load experiment", kLoadExp, false, {"tif", "tiff"});
    ImGui::Separator();
    if (ImGui::MenuItem("Export image (TIFF/PNG)...")) openFileDialog(dialog_, "Export image", kExportImage, true, {"tif", "tiff", "png"}, "image.tif");
    if (ImGui::MenuItem("Export z-stack (TIFF)...", nullptr, false, !pipeline_->exporting())) {
      auto r = focusRange();
      if (doc_.scene().isStack) {
        stackFrom_ = doc_.scene().focusZUm.front(), stackTo_ = doc_.scene().focusZUm.back(), stackStep_ = doc_.scene().stackStepUm;
      } else {
        stackFrom_ = r[0], stackTo_ = r[1], stackStep_ = doc_.scene().psf.voxelUm[2];
      }
      openFileDialog(dialog_, "Export z-stack", kExportStack, true, {"tif", "tiff"}, "stack.tif");
    }
    if (ImGui::MenuItem("Save fluorophores (CSV)...", nullptr, false, result_ && result_->fluorophores))
      openFileDialog(dialog_, "Save fluorophores", kSaveCsv, true, {"csv"}, "fluorophores.csv");
    ImGui::Separator();
    if (ImGui::MenuItem("Quit")) glfwSetWindowShouldClose(window_, 1);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    std::string u = "Undo " + doc_.undoLabel(), r = "Redo " + doc_.redoLabel();
    if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, doc_.canUndo())) doc_.undo();
    if (ImGui::MenuItem(r.c_str(), "Ctrl+Y", false, doc_.canRedo())) doc_.redo();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Reset 3D view", "R")) resetView();
    ImGui::MenuItem("Wireframe", nullptr, &view3dScene_.wireframe);
    ImGui::MenuItem("Meshes", nullptr, &view3dScene_.showMeshes);
    ImGui::MenuItem("Fluorophores", nullptr, &view3dScene_.showPoints);
    ImGui::MenuItem("PSF z reach", nullptr, &view3dScene_.showPsfBox);
    if (ImGui::MenuItem("Reset image zoom")) zoom_ = 1, panX_ = panY_ = 0;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Lessons")) {
    if (lessonNames_.empty()) ImGui::MenuItem("no lessons folder found", nullptr, false, false);
    for (const auto& n : lessonNames_)
      if (ImGui::MenuItem(n.c_str(), nullptr, lesson_ && lesson_->name == n)) openLesson(n, 0);
    ImGui::EndMenu();
  }
  std::string title = (doc_.path().empty() ? std::string("untitled") : baseName(doc_.path())) + (doc_.modified() ? " *" : "");
  ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(title.c_str()).x - 16);
  ImGui::TextDisabled("%s", title.c_str());
  ImGui::EndMainMenuBar();
}

void App::draw3d(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::Begin("3D view", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                       ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImVec2 pos = ImGui::GetCursorScreenPos(), avail = ImGui::GetContentRegionAvail();
  int pw = std::max(1, static_cast<int>(avail.x * fbScale_)), ph = std::max(1, static_cast<int>(avail.y * fbScale_));
  const Scene& sc = doc_.scene();
  view3dScene_.selected = selected_;
  view3dScene_.fovX0 = sc.image.originXUm, view3dScene_.fovY0 = sc.image.originYUm;
  view3dScene_.fovX1 = sc.image.originXUm + sc.image.width * sc.image.pixelUm;
  view3dScene_.fovY1 = sc.image.originYUm + sc.image.height * sc.image.pixelUm;
  view3dScene_.focusZUm = focusZ();
  if (result_ && result_->psf) view3dScene_.psfMinZUm = result_->psf->minZUm(), view3dScene_.psfMaxZUm = result_->psf->maxZUm();
  GLuint tex = view3d_.draw(pw, ph, view3dScene_);
  // The framebuffer texture is bottom-up: flip v.
  ImGui::Image(texId(tex), avail, ImVec2(0, 1), ImVec2(1, 0));
  rects_.view3d = {pos.x * static_cast<float>(fbScale_), pos.y * static_cast<float>(fbScale_), avail.x * static_cast<float>(fbScale_),
                   avail.y * static_cast<float>(fbScale_)};
  ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemHovered()) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) view3d_.orbit(io.MouseDelta.x, io.MouseDelta.y);
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle))
      view3d_.pan(io.MouseDelta.x, io.MouseDelta.y, static_cast<int>(avail.y));
    if (io.MouseWheel != 0) view3d_.zoom(io.MouseWheel);
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) resetView();
  }
  // Axis labels with the µm scale.
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    glm::vec3 e(0);
    e[a] = view3d_.axisLengthUm * 1.08f;
    glm::vec2 p;
    if (view3d_.project(e, pw, ph, p)) dl->AddText(ImVec2(pos.x + p.x / fbScale_, pos.y + p.y / fbScale_), IM_COL32(230, 230, 230, 255), names[a]);
  }
  glm::vec3 t(view3d_.tickUm, 0, 0);
  glm::vec2 p;
  if (view3d_.project(t, pw, ph, p)) {
    std::string lab = fmt("%g µm", view3d_.tickUm);
    dl->AddText(ImVec2(pos.x + p.x / fbScale_, pos.y + p.y / fbScale_ + 4), IM_COL32(200, 200, 200, 255), lab.c_str());
  }
  std::string info = fmt("focal plane z = %.3f µm", focusZ());
  if (result_ && result_->fluorophores) info += "   " + std::to_string(result_->fluorophores->size()) + " fluorophores";
  dl->AddText(ImVec2(pos.x + 8, pos.y + avail.y - ImGui::GetTextLineHeight() - 6), IM_COL32(220, 220, 220, 255), info.c_str());
  dl->AddText(ImVec2(pos.x + 8, pos.y + 6), IM_COL32(160, 160, 160, 255), "drag: orbit  right-drag: pan  wheel: zoom  R: reset");
  ImGui::End();
  ImGui::PopStyleVar();
}

void App::drawImageLayer(const char* id, GLuint tex, float x, float y, float w, float h, bool interactive) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(ImVec2(x, y), ImVec2(x + w, y + h), IM_COL32(8, 8, 10, 255));
  if (!result_ || !result_->shown || !tex) {
    dl->AddText(ImVec2(x + 10, y + 10), IM_COL32(200, 200, 200, 255), pipeline_->busy() ? "rendering..." : "no image yet");
    return;
  }
  const ImageGeometry& g = result_->shown->geometry;
  float fit = std::min(w / g.width, h / g.height);
  float s = fit * zoom_;
  float iw = g.width * s, ih = g.height * s;
  float ix = x + 0.5f * (w - iw) + panX_, iy = y + 0.5f * (h - ih) + panY_;
  dl->PushClipRect(ImVec2(x, y), ImVec2(x + w, y + h), true);
  dl->AddImage(texId(tex), ImVec2(ix, iy), ImVec2(ix + iw, iy + ih));
  if (interactive) {
    float cx0 = std::max(ix, x), cy0 = std::max(iy, y), cx1 = std::min(ix + iw, x + w), cy1 = std::min(iy + ih, y + h);
    float f = static_cast<float>(fbScale_);
    rects_.imageDrawn = {cx0 * f, cy0 * f, std::max(0.0f, cx1 - cx0) * f, std::max(0.0f, cy1 - cy0) * f};
  }
  // µm <-> screen.
  auto toScreen = [&](double xu, double yu) {
    return ImVec2(ix + static_cast<float>((xu - g.originXUm) / g.pixelUm) * s, iy + static_cast<float>((yu - g.originYUm) / g.pixelUm) * s);
  };
  if (hasProfile_) {
    dl->AddLine(toScreen(p0_[0], p0_[1]), toScreen(p1_[0], p1_[1]), IM_COL32(0, 230, 255, 255), 2);
    dl->AddCircleFilled(toScreen(p0_[0], p0_[1]), 3, IM_COL32(0, 230, 255, 255));
  }
  // Scale bar: about a fifth of the panel.
  float umPerPx = static_cast<float>(g.pixelUm) / s;
  float len = niceLength(w * 0.2f * umPerPx);
  float barPx = len / umPerPx;
  ImVec2 b0(x + 14, y + h - 22);
  dl->AddRectFilled(b0, ImVec2(b0.x + barPx, b0.y + 5), IM_COL32(255, 255, 255, 255));
  std::string lab = fmt("%g µm", len);
  dl->AddText(ImVec2(b0.x, b0.y - ImGui::GetTextLineHeight() - 2), IM_COL32(255, 255, 255, 255), lab.c_str());
  dl->AddText(ImVec2(x + 6, y + 4), IM_COL32(200, 200, 200, 255), id);
  dl->PopClipRect();

  if (!interactive) return;
  ImGui::SetCursorScreenPos(ImVec2(x, y));
  ImGui::InvisibleButton(id, ImVec2(std::max(w, 1.0f), std::max(h, 1.0f)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  ImGuiIO& io = ImGui::GetIO();
  auto toUm = [&](ImVec2 m) {
    return std::array<double, 2>{g.originXUm + (m.x - ix) / s * g.pixelUm, g.originYUm + (m.y - iy) / s * g.pixelUm};
  };
  if (ImGui::IsItemHovered()) {
    auto u = toUm(io.MousePos);
    int i = static_cast<int>(std::floor((u[0] - g.originXUm) / g.pixelUm)), j = static_cast<int>(std::floor((u[1] - g.originYUm) / g.pixelUm));
    if (i >= 0 && j >= 0 && i < g.width && j < g.height) {
      std::string units = doc_.scene().camera.units.empty() || !noise_ ? "photons" : doc_.scene().camera.units;
      hover_ = fmt("x %.3f µm", g.pixelCentreX(i)) + fmt("  y %.3f µm", g.pixelCentreY(j)) + fmt("  value %.4g ", result_->shown->at(i, j)) + units;
      if (result_->expected && result_->expected->geometry.width == g.width) {
        PixelSignalNoise sn = cameraSignalNoise(result_->expected->at(i, j), doc_.scene().camera);
        hover_ += sn.variance > 0 ? fmt("  SNR %.3g", sn.signal / std::sqrt(sn.variance)) : std::string("  SNR -");
      }
      if (!expPlane_.pixels.empty() && compareMode_ > 0) hover_ += fmt("  exp %.4g", expPlane_.at(i, j));
    } else {
      hover_.clear();
    }
    if (io.MouseWheel != 0) {
      float old = zoom_;
      zoom_ = std::clamp(zoom_ * std::pow(1.2f, io.MouseWheel), 0.25f, 64.0f);
      // Keep the point under the cursor fixed.
      float cxp = io.MousePos.x - (x + 0.5f * w), cyp = io.MousePos.y - (y + 0.5f * h);
      panX_ = cxp - (cxp - panX_) * zoom_ / old;
      panY_ = cyp - (cyp - panY_) * zoom_ / old;
    }
    if (profileTool_ && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      auto a = toUm(io.MousePos);
      p0_[0] = p1_[0] = a[0], p0_[1] = p1_[1] = a[1];
      draggingProfile_ = true;
      hasProfile_ = true;
    }
  } else {
    hover_.clear();
  }
  if (draggingProfile_) {
    auto a = toUm(io.MousePos);
    p1_[0] = a[0], p1_[1] = a[1];
    computeProfile();
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) draggingProfile_ = false;
  } else if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                                        (!profileTool_ && ImGui::IsMouseDragging(ImGuiMouseButton_Left)))) {
    panX_ += io.MouseDelta.x, panY_ += io.MouseDelta.y;
  }
}

void App::drawImage(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Simulated image", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                               ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGuiStyle& st = ImGui::GetStyle();
  // Contrast and colormap row.
  ImGui::Checkbox("auto", &autoContrast_);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(w * 0.35f);
  float range[2] = {lo_, hi_};
  if (ImGui::DragFloat2("contrast", range, std::max((hi_ - lo_) * 0.005f, 1e-6f), 0, 0, "%.4g")) {
    lo_ = range[0], hi_ = std::max(range[1], range[0] + 1e-9f);
    autoContrast_ = false;
    updateImageTexture();
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(w * 0.2f);
  if (ImGui::BeginCombo("##cmap", colormapNames()[colormap_].c_str())) {
    for (int c = 0; c < 4; ++c)
      if (ImGui::Selectable(colormapNames()[c].c_str(), c == colormap_)) colormap_ = c, updateImageTexture();
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  if (ImGui::Checkbox("profile", &profileTool_) && !profileTool_) draggingProfile_ = false;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("drag a line on the image to plot its intensity profile");
  static bool wasAuto = true;
  if (autoContrast_ && !wasAuto) updateImageTexture();
  wasAuto = autoContrast_;

  ImVec2 pos = ImGui::GetCursorScreenPos(), avail = ImGui::GetContentRegionAvail();
  float plotH = hasProfile_ ? std::min(avail.y * 0.3f, 190.0f) : 0;
  float footer = ImGui::GetTextLineHeightWithSpacing() * 2 + st.ItemSpacing.y;
  float imgH = std::max(avail.y - plotH - footer, 40.0f);
  bool side = !exp_.data.empty() && compareMode_ == 1;
  rects_.image = {pos.x * static_cast<float>(fbScale_), pos.y * static_cast<float>(fbScale_), avail.x * static_cast<float>(fbScale_),
                  imgH * static_cast<float>(fbScale_)};
  if (side) {
    float half = avail.x * 0.5f - 2;
    drawImageLayer("simulated", imageTex_, pos.x, pos.y, half, imgH, true);
    drawImageLayer(("experiment, plane " + std::to_string(expPlaneIndex_)).c_str(), expTex_, pos.x + half + 4, pos.y, half, imgH, false);
  } else {
    drawImageLayer(compareMode_ == 2 && !exp_.data.empty() ? "blend" : compareMode_ == 3 && !exp_.data.empty() ? "simulated - experiment" : "simulated",
                   imageTex_, pos.x, pos.y, avail.x, imgH, true);
  }
  ImGui::SetCursorScreenPos(ImVec2(pos.x, pos.y + imgH + st.ItemSpacing.y));
  if (hasProfile_ && !profile_.value.empty()) {
    std::vector<float> v(profile_.value.begin(), profile_.value.end());
    float mn = *std::min_element(v.begin(), v.end()), mx = *std::max_element(v.begin(), v.end());
    std::vector<float> ve(profileExp_.value.begin(), profileExp_.value.end());
    for (float q : ve)
      if (std::isfinite(q)) mn = std::min(mn, q), mx = std::max(mx, q);
    float bw = ImGui::CalcTextSize("Export CSV").x + 2 * st.FramePadding.x;
    ImVec2 plotSize(avail.x - bw - st.ItemSpacing.x, plotH - st.ItemSpacing.y);
    ImVec2 pp = ImGui::GetCursorScreenPos();
    std::string overlay = fmt("%.3g µm long", profile_.positionUm.back());
    if (fit_.converged) overlay += fmt(", Gaussian sigma %.3f µm", fit_.sigma) + fmt(" (FWHM %.3f µm)", 2.3548 * fit_.sigma);
    if (!ve.empty() && fitExp_.converged) overlay += fmt("; experiment sigma %.3f µm", fitExp_.sigma);
    ImGui::PlotLines("##profile", v.data(), static_cast<int>(v.size()), 0, overlay.c_str(), mn, mx, plotSize);
    // The experiment's profile and the fit drawn over the same axes.
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->PushClipRect(pp, ImVec2(pp.x + plotSize.x, pp.y + plotSize.y), true);
    auto plot = [&](const std::vector<double>& pos, const std::vector<double>& val, ImU32 col) {
      double L = std::max(profile_.positionUm.back(), 1e-12);
      for (size_t k = 1; k < val.size(); ++k) {
        if (!std::isfinite(val[k]) || !std::isfinite(val[k - 1])) continue;
        auto P = [&](size_t q) {
          return ImVec2(pp.x + st.FramePadding.x + static_cast<float>(pos[q] / L) * (plotSize.x - 2 * st.FramePadding.x),
                        pp.y + plotSize.y - st.FramePadding.y - static_cast<float>((val[q] - mn) / std::max(mx - mn, 1e-30f)) * (plotSize.y - 2 * st.FramePadding.y));
        };
        dl->AddLine(P(k - 1), P(k), col, 1.5f);
      }
    };
    if (!ve.empty()) plot(profileExp_.positionUm, profileExp_.value, IM_COL32(255, 140, 60, 255));
    if (fit_.converged) {
      std::vector<double> fv;
      for (double sp : profile_.positionUm) {
        double d = (sp - fit_.centre) / fit_.sigma;
        fv.push_back(fit_.offset + fit_.amplitude * std::exp(-0.5 * d * d));
      }
      plot(profile_.positionUm, fv, IM_COL32(255, 255, 0, 160));
    }
    dl->PopClipRect();
    ImGui::SameLine();
    ImGui::BeginGroup();
    if (ImGui::Button("Export CSV")) openFileDialog(dialog_, "Save profile", kSaveProfile, true, {"csv"}, "profile.csv");
    if (ImGui::Button("Clear")) hasProfile_ = false;
    ImGui::EndGroup();
  }
  if (!hover_.empty()) ImGui::TextUnformatted(hover_.c_str());
  else ImGui::TextDisabled("hover the image for x, y (µm) and value; wheel: zoom, drag: pan");
  std::string line;
  if (result_) {
    line = result_->engineName + fmt("  %.1f ms", result_->report.ms);
    if (!exp_.data.empty() && compareMode_ > 0) line += fmt("   NCC %.4f", ncc_);
  }
  if (pipeline_->busy()) line += "   rendering...";
  ImGui::TextUnformatted(line.c_str());
  ImGui::End();
}

void App::drawControls(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Controls", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                        ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::PushItemWidth(w * 0.52f);
  controlsRender();
  controlsFocus();
  controlsSpecimens();
  controlsPsf();
  controlsCamera();
  controlsImage();
  controlsExperiment();
  ImGui::PopItemWidth();
  if (!editError_.empty()) {
    ImGui::Separator();
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.45f, 0.4f, 1));
    ImGui::TextWrapped("%s", editError_.c_str());
    ImGui::PopStyleColor();
  }
  if (result_ && !result_->error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.45f, 0.4f, 1));
    ImGui::TextWrapped("render: %s", result_->error.c_str());
    ImGui::PopStyleColor();
  }
  if (!meshError_.empty()) ImGui::TextWrapped("mesh: %s", meshError_.c_str());
  if (!status_.empty()) ImGui::TextDisabled("%s", status_.c_str());
  ImGui::End();
}

void App::controlsRender() {
  if (!ImGui::CollapsingHeader("Rendering", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (ImGui::BeginCombo("algorithm", algorithm_.c_str())) {
    for (const auto& a : algorithmNames())
      if (ImGui::Selectable(a.c_str(), a == algorithm_)) algorithm_ = a;
    ImGui::EndCombo();
  }
  if (ImGui::BeginCombo("backend", backend_ == "auto" ? "auto (CUDA > GL > CPU)" : backend_.c_str())) {
    for (const auto& b : backendNames())
      if (ImGui::Selectable(b == "auto" ? "auto (CUDA > GL > CPU)" : b.c_str(), b == backend_)) backend_ = b;
    ImGui::EndCombo();
  }
  if (result_) {
    ImGui::Text("engine: %s, last frame %.1f ms", result_->engineName.empty() ? "-" : result_->engineName.c_str(), result_->report.ms);
    if (!result_->backendNotes.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("auto skipped: %s", result_->backendNotes.c_str());
    if (!result_->report.psfCrop.empty()) ImGui::TextDisabled("%s", result_->report.psfCrop.c_str());
  }
  if (refFuture_.valid() && refFuture_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) refReport_ = refFuture_.get();
  bool canCompare = result_ && result_->expected && result_->rendered && result_->psf && !refFuture_.valid();
  if (ImGui::Button(refFuture_.valid() ? "computing..." : "Error vs reference") && canCompare) {
    auto f = result_->rendered;
    auto p = result_->psf;
    auto e = result_->expected;
    double z = result_->focusZUm;
    refFuture_ = std::async(std::launch::async, [f, p, e, z]() -> std::string {
      try {
        RenderRequest rq;
        rq.fluorophores = f.get();
        rq.psf = p.get();
        rq.geometry = e->geometry;
        rq.focalZUm = {z};
        RenderResult r = makeEngine("reference", "cpu")->render(rq);
        const auto& ref = r.stack.planes.at(0).pixels;
        double num = 0, den = 0, maxErr = 0, peak = 0;
        for (size_t k = 0; k < ref.size(); ++k) {
          double d = static_cast<double>(e->pixels[k]) - ref[k];
          num += d * d, den += static_cast<double>(ref[k]) * ref[k];
          maxErr = std::max(maxErr, std::fabs(d)), peak = std::max(peak, std::fabs(static_cast<double>(ref[k])));
        }
        char b[160];
        std::snprintf(b, sizeof b, "vs reference: rel L2 %.2e, max/peak %.2e (reference %.0f ms)", den > 0 ? std::sqrt(num / den) : 0.0,
                      peak > 0 ? maxErr / peak : 0.0, r.report.ms);
        return b;
      } catch (const std::exception& ex) {
        return std::string("reference: ") + ex.what();
      }
    });
  }
  if (!refReport_.empty()) ImGui::TextWrapped("%s", refReport_.c_str());
  if (pipeline_->exporting()) {
    ImGui::ProgressBar(pipeline_->exportProgress(), ImVec2(ImGui::GetContentRegionAvail().x * 0.7f, 0), "z-stack");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) pipeline_->cancelExport();
  } else if (!pipeline_->exportMessage().empty()) {
    ImGui::TextDisabled("z-stack: %s", pipeline_->exportMessage().c_str());
  }
}

void App::controlsFocus() {
  if (!ImGui::CollapsingHeader("Focal plane", ImGuiTreeNodeFlags_DefaultOpen)) return;
  auto r = focusRange();
  double z = focusZ();
  if (ImGui::SliderScalar("z (µm)", ImGuiDataType_Double, &z, &r[0], &r[1], "%.3f")) setFocusZ(z);
  if (ImGui::IsItemDeactivated()) doc_.endMerge();
  if (ImGui::Button("-")) setFocusZ(focusZ() - focusStepUm_);
  ImGui::SameLine();
  if (ImGui::Button("+")) setFocusZ(focusZ() + focusStepUm_);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.3f);
  ImGui::InputDouble("step", &focusStepUm_, 0, 0, "%.3f");
  focusStepUm_ = std::max(focusStepUm_, 1e-4);
  ImGui::Checkbox("play z sweep", &playing_);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
  ImGui::DragFloat("µm/s", &playSpeedUmPerS_, 0.05f, 0.05f, 20, "%.2f");
  ImGui::TextDisabled("keys: W/PgUp up, S/PgDn down, Space play");
}

void App::controlsImage() {
  if (!ImGui::CollapsingHeader("Image")) return;
  const ImageGeometry& g = doc_.scene().image;
  int size[2] = {g.width, g.height};
  if (ImGui::InputInt2("size (px)", size, ImGuiInputTextFlags_EnterReturnsTrue)) {
    applyEdit("image size", [&](Json& j) {
      j["image"]["width"] = std::clamp(size[0], 1, 16384);
      j["image"]["height"] = std::clamp(size[1], 1, 16384);
    });
  }
  double px = g.pixelUm;
  if (ImGui::DragScalar("pixel (µm)", ImGuiDataType_Double, &px, 0.001f, nullptr, nullptr, "%.4f") && px > 0)
    applyEdit("pixel size", [&](Json& j) { j["image"]["pixel_um"] = px; }, "pixel");
  if (ImGui::IsItemDeactivated()) doc_.endMerge();
  bool centred = !doc_.json().contains("image") || !doc_.json()["image"].contains("origin_um");
  ImGui::TextDisabled(centred ? "field of view centred on x = y = 0" : "origin (%.3f, %.3f) µm", g.originXUm, g.originYUm);
  if (!centred && ImGui::SmallButton("centre it")) applyEdit("centre image", [](Json& j) { j["image"].erase("origin_um"); });
}

void App::controlsSpecimens() {
  if (!ImGui::CollapsingHeader("Specimens", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const Scene& sc = doc_.scene();
  const Json& specs = doc_.json().contains("specimens") ? doc_.json()["specimens"] : Json::array();
  if (selected_ >= static_cast<int>(sc.specimens.size())) selected_ = -1;
  ImGui::BeginChild("speclist", ImVec2(0, ImGui::GetTextLineHeightWithSpacing() * std::clamp<float>(sc.specimens.size() + 0.5f, 1.5f, 5.5f)), true);
  for (size_t s = 0; s < sc.specimens.size(); ++s) {
    glm::vec3 c = specimenColour(static_cast<int>(s));
    ImGui::ColorButton(("##c" + std::to_string(s)).c_str(), ImVec4(c.r, c.g, c.b, 1), ImGuiColorEditFlags_NoTooltip,
                       ImVec2(ImGui::GetTextLineHeight(), ImGui::GetTextLineHeight()));
    ImGui::SameLine();
    std::string label = (sc.specimens[s].name.empty() ? sc.specimens[s].geometry.type : sc.specimens[s].name) + "##" + std::to_string(s);
    if (ImGui::Selectable(label.c_str(), selected_ == static_cast<int>(s))) selected_ = selected_ == static_cast<int>(s) ? -1 : static_cast<int>(s);
  }
  ImGui::EndChild();
  static std::string addType = "sphere";
  static std::vector<std::string> types;
  if (types.empty()) types = probeChoices(geometryParser(), Json{{"type", "sphere"}}, "type");
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.4f);
  if (ImGui::BeginCombo("##addtype", addType.c_str())) {
    for (const auto& t : types)
      if (t != "mesh" && ImGui::Selectable(t.c_str(), t == addType)) addType = t;
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  if (ImGui::Button("Add")) {
    std::string t = addType;
    applyEdit("add " + t, [&](Json& j) {
      if (!j.contains("specimens")) j["specimens"] = Json::array();
      j["specimens"].push_back(Json{{"name", t}, {"geometry", primitiveDefaults(t)}});
    });
    if (editError_.empty()) selected_ = static_cast<int>(doc_.scene().specimens.size()) - 1;
  }
  ImGui::SameLine();
  if (ImGui::Button("Mesh file...")) openFileDialog(dialog_, "Add mesh", kAddMesh, false, {"obj", "ply", "vtk", "stl"});
  if (ImGui::Button("Resample")) {
    applyEdit("resample", [](Json& j) { j["seed"] = j.value("seed", 0) + 1; });
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("draw new fluorophore positions (the scene seed + 1)");
  ImGui::SameLine();
  ImGui::TextDisabled("seed %llu", static_cast<unsigned long long>(sc.seed));

  if (selected_ < 0) {
    ImGui::TextDisabled("select a specimen to edit it");
    return;
  }
  size_t s = static_cast<size_t>(selected_);
  const SpecimenSpec& sp = sc.specimens[s];
  std::string ids = std::to_string(s);
  ImGui::PushID(static_cast<int>(s));
  ImGui::Separator();
  std::string name = sp.name;
  if (ImGui::InputText("name", &name, ImGuiInputTextFlags_EnterReturnsTrue))
    applyEdit("rename", [&](Json& j) { j["specimens"][s]["name"] = name; });
  auto vecEdit = [&](const char* label, const char* key, Vec3 v, float speed, const char* what) {
    double a[3] = {v[0], v[1], v[2]};
    if (ImGui::DragScalarN(label, ImGuiDataType_Double, a, 3, speed, nullptr, nullptr, "%.3f"))
      applyEdit(what, [&](Json& j) { j["specimens"][s][key] = Json::array({a[0], a[1], a[2]}); }, std::string(key) + ids);
    if (ImGui::IsItemDeactivated()) doc_.endMerge();
  };
  vecEdit("position (µm)", "position_um", sp.transform.translationUm, 0.02f, "move");
  vecEdit("rotation (deg)", "rotation_deg", sp.transform.rotationDeg, 0.5f, "rotate");
  vecEdit("scale", "scale", sp.transform.scale, 0.01f, "scale");
  double br = sp.brightness;
  if (ImGui::DragScalar("brightness", ImGuiDataType_Double, &br, 0.01f, nullptr, nullptr, "%.3g") && br >= 0)
    applyEdit("brightness", [&](Json& j) { j["specimens"][s]["brightness"] = br; }, "bright" + ids);
  if (ImGui::IsItemDeactivated()) doc_.endMerge();

  // Labeling: mode and one amount.
  Json lab = specs[s].contains("labeling") ? specs[s]["labeling"] : Json::object();
  std::string mode = sp.labeling.mode == LabelingSpec::Mode::Surface ? "surface" : "volume";
  if (ImGui::BeginCombo("labeling", mode.c_str())) {
    for (const auto& m : probeChoices(labelingParser(), Json::object(), "mode"))
      if (ImGui::Selectable(m.c_str(), m == mode)) {
        applyEdit("labeling " + m, [&](Json& j) {
          Json& l = j["specimens"][s]["labeling"];
          if (!l.is_object()) l = Json::object();
          l["mode"] = m;
          // Keep the amount meaningful: a surface density becomes a volume one and back.
          if (m == "volume" && l.contains("density_per_um2")) l["density_per_um3"] = l["density_per_um2"], l.erase("density_per_um2");
          if (m == "surface" && l.contains("density_per_um3")) l["density_per_um2"] = l["density_per_um3"], l.erase("density_per_um3");
          if (!l.contains("density_per_um2") && !l.contains("density_per_um3") && !l.contains("count"))
            l[m == "volume" ? "density_per_um3" : "density_per_um2"] = 1000;
        });
      }
    ImGui::EndCombo();
  }
  const char* amountKeys[3] = {"density_per_um2", "density_per_um3", "count"};
  int amount = static_cast<int>(sp.labeling.amount);
  double value = sp.labeling.value;
  if (ImGui::DragScalar(amountKeys[amount], ImGuiDataType_Double, &value, static_cast<float>(std::max(value * 0.01, 0.1)), nullptr, nullptr,
                        amount == 2 ? "%.0f" : "%.4g") && value >= 0) {
    applyEdit("density", [&](Json& j) {
      Json& l = j["specimens"][s]["labeling"];
      if (!l.is_object()) l = Json::object();
      for (const char* k : amountKeys) l.erase(k);
      if (amount == 2) l["count"] = static_cast<long long>(std::llround(value));
      else l[amountKeys[amount]] = value;
    }, "density" + ids);
  }
  if (ImGui::IsItemDeactivated()) doc_.endMerge();
  if (ImGui::SmallButton(amount == 2 ? "use a density" : "use a count")) {
    applyEdit("labeling amount", [&](Json& j) {
      Json& l = j["specimens"][s]["labeling"];
      if (!l.is_object()) l = Json::object();
      for (const char* k : amountKeys) l.erase(k);
      if (amount == 2) l[mode == "volume" ? "density_per_um3" : "density_per_um2"] = 1000;
      else l["count"] = result_ && result_->fluorophores ? 1000 : 1000;
    });
  }
  ImGui::SameLine();
  bool exact = sp.labeling.exactCount;
  if (ImGui::Checkbox("exact count", &exact))
    applyEdit("exact count", [&](Json& j) { j["specimens"][s]["labeling"]["exact_count"] = exact; });

  if (ImGui::TreeNode("geometry", "geometry: %s", sp.geometry.type.c_str())) {
    Json geo = specs[s]["geometry"];
    bool active = false;
    if (editJsonObject("geo", geo, geometryParser(), {"type"}, &active))
      applyEdit("edit geometry", [&](Json& j) { j["specimens"][s]["geometry"] = geo; }, active ? "geo" + ids : "");
    if (!active) doc_.endMerge();
    ImGui::TreePop();
  }
  if (ImGui::Button("Delete specimen")) {
    applyEdit("delete specimen", [&](Json& j) { j["specimens"].erase(s); });
    selected_ = -1;
  }
  ImGui::SameLine();
  if (ImGui::Button("Duplicate")) {
    applyEdit("duplicate specimen", [&](Json& j) {
      Json c = j["specimens"][s];
      j["specimens"].push_back(c);
    });
  }
  ImGui::PopID();
}

void App::controlsPsf() {
  if (!ImGui::CollapsingHeader("PSF", ImGuiTreeNodeFlags_DefaultOpen)) return;
  Json psf = doc_.json().contains("psf") ? doc_.json()["psf"] : Json::object();
  if (!psf.contains("file")) {
    std::string model = psf.value("model", std::string("gaussian"));
    if (ImGui::BeginCombo("model", model.c_str())) {
      for (const auto& m : probeChoices(psfParser(), Json::object(), "model"))
        if (ImGui::Selectable(m.c_str(), m == model)) {
          applyEdit("PSF model " + m, [&](Json& j) {
            Json p = j.contains("psf") ? j["psf"] : Json::object();
            p["model"] = m;
            // Drop keys the new model does not take.
            auto keys = probeKeys(psfParser(), p);
            for (auto it = p.begin(); it != p.end();) {
              if (!keys.empty() && std::find(keys.begin(), keys.end(), it.key()) == keys.end()) it = p.erase(it);
              else ++it;
            }
            j["psf"] = p;
          });
        }
      ImGui::EndCombo();
    }
  } else {
    ImGui::TextWrapped("measured PSF: %s", psf["file"].get<std::string>().c_str());
  }
  bool active = false;
  if (editJsonObject("psf", psf, psfParser(), {"model", "file"}, &active))
    applyEdit("edit PSF", [&](Json& j) { j["psf"] = psf; }, active ? "psf" : "");
  if (!active) doc_.endMerge();
  if (psfXyTex_ && result_ && result_->psf) {
    const Psf& p = *result_->psf;
    float w = ImGui::GetContentRegionAvail().x * 0.48f;
    float hxy = w * static_cast<float>(p.ny * p.dyUm / (p.nx * p.dxUm));
    float hxz = w * static_cast<float>(p.nz * p.dzUm / (p.nx * p.dxUm));
    ImGui::Image(texId(psfXyTex_), ImVec2(w, hxy));
    ImGui::SameLine();
    ImGui::Image(texId(psfXzTex_), ImVec2(w, std::min(hxz, w * 3)));
    ImGui::TextDisabled("xy (in focus) | xz (z up); %dx%dx%d, %.3g x %.3g x %.3g µm", p.nx, p.ny, p.nz, p.dxUm, p.dyUm, p.dzUm);
    if (ImGui::Checkbox("log scale", &psfLog_)) updatePsfTextures();
  }
}

void App::controlsCamera() {
  if (!ImGui::CollapsingHeader("Camera and noise")) return;
  ImGui::Checkbox("noise on", &noise_);
  ImGui::SameLine();
  ImGui::Checkbox("freeze", &freezeNoise_);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Off: a new noise draw every frame (live). On: keep this draw (frame %u).",
                      doc_.scene().camera.frame + noiseFrame_);
  Json cam = doc_.json().contains("camera") ? doc_.json()["camera"] : Json::object();
  std::string model = cam.value("model", std::string("none"));
  if (ImGui::BeginCombo("camera", model.c_str())) {
    for (const auto& m : cameraModelNames())
      if (ImGui::Selectable(m.c_str(), m == model)) {
        applyEdit("camera " + m, [&](Json& j) {
          Json c = j.contains("camera") ? j["camera"] : Json::object();
          c["model"] = m;
          j["camera"] = c;
        });
      }
    ImGui::EndCombo();
  }
  bool active = false;
  if (editJsonObject("camera", cam, cameraParser(), {"model"}, &active))
    applyEdit("edit camera", [&](Json& j) { j["camera"] = cam; }, active ? "camera" : "");
  if (!active) doc_.endMerge();
  const CameraSpec& c = doc_.scene().camera;
  ImGui::TextDisabled("preset: qe %.2f, read %.2g e-, EM %.3g, %.3g e-/ADU, offset %.3g, %d bit, %s", c.qe, c.readNoiseE, c.emGain,
                      c.gainEPerAdu, c.offsetAdu, c.bits, c.units.c_str());
  controlsSnr();
  controlsSamplingNoise();
}

void App::controlsSnr() {
  // From the model (render/camera.h), not from the noisy sample.
  if (ImGui::RadioButton("show image", &imageView_, 0)) updateImageTexture();
  ImGui::SameLine();
  if (ImGui::RadioButton("show SNR map", &imageView_, 1)) updateImageTexture();
  if (!result_ || !result_->expected) return;
  const Image& e = *result_->expected;
  const CameraSpec& c = doc_.scene().camera;
  // Recomputed only when the image, the camera or the radius changed (not for every UI frame).
  const std::string key = std::to_string(result_->jobId) + "|" +
                          std::to_string(doc_.revisions().camera) + "|" + std::to_string(snrRadiusPx_);
  if (key != snrKey_) {
    snr_ = snrSummary(e, c, snrRadiusPx_);
    snrKey_ = key;
  }
  const SnrSummary& snr = snr_;
  if (snr.pixels == 0) {
    ImGui::TextDisabled("SNR: no signal in the image");
    return;
  }
  auto text = [](double v) { return std::isinf(v) ? std::string("inf (no noise in this model)") : fmt("%.3g", v); };
  ImGui::Text("SNR of the brightest pixel: %s", text(snr.peakPixel).c_str());
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.4f);
  ImGui::SliderInt("region radius (px)", &snrRadiusPx_, 0, 20);
  ImGui::Text("SNR of the %zu-pixel disc around it: %s", snr.pixels, text(snr.region).c_str());
}

void App::controlsSamplingNoise() {
  // "Density high enough?": split the sampling in halves and compare their images (render/sampling_noise.h).
  if (noiseFuture_.valid() && noiseFuture_.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
    noiseReport_ = noiseFuture_.get();
  bool can = result_ && result_->expected && result_->rendered && result_->psf && !noiseFuture_.valid();
  if (ImGui::Button(noiseFuture_.valid() ? "estimating..." : "Density high enough?") && can) {
    auto f = result_->rendered;
    auto p = result_->psf;
    ImageGeometry g = result_->expected->geometry;
    double z = result_->focusZUm;
    std::string algorithm = result_->engineName.substr(0, result_->engineName.find('/'));
    noiseFuture_ = std::async(std::launch::async, [f, p, g, z, algorithm]() -> std::string {
      try {
        // The fast engine of the last frame when it is a CPU one; the reference otherwise.
        std::string alg = (algorithm == "gather" || algorithm == "splat" || algorithm == "fourier") ? algorithm : "reference";
        SamplingNoise n = estimateSamplingNoise(*f, *p, g, {z}, alg, "cpu");
        char b[200];
        std::snprintf(b, sizeof b, "sampling noise %.3g%% of the image (halves differ %.3g%%); %s", 100 * n.imageRelativeNoise,
                      100 * n.halvesRelativeL2,
                      n.imageRelativeNoise <= 0.01 ? "density is high enough for 1%"
                                                   : ("x" + std::to_string(n.densityFactorFor(0.01)).substr(0, 5) +
                                                      " density for 1%").c_str());
        return b;
      } catch (const std::exception& ex) {
        return std::string("sampling noise: ") + ex.what();
      }
    });
  }
  if (!noiseReport_.empty()) ImGui::TextWrapped("%s", noiseReport_.c_str());
}

void App::controlsExperiment() {
  if (!ImGui::CollapsingHeader("Experimental image")) return;
  if (ImGui::Button("Load TIFF stack...")) openFileDialog(dialog_, "Load experiment", kLoadExp, false, {"tif", "tiff"});
  if (exp_.data.empty()) {
    ImGui::TextDisabled("none loaded (or drop a .tif on the window)");
    return;
  }
  ImGui::TextWrapped("%s: %dx%dx%d", baseName(expPath_).c_str(), exp_.width, exp_.height, exp_.depth);
  bool ch = false;
  ch |= ImGui::InputDouble("pixel (µm)", &expPixelUm_, 0, 0, "%.4f");
  ch |= ImGui::InputDouble("z spacing (µm)", &expSpacingUm_, 0, 0, "%.4f");
  ch |= ImGui::InputDouble("plane 0 z (µm)", &expFirstZUm_, 0, 0, "%.4f");
  ch |= ImGui::Combo("show", &compareMode_, kCompareModes, 4);
  if (compareMode_ == 2) ch |= ImGui::SliderFloat("blend", &blend_, 0, 1);
  ch |= ImGui::Checkbox("rescale simulated to experiment range", &rescale_);
  expPixelUm_ = std::max(expPixelUm_, 1e-6);
  if (ch) {
    expKey_.clear();
    updateImageTexture();
  }
  ImGui::Text("plane %d; NCC %.4f", expPlaneIndex_, ncc_);
}

void App::drawDialogs() {
  std::string path;
  if (fileDialog(dialog_, path)) {
    switch (dialog_.purpose) {
      case kOpenScene: openScene(path); break;
      case kSaveScene: saveScene(fileExtension(path) == "json" ? path : path + ".json"); break;
      case kAddMesh: addMeshSpecimen(path); break;
      case kExportImage: exportImage(path); break;
      case kLoadExp: loadExperiment(path); break;
      case kSaveCsv:
        try {
          writeFluorophoresCsv(path, *result_->fluorophores);
          status_ = "saved " + path;
        } catch (const std::exception& e) {
          showError(e.what());
        }
        break;
      case kSaveProfile:
        try {
          std::vector<std::string> names{"simulated"};
          std::vector<std::vector<double>> cols{profile_.value};
          if (!profileExp_.value.empty()) names.push_back("experiment"), cols.push_back(profileExp_.value);
          writeFileAtomically(path, profileCsv(profile_.positionUm, names, cols));
          status_ = "saved " + path;
        } catch (const std::exception& e) {
          showError(e.what());
        }
        break;
      case kExportStack: {
        StackExport e;
        e.job.scene = doc_.scene();
        e.job.algorithm = algorithm_;
        e.job.backend = backend_;
        e.job.noise = noise_;
        e.job.shownSpecimens = shownSpecimens_;
        e.planesUm = stackPlanes(stackFrom_, stackTo_, std::max(stackStep_, 1e-4));
        e.path = path;
        e.format = stackUint16_ ? tiff16FormatFor(e.job.scene.camera, noise_) : TiffFormat::Float32;
        pipeline_->exportStack(std::move(e));
        break;
      }
    }
  }
  if (dialog_.purpose == kExportStack && ImGui::IsPopupOpen(dialog_.title.c_str())) {
    // Stack range is edited in the dialog's companion window.
    ImGui::SetNextWindowPos(ImVec2(20, 60), ImGuiCond_Appearing);
    ImGui::Begin("z-stack planes", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    ImGui::InputDouble("from (µm)", &stackFrom_, 0, 0, "%.3f");
    ImGui::InputDouble("to (µm)", &stackTo_, 0, 0, "%.3f");
    ImGui::InputDouble("step (µm)", &stackStep_, 0, 0, "%.3f");
    ImGui::Checkbox("16-bit", &stackUint16_);
    ImGui::End();
  }
  if (offerRestore_) {
    ImGui::OpenPopup("Restore autosave?");
    offerRestore_ = false;
  }
  if (ImGui::BeginPopupModal("Restore autosave?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("FluoroSim did not exit cleanly last time. Restore the autosaved scene?");
    ImGui::TextDisabled("%s", autosave_.path().c_str());
    if (ImGui::Button("Restore")) {
      try {
        autosave_.restore(doc_);
        resetView();
      } catch (const std::exception& e) {
        showError(e.what());
      }
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard")) {
      autosave_.discard();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (errorPopup_) {
    ImGui::OpenPopup("Error");
    errorPopup_ = false;
  }
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40);
    ImGui::TextUnformatted(shownError_.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::Button("OK")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (confirmQuit_) {
    ImGui::OpenPopup("Unsaved changes");
    confirmQuit_ = false;
  }
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("The scene has unsaved changes. Quit anyway?");
    if (ImGui::Button("Quit")) {
      quitNow_ = true;
      glfwSetWindowShouldClose(window_, 1);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) {
      glfwSetWindowShouldClose(window_, 0);
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

}  // namespace fluorosim::app
