#pragma once
// Shared accuracy cases for every engine test executable (CPU, CUDA, GL): named scenes
// (fluorophores, PSF, image geometry, focal planes) with fixed seeds, the bound each
// engine must meet against reference/cpu, and the comparison itself. Header-only.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "render/base/image.h"
#include "render/engine/engine.h"
#include "render/psf/psf.h"
#include "render/psf/psf_model.h"
#include "sampling/fluorophores.h"
#include "sampling/labeling.h"
#include "sampling/mesh.h"

namespace fluorosim {
namespace engine_cases {

// The contract of gather, splat and fourier (relative L2 vs reference, grids matching).
constexpr double kExactRelL2 = 1e-5;
// fourier-paper's documented bound (docs/accuracy.md; the same figure auto uses).
constexpr double kFourierPaperRelL2 = 0.5;

struct EngineCase {
  std::string name;
  Fluorophores fluorophores;
  Psf psf;
  ImageGeometry geometry;
  std::vector<double> focalZUm;
  // Bound of gather/splat/fourier vs reference. Larger than kExactRelL2 only when the
  // PSF is resampled onto the image grid; then engines must also agree with each other
  // to kExactRelL2.
  double maxRelL2 = kExactRelL2;
  bool resampled = false;
  bool expectBlack = false;  // every engine must return exact zeros
};

struct Comparison {
  double relL2 = 0;        // ||a - r||_2 / ||r||_2 (absolute when r is all zero)
  double maxOverPeak = 0;  // max |a - r| / max |r| (absolute when r is all zero)
};

// Compares one image to its reference.
inline Comparison compareToReference(const Image& image, const Image& ref) {
  double num = 0, den = 0, maxErr = 0, peak = 0;
  size_t n = std::min(image.pixels.size(), ref.pixels.size());
  for (size_t i = 0; i < n; ++i) {
    double d = static_cast<double>(image.pixels[i]) - ref.pixels[i];
    num += d * d;
    den += static_cast<double>(ref.pixels[i]) * ref.pixels[i];
    maxErr = std::max(maxErr, std::fabs(d));
    peak = std::max(peak, std::fabs(static_cast<double>(ref.pixels[i])));
  }
  if (image.pixels.size() != ref.pixels.size()) return {INFINITY, INFINITY};
  Comparison c;
  c.relL2 = den > 0 ? std::sqrt(num / den) : std::sqrt(num);
  c.maxOverPeak = peak > 0 ? maxErr / peak : maxErr;
  return c;
}

// The worst comparison over the planes of two stacks.
inline Comparison compareToReference(const ImageStack& stack, const ImageStack& ref) {
  Comparison worst;
  if (stack.planes.size() != ref.planes.size()) return {INFINITY, INFINITY};
  for (size_t p = 0; p < ref.planes.size(); ++p) {
    Comparison c = compareToReference(stack.planes[p], ref.planes[p]);
    worst.relL2 = std::max(worst.relL2, c.relL2);
    worst.maxOverPeak = std::max(worst.maxOverPeak, c.maxOverPeak);
  }
  return worst;
}

// A request for a case (threads 0: all).
inline RenderRequest requestFor(const EngineCase& c, int threads = 0) {
  RenderRequest rq;
  rq.fluorophores = &c.fluorophores;
  rq.psf = &c.psf;
  rq.geometry = c.geometry;
  rq.focalZUm = c.focalZUm;
  rq.threads = threads;
  return rq;
}

// Uniform numbers in [0, 1) from a fixed 64-bit LCG: the same on every platform.
struct CaseRng {
  uint64_t s;
  explicit CaseRng(uint64_t seed) : s(seed * 0x9e3779b97f4a7c15ull + 1) {}
  double next() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  }
  double in(double lo, double hi) { return lo + (hi - lo) * next(); }
};

// Gaussian widefield PSF (NA 1.4, 520 nm) of the given size and voxel, slice-normalised.
inline Psf gaussianPsf(int nx, int ny, int nz, double dxUm, double dzUm) {
  PsfSpec s;
  s.size = {nx, ny, nz};
  s.voxelUm = {dxUm, dxUm, dzUm};
  return makeGaussianPsf(s);
}

// A smooth PSF that is non-zero up to its borders (a wide Gaussian), so lookups at the
// grid's edges see the convention's step to zero.
inline Psf smoothPsf(int nx, int ny, int nz, double dxUm, double dzUm) {
  Psf p;
  p.resize(nx, ny, nz, dxUm, dxUm, dzUm);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double r2 = (i - p.cx) * (i - p.cx) + (j - p.cy) * (j - p.cy), z = k - p.cz;
        p.at(i, j, k) = static_cast<float>(std::exp(-r2 / 128.0 - z * z / 50.0) / 400.0);
      }
  return p;
}

