#pragma once
// The desktop's own file dialog, run as a child process so the render loop goes on: `zenity --file-selection`
// (GNOME and most GTK desktops) or `kdialog` (KDE), whichever is on PATH (zenity first, kdialog first under
// KDE). The app falls back to its ImGui dialog when neither is there, when one fails to run or exits with an
// error, when there is no display, or when asked not to use them (fluorosim --no-native-dialog,
// FLUOROSIM_NO_NATIVE_DIALOG=1). Asking before a file is overwritten stays the app's (OverwriteCheck), so the
// dialogs are run without their own overwrite prompt where they have one. Window-less (POSIX processes).
#include <sys/types.h>

#include <string>
#include <vector>

namespace fluorosim::app {

enum class NativeDialogTool { None, Zenity, KDialog };
const char* nativeDialogToolName(NativeDialogTool tool);

// What to ask for.
struct NativeDialogRequest {
  std::string title;
  bool saving = false;
  std::vector<std::string> extensions;  // lower case without the dot; empty: all files
  std::string directory;                // where it opens ("" : the working folder)
  std::string suggestedName;            // save mode: the file name it proposes
};

// The program to use: None when disabled (FLUOROSIM_NO_NATIVE_DIALOG set to anything but "" or "0"), when there is
// no display ($DISPLAY and $WAYLAND_DISPLAY unset) or neither program is on $PATH; else zenity, or kdialog when
// only it is there or the desktop is KDE ($XDG_CURRENT_DESKTOP holds "KDE") and it is there.
NativeDialogTool findNativeDialogTool();
// The full path of program on $PATH ("" when absent).
std::string findOnPath(const std::string& program);

// The command line (argv, the program first) that asks tool for the request.
std::vector<std::string> nativeDialogCommand(NativeDialogTool tool, const NativeDialogRequest& request);

// One dialog at a time: start it, then poll each frame until it is no longer Running.
class NativeDialog {
 public:
  enum class State { Idle, Running, Chosen, Cancelled, Failed };
  NativeDialog() = default;
  NativeDialog(const NativeDialog&) = delete;
  NativeDialog& operator=(const NativeDialog&) = delete;
  ~NativeDialog();  // a dialog still open is ended (SIGTERM)
  // Starts tool (ending a dialog still open). False (state Failed, why in error()) when it could not be started.
  bool start(NativeDialogTool tool, const NativeDialogRequest& request, int tag = 0);
  // Reads the child's output and reaps it when it exited: Chosen (path()), Cancelled (exit status 1, or 0 with
  // nothing printed), Failed (any other exit status, a signal, or the program could not run: error()).
  State poll();
  State state() const { return state_; }
  const std::string& path() const { return path_; }
  const std::string& error() const { return error_; }
  int tag() const { return tag_; }  // the caller's (what the dialog is for)
  bool saving() const { return request_.saving; }
  const NativeDialogRequest& request() const { return request_; }
  NativeDialogTool tool() const { return tool_; }
  // Back to Idle after the caller took the outcome.
  void reset();

 private:
  void stop();
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string out_, path_, error_;
  State state_ = State::Idle;
  NativeDialogRequest request_;
  NativeDialogTool tool_ = NativeDialogTool::None;
  int tag_ = 0;
};

}  // namespace fluorosim::app
