#pragma once
// The accuracy metric of docs/accuracy.md, written once: relative L2 error ||a - ref|| / ||ref|| and
// the largest pixel error relative to the reference's peak, summed in double. The lessons, the app's
// "error vs reference", the benchmarks and the tests all use it.
#include <cmath>
#include <cstddef>

#include "render/base/image.h"

namespace fluorosim {

struct ImageError {
  double relL2 = 0;        // sqrt(Σ(a - ref)² / Σ ref²); INFINITY when ref is zero and a is not
  double maxOverPeak = 0;  // max |a - ref| / max |ref| (the absolute max when ref is zero)
};

// Adds pixel pairs one at a time (any order of pixels gives the same sums only in the same order).
struct ErrorAccumulator {
  double diff2 = 0, ref2 = 0, maxAbs = 0, peak = 0;
  void add(double a, double ref) {
    const double d = a - ref;
    diff2 += d * d;
    ref2 += ref * ref;
    maxAbs = std::fmax(maxAbs, std::fabs(d));
    peak = std::fmax(peak, std::fabs(ref));
  }
  ImageError result() const {
    ImageError e;
    e.relL2 = ref2 > 0 ? std::sqrt(diff2 / ref2) : (diff2 > 0 ? INFINITY : 0.0);
    e.maxOverPeak = peak > 0 ? maxAbs / peak : maxAbs;
    return e;
  }
};

// The error of a against ref over every pixel of two images of one size; throws Error otherwise.
ImageError imageError(const Image& a, const Image& ref);
// Over every pixel of every plane of two stacks of one shape; throws Error otherwise.
ImageError stackError(const ImageStack& a, const ImageStack& ref);

}  // namespace fluorosim
