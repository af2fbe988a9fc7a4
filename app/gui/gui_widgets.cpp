#include "app/gui/gui_widgets.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/gui/schema_controls.h"

namespace fluorosim::app {

std::string fileExtension(const std::string& path) {
  auto slash = path.find_last_of('/');
  auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

namespace {
// 1 to 4 numbers: edited with one numeric widget per element.
bool smallNumberArray(const Json& v) {
  return v.is_array() && !v.empty() && v.size() <= 4 &&
         std::all_of(v.begin(), v.end(), [](const Json& e) { return e.is_number(); });
}

// The control's bounds from the key's range (nullptr: unbounded).
struct Bounds {
  double lo = 0, hi = 0;
  bool clamped = false, slider = false;
  explicit Bounds(const SchemaKey* k) {
    if (!k) return;
    ControlRange r = controlRange(*k);
    lo = r.lo, hi = r.hi, clamped = r.clamped, slider = r.slider;
  }
  const double* min() const { return clamped ? &lo : nullptr; }
  const double* max() const { return clamped ? &hi : nullptr; }
  long long clamp(long long x) const {
    if (!clamped) return x;
    return std::clamp<long long>(x, static_cast<long long>(std::max(lo, -9e18)),
                                 static_cast<long long>(std::min(hi, 9e18)));
  }
};

bool editInteger(const char* label, Json& v, const Bounds& b) {
  long long x = v.get<long long>();
  int xi = static_cast<int>(std::clamp<long long>(x, INT_MIN, INT_MAX));
  bool edited = b.slider ? ImGui::SliderInt(label, &xi, static_cast<int>(b.lo), static_cast<int>(b.hi))
                         : ImGui::InputInt(label, &xi);
  if (edited) v = b.clamp(xi);
  return edited;
}

bool editNumber(const char* label, Json& v, const Bounds& b) {
  double x = v.get<double>();
  if (b.slider) {
    if (!ImGui::SliderScalar(label, ImGuiDataType_Double, &x, &b.lo, &b.hi, "%.4g")) return false;
  } else {
    float speed = static_cast<float>(std::max(std::fabs(x) * 0.005, 1e-4));
    if (!ImGui::DragScalar(label, ImGuiDataType_Double, &x, speed, b.min(), b.max(), "%.4g",
                           b.clamped ? ImGuiSliderFlags_AlwaysClamp : 0))
      return false;
  }
  v = x;
  return true;
}

bool editNumberArray(const char* label, Json& v, const Bounds& b) {
  const int n = static_cast<int>(v.size());
  if (std::all_of(v.begin(), v.end(), [](const Json& e) { return e.is_number_integer(); })) {
    int a[4] = {0, 0, 0, 0};
    for (int q = 0; q < n; ++q) a[q] = v[q].get<int>();
    if (!ImGui::InputScalarN(label, ImGuiDataType_S32, a, n, nullptr, nullptr, "%d",
                             ImGuiInputTextFlags_EnterReturnsTrue))
      return false;
    for (int q = 0; q < n; ++q) v[q] = b.clamp(a[q]);
    return true;
  }
  double a[4] = {0, 0, 0, 0};
  for (int q = 0; q < n; ++q) a[q] = v[q].get<double>();
  if (!ImGui::DragScalarN(label, ImGuiDataType_Double, a, n, 0.01f, b.min(), b.max(), "%.4g",
                          b.clamped ? ImGuiSliderFlags_AlwaysClamp : 0))
    return false;
  for (int q = 0; q < n; ++q) v[q] = a[q];
  return true;
}

// One key's control, by the value's JSON type; k: its schema row (nullptr for a key the schema lacks).
bool editValue(const std::string& name, Json& v, const SchemaKey* k) {
  const char* label = name.c_str();
  const Bounds b(k);
  if (v.is_boolean()) {
    bool x = v.get<bool>();
    if (!ImGui::Checkbox(label, &x)) return false;
    v = x;
    return true;
  }
  if (v.is_number_integer() || v.is_number_unsigned()) return editInteger(label, v, b);
  if (v.is_number()) return editNumber(label, v, b);
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (k && !k->choices.empty()) {
      bool changed = false;
      if (ImGui::BeginCombo(label, s.c_str())) {
        for (const auto& c : k->choices)
          if (ImGui::Selectable(c.c_str(), c == s)) v = c, changed = true;
        ImGui::EndCombo();
      }
      return changed;
    }
    if (!ImGui::InputText(label, &s, ImGuiInputTextFlags_EnterReturnsTrue)) return false;
    v = s;
    return true;
  }
  if (smallNumberArray(v)) return editNumberArray(label, v, b);
  // Anything else (objects, long or mixed arrays) is edited as JSON text.
  std::string text = v.dump();
  if (!ImGui::InputText(label, &text, ImGuiInputTextFlags_EnterReturnsTrue)) return false;
  try {
    v = Json::parse(text);
    return true;
  } catch (...) {
    return false;
  }
}

// The "add key..." row: one of the absent keys and its value as JSON text (not JSON: taken as a string).
bool addKeyRow(const char* id, Json& obj, const SchemaObject& schema, const std::vector<std::string>& absent) {
  static std::map<std::string, std::pair<std::string, std::string>> pendingAdds;  // per editor id
  auto& [addKey, addValue] = pendingAdds[id];
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.45f);
  if (ImGui::BeginCombo("##addkey", addKey.empty() ? "add key..." : addKey.c_str())) {
    for (const auto& k : absent) {
      if (ImGui::Selectable(k.c_str(), k == addKey)) addKey = k;
      if (const SchemaKey* sk = schema.find(k)) schemaTooltipOnHover(*sk);
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.6f);
  const SchemaKey* chosen = schema.find(addKey);
  const std::string hint = chosen && !chosen->defaultValue.is_null() ? chosen->defaultValue.dump() : "JSON value";
  ImGui::InputTextWithHint("##addvalue", hint.c_str(), &addValue);
  ImGui::SameLine();
  if (!ImGui::SmallButton("add") || addKey.empty() || std::find(absent.begin(), absent.end(), addKey) == absent.end())
    return false;
  try {
    obj[addKey] = Json::parse(addValue);
  } catch (...) {
    obj[addKey] = addValue;
  }
  addKey.clear(), addValue.clear();
  return true;
}
}  // namespace

void schemaTooltipOnHover(const SchemaKey& key) {
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", schemaTooltip(key).c_str());
}

void tooltip(const std::string& text) {
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", text.c_str());
}

bool editJsonObject(const char* id, Json& obj, const SchemaObject& schema, const std::vector<std::string>& fixed,
                    bool* active) {
  bool changed = false;
  ImGui::PushID(id);
  std::vector<std::string> keys = schema.keyNames();
  for (auto it = obj.begin(); it != obj.end(); ++it)  // keys the schema lacks: shown, so they can be removed
    if (!schema.find(it.key())) keys.push_back(it.key());
  std::vector<std::string> absent;
  for (const auto& k : keys) {
    if (std::find(fixed.begin(), fixed.end(), k) != fixed.end()) continue;
    if (!obj.contains(k)) {
      absent.push_back(k);
      continue;
    }
    const SchemaKey* sk = schema.find(k);
    ImGui::PushID(k.c_str());
    changed = editValue(k, obj[k], sk) || changed;
    if (active && ImGui::IsItemActive()) *active = true;
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s", sk ? schemaTooltip(*sk).c_str() : "not a key of this object: remove it");
    ImGui::SameLine();
    if (ImGui::SmallButton("x")) {
      obj.erase(k);
      changed = true;
      ImGui::PopID();
      break;
    }
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("remove %s (use the default%s)", k.c_str(),
                        sk && !sk->defaultValue.is_null() ? (", " + sk->defaultValue.dump()).c_str() : "");
    ImGui::PopID();
  }
  if (!absent.empty() && addKeyRow(id, obj, schema, absent)) changed = true;
  ImGui::PopID();
  return changed;
}

void openFileDialog(FileDialog& d, const std::string& title, int purpose, bool saving,
                    const std::vector<std::string>& extensions, const std::string& suggestedName) {
  d.title = title;
  d.purpose = purpose;
  d.saving = saving;
  d.extensions = extensions;
  d.fileName = suggestedName;
  if (d.directory.empty()) {
    char buf[PATH_MAX];
    d.directory = getcwd(buf, sizeof buf) ? buf : ".";
  }
  d.requestOpen = true;
  d.cancelled = false;
}

bool fileDialog(FileDialog& d, std::string& chosen) {
  if (d.requestOpen) {
    ImGui::OpenPopup(d.title.c_str());
    d.requestOpen = false;
  }
  bool done = false;
  ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_Appearing);
  if (ImGui::BeginPopupModal(d.title.c_str(), nullptr)) {
    ImGui::TextUnformatted("Folder:");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    ImGui::InputText("##dir", &d.directory);
    std::vector<std::pair<std::string, bool>> entries;
    if (DIR* dir = opendir(d.directory.c_str())) {
      while (dirent* e = readdir(dir)) {
        std::string n = e->d_name;
        if (n == "." || (n.size() > 1 && n[0] == '.' && n != "..")) continue;
        struct stat st;
        bool isDir = stat((d.directory + "/" + n).c_str(), &st) == 0 && S_ISDIR(st.st_mode);
        if (!isDir && !d.extensions.empty() &&
            std::find(d.extensions.begin(), d.extensions.end(), fileExtension(n)) == d.extensions.end())
          continue;
        entries.push_back({n, isDir});
      }
      closedir(dir);
    }
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
      return a.second != b.second ? a.second > b.second : a.first < b.first;
    });
    ImGui::BeginChild("entries", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * 2.2f), true);
    for (const auto& [name, isDir] : entries) {
      std::string label = isDir ? name + "/" : name;
      if (ImGui::Selectable(label.c_str(), name == d.fileName, ImGuiSelectableFlags_AllowDoubleClick)) {
        if (isDir) {
          if (name == "..") {
            auto s = d.directory.find_last_of('/');
            d.directory = s == std::string::npos || s == 0 ? "/" : d.directory.substr(0, s);
          } else {
            d.directory += (d.directory.back() == '/' ? "" : "/") + name;
          }
        } else {
          d.fileName = name;
          if (ImGui::IsMouseDoubleClicked(0)) {
            chosen = d.directory + "/" + d.fileName;
            done = true;
          }
        }
      }
    }
    ImGui::EndChild();
    ImGui::TextUnformatted("File:");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    bool enter = ImGui::InputText("##file", &d.fileName, ImGuiInputTextFlags_EnterReturnsTrue);
    if ((ImGui::Button(d.saving ? "Save" : "Open") || enter) && !d.fileName.empty()) {
      chosen = d.fileName[0] == '/' ? d.fileName : d.directory + "/" + d.fileName;
      done = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) d.cancelled = true, ImGui::CloseCurrentPopup();
    if (done) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  return done;
}

}  // namespace fluorosim::app
