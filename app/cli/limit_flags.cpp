// The resource-limit flags of fluorosim-cli: --max-triangles and friends, one per
// key of a scene's "limits" object (underscores become dashes).
#include <climits>

#include "app/cli/args.h"

namespace fluorosim {

namespace {
// "--max-image-pixels" for "max_image_pixels".
std::string flagOf(const std::string& key) {
  std::string f = "--" + key;
  std::replace(f.begin(), f.end(), '_', '-');
  return f;
}
}  // namespace

const std::vector<std::string>& limitFlagNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const char* key : resourceLimitKeys()) out.push_back(flagOf(key));
    return out;
  }();
  return names;
}

void applyLimitFlags(const Args& a, ResourceLimits& limits) {
  for (const char* key : resourceLimitKeys()) {
    std::string flag = flagOf(key);
    if (a.has(flag))
      *resourceLimitField(limits, key) = static_cast<uint64_t>(toInteger(flag, a.get(flag), 1, LLONG_MAX));
  }
}

ResourceLimits limitsWithFlags(const Args& a, const ResourceLimits& base) {
  ResourceLimits out = base;
  applyLimitFlags(a, out);
  return out;
}

std::string limitFlagsHelp() {
  std::string line = "  resource limits, N >= 1 each, over the scene's \"limits\" (docs/scene-format.md):";
  for (const auto& f : limitFlagNames()) line += " " + f + " N";
  return line + "\n";
}

}  // namespace fluorosim
