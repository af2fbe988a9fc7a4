#pragma once
// The app's settings, kept across runs in the user's config folder ($XDG_CONFIG_HOME or ~/.config, then
// fluorosim/): the colormap and auto-contrast mode, the recent scene files (File > Recent, at most 10, the latest
// first), the last lesson and step (Lessons > Resume) and each lesson's progress. Window-less. ImGui's window layout
// sits beside them in imgui.ini (main.cpp).
#include <map>
#include <set>
#include <string>
#include <vector>

namespace fluorosim::app {

// How far a student got in one lesson: the step reached (the lesson opens there), the steps whose task was done,
// the answers given (step → the choice's index or the typed text) and the steps whose answer was shown unanswered.
struct LessonProgress {
  int step = 0;
  std::set<int> tasksDone;
  std::map<int, std::string> answers;
  std::set<int> revealed;
  bool operator==(const LessonProgress& o) const {
    return step == o.step && tasksDone == o.tasksDone && answers == o.answers && revealed == o.revealed;
  }
  bool operator!=(const LessonProgress& o) const { return !(*this == o); }
};

struct AppSettings {
  std::string colormap = "gray";         // a colormapNames() entry
  std::string autoContrast = "min-max";  // an autoContrastModeNames() entry
  std::vector<std::string> recentFiles;  // the latest first, at most kMaxRecentFiles
  std::string lastLesson;                // the lesson's file ("" when none was opened)
  int lastLessonStep = 0;
  std::map<std::string, LessonProgress> lessonProgress;  // by the lesson file's absolute path
  bool operator==(const AppSettings& o) const {
    return colormap == o.colormap && autoContrast == o.autoContrast && recentFiles == o.recentFiles &&
           lastLesson == o.lastLesson && lastLessonStep == o.lastLessonStep && lessonProgress == o.lessonProgress;
  }
  bool operator!=(const AppSettings& o) const { return !(*this == o); }
};
constexpr size_t kMaxRecentFiles = 10;

// A path made absolute (kept paths work from any folder the app starts in).
std::string absolutePath(const std::string& path);
// The settings folder: $XDG_CONFIG_HOME/fluorosim, or ~/.config/fluorosim.
std::string settingsDir();
// Puts path first in the recent files (moved when already there), keeping at most kMaxRecentFiles.
void addRecentFile(AppSettings& s, const std::string& path);
// Reads a settings file. No file gives the defaults; a damaged one (not JSON, wrong types) gives the defaults, or
// the keys that read well, and a one-line warning naming the file in *warning (never throws). Unknown keys are
// ignored (a newer version's).
AppSettings loadSettings(const std::string& path, std::string* warning);
// Writes the settings as JSON atomically (a temporary file renamed over the old one), making the folder; throws
// Error on failure.
void saveSettings(const AppSettings& s, const std::string& path);

}  // namespace fluorosim::app
