// Lesson files: parsing, validation, the state at a step, feature probes and text templates.
#include "lessons/lesson.h"

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "lessons/lesson_measures.h"
#include "lessons/lesson_parse.h"
#include "render/base/error.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"
#include "render/psf/psf_model.h"
#include "sampling/geometry.h"
#include "sampling/labeling.h"

namespace fluorosim {

namespace {

std::string dirOf(const std::string& path) {
  auto s = path.find_last_of('/');
  return s == std::string::npos ? "." : path.substr(0, s);
}

bool isDir(const std::string& p) {
  DIR* d = opendir(p.c_str());
  if (!d) return false;
  closedir(d);
  return true;
}

std::vector<std::string> stringList(const JsonNode& n) {
  n.requireArray();
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i) out.push_back(n[i].string());
  return out;
}

LineSpec parseLine(const JsonNode& n) {
  n.requireObject({"from_um", "to_um"});
  auto a = n["from_um"].numbers(2), b = n["to_um"].numbers(2);
  LineSpec l;
  l.fromUm = {a[0], a[1]};
  l.toUm = {b[0], b[1]};
  if (a == b) n.fail("the line's ends must differ");
  return l;
}

std::array<double, 4> parseRegion(const JsonNode& n) {
  auto r = n.numbers(4);
  if (!(r[2] > r[0] && r[3] > r[1])) n.expected("[x0, y0, x1, y1] with x1 > x0 and y1 > y0 (µm)");
  return {r[0], r[1], r[2], r[3]};
}

}  // namespace

// As JsonNode::requireObject, for a key list held in a table.
void lesson_detail::requireKeys(const JsonNode& n, const std::vector<std::string>& allowed) {
  if (!n.value().is_object()) n.expected("an object");
  for (auto it = n.value().begin(); it != n.value().end(); ++it)
    if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end()) {
      std::string known;
      for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
      fail(n.file(), n.path() + "." + it.key(), "unknown key (known keys here: " + known + ")");
    }
}

