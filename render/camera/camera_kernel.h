#pragma once
// The per-pixel camera transform (docs/camera.md) as pure host+device functions:
// the output of pixel p is a function of (expected value, CameraKernelParams, p)
// only. Random numbers come from Philox4x32-10 with counter
// (pixel, frame, purpose, block) under the seed's key, so CPU, CUDA and GL draw the
// same words for the same pixel whatever the thread count or tiling. Every loop is
// bounded; only sqrt, log, exp, cos and floor are used (all exist in CUDA device code).
#include <cmath>
#include <cstdint>

#include "render/base/rng.h"

namespace fluorosim {

// Output units of the camera (CameraKernelParams::units; the codes of camera.h's CameraUnits).
enum CameraUnitsCode : int { kCameraPhotons = 0, kCameraElectrons = 1, kCameraAdu = 2 };

// Philox counter word 2 per noise stage (each stage has its own stream, so changing
// one parameter never reshuffles another stage's draws).
constexpr uint32_t kCameraPurposeGaussian = 0x43414D31u;  // "CAM1": the paper's Gaussian noise
constexpr uint32_t kCameraPurposeShot = 0x53484F54u;      // "SHOT": Poisson shot noise
constexpr uint32_t kCameraPurposeEm = 0x454D4741u;        // "EMGA": EM gain register
constexpr uint32_t kCameraPurposeRead = 0x52454144u;      // "READ": read noise

// Bounds on rejection loops (the chance of reaching them is below 1e-60 per pixel;
// a deterministic approximation is returned then).
constexpr int kCameraMaxRejections = 64;
// Poisson means below this use inversion (one uniform); above, PTRS.
constexpr double kCameraPoissonInversionMax = 12.0;

// Plain-data camera parameters for the kernel (no strings: copy it to a device as is).
struct CameraKernelParams {
  double photonsPerFluorophore = 1;  // expected photons = this × image value + background
  double backgroundPhotons = 0;      // photons per pixel
  int physicalNoise = 0;             // 1: shot noise, EM excess noise and read noise are drawn
  double qe = 1;                     // photoelectrons per photon (mean)
  double readNoiseE = 0;             // Gaussian read noise, electrons rms at the ADC
  double emGain = 1;                 // mean EM gain (1: no EM register)
  double gainEPerAdu = 1;            // electrons at the ADC per ADU
  double offsetAdu = 0;              // ADU added before the ADC
  int bits = 0;                      // ADC bit depth (0: no rounding or clipping)
  int units = kCameraPhotons;
  double gaussianSigma = 0, gaussianMean = 0;  // the paper's additive noise, output units
  uint32_t key0 = 0, key1 = 0;                 // Philox key: the seed's low and high words
  uint32_t frame = 0;
};

// One pixel's Philox words for one purpose: block b is philox(pixel, frame, purpose, b).
struct CameraPixelStream {
  uint32_t pixel, frame, purpose, key0, key1;
  uint32_t block = 0;
  int word = 4;
  Philox4 buffer{};

