#pragma once
// The app's dialogs and messages: the file dialog and what it is for, the error popup, the
// last edit error and status line, the quit, unsaved-changes, overwrite and restore prompts, the z-stack range.
#include <array>
#include <string>

#include "app/gui/gui_widgets.h"

namespace fluorosim::app {

// What the file dialog was opened for (FileDialog::purpose).
enum DialogPurpose {
  kOpenScene = 1,
  kSaveScene,
  kAddMesh,
  kExportImage,
  kExportStack,
  kSaveCsv,
  kLoadExp,
  kSaveProfile,
  kSaveFigure,
  kSaveWindow
};

// Where the panels were drawn in the last frame, in framebuffer pixels (top-left origin).
struct PanelRects {
  std::array<float, 4> view3d{}, image{}, imageDrawn{};  // x, y, w, h; imageDrawn: the image itself
};

struct StackRange {
  double fromUm = -1, toUm = 1, stepUm = 0.1;
  bool uint16 = false;
};

struct UiState {
  FileDialog dialog;
  std::string shownError;  // the error popup's message (also App::lastError)
  std::string editError;   // why the last edit was refused ("" when it was applied)
  std::string status;
  bool errorPopup = false, confirmQuit = false, quitNow = false, offerRestore = false;
  bool confirmReplace = false;  // open the Save / Discard / Cancel prompt (replaceWhat: what would replace the scene)
  bool confirmOverwrite = false;  // open the "replace it?" prompt of Save-as (overwritePath)
  std::string replaceWhat, overwritePath;
  StackRange stack;    // the z-stack export's planes
  int selected = -1;   // the specimen being edited (-1: none)
  double fbScale = 1;  // framebuffer pixels per logical pixel
  PanelRects rects;
  bool nativeDialogOpen = false;  // the desktop's file dialog is up (native_dialog.h) for dialog.purpose
};

// Shows message in the error popup.
inline void showError(UiState& ui, const std::string& message) {
  ui.shownError = message;
  ui.errorPopup = true;
}

}  // namespace fluorosim::app
