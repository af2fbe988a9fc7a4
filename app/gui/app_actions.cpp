// The App's actions: keys, menu and dialog results, dropped files, and the file operations.
#include "app/gui/app.h"

#include <GLFW/glfw3.h>

#include <algorithm>

#include <imgui.h>

#include "app/gui/panels/panel_util.h"
#include "app/gui/panels/panels.h"
#include "render/engine/engine.h"
#include "render/io/atomic_file.h"
#include "render/io/png_io.h"
#include "render/io/tiff_io.h"
#include "render/pipeline/pipeline.h"
#include "render/scene/provenance.h"

namespace fluorosim::app {

void App::documentReplaced(bool resetStep) {
  ui_.selected = -1;
  resetFocalPlane(focus_, doc_.scene());
  if (resetStep) focus_.stepUm = doc_.scene().psf.voxelUm[2];
  updateMeshes();
  resetView();
}

void App::newScene() {
  doc_.loadJson(defaultSceneJson(), "", ".");
  documentReplaced(false);
}

void App::openScene(const std::string& path) {
  try {
    doc_.load(path);
    documentReplaced(true);
    ui_.status = "opened " + path;
  } catch (const std::exception& e) {
    showError(ui_, e.what());
  }
}

void App::saveScene(const std::string& path) {
  try {
    doc_.save(path, focus_.zUm);  // the file opens at the plane on screen
    ui_.status = "saved " + path;
  } catch (const std::exception& e) {
    showError(ui_, e.what());
  }
}

void App::saveSceneOrAsk() {
  if (doc_.path().empty())
    openFileDialog(ui_.dialog, "Save scene", kSaveScene, true, {"json"}, "scene.json");
  else
    saveScene(doc_.path());
}

void App::requestReplace(const ReplaceAction& a) {
  if (auto run = pending_.request(a, doc_)) return runReplace(*run);
  ui_.confirmReplace = true;
  ui_.replaceWhat = describeReplaceAction(a);
}

void App::runReplace(const ReplaceAction& a) {
  switch (a.kind) {
    case ReplaceAction::NewScene:
      return newScene();
    case ReplaceAction::OpenScene:
    case ReplaceAction::DropScene:
      return openScene(a.path);
    case ReplaceAction::OpenLesson:
      return openLesson(a.path, a.step);
  }
}

void App::finishReplace(const PendingAction::Outcome& o) {
  if (!o.error.empty()) showError(ui_, "not saved: " + o.error);
  if (o.openSaveAs) openFileDialog(ui_.dialog, "Save scene", kSaveScene, true, {"json"}, "scene.json");
  if (o.run) runReplace(*o.run);
}

void App::answerReplace(int answer) {
  const bool saving = answer == 0 && !doc_.path().empty();
  const std::string path = doc_.path();
  PendingAction::Outcome o = pending_.answer(static_cast<PendingAction::Answer>(answer), doc_, focus_.zUm);
  if (saving && o.error.empty()) ui_.status = "saved " + path;
  finishReplace(o);
}

void App::saveAsChosen(const std::string& path) {
  if (overwrite_.mayWrite(path)) return writeSaveAs(path);
  ui_.confirmOverwrite = true;
  ui_.overwritePath = path;
}

void App::writeSaveAs(const std::string& path) {
  if (pending_.state() != PendingAction::State::SavingAs) return saveScene(path);
  PendingAction::Outcome o = pending_.savedAs(doc_, path, focus_.zUm);
  if (o.error.empty()) ui_.status = "saved " + path;
  finishReplace(o);
}

void App::loadExperiment(const std::string& path) {
  try {
    loadExperimentStack(experiment_, path);
    display_.imageStale = true;
    refreshTextures();
    const TiffVolume& s = experiment_.stack;
    ui_.status = "loaded " + path + " (" + std::to_string(s.width) + "x" + std::to_string(s.height) + "x" +
                 std::to_string(s.depth) + ")";
  } catch (const std::exception& e) {
    showError(ui_, e.what());
  }
}

void App::exportImage(const std::string& path) {
  if (!result_ || !result_->shown) return showError(ui_, "no image to export yet");
  try {
    if (fileExtension(path) == "png") {
      writePng(path, *result_->shown);
    } else {
      // Float32 TIFF with what made it; a name ending .ome.tif(f) gets OME-TIFF metadata.
      TiffWriteOptions o;
      o.provenance = imageProvenance(doc_.scene(), result_->engineName, render_.noise);
      o.emissionNm = doc_.scene().psf.wavelengthNm;
      auto endsWith = [&](const std::string& e) {
        return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
      };
      const bool ome = endsWith(".ome.tif") || endsWith(".ome.tiff");
      if (ome) o.layout = TiffLayout::Ome;
      writeImageTiff(path, {*result_->shown}, 0, TiffFormat::Float32,
                     ome ? focus_.zUm - doc_.scene().focusOffsetUm : std::nan(""), o);
    }
    ui_.status = "exported " + path;
  } catch (const std::exception& e) {
    showError(ui_, e.what());
  }
}

void App::openStackDialog() {
  const Scene& sc = doc_.scene();
  StackRange& s = ui_.stack;
  if (sc.isStack) {
    s.fromUm = sc.focusZUm.front(), s.toUm = sc.focusZUm.back(), s.stepUm = sc.stackStepUm;
  } else {
    auto r = meshes_.focusRange(focus_.zUm);
    s.fromUm = r[0], s.toUm = r[1], s.stepUm = sc.psf.voxelUm[2];
  }
  openFileDialog(ui_.dialog, "Export z-stack", kExportStack, true, {"tif", "tiff"}, "stack.tif");
}

void App::exportStack(const std::string& path) {
  StackExport e;
  e.job = makePipelineJob(doc_, focus_.zUm, render_);
  e.job.noiseFrame = 0;
  e.planesUm = stackPlanes(ui_.stack.fromUm, ui_.stack.toUm, std::max(ui_.stack.stepUm, 1e-4));
  e.path = path;
  e.format = ui_.stack.uint16 ? tiff16FormatFor(e.job.scene.camera, render_.noise) : TiffFormat::Float32;
  pipeline_->exportStack(std::move(e));
}

void App::deleteSelected() {
  if (ui_.selected < 0 || ui_.selected >= static_cast<int>(doc_.scene().specimens.size())) return;
  int s = ui_.selected;
  applyEdit(doc_, ui_, "delete specimen", [s](Json& j) { j["specimens"].erase(static_cast<size_t>(s)); });
  ui_.selected = -1;
}

void App::handleKeys() {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  bool ctrl = io.KeyCtrl;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) {
    if (io.KeyShift)
      doc_.redo();
    else
      doc_.undo();
  }
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Y, false)) doc_.redo();
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) saveSceneOrAsk();
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_O, false))
    openFileDialog(ui_.dialog, "Open scene", kOpenScene, false, {"json"});
  if (ctrl) return;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_PageUp)) || ImGui::IsKeyPressed(GLFW_KEY_W))
    focus_.zUm += focus_.stepUm;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_PageDown)) || ImGui::IsKeyPressed(GLFW_KEY_S))
    focus_.zUm -= focus_.stepUm;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space), false)) focus_.playing = !focus_.playing;
  if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) resetView();
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Delete), false)) deleteSelected();
  if (ImGui::IsKeyPressed(GLFW_KEY_F1, false)) shortcutsOpen_ = true;
}

