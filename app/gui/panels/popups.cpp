#include <imgui.h>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panels.h"

namespace fluorosim::app {

namespace {
// Opens popup `name` once when flag is set.
void openWhen(bool& flag, const char* name) {
  if (!flag) return;
  ImGui::OpenPopup(name);
  flag = false;
}

// The z-stack range is edited in the save dialog's companion window.
void stackRangeWindow(UiState& ui) {
  if (ui.dialog.purpose != kExportStack || !(ui.nativeDialogOpen || ImGui::IsPopupOpen(ui.dialog.title.c_str())))
    return;
  ImGui::SetNextWindowPos(ImVec2(20, 60), ImGuiCond_Appearing);
  ImGui::Begin("z-stack planes", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::InputDouble("from (µm)", &ui.stack.fromUm, 0, 0, "%.3f");
  tooltip("the first plane's z, in µm");
  ImGui::InputDouble("to (µm)", &ui.stack.toUm, 0, 0, "%.3f");
  tooltip("the last plane's z, in µm");
  ImGui::InputDouble("step (µm)", &ui.stack.stepUm, 0, 0, "%.3f");
  tooltip("the distance between planes, in µm");
  ImGui::Checkbox("16-bit", &ui.stack.uint16);
  tooltip("write 16-bit integer pages (off: 32-bit float)");
  ImGui::End();
}

// Save / Discard / Cancel before a new scene, an opened or dropped file or a lesson replaces the edited one, and
// Save-as's "replace it?".
void replacePopups(UiState& ui, PopupActions& a) {
  openWhen(ui.confirmReplace, "Save changes?");
  if (ImGui::BeginPopupModal("Save changes?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("The scene has unsaved changes. Save them before you %s?", ui.replaceWhat.c_str());
    ImGui::TextDisabled("Discard loses the changes and their undo history.");
    if (ImGui::Button("Save")) a.replaceAnswer = 0, ImGui::CloseCurrentPopup();
    tooltip("save the scene first, then go on");
    ImGui::SameLine();
    if (ImGui::Button("Discard")) a.replaceAnswer = 1, ImGui::CloseCurrentPopup();
    tooltip("go on without saving: the changes are lost");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) a.replaceAnswer = 2, ImGui::CloseCurrentPopup();
    tooltip("keep the edited scene open");
    ImGui::EndPopup();
  }
  openWhen(ui.confirmOverwrite, "Replace file?");
  if (ImGui::BeginPopupModal("Replace file?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s already exists. Replace it?", ui.overwritePath.c_str());
    if (ImGui::Button("Replace")) a.overwriteAnswer = 1, ImGui::CloseCurrentPopup();
    tooltip("overwrite the file");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) a.overwriteAnswer = 0, ImGui::CloseCurrentPopup();
    tooltip("do not save");
    ImGui::EndPopup();
  }
}
}  // namespace

PopupActions popups(UiState& ui, const std::string& autosavePath) {
  PopupActions a;
  stackRangeWindow(ui);
  openWhen(ui.offerRestore, "Restore autosave?");
  if (ImGui::BeginPopupModal("Restore autosave?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("FluoroSim did not exit cleanly last time. Restore the autosaved scene?");
    ImGui::TextDisabled("%s", autosavePath.c_str());
    if (ImGui::Button("Restore")) a.restoreAutosave = true, ImGui::CloseCurrentPopup();
    tooltip("open the autosaved scene");
    ImGui::SameLine();
    if (ImGui::Button("Discard")) a.discardAutosave = true, ImGui::CloseCurrentPopup();
    tooltip("delete the autosave and start as usual");
    ImGui::EndPopup();
  }
  openWhen(ui.errorPopup, "Error");
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40);
    ImGui::TextUnformatted(ui.shownError.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::Button("OK")) ImGui::CloseCurrentPopup();
    tooltip("close this message");
    ImGui::EndPopup();
  }
  openWhen(ui.confirmQuit, "Unsaved changes");
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("The scene has unsaved changes. Quit anyway?");
    if (ImGui::Button("Quit")) a.quit = true, ImGui::CloseCurrentPopup();
    tooltip("quit: the changes are lost");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) a.cancelQuit = true, ImGui::CloseCurrentPopup();
    tooltip("keep working");
    ImGui::EndPopup();
  }
  replacePopups(ui, a);
  return a;
}

}  // namespace fluorosim::app
