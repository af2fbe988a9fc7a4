// The App's desktop habits: the desktop's own file dialog (native_dialog.h) in front of the ImGui one, File > Save
// figure (figure.h) and Save window, the Help windows, and the Add mesh dialog (state/mesh_dialog.h).
#include <imgui.h>

#include <algorithm>

#include "app/gui/app.h"
#include "app/gui/colormap.h"
#include "app/gui/panels/desktop_panels.h"
#include "app/gui/panels/panel_util.h"
#include "render/base/error.h"

namespace fluorosim::app {

void App::startDesktop() {
  nativeTool_ = options_.nativeDialog ? findNativeDialogTool() : NativeDialogTool::None;
  if (options_.show == "open") openFileDialog(ui_.dialog, "Open scene", kOpenScene, false, {"json"});
  shortcutsOpen_ = options_.show == "shortcuts", primerOpen_ = options_.show == "primer";
  figureOpen_ = options_.show == "save-figure";
  if (!options_.addMesh.empty()) openMeshDialog(meshDialog_, options_.addMesh);
  if (options_.colormap.empty()) return;
  const auto& names = colormapNames();
  auto it = std::find(names.begin(), names.end(), options_.colormap);
  if (it == names.end()) throw Error("--colormap: unknown colormap '" + options_.colormap + "'");
  display_.colormap = static_cast<int>(it - names.begin());
}

// A dialog asked for this frame goes to the desktop's program when there is one; the outcome comes back as the
// ImGui dialog's would (finishDialog, or cancelled); a program that fails hands over to the ImGui dialog.
void App::runNativeDialog() {
  FileDialog& d = ui_.dialog;
  if (d.requestOpen && nativeTool_ != NativeDialogTool::None) {
    NativeDialogRequest r{d.title, d.saving, d.extensions, d.directory, d.fileName};
    if (native_.start(nativeTool_, r, d.purpose)) {
      d.requestOpen = false;
      ui_.nativeDialogOpen = true;
    } else {
      ui_.status = native_.error() + "; the app's own file dialog instead";
      nativeTool_ = NativeDialogTool::None;
      native_.reset();
    }
  }
  const NativeDialog::State st = native_.poll();
  if (st == NativeDialog::State::Idle || st == NativeDialog::State::Running) return;
  ui_.nativeDialogOpen = false;
  const NativeDialogRequest r = native_.request();
  const int purpose = native_.tag();
  const std::string chosen = native_.path(), why = native_.error();
  native_.reset();
  if (st == NativeDialog::State::Failed) {
    // Not again this run: the app's own dialog from now on, starting with this one.
    ui_.status = why + "; the app's own file dialog instead";
    nativeTool_ = NativeDialogTool::None;
    openFileDialog(d, r.title, purpose, r.saving, r.extensions, r.suggestedName);
    return;
  }
  d.purpose = purpose;
  if (st == NativeDialog::State::Cancelled) {
    d.cancelled = true;
    return;
  }
  auto slash = chosen.find_last_of('/');
  if (slash != std::string::npos && slash > 0) d.directory = chosen.substr(0, slash);  // the next one opens there
  finishDialog(chosen);
}

void App::drawDesktopWindows() {
  imguiDialogOpen_ = !ui_.dialog.title.empty() && ImGui::IsPopupOpen(ui_.dialog.title.c_str());
  const bool haveImage = !textures_.imageRgba.empty() && result_ && result_->shown;
  if (figureWindow(figure_, figureOpen_, haveImage, profile_.has))
    openFileDialog(ui_.dialog, "Save figure", kSaveFigure, true, {"png"}, "figure.png");
  shortcutsWindow(shortcutsOpen_);
  if (primerOpen_ && primer_.sections.empty()) primer_ = parsePrimer(primerMarkdown());
  std::string lesson = primerWindow(primerOpen_, primer_, lesson_.names);
  if (!lesson.empty()) requestReplace({ReplaceAction::OpenLesson, lesson, 0});
  if (meshDialogWindow(meshDialog_)) addMeshSpecimen(meshSpecimenJson(meshDialog_));
}

FigureContent App::figureContent() const {
  FigureContent c;
  if (!result_ || !result_->shown || textures_.imageRgba.empty()) return c;
  const ImageGeometry& g = result_->shown->geometry;
  c.imageWidth = textures_.imageWidth, c.imageHeight = textures_.imageHeight, c.rgba = textures_.imageRgba;
  c.pixelUm = g.pixelUm, c.originXUm = g.originXUm, c.originYUm = g.originYUm;
  const Scene& sc = doc_.scene();
  c.title = doc_.json().value("name", std::string());
  if (c.title.empty() && lesson_.lesson && lesson_.step < lesson_.lesson->steps.size())
    c.title = lesson_.lesson->title + " - " + lesson_.lesson->steps[lesson_.step].title;
  if (c.title.empty()) c.title = doc_.path().empty() ? std::string("untitled scene") : baseName(doc_.path());
  c.annotation = fmt("focal plane z = %.3f µm", focus_.zUm) + fmt(", NA %.2f", sc.psf.na) +
                 fmt(", emission %.0f nm", sc.psf.wavelengthNm) + fmt(", %.4g µm pixels", g.pixelUm) + ", " +
                 result_->engineName + (render_.noise && cameraDrawsNoise(sc.camera) ? ", camera noise" : ", no noise");
  c.valueUnits = cameraUnitsName(render_.noise ? sc.camera.units : CameraUnits::Photons);
  c.hasProfile = profile_.has && !profile_.simulated.value.empty();
  for (int k = 0; k < 2; ++k) c.profileFromUm[k] = profile_.p0[k], c.profileToUm[k] = profile_.p1[k];
  c.profilePositionUm = profile_.simulated.positionUm, c.profileValue = profile_.simulated.value;
  return c;
}

void App::saveFigure(const std::string& path, const FigureOptions& options) {
  FigureLayout layout;
  RgbImage im = composeFigure(figureContent(), options, &layout);
  writePngFile(path, im);
  ui_.status = "saved " + path + " (" + std::to_string(im.width) + " x " + std::to_string(im.height) +
               fmt(" pixels, scale bar %g µm)", layout.scaleBarUm);
}

void App::saveChosen(const std::string& path, int purpose) {
  if (overwrite_.mayWrite(path)) return writeChosen(path, purpose);
  ui_.confirmOverwrite = true;
  ui_.overwritePath = path;
  overwritePurpose_ = purpose;
}

void App::writeChosen(const std::string& path, int purpose) {
  if (path.empty()) return;
  if (purpose != kSaveFigure && purpose != kSaveWindow) return writeExport(path, purpose);
  if (purpose == kSaveFigure) {
    try {
      saveFigure(path, figure_);
    } catch (const std::exception& e) {
      showError(ui_, e.what());
    }
    return;
  }
  windowSavePath_ = path;
  windowSaveFrames_ = 2;  // the dialog or prompt that asked is gone from the frame saved
}

Json App::dialogReport() const {
  if (ui_.nativeDialogOpen)
    return Json{{"title", native_.request().title}, {"by", nativeDialogToolName(native_.tool())}};
  if (imguiDialogOpen_) return Json{{"title", ui_.dialog.title}, {"by", "imgui"}};
  return nullptr;
}

std::string App::windowSaveDue() {
  if (windowSavePath_.empty() || --windowSaveFrames_ > 0) return "";
  std::string p = windowSavePath_;
  windowSavePath_.clear();
  return p;
}

void App::windowSaved(const std::string& path, const std::string& error) {
  if (!error.empty())
    showError(ui_, error);
  else
    ui_.status = "saved " + path;
}

void App::addMeshSpecimen(const Json& specimen) {
  const std::string name = specimen.value("name", std::string("mesh"));
  applyEdit(doc_, ui_, "add " + name, [&](Json& j) {
    if (!j.contains("specimens")) j["specimens"] = Json::array();
    j["specimens"].push_back(specimen);
  });
  if (!ui_.editError.empty())
    showError(ui_, ui_.editError);
  else
    ui_.selected = static_cast<int>(doc_.scene().specimens.size()) - 1;
}

}  // namespace fluorosim::app