// n emitters uniform in a box, brightness in [0.5, 1.5).
inline Fluorophores randomBox(uint64_t seed, size_t n, double halfXUm, double halfYUm, double z0Um, double z1Um) {
  CaseRng r(seed);
  Fluorophores f;
  f.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    float x = static_cast<float>(r.in(-halfXUm, halfXUm)), y = static_cast<float>(r.in(-halfYUm, halfYUm));
    float z = static_cast<float>(r.in(z0Um, z1Um)), b = static_cast<float>(r.in(0.5, 1.5));
    f.push(x, y, z, b, static_cast<int32_t>(i % 3));
  }
  return f;
}

// A surface-labelled sphere (diameter 1 µm by default) centred at (x, y, z).
inline Fluorophores sphere(uint64_t seed, uint32_t specimen, size_t n, double x, double y, double z,
                           double radiusUm = 0.5) {
  Mesh m = makeIcosphere(radiusUm, 3);
  for (auto& v : m.vertices) {
    v[0] += x;
    v[1] += y;
    v[2] += z;
  }
  Fluorophores f = sampleSurface(m, n, 1.0f, SampleKey{seed, specimen});
  for (auto& s : f.specimen) s = static_cast<int32_t>(specimen);
  return f;
}

// The cases every engine runs (small enough for reference; under a second each).
inline std::vector<EngineCase> engineCases() {
  std::vector<EngineCase> cases;
  const Psf psf41 = gaussianPsf(41, 41, 21, 0.065, 0.1);
  {
    EngineCase c{"random box, centred grid", randomBox(1, 2000, 1.5, 1.5, -0.4, 0.4), psf41,
                 ImageGeometry::centred(64, 64, 0.065), {0.0}};
    cases.push_back(c);
  }
  {
    EngineCase c{"random box, shifted origin, off-grid focus", randomBox(2, 2000, 1.2, 1.0, -0.5, 0.3), psf41,
                 ImageGeometry{48, 40, 0.065, -1.6371, -1.3013}, {0.137}};
    cases.push_back(c);
  }
  {
    EngineCase c{"1 um sphere (paper scene, small)", sphere(3, 0, 8000, 0.01, -0.02, 0.0),
                 gaussianPsf(61, 61, 41, 0.065, 0.1), ImageGeometry::centred(64, 64, 0.065), {0.0}};
    cases.push_back(c);
  }
  {
    Fluorophores f = sphere(4, 0, 2500, -0.8, 0.3, 0.0);
    f.append(sphere(4, 1, 2500, 0.9, -0.2, 1.0));
    EngineCase c{"two spheres 1 um apart in z, z-stack on the PSF z grid", f, psf41,
                 ImageGeometry::centred(48, 40, 0.065), {-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5}};
    cases.push_back(c);
  }
  {
    EngineCase c{"z-stack off the PSF z grid", randomBox(5, 1500, 1.0, 1.0, -0.3, 0.3), psf41,
                 ImageGeometry::centred(40, 40, 0.065), {-0.25, 0.03, 0.31, 0.35}};
    cases.push_back(c);
  }
  {
    // Lookups land exactly on the grid's first and last voxels laterally and axially:
    // pixel centres at 0.0325 + 0.065 i, PSF centre 20, so x = 0.0325 + 20·0.065 sits
    // on the boundary of pixel 0's lookup.
    Fluorophores f;
    const double d = 0.065;
    for (int a : {-20, 20})
      for (int b : {-20, 0, 20}) f.push(static_cast<float>(0.0325 + a * d), static_cast<float>(0.0325 + b * d), 0, 1, 0);
    f.push(0.0325f, 0.0325f, -1.0f, 2.0f, 0);  // focal z - z = +1.0 = the last slice exactly
    f.push(0.0325f, 0.0325f, 1.0f, 2.0f, 0);   // the first slice exactly
    EngineCase c{"fluorophores exactly on the PSF boundary", f, smoothPsf(41, 41, 21, d, 0.1), ImageGeometry::centred(32, 32, d), {0.0}};
    cases.push_back(c);
  }
  {
    Fluorophores f;
    f.push(0, 0, 1.2f, 1, 0);    // axially beyond the PSF (reach ±1 µm)
    f.push(0, 0, -1.05f, 1, 0);  // just beyond
    f.push(3.0f, 0, 0, 1, 1);    // laterally beyond the reach (1.3 µm + image half 1.04 µm)
    f.push(-0.4f, 2.5f, 0, 1, 1);
    EngineCase c{"fluorophores beyond the PSF's reach", f, psf41, ImageGeometry::centred(32, 32, 0.065), {0.0}};
    c.expectBlack = true;
    cases.push_back(c);
  }
  {
    // A random PSF whose borders are non-zero, larger than the 16x12 image.
    Psf p;
    p.resize(33, 29, 7, 0.065, 0.065, 0.1);
    CaseRng r(6);
    for (float& v : p.data) v = static_cast<float>(r.in(0.1, 1.0));
    EngineCase c{"PSF larger than the image, non-zero borders", randomBox(7, 400, 1.6, 1.4, -0.35, 0.35), p,
                 ImageGeometry::centred(16, 12, 0.065), {0.0, 0.05}};
    cases.push_back(c);
  }
  {
    // One specimen beside the field of view (reaching in), one far outside it.
    Fluorophores f = sphere(8, 0, 3000, 1.6, 0.2, 0.1);
    f.append(sphere(8, 1, 3000, 30.0, -30.0, 0.0));
    EngineCase c{"specimen outside the field of view", f, psf41, ImageGeometry::centred(40, 40, 0.065), {0.0}};
    cases.push_back(c);
  }
  {
    EngineCase c{"zero fluorophores", Fluorophores{}, psf41, ImageGeometry::centred(24, 24, 0.065), {0.0, 0.3}};
    c.expectBlack = true;
    cases.push_back(c);
  }
  {
    // Pixels of 80 nm on a 65 nm PSF: gather, splat and fourier resample the PSF onto
    // the image grid and agree with each other; reference keeps the original grid.
    EngineCase c{"pixel 80 nm, PSF 65 nm (resampled)", randomBox(9, 2000, 1.2, 1.2, -0.3, 0.3), psf41,
                 ImageGeometry::centred(40, 40, 0.08), {0.0}};
    c.resampled = true;
    c.maxRelL2 = 0.08;  // measured 0.064 (docs/accuracy.md)
    cases.push_back(c);
  }
  return cases;
}

// n emitters (all brightness 1) spread over ±0.15 µm around the centre of a 4x4 image:
// millions of terms per pixel, where reference is still cheap.
inline EngineCase manyEmittersCase(size_t n) {
  EngineCase c{"many emitters on a tiny image", randomBox(10, n, 0.15, 0.15, -0.2, 0.2), gaussianPsf(21, 21, 11, 0.065, 0.1),
               ImageGeometry::centred(4, 4, 0.065), {0.0}};
  std::fill(c.fluorophores.brightness.begin(), c.fluorophores.brightness.end(), 1.0f);
  return c;
}

}  // namespace engine_cases
}  // namespace fluorosim
