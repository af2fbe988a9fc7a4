#pragma once
// Small random scenes with fixed seeds for the GL engine tests, and image comparison.
#include <cmath>
#include <random>
#include <string>

#include "render/engine/engine.h"
#include "render/psf/psf_model.h"

namespace fluorosim::gltest {

struct Scene {
  Fluorophores fluorophores;
  Psf psf;
  ImageGeometry geometry;
  std::vector<double> focalZUm;
  RenderRequest request() const {
    RenderRequest rq;
    rq.fluorophores = &fluorophores;
    rq.psf = &psf;
    rq.geometry = geometry;
    rq.focalZUm = focalZUm;
    return rq;
  }
};

// A Gaussian PSF of nx x nx x nz voxels (dx µm laterally, dz axially), slice-normalised.
inline Psf gaussianPsf(int nx, int nz, double dxUm, double dzUm) {
  PsfSpec spec;
  spec.size = {nx, nx, nz};
  spec.voxelUm = {dxUm, dxUm, dzUm};
  spec.voxelGiven = true;
  Psf psf = makeGaussianPsf(spec);
  normalizePsf(psf, "slice");
  return psf;
}

// n emitters in `specimens` clusters over a width x height image of pixelUm pixels, some
// beyond the edges and beyond the PSF's axial reach; brightness 50..150, a few zero.
inline Scene randomScene(unsigned seed, int n, int specimens, int width, int height, double pixelUm, const Psf& psf) {
  Scene s;
  s.psf = psf;
  s.geometry = ImageGeometry::centred(width, height, pixelUm);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  double halfW = 0.5 * width * pixelUm + psf.reachXUm(), halfH = 0.5 * height * pixelUm + psf.reachYUm();
  for (int c = 0; c < specimens; ++c) {
    double cx = (2 * u(rng) - 1) * 0.6 * halfW, cy = (2 * u(rng) - 1) * 0.6 * halfH, r = 0.3 * halfW;
    for (int k = 0; k < n / specimens; ++k) {
      float x = static_cast<float>(cx + (2 * u(rng) - 1) * r), y = static_cast<float>(cy + (2 * u(rng) - 1) * r);
      float z = static_cast<float>((2 * u(rng) - 1) * 1.2 * psf.maxZUm());
      float b = k % 17 == 5 ? 0.0f : static_cast<float>(50 + 100 * u(rng));
      // Specimens interleaved in storage order: the engines must not rely on grouping.
      s.fluorophores.push(x, y, z, b, c);
    }
  }
  s.focalZUm = {0.0, 0.37 * psf.dzUm, -1.5 * psf.dzUm};
  return s;
}

struct Difference {
  double relL2 = 0;     // ||a - ref|| / ||ref||
  double maxRel = 0;    // max |a - ref| / max |ref|
};

inline Difference compare(const ImageStack& a, const ImageStack& ref) {
  double num = 0, den = 0, maxDiff = 0, peak = 0;
  for (size_t p = 0; p < ref.planes.size(); ++p)
    for (size_t i = 0; i < ref.planes[p].pixels.size(); ++i) {
      double d = static_cast<double>(a.planes.at(p).pixels.at(i)) - ref.planes[p].pixels[i];
      num += d * d;
      den += static_cast<double>(ref.planes[p].pixels[i]) * ref.planes[p].pixels[i];
      maxDiff = std::max(maxDiff, std::fabs(d));
      peak = std::max(peak, std::fabs(static_cast<double>(ref.planes[p].pixels[i])));
    }
  Difference out;
  out.relL2 = den > 0 ? std::sqrt(num / den) : std::sqrt(num);
  out.maxRel = peak > 0 ? maxDiff / peak : maxDiff;
  return out;
}

}  // namespace fluorosim::gltest
