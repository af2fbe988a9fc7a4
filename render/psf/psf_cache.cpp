#include "render/psf/psf_cache.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/io/atomic_file.h"

namespace fluorosim {

namespace {

// Bump when the generated values change for the same parameters.
constexpr const char* kGeneratorVersion = "fluorosim-psf-3";  // 3: 8 rad pupil panels, BLAS products
constexpr const char* kMagic = "FLUOROSIM-PSF-CACHE 1\n";

uint64_t fnv1a(const char* p, size_t n, uint64_t h = 1469598103934665603ull) {
  for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(p[i])) * 1099511628211ull;
  return h;
}

void appendOptics(std::ostringstream& o, const PsfSpec& s) {
  o << psfModelName(s.model) << " na=" << s.na << " wl=" << s.wavelengthNm << " ni=" << s.ni << " ni0=" << s.ni0
    << " ns=" << s.ns << " ng=" << s.ng << " ng0=" << s.ng0 << " tg=" << s.tgUm << " tg0=" << s.tg0Um
    << " ti0=" << s.ti0Um << " depth=" << s.depthUm;
  // Depth variance (absent from the key otherwise, so depth-invariant keys stay as they were).
  // dv2: rows above the coverslip held at depth -0.25 um (psf_model.cpp, depthAtOffset).
  if (rowsVaryInDepth(s)) o << " dv2-coverslip=" << coverslipZ(s) << " dv-focus=" << s.planeFocusUm;
}

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <class T>
bool get(const std::string& in, size_t& at, T& v) {
  if (in.size() < at + sizeof(T)) return false;
  std::memcpy(&v, in.data() + at, sizeof(T));
  at += sizeof(T);
  return true;
}

bool decode(const std::string& bytes, const std::string& key, Psf& psf) {
  size_t at = 0, magic = std::strlen(kMagic);
  if (bytes.compare(0, magic, kMagic) != 0) return false;
  at = magic;
  uint32_t keyLen = 0;
  if (!get(bytes, at, keyLen) || keyLen != key.size() || bytes.compare(at, keyLen, key) != 0) return false;
  at += keyLen;
  int32_t n[3];
  double d[6];
  for (auto& v : n)
    if (!get(bytes, at, v) || v < 1 || v > 4096) return false;
  for (auto& v : d)
    if (!get(bytes, at, v) || !std::isfinite(v)) return false;
  size_t count = static_cast<size_t>(n[0]) * n[1] * n[2];
  if (bytes.size() != at + count * sizeof(float) + sizeof(uint64_t)) return false;
  uint64_t sum = 0;
  size_t end = at + count * sizeof(float);
  std::memcpy(&sum, bytes.data() + end, sizeof(sum));
  if (sum != fnv1a(bytes.data(), end)) return false;
  psf.resize(n[0], n[1], n[2], d[0], d[1], d[2]);
  psf.cx = d[3], psf.cy = d[4], psf.cz = d[5];
  std::memcpy(psf.data.data(), bytes.data() + at, count * sizeof(float));
  for (float v : psf.data)
    if (!std::isfinite(v)) return false;
  return true;
}

std::string encode(const std::string& key, const Psf& psf) {
  std::string out = kMagic;
  put(out, static_cast<uint32_t>(key.size()));
  out += key;
  for (int v : {psf.nx, psf.ny, psf.nz}) put(out, static_cast<int32_t>(v));
  for (double v : {psf.dxUm, psf.dyUm, psf.dzUm, psf.cx, psf.cy, psf.cz}) put(out, v);
  out.append(reinterpret_cast<const char*>(psf.data.data()), psf.data.size() * sizeof(float));
  put(out, fnv1a(out.data(), out.size()));
  return out;
}

}  // namespace

std::string psfCacheDir() {
  const char* own = std::getenv("FLUOROSIM_CACHE_DIR");
  if (own && *own) return std::string(own) == "off" ? "" : own;
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg && *xdg) return std::string(xdg) + "/fluorosim";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::string(home) + "/.cache/fluorosim";
  return "";
}

std::string psfCacheKey(const PsfSpec& s) {
  std::ostringstream o;
  o.precision(17);
  o << kGeneratorVersion << " ";
  appendOptics(o, s);
  o << " size=" << s.size[0] << "," << s.size[1] << "," << s.size[2] << " voxel=" << s.voxelUm[0] << "," << s.voxelUm[1]
    << "," << s.voxelUm[2] << " normalize=" << s.normalize;
  if (s.model == PsfModel::Confocal) {
    o << " pinhole=" << s.pinholeAu << " emission=[";
    appendOptics(o, confocalEmissionSpec(s));
    o << "] excitation=[";
    appendOptics(o, confocalExcitationSpec(s));
    o << "]";
  }
  return o.str();
}

std::string psfCachePath(const PsfSpec& spec, const std::string& dir) {
  std::string key = psfCacheKey(spec);
  char name[40];
  std::snprintf(name, sizeof name, "psf-%016llx.bin", static_cast<unsigned long long>(fnv1a(key.data(), key.size())));
  return dir + "/" + name;
}

Psf cachedPsf(const PsfSpec& spec, const std::string& dir, bool* hit) {
  if (hit) *hit = false;
  if (dir.empty()) return generatePsf(spec);
  const std::string key = psfCacheKey(spec), path = psfCachePath(spec, dir);
  {
    std::ifstream in(path, std::ios::binary);
    if (in) {
      std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      Psf psf;
      if (decode(bytes, key, psf)) {
        if (hit) *hit = true;
        return psf;
      }
    }
  }
  Psf psf = generatePsf(spec);
  try {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    writeFileAtomically(path, encode(key, psf));
  } catch (const std::exception&) {
    // The cache is an optimisation: an unwritable folder must not fail the render.
  }
  return psf;
}

}  // namespace fluorosim