  FLUOROSIM_HOST_DEVICE CameraPixelStream(const CameraKernelParams& p, uint32_t pixelIndex, uint32_t streamPurpose)
      : pixel(pixelIndex), frame(p.frame), purpose(streamPurpose), key0(p.key0), key1(p.key1) {}
  FLUOROSIM_HOST_DEVICE uint32_t nextU32() {
    if (word == 4) {
      buffer = philox4x32(pixel, frame, purpose, block++, key0, key1);
      word = 0;
    }
    return buffer.v[word++];
  }
  // Uniform in (0, 1) with 53 random bits.
  FLUOROSIM_HOST_DEVICE double uniform() {
    uint64_t a = nextU32() >> 5, b = nextU32() >> 6;
    return (a * 67108864.0 + b + 0.5) * (1.0 / 9007199254740992.0);
  }
  // Standard normal (Box-Muller, cosine branch).
  FLUOROSIM_HOST_DEVICE double normal() {
    double u1 = uniform(), u2 = uniform();
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
  }
};

// log(k!) for integer k >= 0 without lgamma: exact product below 10, Stirling's
// series with three correction terms above (relative error < 1e-10).
FLUOROSIM_HOST_DEVICE inline double cameraLogFactorial(double k) {
  if (k < 10) {
    double f = 1;
    for (int i = 2; i <= static_cast<int>(k); ++i) f *= i;
    return log(f);
  }
  const double r = 1.0 / k, r2 = r * r;
  return k * log(k) - k + 0.5 * log(6.283185307179586 * k) + r * (1.0 / 12 - r2 * (1.0 / 360 - r2 / 1260));
}

// Poisson variate of the given mean (<= 0 or NaN gives 0). Inversion by sequential
// search for mean < 12 (one uniform, at most 120 steps); Hörmann's PTRS transformed
// rejection (1993) above, exact up to the log-factorial's 1e-10.
FLUOROSIM_HOST_DEVICE inline double cameraPoisson(double mean, CameraPixelStream& s) {
  if (!(mean > 0)) return 0;
  if (mean < kCameraPoissonInversionMax) {
    const double u = s.uniform();
    double p = exp(-mean), cdf = p;
    int k = 0;
    while (u > cdf && k < 120) {
      ++k;
      p *= mean / k;
      cdf += p;
    }
    return k;
  }
  struct LogFactorial {
    FLUOROSIM_HOST_DEVICE double operator()(double k) const { return cameraLogFactorial(k); }
  };
  return poissonPtrs(mean, s, LogFactorial{}, kCameraMaxRejections);
}

// Gamma variate with shape >= 1 and scale 1 (Marsaglia and Tsang 2000; acceptance > 95%).
FLUOROSIM_HOST_DEVICE inline double cameraGamma(double shape, CameraPixelStream& s) {
  const double d = shape - 1.0 / 3.0, c = 1.0 / sqrt(9.0 * d);
  for (int it = 0; it < kCameraMaxRejections; ++it) {
    const double x = s.normal();
    double v = 1 + c * x;
    if (v <= 0) continue;
    v = v * v * v;
    const double u = s.uniform(), x2 = x * x;
    if (u < 1 - 0.0331 * x2 * x2) return d * v;
    if (log(u) < 0.5 * x2 + d * (1 - v + log(v))) return d * v;
  }
  return d;
}

// The camera applied to one pixel: `expected` is the engine's value (photons per unit
// brightness), `pixel` the pixel's index in the whole image (row-major). Returns the
// output in p.units: photons = the noise-free expectation; electrons = at the ADC
// (after EM gain); ADU = electrons / gain + offset, rounded and clipped to [0, 2^bits - 1].
FLUOROSIM_HOST_DEVICE inline double cameraPixel(double expected, const CameraKernelParams& p, uint32_t pixel) {
  const double photons = p.photonsPerFluorophore * expected + p.backgroundPhotons;
  double out = photons;
  if (p.units != kCameraPhotons) {
    double electrons = p.qe * photons;
    if (p.physicalNoise) {
      CameraPixelStream shot(p, pixel, kCameraPurposeShot);
      electrons = cameraPoisson(electrons, shot);
      // EM register: n electrons in give Gamma(shape n, scale gain) out.
      if (p.emGain > 1 && electrons > 0) {
        CameraPixelStream em(p, pixel, kCameraPurposeEm);
        electrons = p.emGain * cameraGamma(electrons, em);
      }
      if (p.readNoiseE > 0) {
        CameraPixelStream read(p, pixel, kCameraPurposeRead);
        electrons += p.readNoiseE * read.normal();
      }
    } else {
      electrons *= p.emGain;
    }
    out = p.units == kCameraElectrons ? electrons : electrons / p.gainEPerAdu + p.offsetAdu;
  }
  if (p.gaussianSigma > 0) {
    // The paper's noise; the same words as the original CPU implementation.
    Philox4 r = philox4x32(pixel, p.frame, kCameraPurposeGaussian, 0, p.key0, p.key1);
    out += p.gaussianSigma * sqrt(-2.0 * log(uniformOpen(r.v[0]))) * cos(6.283185307179586 * uniformOpen(r.v[1]));
  }
  out += p.gaussianMean;
  if (p.units == kCameraAdu && p.bits > 0) {
    const double maxAdu = ldexp(1.0, p.bits) - 1;
    out = floor(out + 0.5);
    out = out < 0 ? 0 : (out > maxAdu ? maxAdu : out);
  }
  return out;
}

}  // namespace fluorosim