namespace {
using lesson_detail::requireKeys;

LessonMeasure parseMeasure(const JsonNode& n) {
  if (!n.value().is_object()) n.expected("an object");
  LessonMeasure m;
  m.path = n.path();
  m.type = n["type"].string();
  const MeasureType* t = findMeasureType(m.type);
  if (!t) {
    std::string names;
    for (const auto& mt : measureTypes()) names += (names.empty() ? "" : ", ") + std::string(mt.type);
    n["type"].fail("unknown measure type \"" + m.type + "\" (known: " + names + ")");
  }
  requireKeys(n, t->keys);
  m.name = n["name"].string();
  if (m.name.empty() || m.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
    n["name"].expected("a name of lower-case letters, digits and _");
  if (n.has("plane_z_um")) n["plane_z_um"].number();
  if (n.has("image")) n["image"].oneOf({"shown", "expected"});
  if (n.has("profile")) parseLine(n["profile"]);
  if (n.has("spacing_um")) n["spacing_um"].positive();
  if (n.has("min_prominence")) {
    double p = n["min_prominence"].positive();
    if (p >= 1) n["min_prominence"].expected("a fraction of the profile's maximum below 1");
  }
  if (n.has("frames")) {
    long long f = n["frames"].integer();
    if (f < 1 || f > 1000) n["frames"].expected("a frame count from 1 to 1000");
  }
  if (n.has("point_um")) n["point_um"].numbers(2);
  if (n.has("z_range_um")) {
    auto r = n["z_range_um"].numbers(2);
    if (!(r[1] > r[0])) n["z_range_um"].expected("[lo, hi] with lo < hi");
  }
  for (const char* k : {"region_um", "signal_region_um", "background_region_um"})
    if (n.has(k)) parseRegion(n[k]);
  if (m.type == "snr") {
    n["signal_region_um"];
    n["background_region_um"];
  }
  if (m.type == "value_at" || m.type == "axial_peak") n["point_um"];
  if (n.has("seed_offset")) {
    long long s = n["seed_offset"].integer();
    if (s < 1) n["seed_offset"].expected("a seed offset >= 1");
  }
  if (m.type == "top_visible_z") {
    n["snr_threshold"].positive();
    n.number("reference_z_um", 0);
  }
  if (n.has("samplings")) {
    long long r = n["samplings"].integer();
    if (r < 0 || r > 10000) n["samplings"].expected("a number of samplings from 0 to 10000");
  }
  if (n.has("target")) {
    double p = n["target"].number();
    if (!(p > 0.5 && p < 1)) n["target"].expected("a correctness between 0.5 and 1");
  }
  if (n.has("profile_intervals")) n["profile_intervals"].boolean();
  if (m.type == "ratio") {
    n["of"].string();
    n["to"].string();
  }
  if (m.type == "difference") {
    n["of"].string();
    n["minus"].string();
  }
  m.params = n.value();
  return m;
}

}  // namespace

LessonExpect lesson_detail::parseExpect(const JsonNode& n) {
  n.requireObject({"value", "min", "max", "equals", "tolerance", "less_than", "greater_than", "factor", "why"});
  LessonExpect e;
  e.path = n.path();
  e.value = n["value"].string();
  if (n.has("min")) e.min = n["min"].number();
  if (n.has("max")) e.max = n["max"].number();
  if (n.has("equals")) e.equals = n["equals"].number();
  if (n.has("tolerance")) e.tolerance = n["tolerance"].nonNegative();
  if (n.has("less_than")) e.lessThan = n["less_than"].string();
  if (n.has("greater_than")) e.greaterThan = n["greater_than"].string();
  if (n.has("factor")) e.factor = n["factor"].positive();
  e.why = n.string("why", "");
  if (!e.min && !e.max && !e.equals && e.lessThan.empty() && e.greaterThan.empty())
    n.fail("an expectation needs min, max, equals, less_than or greater_than");
  if (n.has("tolerance") && !e.equals) n["tolerance"].fail("tolerance goes with equals");
  if (n.has("factor") && e.lessThan.empty() && e.greaterThan.empty())
    n["factor"].fail("factor goes with less_than or greater_than");
  return e;
}

void lesson_detail::validateSet(const JsonNode& n) {
  n.requireObject({"focus_z_um", "focus_stack_um", "algorithm", "density_scale", "noise", "camera", "psf", "image",
                   "seed", "show", "specimens", "profile", "view"});
  if (n.has("focus_z_um") && n.has("focus_stack_um")) n.fail("give focus_z_um or focus_stack_um, not both");
  if (n.has("focus_z_um")) n["focus_z_um"].number();
  if (n.has("focus_stack_um")) n["focus_stack_um"].numbers(3);
  if (n.has("algorithm")) {
    std::string a = n["algorithm"].string();
    const auto& names = algorithmNames();
    if (std::find(names.begin(), names.end(), a) == names.end()) n["algorithm"].expected("an algorithm name");
  }
  if (n.has("density_scale")) n["density_scale"].positive();
  if (n.has("noise")) n["noise"].boolean();
  for (const char* k : {"camera", "psf", "image", "specimens"})
    if (n.has(k) && !n[k].value().is_object()) n[k].expected("an object");
  if (n.has("seed") && n["seed"].integer() < 0) n["seed"].expected("a seed >= 0");
  if (n.has("show")) {
    JsonNode s = n["show"];
    s.requireArray();
    for (size_t i = 0; i < s.size(); ++i) s[i].string();
  }
  if (n.has("specimens"))
    for (auto it = n["specimens"].value().begin(); it != n["specimens"].value().end(); ++it)
      if (!it.value().is_object()) n["specimens"][it.key().c_str()].expected("an object (changes to that specimen)");
  if (n.has("profile")) parseLine(n["profile"]);
  if (n.has("view")) {
    JsonNode v = n["view"];
    v.requireObject({"azimuth_deg", "elevation_deg", "distance_um"});
    v.number("azimuth_deg", 0);
    v.number("elevation_deg", 0);
    if (v.has("distance_um")) v["distance_um"].nonNegative();
  }
}

namespace {
int specimenIndex(const Json& sceneJson, const std::string& name) {
  if (!sceneJson.contains("specimens") || !sceneJson["specimens"].is_array()) return -1;
  const Json& sp = sceneJson["specimens"];
  for (size_t i = 0; i < sp.size(); ++i)
    if (sp[i].is_object() && sp[i].contains("name") && sp[i]["name"] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

// Applies one step's changes to the state (the scene JSON is re-parsed by the caller).
void lesson_detail::applySet(LessonState& st, const JsonNode& set) {
  Json& sc = st.sceneJson;
  if (set.has("focus_z_um")) sc["focus"] = Json{{"z_um", set["focus_z_um"].value()}};
  if (set.has("focus_stack_um")) sc["focus"] = Json{{"stack_um", set["focus_stack_um"].value()}};
  if (set.has("algorithm")) st.algorithm = set["algorithm"].string();
  if (set.has("density_scale")) st.densityScale = set["density_scale"].number();
  if (set.has("noise")) st.noise = set["noise"].boolean();
  for (const char* k : {"camera", "psf", "image"})
    if (set.has(k)) {
      if (!sc.contains(k) || !sc[k].is_object()) sc[k] = Json::object();
      sc[k].merge_patch(set[k].value());
    }
  if (set.has("seed")) sc["seed"] = set["seed"].value();
  if (set.has("specimens"))
    for (auto it = set["specimens"].value().begin(); it != set["specimens"].value().end(); ++it) {
      int s = specimenIndex(sc, it.key());
      if (s < 0) set["specimens"][it.key().c_str()].fail("no specimen named \"" + it.key() + "\" in the scene");
      sc["specimens"][s].merge_patch(it.value());
    }
  if (set.has("show")) {
    st.shownSpecimens.clear();
    JsonNode s = set["show"];
    for (size_t i = 0; i < s.size(); ++i) {
      int idx = specimenIndex(sc, s[i].string());
      if (idx < 0) s[i].fail("no specimen named \"" + s[i].string() + "\" in the scene");
      st.shownSpecimens.push_back(idx);
    }
  }
  if (set.has("profile")) st.profile = parseLine(set["profile"]);
  if (set.has("view")) {
    JsonNode v = set["view"];
    st.view.azimuthDeg = v.number("azimuth_deg", st.view.azimuthDeg);
    st.view.elevationDeg = v.number("elevation_deg", st.view.elevationDeg);
    st.view.distanceUm = v.number("distance_um", st.view.distanceUm);
  }
}

namespace {
bool probeRejects(const std::function<void()>& probe, const std::string& place) {
  try {
    probe();
  } catch (const Error& e) {
    return std::string(e.what()).rfind("probe: " + place + ":", 0) == 0;
  } catch (const std::exception&) {
    return true;
  }
  return false;
}

}  // namespace

bool lessonFeatureAvailable(const std::string& feature) {
  auto colon = feature.find(':');
  std::string kind = feature.substr(0, colon), what = colon == std::string::npos ? "" : feature.substr(colon + 1);
  if (kind == "geometry") {
    Json j{{"type", what}};
    return !probeRejects([&] { parseGeometry(JsonNode(j, "probe", "geometry"), ""); }, "geometry.type");
  }
  if (kind == "psf") {
    Json j{{"model", what}};
    return !probeRejects([&] { parsePsfSpec(JsonNode(j, "probe", "psf"), ""); }, "psf.model");
  }
  if (kind == "camera") {
    Json j{{"model", what}};
    return !probeRejects([&] { parseCameraSpec(JsonNode(j, "probe", "camera")); }, "camera.model");
  }
  if (kind == "labeling" && what == "volume") {
    // A property of the build: probed once per process (it runs TetGen in a child process).
    static const bool volume = [] {
      try {
        LabelingSpec spec;
        spec.mode = LabelingSpec::Mode::Volume;
        spec.amount = LabelingSpec::Amount::Count;
        spec.value = 10;
        spec.exactCount = true;
        return labelMesh(makeIcosphere(1.0, 1), spec, 1.0f, SampleKey{1, 0}).size() == 10;
      } catch (const std::exception&) {
        return false;
      }
    }();
    return volume;
  }
  if (kind == "labeling" && what == "expectation") {
    Json j{{"density_per_um2", 1}, {"expectation", true}};
    try {
      return parseLabeling(JsonNode(j, "probe", "labeling")).expectation;
    } catch (const std::exception&) {
      return false;
    }
  }
  if (kind == "engine") {
    try {
      makeEngine(what, "cpu");
      return true;
    } catch (const std::exception&) {
      return false;
    }
  }
  throw Error("unknown lesson feature \"" + feature +
              "\" (kinds: geometry:, psf:, camera:, labeling:volume, labeling:expectation, engine:)");
}

std::vector<std::string> lessonTextPlaceholders(const std::string& text) {
  std::vector<std::string> names;
  for (size_t p = text.find('{'); p != std::string::npos; p = text.find('{', p + 1)) {
    size_t e = text.find('}', p);
    if (e == std::string::npos) break;
    std::string inner = text.substr(p + 1, e - p - 1);
    names.push_back(inner.substr(0, inner.find(':')));
  }
  return names;
}

std::string fillLessonText(const std::string& text, const std::map<std::string, double>& values) {
  std::string out;
  size_t pos = 0;
  for (size_t p = text.find('{'); p != std::string::npos; p = text.find('{', pos)) {
    size_t e = text.find('}', p);
    if (e == std::string::npos) break;
    out += text.substr(pos, p - pos);
    std::string inner = text.substr(p + 1, e - p - 1), name = inner.substr(0, inner.find(':'));
    auto it = values.find(name);
    if (it == values.end()) throw Error("lesson text: {" + name + "} names no measured value");
    char buf[64];
    if (inner.size() > name.size()) {
      int decimals = std::atoi(inner.c_str() + name.size() + 1);
      std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 9), it->second);
    } else if (std::isfinite(it->second) && std::fabs(it->second) < 1e7 && it->second == std::round(it->second)) {
      std::snprintf(buf, sizeof buf, "%.0f", it->second);  // counts read as integers
    } else if (std::isfinite(it->second) && it->second != 0 && std::fabs(it->second) >= 1e-4 &&
               std::fabs(it->second) < 1e7) {
      // Three significant digits without exponent notation.
      int decimals = std::max(0, 2 - static_cast<int>(std::floor(std::log10(std::fabs(it->second)))));
      std::snprintf(buf, sizeof buf, "%.*f", decimals, it->second);
    } else {
      std::snprintf(buf, sizeof buf, "%.3g", it->second);
    }
    out += buf;
    pos = e + 1;
  }
  return out + text.substr(pos);
}

Lesson parseLesson(const Json& json, const std::string& file, const std::string& baseDir) {
  using namespace lesson_detail;
  JsonNode root(json, file, "");
  root.requireObject({"title", "goal", "scene", "scene_file", "requires", "steps"});
  Lesson L;
  L.file = file;
  L.baseDir = baseDir;
  std::string stem = file.substr(file.find_last_of('/') == std::string::npos ? 0 : file.find_last_of('/') + 1);
  L.name = stem.size() > 5 && stem.substr(stem.size() - 5) == ".json" ? stem.substr(0, stem.size() - 5) : stem;
  L.title = root["title"].string();
  L.goal = root["goal"].string();
  if (root.has("scene") == root.has("scene_file")) root.fail("give exactly one of scene or scene_file");
  if (root.has("scene")) {
    if (!root["scene"].value().is_object()) root["scene"].expected("an object (a scene, docs/scene-format.md)");
    L.sceneJson = root["scene"].value();
  } else {
    std::string sf = root["scene_file"].string();
    std::string path = !sf.empty() && sf[0] == '/' ? sf : baseDir + "/" + sf;
    L.sceneJson = readJsonFile(path);
    L.baseDir = dirOf(path);
  }
  if (root.has("requires")) L.requiredFeatures = stringList(root["requires"]);
  for (const auto& f : L.requiredFeatures) lessonFeatureAvailable(f);  // throws on an unknown kind
  JsonNode steps = root["steps"];
  steps.requireArray();
  if (steps.size() == 0) steps.fail("a lesson needs at least one step");
  std::set<std::string> defined;
  auto needDefined = [&](const JsonNode& at, const std::string& name) {
    if (!defined.count(name)) at.fail("\"" + name + "\" is not measured by this or an earlier step");
  };
  for (size_t k = 0; k < steps.size(); ++k) {
    JsonNode s = steps[k];
    s.requireObject({"title", "text", "question", "reveal", "set", "requires", "measure", "expect", "task", "choices",
                     "answer", "answer_number", "answer_text", "because"});
    LessonStep st;
    st.title = s.string("title", "");
    st.text = s["text"].string();
    st.question = s.string("question", "");
    st.reveal = s.string("reveal", "");
    if (s.has("reveal") && !s.has("question")) s["reveal"].fail("a reveal needs a question");
    if (s.has("set")) {
      validateSet(s["set"]);
      st.set = s["set"].value();
    }
    if (s.has("requires")) st.requiredFeatures = stringList(s["requires"]);
    for (const auto& f : st.requiredFeatures) lessonFeatureAvailable(f);
    if (s.has("measure")) {
      JsonNode ms = s["measure"];
      ms.requireArray();
      for (size_t i = 0; i < ms.size(); ++i) {
        LessonMeasure m = parseMeasure(ms[i]);
        if (m.type == "ratio") {
          needDefined(ms[i]["of"], m.params["of"]);
          needDefined(ms[i]["to"], m.params["to"]);
        }
        if (m.type == "difference") {
          needDefined(ms[i]["of"], m.params["of"]);
          needDefined(ms[i]["minus"], m.params["minus"]);
        }
        if (m.type == "sweep" && m.params.contains("level")) {
          const Json& level = m.params["level"];
          if (level.is_string())
            needDefined(ms[i]["level"], level.get<std::string>());
          else if (!level.is_number())
            ms[i]["level"].expected("a number or the name of an earlier value");
        }
        for (const auto& o : measureOutputs(m)) {
          if (defined.count(o)) ms[i]["name"].fail("the value \"" + o + "\" is measured twice");
          defined.insert(o);
        }
        st.measures.push_back(std::move(m));
      }
    }
    if (s.has("expect")) {
      JsonNode es = s["expect"];
      es.requireArray();
      for (size_t i = 0; i < es.size(); ++i) {
        LessonExpect e = parseExpect(es[i]);
        needDefined(es[i]["value"], e.value);
        if (!e.lessThan.empty()) needDefined(es[i]["less_than"], e.lessThan);
        if (!e.greaterThan.empty()) needDefined(es[i]["greater_than"], e.greaterThan);
        st.expects.push_back(std::move(e));
      }
    }
    if (s.has("task")) st.task = parseTask(s["task"], needDefined);
    st.answer = parseAnswer(s, needDefined);
    for (const char* key : {"text", "question", "reveal"})
      if (s.has(key))
        for (const auto& name : lessonTextPlaceholders(s[key].string())) needDefined(s[key], name);
    L.steps.push_back(std::move(st));
  }
  // Build every step's scene now, so a bad change fails at load time; a scene may
  // only fail to build when a feature that its lesson or steps require is missing.
  std::vector<std::string> needed = L.requiredFeatures;
  for (size_t k = 0; k < L.steps.size(); ++k) {
    needed.insert(needed.end(), L.steps[k].requiredFeatures.begin(), L.steps[k].requiredFeatures.end());
    try {
      LessonState st = lessonStateAt(L, k);
      if (const auto& t = L.steps[k].task) {  // the task's solution applies too
        applySet(st, JsonNode(t->solutionSet, L.file, t->path + ".solution.set"));
        taskStudentState(L, st, t->stack);
      }
    } catch (const Error&) {
      bool missing = false;
      for (const auto& f : needed) missing = missing || !lessonFeatureAvailable(f);
      if (!missing) throw;
    }
  }
  return L;
}

LessonState lessonStateAt(const Lesson& L, size_t step) {
  LessonState st;
  st.sceneJson = L.sceneJson;
  for (size_t k = 0; k <= step && k < L.steps.size(); ++k)
    lesson_detail::applySet(st, JsonNode(L.steps[k].set, L.file, "steps[" + std::to_string(k) + "].set"));
  st.scene = parseScene(st.sceneJson, L.file + " (scene at steps[" + std::to_string(step) + "])", L.baseDir);
  scaleDensity(st.scene, st.densityScale);
  return st;
}

Json lessonStepSceneJson(const LessonState& st) {
  Json j = st.sceneJson;
  if (st.densityScale != 1 && j.contains("specimens"))
    for (auto& sp : j["specimens"]) {
      if (!sp.contains("labeling")) sp["labeling"] = Json{{"density_per_um2", 1000}};
      Json& l = sp["labeling"];
      for (const char* k : {"density_per_um2", "density_per_um3"})
        if (l.contains(k)) l[k] = l[k].get<double>() * st.densityScale;
      if (l.contains("count"))
        l["count"] = static_cast<long long>(std::llround(l["count"].get<double>() * st.densityScale));
    }
  return j;
}

Lesson loadLesson(const std::string& pathOrName, const std::string& lessonsDir) {
  std::string path = pathOrName;
  if (path.size() < 5 || path.substr(path.size() - 5) != ".json") {
    if (lessonsDir.empty())
      throw Error("lesson '" + pathOrName + "': no lessons folder found (set FLUOROSIM_LESSONS_DIR)");
    path = lessonsDir + "/" + pathOrName + ".json";
    if (access(path.c_str(), R_OK) != 0) {
      std::string known;
      for (const auto& n : listLessons(lessonsDir)) known += (known.empty() ? "" : ", ") + n;
      throw Error("unknown lesson '" + pathOrName + "' (lessons in " + lessonsDir + ": " + known + ")");
    }
  }
  return parseLesson(readJsonFile(path), path, dirOf(path));
}

std::vector<std::string> listLessons(const std::string& dir) {
  std::vector<std::string> names;
  DIR* d = opendir(dir.c_str());
  if (!d) throw Error(dir + ": cannot open the lessons folder");
  while (dirent* e = readdir(d)) {
    std::string n = e->d_name;
    if (n.size() > 5 && n.substr(n.size() - 5) == ".json" && n[0] != '.') names.push_back(n.substr(0, n.size() - 5));
  }
  closedir(d);
  std::sort(names.begin(), names.end());
  return names;
}

std::string findLessonsDir() {
  if (const char* env = std::getenv("FLUOROSIM_LESSONS_DIR"))
    if (*env) return env;
  // A folder named lessons that holds lessons (a build tree has a lessons/ of build files too).
  auto holdsLessons = [](const std::string& dir) { return isDir(dir) && !listLessons(dir).empty(); };
  if (holdsLessons("lessons")) return "lessons";
  char buf[4096];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  std::string dir = dirOf(std::string(buf, static_cast<size_t>(n)));
  for (int up = 0; up < 6 && dir.size() > 1; ++up) {
    if (holdsLessons(dir + "/lessons")) return dir + "/lessons";
    dir = dirOf(dir);
  }
  return "";
}

}  // namespace fluorosim
