#pragma once
// Constructors of the CPU engines (for the engine factory) and the small pieces
// they share: exact axial and lateral lookups on a prepared PSF.
#include <cmath>
#include <memory>
#include <vector>

#include "render/engine/engine.h"
#include "render/psf/psf_crop.h"

namespace fluorosim {

std::unique_ptr<Engine> makeReferenceEngine();
std::unique_ptr<Engine> makeGatherEngine();
std::unique_ptr<Engine> makeSplatEngine();
// paper: the published nearest-pixel, quarter-slab variant ("fourier-paper").
std::unique_ptr<Engine> makeFourierEngine(bool paper);
std::unique_ptr<Engine> makeAutoEngine();

// fourier under the pixel-integrated model (render/cpu/fourier_pixel.cpp): a type-1 non-uniform FFT per
// axial node of the continuous PSF.
RenderResult renderFourierPixelIntegrated(const RenderRequest& rq, const std::string& engine);
// gather (pixelMajor) and splat under the pixel-integrated model (render/cpu/direct_pixel.cpp).
RenderResult renderDirectPixelIntegrated(const RenderRequest& rq, const std::string& engine, bool pixelMajor);

// Prepared slice k and weight w of slice k + 1 for an emitter at zUm seen at focalZUm,
// as the reference's trilinear lookup on the original grid; false when it is outside.
inline bool axialTaps(const PreparedPsf& p, double focalZUm, double zUm, int& k, double& w) {
  double u = (focalZUm - zUm) / p.psf.dzUm + (p.psf.cz + p.k0);
  int ko;
  if (!axisWeights(u, p.originalNz, ko, w)) return false;
  k = ko - p.k0;
  // The axial crop keeps every slice a lookup can touch, so this never drops a tap.
  return k >= 0 && k < p.psf.nz && (w == 0 || k + 1 < p.psf.nz);
}

// Pixels first .. first + count - 1 along one image axis whose PSF lookups fall in
// [0, n - 1] (docs/conventions.md), with the two PSF indices and the weight of i1.
struct AxisSpan {
  int first = 0, count = 0;
  std::vector<int> i0, i1;
  std::vector<float> w;
};

// Fills s for an emitter at posUm on an axis with pixel centres originUm + (i + 0.5)·pixelUm
// (npix pixels) and a PSF axis of n samples, spacing spacingUm, centre c.
inline void axisSpan(double originUm, double pixelUm, int npix, double posUm, double spacingUm, double c, int n,
                     AxisSpan& s) {
  s.count = 0;
  s.i0.clear();
  s.i1.clear();
  s.w.clear();
  double lo = (posUm - c * spacingUm - originUm) / pixelUm - 0.5, hi = (posUm + (n - 1 - c) * spacingUm - originUm) / pixelUm - 0.5;
  if (!(hi >= -1) || !(lo <= npix)) return;
  int a = static_cast<int>(std::max(0.0, std::floor(lo) - 1)), b = static_cast<int>(std::min(npix - 1.0, std::ceil(hi) + 1));
  for (int i = a; i <= b; ++i) {
    double u = (originUm + (i + 0.5) * pixelUm - posUm) / spacingUm + c;
    int k;
    double w;
    if (!axisWeights(u, n, k, w)) {
      if (s.count) break;
      continue;
    }
    if (!s.count) s.first = i;
    ++s.count;
    s.i0.push_back(k);
    s.i1.push_back(std::min(k + 1, n - 1));
    s.w.push_back(static_cast<float>(w));
  }
}

// Per-specimen screen-space rectangles (pixels, inclusive) of the emitters dilated by the
// PSF's lateral reach, clipped to the image; empty ones dropped.
struct PixelRect {
  int x0, x1, y0, y1;
};
std::vector<PixelRect> specimenRects(const Fluorophores& f, const Psf& psf, const ImageGeometry& g);

// Validates rq (throws before any work), prepares its PSF into prep and returns the
// zero images to draw into, with the engine name, threads and PSF crop reported.
RenderResult beginRender(const RenderRequest& rq, const std::string& engine, PreparedPsf& prep);

// The zero images of a request (one per focal plane), for engines with nothing to draw.
RenderResult blackResult(const RenderRequest& rq, const std::string& engine);

}  // namespace fluorosim
