#include "app/gui/schema_probe.h"

#include "render/camera/camera.h"
#include "render/psf/psf_model.h"
#include "sampling/geometry.h"
#include "sampling/labeling.h"

namespace fluorosim::app {

namespace {
const char* kProbeKey = "__fluorosim_probe__";

std::vector<std::string> splitList(const std::string& s, bool quoted) {
  std::vector<std::string> out;
  size_t p = 0;
  while (p < s.size()) {
    size_t c = s.find(',', p);
    std::string item = s.substr(p, c == std::string::npos ? std::string::npos : c - p);
    while (!item.empty() && item.front() == ' ') item.erase(0, 1);
    while (!item.empty() && item.back() == ' ') item.pop_back();
    if (quoted) {
      if (item.size() < 2 || item.front() != '"' || item.back() != '"') return {};
      item = item.substr(1, item.size() - 2);
    }
    if (!item.empty()) out.push_back(item);
    if (c == std::string::npos) break;
    p = c + 1;
  }
  return out;
}
}  // namespace

ObjectParser geometryParser() {
  return [](const Json& j) { parseGeometry(JsonNode(j, "geometry", ""), "."); };
}
ObjectParser psfParser() {
  return [](const Json& j) { parsePsfSpec(JsonNode(j, "psf", ""), "."); };
}
ObjectParser cameraParser() {
  return [](const Json& j) { parseCameraSpec(JsonNode(j, "camera", "")); };
}
ObjectParser labelingParser() {
  return [](const Json& j) { parseLabeling(JsonNode(j, "labeling", "")); };
}

std::string parseError(const ObjectParser& parse, const Json& obj) {
  try {
    parse(obj);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> probeKeys(const ObjectParser& parse, const Json& obj) {
  Json j = obj.is_object() ? obj : Json::object();
  j[kProbeKey] = 0;
  std::string msg = parseError(parse, j);
  const std::string marker = "known keys here: ";
  size_t p = msg.find(marker);
  if (p == std::string::npos || msg.find(kProbeKey) == std::string::npos) return {};
  size_t e = msg.find(')', p);
  return splitList(msg.substr(p + marker.size(), e == std::string::npos ? std::string::npos : e - p - marker.size()), false);
}

std::vector<std::string> probeChoices(const ObjectParser& parse, const Json& obj, const std::string& key) {
  Json j = obj.is_object() ? obj : Json::object();
  j[key] = "\x01";
  std::string msg = parseError(parse, j);
  const std::string marker = "one of ";
  size_t p = msg.find(marker);
  if (p == std::string::npos || msg.find(key) == std::string::npos) return {};
  std::string rest = msg.substr(p + marker.size());
  // The list ends where the quoted items end (", got ..." may follow).
  size_t got = rest.find(", got");
  if (got != std::string::npos) rest = rest.substr(0, got);
  return splitList(rest, true);
}

}  // namespace fluorosim::app
