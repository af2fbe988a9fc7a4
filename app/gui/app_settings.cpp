// The App's settings kept across runs (state/settings.h) and ImGui's window layout (imgui.ini beside them), both
// written atomically; not in screenshot mode, so screenshots stay reproducible.
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app/gui/app.h"
#include "app/gui/colormap.h"
#include "render/io/atomic_file.h"

namespace fluorosim::app {

namespace {
int indexOf(const std::vector<std::string>& names, const std::string& name, int fallback) {
  auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? fallback : static_cast<int>(it - names.begin());
}
}  // namespace

void App::loadAppSettings() {
  const std::string dir = settingsDir();
  settingsPath_ = dir + "/settings.json";
  iniPath_ = dir + "/imgui.ini";
  std::string warning;
  settings_ = loadSettings(settingsPath_, &warning);
  if (!warning.empty()) ui_.status = "settings: " + warning, std::fprintf(stderr, "fluorosim: %s\n", warning.c_str());
  const auto& cmaps = imageColormaps();
  const int c = indexOf(colormapNames(), settings_.colormap, kColormapGray);
  display_.colormap = std::find(cmaps.begin(), cmaps.end(), c) != cmaps.end() ? c : kColormapGray;
  display_.autoMode = indexOf(autoContrastModeNames(), settings_.autoContrast, 0);
  lastDocPath_.clear();  // the scene opened at start joins the recent files at the first sync
  FILE* f = std::fopen(iniPath_.c_str(), "rb");
  if (f) std::fclose(f), ImGui::LoadIniSettingsFromDisk(iniPath_.c_str());
}

// The settings as they are now (colormap, recent files, lesson); written when they changed.
void App::syncSettings() {
  if (settingsPath_.empty()) return;
  AppSettings next = settings_;
  next.colormap = colormapNames()[display_.colormap];
  next.autoContrast = autoContrastModeNames()[display_.autoMode];
  if (doc_.path() != lastDocPath_) {
    lastDocPath_ = doc_.path();
    if (!lastDocPath_.empty()) addRecentFile(next, absolutePath(lastDocPath_));  // opened, saved or saved as
  }
  if (lesson_.lesson) {
    next.lastLesson = absolutePath(lesson_.lesson->file), next.lastLessonStep = static_cast<int>(lesson_.step);
    next.lessonProgress[next.lastLesson] = lesson_.progress;
  }
  ImGuiIO& io = ImGui::GetIO();
  try {
    if (next != settings_) saveSettings(next, settingsPath_);
    settings_ = next;
    if (io.WantSaveIniSettings) {
      size_t n = 0;
      const char* ini = ImGui::SaveIniSettingsToMemory(&n);
      writeFileAtomically(iniPath_, std::string(ini, n));
      io.WantSaveIniSettings = false;
    }
  } catch (const std::exception& e) {
    settings_ = next;  // not retried every frame
    io.WantSaveIniSettings = false;
    ui_.status = std::string("settings: ") + e.what();
  }
}

}  // namespace fluorosim::app
