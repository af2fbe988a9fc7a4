// PSF preparation for one scene: lateral resampling, axial and lateral crops.
#include "render/psf/psf_crop.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "render/base/error.h"

namespace fluorosim {

void axialReach(const Psf& psf, double zMinUm, double zMaxUm, double focalMinUm, double focalMaxUm, int& k0, int& k1) {
  double uMin = (focalMinUm - zMaxUm) / psf.dzUm + psf.cz, uMax = (focalMaxUm - zMinUm) / psf.dzUm + psf.cz;
  k0 = 0;
  k1 = -1;
  if (!(uMax >= 0) || !(uMin <= psf.nz - 1)) return;
  k0 = static_cast<int>(std::max(0.0, std::floor(uMin) - 1));
  k1 = static_cast<int>(std::min(psf.nz - 1.0, std::floor(uMax) + 2));
}

PsfBox lateralCrop(const Psf& psf, int k0, int k1, double keepEnergy) {
  PsfBox box{0, psf.nx - 1, 0, psf.ny - 1, k0, k1};
  if (k1 < k0) return box;
  const int ns = k1 - k0 + 1;
  std::vector<double> total(ns, 0.0), kept;
  for (int s = 0; s < ns; ++s)
    for (int j = 0; j < psf.ny; ++j)
      for (int i = 0; i < psf.nx; ++i) total[s] += std::fabs(psf.at(i, j, k0 + s));
  kept = total;
  const bool exact = keepEnergy >= 1.0;
  std::vector<double> line(ns);
  // Energy of one edge line (0: left column, 1: right, 2: top row, 3: bottom) of the window, per slice.
  auto edge = [&](int e) {
    for (int s = 0; s < ns; ++s) {
      double sum = 0;
      int k = k0 + s;
      if (e < 2) {
        int i = e == 0 ? box.i0 : box.i1;
        for (int j = box.j0; j <= box.j1; ++j) sum += std::fabs(psf.at(i, j, k));
      } else {
        int j = e == 2 ? box.j0 : box.j1;
        for (int i = box.i0; i <= box.i1; ++i) sum += std::fabs(psf.at(i, j, k));
      }
      line[s] = sum;
    }
  };
  for (;;) {
    int best = -1;
    double bestCost = 0;
    std::vector<double> bestLine;
    for (int e = 0; e < 4; ++e) {
      if ((e < 2 && box.i0 >= box.i1) || (e >= 2 && box.j0 >= box.j1)) continue;
      edge(e);
      bool allowed = true;
      double cost = 0;
      for (int s = 0; s < ns && allowed; ++s) {
        if (exact) {
          allowed = line[s] == 0;
        } else if (total[s] > 0) {
          allowed = kept[s] - line[s] >= keepEnergy * total[s];
          cost = std::max(cost, line[s] / total[s]);
        }
      }
      if (allowed && (best < 0 || cost < bestCost)) {
        best = e;
        bestCost = cost;
        bestLine = line;
      }
    }
    if (best < 0) break;
    for (int s = 0; s < ns; ++s) kept[s] -= bestLine[s];
    if (best == 0) ++box.i0;
    else if (best == 1) --box.i1;
    else if (best == 2) ++box.j0;
    else --box.j1;
  }
  // All-zero slices leave a single voxel: then nothing reaches the image.
  bool anyEnergy = false;
  for (double t : total) anyEnergy |= t > 0;
  if (!anyEnergy) return PsfBox{0, -1, 0, -1, k0, k1};
  box.i0 = std::max(0, box.i0 - 1);
  box.i1 = std::min(psf.nx - 1, box.i1 + 1);
  box.j0 = std::max(0, box.j0 - 1);
  box.j1 = std::min(psf.ny - 1, box.j1 + 1);
  return box;
}

Psf cropPsf(const Psf& psf, const PsfBox& b, bool zeroRing) {
  Psf out;
  out.resize(b.i1 - b.i0 + 1, b.j1 - b.j0 + 1, b.k1 - b.k0 + 1, psf.dxUm, psf.dyUm, psf.dzUm);
  out.cx = psf.cx - b.i0;
  out.cy = psf.cy - b.j0;
  out.cz = psf.cz - b.k0;
  for (int k = 0; k < out.nz; ++k)
    for (int j = 0; j < out.ny; ++j)
      std::memcpy(&out.at(0, j, k), &psf.data[(static_cast<size_t>(b.k0 + k) * psf.ny + b.j0 + j) * psf.nx + b.i0], sizeof(float) * out.nx);
  if (zeroRing)
    for (int k = 0; k < out.nz; ++k)
      for (int j = 0; j < out.ny; ++j)
        for (int i = 0; i < out.nx; ++i)
          if (i == 0 || j == 0 || i == out.nx - 1 || j == out.ny - 1) out.at(i, j, k) = 0;
  return out;
}

Psf resamplePsfLaterally(const Psf& psf, double pixelUm) {
  auto side = [&](double reachUm) { return static_cast<int>(std::ceil(reachUm / pixelUm - 1e-9)) + 1; };
  int left = side(psf.cx * psf.dxUm), right = side((psf.nx - 1 - psf.cx) * psf.dxUm);
  int top = side(psf.cy * psf.dyUm), bottom = side((psf.ny - 1 - psf.cy) * psf.dyUm);
  if (left + right + 1 > 8192 || top + bottom + 1 > 8192)
    throw Error("render: resampling the PSF onto " + std::to_string(pixelUm) + " um pixels needs over 8192 voxels a side");
  Psf out;
  out.resize(left + right + 1, top + bottom + 1, psf.nz, pixelUm, pixelUm, psf.dzUm);
  out.cx = left;
  out.cy = top;
  out.cz = psf.cz;
  for (int k = 0; k < psf.nz; ++k) {
    double oz = (k - psf.cz) * psf.dzUm;
    for (int j = 0; j < out.ny; ++j)
      for (int i = 0; i < out.nx; ++i)
        out.at(i, j, k) = static_cast<float>(psf.sample((i - out.cx) * pixelUm, (j - out.cy) * pixelUm, oz));
  }
  return out;
}

namespace {
uint64_t mix(uint64_t h, uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  return h * 0xff51afd7ed558ccdull;
}
uint64_t bitsOf(double d) {
  uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}
}  // namespace

uint64_t psfFingerprint(const Psf& psf) {
  uint64_t h = 0x84222325cbf29ce4ull;
  for (double v : {double(psf.nx), double(psf.ny), double(psf.nz), psf.dxUm, psf.dyUm, psf.dzUm, psf.cx, psf.cy, psf.cz})
    h = mix(h, bitsOf(v));
  // Four independent lanes over the data words, then folded.
  uint64_t lane[4] = {1, 2, 3, 4};
  const size_t n = psf.data.size();
  std::vector<uint32_t> words(psf.data.size());
  if (n) std::memcpy(words.data(), psf.data.data(), n * sizeof(float));
  size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (int l = 0; l < 4; ++l) lane[l] = (lane[l] ^ words[i + l]) * 0x100000001b3ull;
  for (; i < n; ++i) lane[0] = (lane[0] ^ words[i]) * 0x100000001b3ull;
  for (uint64_t l : lane) h = mix(h, l);
  return h;
}

bool psfMatchesPixel(const Psf& psf, double pixelUm) {
  return std::fabs(psf.dxUm - pixelUm) <= 1e-6 * pixelUm && std::fabs(psf.dyUm - pixelUm) <= 1e-6 * pixelUm;
}

namespace {
// The last few lateral resamplings, keyed by (PSF fingerprint, pixel).
std::shared_ptr<const Psf> cachedResample(const Psf& psf, uint64_t fp, double pixelUm) {
  static std::mutex m;
  static std::vector<std::pair<std::pair<uint64_t, uint64_t>, std::shared_ptr<const Psf>>> cache;
  std::pair<uint64_t, uint64_t> key{fp, bitsOf(pixelUm)};
  {
    std::lock_guard<std::mutex> lock(m);
    for (auto& e : cache)
      if (e.first == key) return e.second;
  }
  auto r = std::make_shared<const Psf>(resamplePsfLaterally(psf, pixelUm));
  std::lock_guard<std::mutex> lock(m);
  cache.insert(cache.begin(), {key, r});
  if (cache.size() > 2) cache.pop_back();
  return r;
}

std::string dims(const Psf& p) {
  return std::to_string(p.nx) + "x" + std::to_string(p.ny) + "x" + std::to_string(p.nz);
}
}  // namespace

PreparedPsf preparePsf(const Psf& psf, const Fluorophores& f, const ImageGeometry& g,
                       const std::vector<double>& focalZUm, double keepEnergy) {
  PreparedPsf out;
  out.originalNz = psf.nz;
  uint64_t fp = psfFingerprint(psf);
  std::shared_ptr<const Psf> resampled;
  const Psf* base = &psf;
  if (!psfMatchesPixel(psf, g.pixelUm)) {
    resampled = cachedResample(psf, fp, g.pixelUm);
    base = resampled.get();
    out.resampled = true;
  }
  std::ostringstream note;
  note << "psf " << dims(psf);
  if (out.resampled) {
    note.precision(4);
    note << " resampled laterally from " << psf.dxUm << "x" << psf.dyUm << " um to the " << g.pixelUm
         << " um image pixels (" << dims(*base) << ")";
  }
  if (f.size() == 0) {
    out.report = note.str() + " -> nothing to render (no fluorophores)";
    return out;
  }
  float zMin = f.z[0], zMax = f.z[0];
  for (float z : f.z) {
    zMin = std::min(zMin, z);
    zMax = std::max(zMax, z);
  }
  auto [fMin, fMax] = std::minmax_element(focalZUm.begin(), focalZUm.end());
  int k0, k1;
  axialReach(*base, zMin, zMax, *fMin, *fMax, k0, k1);
  PsfBox box = lateralCrop(*base, k0, k1, keepEnergy);
  if (box.empty()) {
    out.report = note.str() + " -> nothing reaches the focal planes for this scene";
    return out;
  }
  out.psf = cropPsf(*base, box, keepEnergy < 1.0);
  out.k0 = box.k0;
  out.lateral = box;
  uint64_t h = mix(mix(fp, out.resampled ? bitsOf(g.pixelUm) : 0), bitsOf(keepEnergy < 1.0 ? keepEnergy : 1.0));
  for (int v : {box.i0, box.i1, box.j0, box.j1}) h = mix(h, static_cast<uint64_t>(v));
  out.lateralKey = h;
  const Psf& p = out.psf;
  for (int k = 0; k < p.nz && !out.edgeNonzero; ++k)
    for (int j = 0; j < p.ny && !out.edgeNonzero; ++j)
      for (int i = 0; i < p.nx; i += (j == 0 || j == p.ny - 1) ? 1 : std::max(1, p.nx - 1))
        if (p.at(i, j, k) != 0) {
          out.edgeNonzero = true;
          break;
        }
  note << " -> " << dims(p) << " for this scene";
  if (keepEnergy < 1.0) note << " (lateral crop keeps " << keepEnergy << " of each slice's energy)";
  out.report = note.str();
  return out;
}

}  // namespace fluorosim
