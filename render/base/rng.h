#pragma once
// Counter-based randomness (Philox4x32-10, Salmon et al. 2011): every draw is a
// pure function of (seed, stream, index, counter), so results never depend on
// threads, chunking or backend. The same code compiles for CUDA.
#include <cmath>
#include <cstdint>

#if defined(__CUDACC__)
#define FLUOROSIM_HOST_DEVICE __host__ __device__
#else
#define FLUOROSIM_HOST_DEVICE
#endif

namespace fluorosim {

struct Philox4 {
  uint32_t v[4];
};

// One Philox4x32-10 block: counter (c0..c3) under key (k0, k1).
FLUOROSIM_HOST_DEVICE inline Philox4 philox4x32(uint32_t c0, uint32_t c1, uint32_t c2, uint32_t c3,
                                                uint32_t k0, uint32_t k1) {
  for (int r = 0; r < 10; ++r) {
    uint64_t p0 = static_cast<uint64_t>(0xD2511F53u) * c0;
    uint64_t p1 = static_cast<uint64_t>(0xCD9E8D57u) * c2;
    uint32_t hi0 = static_cast<uint32_t>(p0 >> 32), lo0 = static_cast<uint32_t>(p0);
    uint32_t hi1 = static_cast<uint32_t>(p1 >> 32), lo1 = static_cast<uint32_t>(p1);
    uint32_t n0 = hi1 ^ c1 ^ k0, n2 = hi0 ^ c3 ^ k1;
    c0 = n0; c1 = lo1; c2 = n2; c3 = lo0;
    k0 += 0x9E3779B9u;
    k1 += 0xBB67AE85u;
  }
  return Philox4{{c0, c1, c2, c3}};
}

// Poisson variate by Hörmann's PTRS transformed rejection (1993), as in NumPy's
// random_poisson_ptrs, for means of about 10 and more: the one implementation behind labeling's
// Poisson counts (poisson, rng.cpp) and the camera's shot noise (cameraPoisson,
// render/camera/camera_kernel.h, on every backend). s.uniform() draws in (0, 1); logFactorial(k)
// is log(k!); after maxRejections rejected pairs it returns floor(mean + 0.5).
template <class Stream, class LogFactorial>
FLUOROSIM_HOST_DEVICE inline double poissonPtrs(double mean, Stream& s, LogFactorial logFactorial,
                                                long long maxRejections) {
  const double slam = sqrt(mean), loglam = log(mean);
  const double b = 0.931 + 2.53 * slam, a = -0.059 + 0.02483 * b;
  const double invalpha = 1.1239 + 1.1328 / (b - 3.4), vr = 0.9277 - 3.6224 / (b - 2);
  for (long long it = 0; it < maxRejections; ++it) {
    const double u = s.uniform() - 0.5, v = s.uniform();
    const double us = 0.5 - fabs(u);
    const double k = floor((2 * a / us + b) * u + mean + 0.43);
    if (us >= 0.07 && v <= vr) return k;
    if (k < 0 || (us < 0.013 && v > us)) continue;
    if (log(v) + log(invalpha) - log(a / (us * us) + b) <= -mean + k * loglam - logFactorial(k)) return k;
  }
  return floor(mean + 0.5);
}

// Uniform in (0, 1) from 32 bits (never 0 or 1, safe for log).
FLUOROSIM_HOST_DEVICE inline double uniformOpen(uint32_t bits) { return (bits + 0.5) * (1.0 / 4294967296.0); }

// A sequential stream over Philox keyed by (seed, stream, index): draw n is
// block n/4, word n%4. Used where a variable number of draws is needed (Poisson).
class Rng {
 public:
  FLUOROSIM_HOST_DEVICE Rng(uint64_t seed, uint32_t stream, uint32_t index)
      : k0_(static_cast<uint32_t>(seed)), k1_(static_cast<uint32_t>(seed >> 32)), stream_(stream), index_(index) {}
  FLUOROSIM_HOST_DEVICE uint32_t nextU32() {
    if (word_ == 4) {
      block_ = philox4x32(counter_++, index_, stream_, 0x464C554Fu, k0_, k1_);
      word_ = 0;
    }
    return block_.v[word_++];
  }
  // Uniform double in (0, 1) with 53 random bits.
  FLUOROSIM_HOST_DEVICE double uniform() {
    uint64_t a = nextU32() >> 5, b = nextU32() >> 6;
    return (a * 67108864.0 + b + 0.5) * (1.0 / 9007199254740992.0);
  }
  // Standard normal by Box-Muller.
  FLUOROSIM_HOST_DEVICE double normal() {
    double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  uint32_t k0_, k1_, stream_, index_;
  uint32_t counter_ = 0;
  Philox4 block_{};
  int word_ = 4;
};

// Poisson variate with the given mean (multiplication for small means,
// Hörmann's PTRS transformed rejection for large ones).
uint64_t poisson(Rng& rng, double mean);

}  // namespace fluorosim
