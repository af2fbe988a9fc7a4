#include "render/base/rng.h"

#include <cmath>
#include <limits>

namespace fluorosim {

uint64_t poisson(Rng& rng, double mean) {
  if (!(mean > 0)) return 0;
  if (mean < 10) {
    double limit = std::exp(-mean), prod = rng.uniform();
    uint64_t k = 0;
    while (prod > limit) { prod *= rng.uniform(); ++k; }
    return k;
  }
  // Labeling never gives up on a rejection (no bound), and takes log(k!) from lgamma.
  struct LogFactorial {
    double operator()(double k) const { return std::lgamma(k + 1); }
  };
  return static_cast<uint64_t>(poissonPtrs(mean, rng, LogFactorial{}, std::numeric_limits<long long>::max()));
}

}  // namespace fluorosim