void App::handleMenu() {
  MenuActions a = menuBar(doc_, ui_, view3dScene_, display_, lesson_, settings_, pipeline_->exporting(),
                          result_ && result_->fluorophores);
  if (a.newScene) requestReplace({ReplaceAction::NewScene, "", 0});
  if (a.save) saveSceneOrAsk();
  if (a.exportStack) openStackDialog();
  if (a.quit) glfwSetWindowShouldClose(window_, 1);
  if (a.undo) doc_.undo();
  if (a.redo) doc_.redo();
  if (a.resetView) resetView();
  if (!a.lesson.empty()) requestReplace({ReplaceAction::OpenLesson, a.lesson, -1});
  if (!a.openRecent.empty()) requestReplace({ReplaceAction::OpenScene, a.openRecent, 0});
  if (a.resumeLesson) requestReplace({ReplaceAction::OpenLesson, settings_.lastLesson, settings_.lastLessonStep});
  if (a.saveFigure) figureOpen_ = true;
  if (a.saveWindow) openFileDialog(ui_.dialog, "Save window", kSaveWindow, true, {"png"}, "window.png");
  if (a.shortcuts) shortcutsOpen_ = true;
  if (a.primer) primerOpen_ = true;
}

void App::handleDropped() {
  for (const auto& p : dropped_) {
    std::string ext = fileExtension(p);
    if (ext == "json")
      requestReplace({ReplaceAction::DropScene, p, 0});
    else if (ext == "obj" || ext == "ply" || ext == "vtk" || ext == "stl" || ext == "off" || ext == "vtp")
      openMeshDialog(meshDialog_, p);  // shows the mesh's extent and checks before it is added
    else if (ext == "tif" || ext == "tiff")
      loadExperiment(p);
    else
      showError(ui_, p + ": drop a scene (.json), a mesh (.obj .ply .vtk .stl .off .vtp) or a TIFF stack");
  }
  dropped_.clear();
}

