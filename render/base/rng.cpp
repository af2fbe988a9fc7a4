#include "render/base/rng.h"

#include <cmath>

namespace fluorosim {

uint64_t poisson(Rng& rng, double mean) {
  if (!(mean > 0)) return 0;
  if (mean < 10) {
    double limit = std::exp(-mean), prod = rng.uniform();
    uint64_t k = 0;
    while (prod > limit) { prod *= rng.uniform(); ++k; }
    return k;
  }
  // PTRS (Hörmann 1993), as in NumPy's random_poisson_ptrs.
  const double slam = std::sqrt(mean), loglam = std::log(mean);
  const double b = 0.931 + 2.53 * slam, a = -0.059 + 0.02483 * b;
  const double invalpha = 1.1239 + 1.1328 / (b - 3.4), vr = 0.9277 - 3.6224 / (b - 2);
  for (;;) {
    double u = rng.uniform() - 0.5, v = rng.uniform();
    double us = 0.5 - std::fabs(u);
    double k = std::floor((2 * a / us + b) * u + mean + 0.43);
    if (us >= 0.07 && v <= vr) return static_cast<uint64_t>(k);
    if (k < 0 || (us < 0.013 && v > us)) continue;
    if (std::log(v) + std::log(invalpha) - std::log(a / (us * us) + b) <= -mean + k * loglam - std::lgamma(k + 1))
      return static_cast<uint64_t>(k);
  }
}

}  // namespace fluorosim
