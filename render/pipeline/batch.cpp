#include "render/pipeline/batch.h"

#include <cmath>
#include <cstdio>

#include "render/base/error.h"

namespace fluorosim {

namespace {
std::string dirOf(const std::string& path) {
  auto s = path.find_last_of('/');
  return s == std::string::npos ? "." : path.substr(0, s);
}

std::string resolve(const std::string& dir, const std::string& f) {
  return (f.empty() || f[0] == '/') ? f : dir + "/" + f;
}

void loadSceneInto(const JsonNode& node, const std::string& manifestDir, BatchItem& item, const ResourceLimits& base) {
  if (node.value().is_string()) {
    item.sceneFile = resolve(manifestDir, node.string());
    item.sceneJson = readJsonFile(item.sceneFile);
    item.sceneBaseDir = dirOf(item.sceneFile);
  } else if (node.value().is_object()) {
    item.sceneFile = node.file();
    item.sceneJson = node.value();
    item.sceneBaseDir = manifestDir;
  } else {
    node.expected("a scene file name or an inline scene object");
  }
  // Validate now so a bad scene fails before any rendering.
  parseScene(item.sceneJson, item.sceneFile, item.sceneBaseDir, base);
}

void readItemKeys(const JsonNode& n, BatchItem& item) {
  if (n.has("seed")) {
    long long s = n["seed"].integer();
    if (s < 0) n["seed"].expected("a seed >= 0");
    item.haveSeed = true;
    item.seed = static_cast<uint64_t>(s);
  }
  if (n.has("density_scale")) item.densityScale = n["density_scale"].nonNegative();
  if (n.has("frame")) {
    long long f = n["frame"].integer();
    if (f < 0 || f > 0xFFFFFFFFll) n["frame"].expected("a frame from 0 to 4294967295");
    item.haveFrame = true;
    item.frame = static_cast<uint32_t>(f);
  }
}

bool validName(const std::string& s) {
  if (s.empty() || s.size() > 200 || s[0] == '.') return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  return true;
}
}  // namespace

BatchManifest loadBatchManifest(const std::string& path, const ResourceLimits& limits) {
  Json j = readJsonFile(path);
  JsonNode root(j, path, "");
  root.requireObject({"scene", "items", "sweep", "algorithm", "backend", "format", "noise"});
  BatchManifest m;
  m.file = path;
  std::string dir = dirOf(path);
  m.algorithm = root.string("algorithm", m.algorithm);
  m.backend = root.string("backend", m.backend);
  if (root.has("format")) m.format = root["format"].oneOf({"tiff", "tiff16"});
  m.noise = root.boolean("noise", true);
  BatchItem base;
  bool haveBase = root.has("scene");
  if (haveBase) loadSceneInto(root["scene"], dir, base, limits);
  if (root.has("items")) {
    JsonNode items = root["items"];
    items.requireArray();
    for (size_t i = 0; i < items.size(); ++i) {
      JsonNode n = items[i];
      n.requireObject({"name", "scene", "seed", "density_scale", "frame"});
      BatchItem it = base;
      if (n.has("scene"))
        loadSceneInto(n["scene"], dir, it, limits);
      else if (!haveBase)
        n.fail("no scene: give items[i].scene or a top-level scene");
      readItemKeys(n, it);
      it.name = n.string("name", "");
      m.items.push_back(it);
    }
  }
  if (root.has("sweep")) {
    JsonNode sw = root["sweep"];
    sw.requireObject({"seeds", "density_scale", "frames"});
    if (!haveBase) sw.fail("a sweep needs a top-level scene");
    std::vector<Json> seeds{Json()}, scales{Json()}, frames{Json()};
    auto list = [&](const char* key, std::vector<Json>& out) {
      if (!sw.has(key)) return;
      JsonNode l = sw[key];
      l.requireArray();
      if (l.size() == 0) l.expected("a non-empty array");
      out.clear();
      for (size_t i = 0; i < l.size(); ++i) out.push_back(l.value()[i]);
    };
    list("seeds", seeds);
    list("density_scale", scales);
    list("frames", frames);
    if (seeds.size() * scales.size() * frames.size() > 10000000) sw.fail("more than 10 million items");
    for (const auto& s : seeds)
      for (const auto& d : scales)
        for (const auto& f : frames) {
          Json item = Json::object();
          if (!s.is_null()) item["seed"] = s;
          if (!d.is_null()) item["density_scale"] = d;
          if (!f.is_null()) item["frame"] = f;
          BatchItem it = base;
          readItemKeys(JsonNode(item, path, "sweep(item " + std::to_string(m.items.size()) + ")"), it);
          m.items.push_back(it);
        }
  }
  if (m.items.empty()) {
    if (!haveBase) root.fail("the manifest has no scene and no items");
    m.items.push_back(base);
  }
  for (size_t i = 0; i < m.items.size(); ++i) {
    m.items[i].index = i;
    if (m.items[i].name.empty()) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "item_%06zu", i);
      m.items[i].name = buf;
    } else if (!validName(m.items[i].name)) {
      fail(path, "items[" + std::to_string(i) + "].name", "use letters, digits, '-', '_' and '.' only");
    }
    for (size_t k = 0; k < i; ++k)
      if (m.items[k].name == m.items[i].name)
        fail(path, "items[" + std::to_string(i) + "].name", "duplicate item name '" + m.items[i].name + "'");
  }
  return m;
}

Scene batchItemScene(const BatchItem& item, const std::string&, const ResourceLimits& base) {
  Scene s = parseScene(item.sceneJson, item.sceneFile, item.sceneBaseDir, base);
  if (item.haveSeed) s.seed = item.seed;
  if (item.haveFrame) s.camera.frame = item.frame;
  scaleDensity(s, item.densityScale);
  return s;
}

std::vector<BatchItem> shardItems(const std::vector<BatchItem>& items, size_t i, size_t n) {
  std::vector<BatchItem> out;
  for (const auto& it : items)
    if (it.index % n == i) out.push_back(it);
  return out;
}

}  // namespace fluorosim
