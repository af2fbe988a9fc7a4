#include "app/gui/state/settings.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/base/json_util.h"
#include "render/io/atomic_file.h"

namespace fluorosim::app {

std::string settingsDir() {
  const char* config = std::getenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  std::string dir = config && *config ? std::string(config) : std::string(home ? home : "/tmp") + "/.config";
  return dir + "/fluorosim";
}

std::string absolutePath(const std::string& path) {
  std::error_code ec;
  auto p = std::filesystem::absolute(path, ec);
  return ec ? path : p.lexically_normal().string();
}

void addRecentFile(AppSettings& s, const std::string& path) {
  auto& r = s.recentFiles;
  r.erase(std::remove(r.begin(), r.end(), path), r.end());
  r.insert(r.begin(), path);
  if (r.size() > kMaxRecentFiles) r.resize(kMaxRecentFiles);
}

namespace {
// Reads key into out when it has the type of out; otherwise notes it in bad.
template <typename T>
void readKey(const Json& j, const char* key, T& out, std::vector<std::string>& bad) {
  if (!j.contains(key)) return;
  try {
    out = j[key].get<T>();
  } catch (const std::exception&) {
    bad.push_back(key);
  }
}

Json progressJson(const LessonProgress& p) {
  Json answers = Json::object();
  for (const auto& [k, v] : p.answers) answers[std::to_string(k)] = v;
  return Json{{"step", p.step}, {"tasks_done", p.tasksDone}, {"answers", answers}, {"revealed", p.revealed}};
}

// One lesson's progress; a key of the wrong type is noted in bad as lesson_progress.FILE.KEY and skipped.
LessonProgress readProgress(const Json& j, const std::string& file, std::vector<std::string>& bad) {
  LessonProgress p;
  const std::string at = "lesson_progress." + file;
  if (!j.is_object()) return bad.push_back(at), p;
  std::vector<std::string> badKeys;
  readKey(j, "step", p.step, badKeys);
  readKey(j, "tasks_done", p.tasksDone, badKeys);
  readKey(j, "revealed", p.revealed, badKeys);
  if (j.contains("answers")) {
    const Json& a = j["answers"];
    bool ok = a.is_object();
    for (auto it = ok ? a.begin() : a.end(); it != a.end(); ++it) {
      const std::string& k = it.key();
      if (it.value().is_string() && !k.empty() && k.size() < 9 &&
          k.find_first_not_of("0123456789") == std::string::npos)
        p.answers[std::stoi(k)] = it.value().get<std::string>();
      else
        ok = false;
    }
    if (!ok) badKeys.push_back("answers");
  }
  if (p.step < 0) p.step = 0, badKeys.push_back("step");
  for (const auto& k : badKeys) bad.push_back(at + "." + k);
  return p;
}
}  // namespace

AppSettings loadSettings(const std::string& path, std::string* warning) {
  AppSettings s;
  std::ifstream in(path, std::ios::binary);
  if (!in) return s;
  std::ostringstream text;
  text << in.rdbuf();
  Json j;
  try {
    j = Json::parse(text.str());
  } catch (const std::exception&) {
    if (warning) *warning = path + ": not valid JSON; the settings were ignored";
    return s;
  }
  if (!j.is_object()) {
    if (warning) *warning = path + ": not a JSON object; the settings were ignored";
    return s;
  }
  std::vector<std::string> bad;
  readKey(j, "colormap", s.colormap, bad);
  readKey(j, "auto_contrast", s.autoContrast, bad);
  readKey(j, "recent_files", s.recentFiles, bad);
  readKey(j, "last_lesson", s.lastLesson, bad);
  readKey(j, "last_lesson_step", s.lastLessonStep, bad);
  if (j.contains("lesson_progress")) {
    if (j["lesson_progress"].is_object())
      for (auto it = j["lesson_progress"].begin(); it != j["lesson_progress"].end(); ++it)
        s.lessonProgress[it.key()] = readProgress(it.value(), it.key(), bad);
    else
      bad.push_back("lesson_progress");
  }
  if (s.recentFiles.size() > kMaxRecentFiles) s.recentFiles.resize(kMaxRecentFiles);
  if (!bad.empty() && warning) {
    std::string keys;
    for (const auto& k : bad) keys += (keys.empty() ? "" : ", ") + k;
    *warning = path + ": ignored " + keys + " (wrong type)";
  }
  return s;
}

void saveSettings(const AppSettings& s, const std::string& path) {
  Json j{{"colormap", s.colormap},      {"auto_contrast", s.autoContrast},      {"recent_files", s.recentFiles},
         {"last_lesson", s.lastLesson}, {"last_lesson_step", s.lastLessonStep}, {"lesson_progress", Json::object()}};
  for (const auto& [file, p] : s.lessonProgress) j["lesson_progress"][file] = progressJson(p);
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  writeFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace fluorosim::app
