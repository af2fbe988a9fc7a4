#pragma once
// Argument parsing shared by the fluorosim-cli verbs, and the per-module flag
// groups (PSF, camera) that several verbs accept.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/base/limits.h"
#include "render/camera/camera.h"
#include "render/psf/psf_model.h"

namespace fluorosim {

// A usage error: printed with the verb's help, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A flag table: name -> takes a value.
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;                // the last value of each valued flag
  std::map<std::string, std::vector<std::string>> repeated;  // every value, for flags that may repeat
  std::map<std::string, bool> switches;
  bool has(const std::string& k) const { return values.count(k) || switches.count(k); }
  std::string get(const std::string& k, const std::string& def = "") const {
    auto it = values.find(k);
    return it == values.end() ? def : it->second;
  }
  std::vector<std::string> getAll(const std::string& k) const {
    auto it = repeated.find(k);
    return it == repeated.end() ? std::vector<std::string>{} : it->second;
  }
};

inline Args parseArgs(int argc, char** argv, int first, const std::vector<std::string>& valued,
               const std::vector<std::string>& flags) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s.size() > 1 && s[0] == '-' && !(std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.')) {
      std::string v;
      auto eq = s.find('=');
      if (eq != std::string::npos) { v = s.substr(eq + 1); s = s.substr(0, eq); }
      if (std::find(flags.begin(), flags.end(), s) != flags.end()) {
        if (eq != std::string::npos) throw UsageError("option " + s + " takes no value");
        a.switches[s] = true;
      } else if (std::find(valued.begin(), valued.end(), s) != valued.end()) {
        if (eq == std::string::npos) {
          if (i + 1 >= argc) throw UsageError("option " + s + " needs a value");
          v = argv[++i];
        }
        a.values[s] = v;
        a.repeated[s].push_back(v);
      } else {
        throw UsageError("unknown option " + s);
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

inline double toNumber(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(d)) throw UsageError(flag + ": '" + v + "' is not a number");
  return d;
}

inline long long toInteger(const std::string& flag, const std::string& v, long long lo, long long hi) {
  char* end = nullptr;
  long long d = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || d < lo || d > hi)
    throw UsageError(flag + ": '" + v + "' is not an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
  return d;
}

inline std::vector<double> toList(const std::string& flag, const std::string& v, char sep, size_t count) {
  std::vector<double> out;
  std::stringstream ss(v);
  std::string cell;
  while (std::getline(ss, cell, sep)) out.push_back(toNumber(flag, cell));
  if (out.size() != count)
    throw UsageError(flag + ": expected " + std::to_string(count) + " numbers separated by '" + std::string(1, sep) + "'");
  return out;
}


// PSF flags (--model, --na, ...): names that take a value, and applying them.
const std::vector<std::string>& psfFlagNames();
void applyPsfFlags(const Args& a, PsfSpec& psf);

// Camera flags (--camera, --photons-per-fluorophore, ...).
const std::vector<std::string>& cameraFlagNames();
void applyCameraFlags(const Args& a, CameraSpec& camera);

// Resource-limit flags (--max-triangles N, --max-fluorophores N, --max-image-pixels N, --max-psf-voxels N,
// --max-stack-planes N, --max-image-stack-bytes N; app/cli/limit_flags.cpp): names that take a value, applying
// them over limits (a scene's "limits" or those in force), and the help line that lists them.
const std::vector<std::string>& limitFlagNames();
void applyLimitFlags(const Args& a, ResourceLimits& limits);
ResourceLimits limitsWithFlags(const Args& a, const ResourceLimits& base);
std::string limitFlagsHelp();

}  // namespace fluorosim