// Writes an export whose path is chosen (and, if the file was there, its replacement confirmed).
void App::writeExport(const std::string& path, int purpose) {
  try {
    switch (purpose) {
      case kExportImage:
        return exportImage(path);
      case kExportStack:
        return exportStack(path);
      case kSaveCsv:
        writeFluorophoresCsv(path, *result_->fluorophores);
        break;
      case kSaveProfile: {
        std::vector<std::string> names{"simulated"};
        std::vector<std::vector<double>> cols{profile_.simulated.value};
        if (!profile_.experiment.value.empty())
          names.push_back("experiment"), cols.push_back(profile_.experiment.value);
        writeFileAtomically(path, profileCsv(profile_.simulated.positionUm, names, cols));
        break;
      }
      default:
        return;
    }
    ui_.status = "saved " + path;
  } catch (const std::exception& e) {
    showError(ui_, e.what());
  }
}

// Writes what a save dialog chose for its purpose (the others open or load): a save asks before replacing a file.
void App::finishDialog(const std::string& path) {
  try {
    switch (ui_.dialog.purpose) {
      case kOpenScene:
        return requestReplace({ReplaceAction::OpenScene, path, 0});
      case kSaveScene:
        return saveAsChosen(fileExtension(path) == "json" ? path : path + ".json");
      case kAddMesh:
        return openMeshDialog(meshDialog_, path);
      case kLoadExp:
        return loadExperiment(path);
      case kSaveFigure:
      case kSaveWindow:
        return saveChosen(fileExtension(path) == "png" ? path : path + ".png", ui_.dialog.purpose);
      case kExportImage:
      case kExportStack:
      case kSaveCsv:
      case kSaveProfile:
        return saveChosen(path, ui_.dialog.purpose);
      default:
        return;
    }
  } catch (const std::exception& e) {
    showError(ui_, e.what());
  }
}

// The autosaved lesson at its step (when one was open), then the autosaved document over it (when it had edits).
void App::restoreAutosave() {
  try {
    AutosaveRecord r = autosave_.read();
    if (!r.lessonFile.empty()) openLesson(r.lessonFile, r.lessonStep);
    if (r.modified || r.lessonFile.empty()) {
      autosave_.restore(doc_);
      documentReplaced(false);
    }
  } catch (const std::exception& e) {
    showError(ui_, e.what());
  }
}

void App::handleDialogs() {
  runNativeDialog();
  std::string path;
  if (fileDialog(ui_.dialog, path)) finishDialog(path);
  if (ui_.dialog.cancelled) {
    ui_.dialog.cancelled = false;
    if (ui_.dialog.purpose == kSaveScene) pending_.saveAsCancelled();  // the parked action is dropped
  }
  PopupActions a = popups(ui_, autosave_.path());
  if (a.replaceAnswer >= 0) answerReplace(a.replaceAnswer);
  if (a.overwriteAnswer >= 0) {
    std::string p = overwrite_.answer(a.overwriteAnswer == 1);
    if (overwritePurpose_ != kSaveScene)
      writeChosen(p, overwritePurpose_);  // an export, Save figure or Save window ("" : cancelled)
    else if (!p.empty())
      writeSaveAs(p);
    else
      pending_.saveAsCancelled();
    overwritePurpose_ = kSaveScene;
  }
  if (a.restoreAutosave) restoreAutosave();
  if (a.discardAutosave) autosave_.discard();
  if (a.quit) ui_.quitNow = true, glfwSetWindowShouldClose(window_, 1);
  if (a.cancelQuit) glfwSetWindowShouldClose(window_, 0);
  drawDesktopWindows();
}

}  // namespace fluorosim::app
