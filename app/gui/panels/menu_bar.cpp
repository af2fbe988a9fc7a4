#include <imgui.h>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panel_util.h"
#include "app/gui/panels/panels.h"

namespace fluorosim::app {

namespace {
void recentMenu(const std::vector<std::string>& recent, MenuActions& a) {
  if (!ImGui::BeginMenu("Recent", !recent.empty())) return;
  for (const auto& f : recent) {
    if (ImGui::MenuItem(baseName(f).c_str())) a.openRecent = f;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", f.c_str());
  }
  ImGui::EndMenu();
}

void fileMenu(UiState& ui, MenuActions& a, const AppSettings& settings, bool exporting, bool haveFluorophores) {
  if (!ImGui::BeginMenu("File")) return;
  FileDialog& d = ui.dialog;
  if (ImGui::MenuItem("New scene")) a.newScene = true;
  if (ImGui::MenuItem("Open scene...", "Ctrl+O")) openFileDialog(d, "Open scene", kOpenScene, false, {"json"});
  recentMenu(settings.recentFiles, a);
  if (ImGui::MenuItem("Save scene", "Ctrl+S")) a.save = true;
  if (ImGui::MenuItem("Save scene as...")) openFileDialog(d, "Save scene", kSaveScene, true, {"json"}, "scene.json");
  ImGui::Separator();
  if (ImGui::MenuItem("Add mesh file...")) openFileDialog(d, "Add mesh", kAddMesh, false, {"obj", "ply", "vtk", "stl", "off", "vtp"});
  if (ImGui::MenuItem("Load experimental TIFF..."))
    openFileDialog(d, "Load experiment", kLoadExp, false, {"tif", "tiff"});
  ImGui::Separator();
  if (ImGui::MenuItem("Export image (TIFF/PNG)..."))
    openFileDialog(d, "Export image", kExportImage, true, {"tif", "tiff", "png"}, "image.tif");
  if (ImGui::MenuItem("Export z-stack (TIFF)...", nullptr, false, !exporting)) a.exportStack = true;
  tooltip("render the planes of a z range and write them as one multi-page TIFF (in the background)");
  if (ImGui::MenuItem("Save fluorophores (CSV)...", nullptr, false, haveFluorophores))
    openFileDialog(d, "Save fluorophores", kSaveCsv, true, {"csv"}, "fluorophores.csv");
  tooltip("write the sampled fluorophores as CSV: x, y, z in µm, brightness, specimen");
  if (ImGui::MenuItem("Save figure (PNG)...")) a.saveFigure = true;
  tooltip("the image as shown (colormap, contrast), with a scale bar, the line profile and a title, as PNG");
  if (ImGui::MenuItem("Save window (PNG)...")) a.saveWindow = true;
  tooltip("a screenshot of the whole window as PNG");
  ImGui::Separator();
  if (ImGui::MenuItem("Quit")) a.quit = true;
  ImGui::EndMenu();
}

void viewMenu(View3dScene& view3d, DisplayState& display, MenuActions& a) {
  if (!ImGui::BeginMenu("View")) return;
  if (ImGui::MenuItem("Reset 3D view", "R")) a.resetView = true;
  ImGui::MenuItem("Wireframe", nullptr, &view3d.wireframe);
  ImGui::MenuItem("Meshes", nullptr, &view3d.showMeshes);
  ImGui::MenuItem("Fluorophores", nullptr, &view3d.showPoints);
  ImGui::MenuItem("PSF z reach", nullptr, &view3d.showPsfBox);
  tooltip("show the z range around the focal plane that the PSF reaches, in the 3D view");
  if (ImGui::MenuItem("Reset image zoom")) display.zoom = 1, display.panX = display.panY = 0;
  ImGui::EndMenu();
}
}  // namespace

MenuActions menuBar(const SceneDocument& doc, UiState& ui, View3dScene& view3d, DisplayState& display,
                    const LessonSession& lessons, const AppSettings& settings, bool exporting, bool haveFluorophores) {
  MenuActions a;
  if (!ImGui::BeginMainMenuBar()) return a;
  fileMenu(ui, a, settings, exporting, haveFluorophores);
  if (ImGui::BeginMenu("Edit")) {
    std::string u = "Undo " + doc.undoLabel(), r = "Redo " + doc.redoLabel();
    if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, doc.canUndo())) a.undo = true;
    if (ImGui::MenuItem(r.c_str(), "Ctrl+Y", false, doc.canRedo())) a.redo = true;
    ImGui::EndMenu();
  }
  viewMenu(view3d, display, a);
  if (ImGui::BeginMenu("Lessons")) {
    if (!settings.lastLesson.empty()) {
      std::string resume = "Resume " + baseName(settings.lastLesson) + ", step " +
                           std::to_string(settings.lastLessonStep + 1);
      if (ImGui::MenuItem(resume.c_str())) a.resumeLesson = true;
      ImGui::Separator();
    }
    if (lessons.names.empty()) ImGui::MenuItem("no lessons folder found", nullptr, false, false);
    for (const auto& n : lessons.names)
      if (ImGui::MenuItem(n.c_str(), nullptr, lessons.lesson && lessons.lesson->name == n)) a.lesson = n;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Keyboard shortcuts", "F1")) a.shortcuts = true;
    if (ImGui::MenuItem("Primer")) a.primer = true;
    ImGui::EndMenu();
  }
  std::string title =
      (doc.path().empty() ? std::string("untitled") : baseName(doc.path())) + (doc.modified() ? " *" : "");
  ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(title.c_str()).x - 16);
  ImGui::TextDisabled("%s", title.c_str());
  ImGui::EndMainMenuBar();
  return a;
}

}  // namespace fluorosim::app
