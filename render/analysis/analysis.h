#pragma once
// Image analysis of the lesson checker and the app's profile tool: line profiles, values at a
// point, peak prominence, Gaussian fits, relative differences (render/analysis/accuracy_metric.h).
#include <array>
#include <cstddef>
#include <vector>

#include "render/base/image.h"

namespace fluorosim {

// A line on the image plane (µm, scene coordinates).
struct LineSpec {
  std::array<double, 2> fromUm{0, 0}, toUm{0, 0};
};

// A profile sampled along a line: positions (µm from the start) and values.
struct Profile {
  std::vector<double> positionUm, value;
};

// Samples the image bilinearly between pixel centres, spacingUm apart, from the
// line's start to its end (clamped at the border).
Profile lineProfile(const Image& image, const LineSpec& line, double spacingUm);

// Bilinear image value at a point (µm); clamped at the border.
double imageValueAt(const Image& image, double xUm, double yUm);

// Indices of the local maxima whose topographic prominence is at least minProminence.
std::vector<size_t> findPeaks(const std::vector<double>& values, double minProminence);

// A Gaussian plus offset fitted by Levenberg-Marquardt: a·exp(-(x-mu)²/(2σ²)) + c.
struct GaussianFit {
  double amplitude = 0, centre = 0, sigma = 0, offset = 0;
  double rmsResidual = 0;
  bool converged = false;
};
GaussianFit fitGaussian(const std::vector<double>& x, const std::vector<double>& y);

// Relative L2 difference ||a - b|| / ||b|| over every pixel of two same-size stacks.
double relativeL2(const ImageStack& a, const ImageStack& b);

}  // namespace fluorosim
