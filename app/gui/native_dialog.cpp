#include "app/gui/native_dialog.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

extern char** environ;

namespace fluorosim::app {

namespace {
bool envSet(const char* name) {
  const char* v = std::getenv(name);
  return v && *v;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// "*.json *.JSON": both cases, since the desktops' globs are case-sensitive.
std::string patterns(const std::vector<std::string>& extensions) {
  std::string p;
  for (const auto& e : extensions) p += (p.empty() ? "" : " ") + ("*." + e) + " *." + upper(e);
  return p;
}

std::string startPath(const NativeDialogRequest& r) {
  std::string dir = r.directory;
  if (dir.empty()) {
    char buf[4096];
    dir = getcwd(buf, sizeof buf) ? buf : ".";
  }
  if (dir.back() != '/') dir += '/';
  return r.saving ? dir + r.suggestedName : dir;
}
}  // namespace

const char* nativeDialogToolName(NativeDialogTool t) {
  return t == NativeDialogTool::Zenity ? "zenity" : t == NativeDialogTool::KDialog ? "kdialog" : "none";
}

std::string findOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "";
  size_t start = 0;
  while (start <= p.size()) {
    size_t end = p.find(':', start);
    if (end == std::string::npos) end = p.size();
    std::string dir = p.substr(start, end - start);
    std::string f = (dir.empty() ? "." : dir) + "/" + program;
    struct stat st;
    if (stat(f.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(f.c_str(), X_OK) == 0) return f;
    start = end + 1;
  }
  return "";
}

NativeDialogTool findNativeDialogTool() {
  const char* off = std::getenv("FLUOROSIM_NO_NATIVE_DIALOG");
  if (off && *off && std::strcmp(off, "0") != 0) return NativeDialogTool::None;
  if (!envSet("DISPLAY") && !envSet("WAYLAND_DISPLAY")) return NativeDialogTool::None;
  const bool zenity = !findOnPath("zenity").empty(), kdialog = !findOnPath("kdialog").empty();
  const char* desktop = std::getenv("XDG_CURRENT_DESKTOP");
  const bool kde = desktop && std::strstr(desktop, "KDE");
  if (kdialog && (kde || !zenity)) return NativeDialogTool::KDialog;
  return zenity ? NativeDialogTool::Zenity : NativeDialogTool::None;
}

std::vector<std::string> nativeDialogCommand(NativeDialogTool tool, const NativeDialogRequest& r) {
  std::vector<std::string> a;
  if (tool == NativeDialogTool::Zenity) {
    a = {"zenity", "--file-selection", "--title=" + r.title, "--filename=" + startPath(r)};
    if (r.saving) a.push_back("--save");
    if (!r.extensions.empty()) a.push_back("--file-filter=" + r.title + " | " + patterns(r.extensions));
    a.push_back("--file-filter=All files | *");
  } else if (tool == NativeDialogTool::KDialog) {
    a = {"kdialog", "--title", r.title, r.saving ? "--getsavefilename" : "--getopenfilename", startPath(r)};
    if (!r.extensions.empty()) a.push_back(r.title + " (" + patterns(r.extensions) + ")");
  }
  return a;
}

NativeDialog::~NativeDialog() { stop(); }

void NativeDialog::stop() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
  }
  if (fd_ >= 0) close(fd_);
  pid_ = -1, fd_ = -1;
}

void NativeDialog::reset() {
  stop();
  state_ = State::Idle;
  out_.clear(), path_.clear(), error_.clear();
}

bool NativeDialog::start(NativeDialogTool tool, const NativeDialogRequest& request, int tag) {
  reset();
  request_ = request, tool_ = tool, tag_ = tag;
  std::vector<std::string> args = nativeDialogCommand(tool, request);
  if (args.empty()) {
    state_ = State::Failed, error_ = "no desktop file dialog";
    return false;
  }
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  int fds[2];
  if (pipe(fds) != 0) {
    state_ = State::Failed, error_ = std::string("pipe: ") + std::strerror(errno);
    return false;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  posix_spawn_file_actions_addclose(&fa, fds[1]);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);  // GTK's warnings are not ours to show
  pid_t pid = -1;
  int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    state_ = State::Failed, error_ = args[0] + ": " + std::strerror(rc);
    return false;
  }
  pid_ = pid, fd_ = fds[0];
  fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL) | O_NONBLOCK);
  state_ = State::Running;
  return true;
}

NativeDialog::State NativeDialog::poll() {
  if (state_ != State::Running) return state_;
  char buf[4096];
  ssize_t n;
  while ((n = read(fd_, buf, sizeof buf)) > 0) out_.append(buf, static_cast<size_t>(n));
  int status = 0;
  pid_t w = waitpid(pid_, &status, WNOHANG);
  if (w == 0) return state_;
  while ((n = read(fd_, buf, sizeof buf)) > 0) out_.append(buf, static_cast<size_t>(n));
  close(fd_);
  pid_ = -1, fd_ = -1;
  const char* name = nativeDialogToolName(tool_);
  while (!out_.empty() && (out_.back() == '\n' || out_.back() == '\r')) out_.pop_back();
  if (w < 0) {
    state_ = State::Failed, error_ = std::string(name) + ": " + std::strerror(errno);
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    state_ = out_.empty() ? State::Cancelled : State::Chosen;
    path_ = out_.substr(0, out_.find('\n'));  // one file: the first line
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 1) {
    state_ = State::Cancelled;
  } else {
    state_ = State::Failed;
    error_ = std::string(name) + (WIFEXITED(status) ? " exited with status " + std::to_string(WEXITSTATUS(status))
                                                    : " ended by signal " + std::to_string(WTERMSIG(status)));
  }
  return state_;
}

}  // namespace fluorosim::app
