#pragma once
// Shared cases for "every backend's camera gives the CPU's image" (docs/camera.md): an expected
// image spanning the camera's regimes and the comparison of a backend's output with the CPU's.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "render/base/image.h"
#include "render/camera/camera.h"

namespace fluorosim::testing {

struct CameraBackendCase {
  std::string label;
  CameraSpec spec;
  double aduTolerance;  // largest difference allowed in the rare pixel that is not bit-identical
};

// Every model and output unit, with photon levels that cross Poisson's inversion/PTRS switch
// (mean 12), EM gain, read noise, the paper's Gaussian stage, and ADC clipping at both ends.
inline std::vector<CameraBackendCase> cameraBackendCases() {
  std::vector<CameraBackendCase> out;
  auto add = [&](const std::string& label, const std::string& model, auto&& tweak) {
    CameraSpec c;
    applyCameraPreset(c, parseCameraModel(model));
    c.photonsPerFluorophore = 50;
    c.backgroundPhotons = 3;
    c.frame = 7;
    tweak(c);
    // One ADU for digital output; otherwise one unit of the output (an electron, or
    // qe x em_gain of them) where a shot-noise draw lands on the other side of a threshold.
    double tol = c.units == CameraUnits::Adu ? 1.0 : c.emGain * 1.0 + 1e-3;
    out.push_back({label, c, tol});
  };
  add("none/photons", "none", [](CameraSpec&) {});
  add("none/adu", "none", [](CameraSpec& c) { c.units = CameraUnits::Adu; c.gainEPerAdu = 2; c.bits = 12; });
  add("gaussian", "gaussian", [](CameraSpec& c) { c.gaussianSigma = 4; c.gaussianMean = 10; });
  add("ideal", "ideal", [](CameraSpec&) {});
  add("scmos", "scmos", [](CameraSpec&) {});
  add("scmos/electrons", "scmos", [](CameraSpec& c) { c.units = CameraUnits::Electrons; });
  add("emccd", "emccd", [](CameraSpec&) {});
  add("ccd+gaussian", "ccd", [](CameraSpec& c) { c.gaussianSigma = 2; });
  add("ccd/clipping", "ccd", [](CameraSpec& c) { c.bits = 8; c.offsetAdu = -5; });
  return out;
}

// A width x height expected image: values log-spaced from 1e-4 to 1e3 (times
// photons_per_fluorophore: up to 5e4 photons) with zeros, a negative value and a NaN mixed in.
inline Image cameraBackendImage(int width = 256, int height = 256) {
  Image img(ImageGeometry::centred(width, height, 0.1));
  const size_t n = img.pixels.size();
  for (size_t i = 0; i < n; ++i) {
    double t = static_cast<double>(i % 4096) / 4095.0;
    img.pixels[i] = static_cast<float>(std::pow(10.0, -4 + 7 * t));
  }
  img.pixels[0] = 0;
  img.pixels[1] = -0.5f;
  img.pixels[2] = std::nanf("");
  for (size_t i = 3; i < n; i += 97) img.pixels[i] = 0;
  return img;
}

struct CameraAgreement {
  size_t pixels = 0, identical = 0;
  double maxDifference = 0;  // over the pixels that are not bit-identical
};

inline CameraAgreement compareCameraImages(const Image& got, const Image& cpu) {
  CameraAgreement a;
  a.pixels = cpu.pixels.size();
  for (size_t i = 0; i < a.pixels; ++i) {
    const float g = got.pixels[i], c = cpu.pixels[i];
    if (g == c || (std::isnan(g) && std::isnan(c))) {
      ++a.identical;
    } else {
      double d = std::fabs(static_cast<double>(g) - c);
      a.maxDifference = std::isfinite(d) ? std::max(a.maxDifference, d) : HUGE_VAL;
    }
  }
  return a;
}

}  // namespace fluorosim::testing
