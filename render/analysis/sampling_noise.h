#pragma once
// The sampling-noise estimate: how much a random labeling's image still depends on
// which points were drawn. The fluorophores are split into two halves (even and odd
// indices: each half is itself a random sampling at half the density), each half is
// rendered, and the images are compared. Lets the app say when the density is high
// enough ("model no more than a scene needs").
#include <functional>
#include <string>
#include <vector>

#include "render/base/image.h"
#include "render/psf/psf.h"
#include "sampling/fluorophores.h"

namespace fluorosim {

struct SamplingNoise {
  size_t fluorophores = 0;
  // ||A − B|| / ||(A + B) / 2||: relative L2 difference of the two half-density images A and B.
  double halvesRelativeL2 = 0;
  // ||A − B|| / ||A + B||: the estimated relative L2 noise of the full sampling's image A + B
  // (for independent halves, A − B has the same noise variance as A + B).
  double imageRelativeNoise = 0;
  // Factor on the density that would bring imageRelativeNoise down to target (noise ∝ 1/√count);
  // 1 when already below it.
  double densityFactorFor(double target) const;
};

// Renders both halves over every focal plane with makeEngine(algorithm, backend) (the reference
// engine by default) and compares them over all planes. Meaningless for expectation-mode points.
SamplingNoise estimateSamplingNoise(const Fluorophores& fluorophores, const Psf& psf, const ImageGeometry& geometry,
                                    const std::vector<double>& focalZUm, const std::string& algorithm = "reference",
                                    const std::string& backend = "cpu", int threads = 0);

// The same with the caller's render of a set of emitters (its engine, image model and PSF: the lessons and the
// app render the halves through their pipeline).
SamplingNoise estimateSamplingNoise(const Fluorophores& fluorophores,
                                    const std::function<ImageStack(const Fluorophores&)>& render);

}  // namespace fluorosim
