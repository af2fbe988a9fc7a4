// expNonPositive (render/base/fast_exp.h) against the C library's exp (correctly rounded to within 1 ulp).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "render/base/fast_exp.h"

using namespace fluorosim;

TEST_CASE("expNonPositive is within 1e-15 (a few ulp) of exp on [-708, 0], 0 below, and NaN for NaN", "[parallel][fast-exp]") {
  double worst = 0;
  for (int i = 0; i <= 2000000; ++i) {
    double x = -708.0 * i / 2000000.0;
    double want = std::exp(x), got = expNonPositive(x);
    worst = std::max(worst, std::abs(got - want) / want);
  }
  // Near 0 and at the reduction's seams (x = (k + 1/2)·ln 2) too.
  for (int k = 0; k < 1021; ++k)
    for (double d : {-1e-12, 0.0, 1e-12}) {
      double x = -(k + 0.5) * std::log(2.0) + d;
      if (x > 0 || x < -708) continue;
      worst = std::max(worst, std::abs(expNonPositive(x) - std::exp(x)) / std::exp(x));
    }
  INFO("worst relative error " << worst);
  CHECK(worst < 1e-15);
  CHECK(expNonPositive(0.0) == 1.0);
  CHECK(expNonPositive(-708.5) == 0.0);
  CHECK(expNonPositive(-1e300) == 0.0);
  CHECK(expNonPositive(-std::numeric_limits<double>::infinity()) == 0.0);
  CHECK(std::isnan(expNonPositive(std::nan(""))));
}
