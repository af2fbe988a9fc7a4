#include "render/cpu/fftw_util.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "render/base/error.h"

namespace fluorosim {

namespace {

// FFTW's planner is not thread-safe: every plan is made under this lock, once per size.
std::mutex& planMutex() {
  static std::mutex m;
  return m;
}

std::string wisdomPath() {
  if (const char* p = std::getenv("FLUOROSIM_FFTW_WISDOM")) return p;
  if (const char* x = std::getenv("XDG_CACHE_HOME")) return std::string(x) + "/fluorosim-fftwf.wisdom";
  if (const char* h = std::getenv("HOME")) return std::string(h) + "/.cache/fluorosim-fftwf.wisdom";
  return "";
}

unsigned plannerFlags() {
  const char* e = std::getenv("FLUOROSIM_FFTW_PLANNER");
  return e && std::string(e) == "estimate" ? FFTW_ESTIMATE : FFTW_MEASURE;
}

}  // namespace

Plans plansFor(int nx, int ny) {
  // Never destroyed: plans live for the whole process (and stay reachable, so LeakSanitizer is quiet).
  static auto& cache = *new std::map<std::pair<int, int>, Plans>;
  static bool wisdomRead = false;
  std::lock_guard<std::mutex> lock(planMutex());
  auto it = cache.find({nx, ny});
  if (it != cache.end()) return it->second;
  std::string path = wisdomPath();
  if (!wisdomRead) {
    wisdomRead = true;
    if (!path.empty()) fftwf_import_wisdom_from_filename(path.c_str());
  }
  fftwf_set_timelimit(5.0);
  FloatBuf r(static_cast<size_t>(nx) * ny);
  ComplexBuf c(static_cast<size_t>(nx / 2 + 1) * ny);
  Plans p;
  p.r2c = fftwf_plan_dft_r2c_2d(ny, nx, r.p, c.p, plannerFlags());
  p.c2r = fftwf_plan_dft_c2r_2d(ny, nx, c.p, r.p, plannerFlags());
  if (!p.r2c || !p.c2r) throw Error("render: FFTW could not plan a " + std::to_string(nx) + "x" + std::to_string(ny) + " transform");
  if (!path.empty()) {
    std::string tmp = path + ".tmp" + std::to_string(reinterpret_cast<uintptr_t>(&p));
    if (fftwf_export_wisdom_to_filename(tmp.c_str())) std::rename(tmp.c_str(), path.c_str());
    else std::remove(tmp.c_str());
  }
  cache[{nx, ny}] = p;
  return p;
}

}  // namespace fluorosim
