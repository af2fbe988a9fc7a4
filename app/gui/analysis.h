#pragma once
// Image analysis for the app's tools (window-less): profile CSV, normalised
// cross-correlation, and picking an experimental plane onto the simulated grid. Line
// profiles and the Gaussian fit are render/lesson.h's (shared with the lesson checker).
#include <string>
#include <vector>

#include "render/base/image.h"
#include "render/io/tiff_io.h"

namespace fluorosim::app {

// CSV with header position_um,<names...>; columns must have the same length as positions.
std::string profileCsv(const std::vector<double>& positionsUm, const std::vector<std::string>& names,
                       const std::vector<std::vector<double>>& columns);

// Pearson normalised cross-correlation of two equal-size images over the pixels finite in
// both (NaN marks no data); 0 when either is constant.
double normalizedCrossCorrelation(const std::vector<float>& a, const std::vector<float>& b);

// The experimental stack's plane nearest to focal z (plane k at firstZUm + k·spacing),
// resampled nearest-pixel onto the simulated image's geometry with the stack's pixel size
// (stack centred on x = y = 0 unless originGiven); pixels outside the stack are NaN.
// planeIndex reports the plane used.
Image experimentPlane(const TiffVolume& stack, double pixelUm, double spacingZUm, double firstZUm, double focusZUm,
                      const ImageGeometry& target, int* planeIndex = nullptr);

// Linear rescale a·v + b taking [min, max] of `from` to [min, max] of `to` (finite values only).
void rescaleToRange(std::vector<float>& from, const std::vector<float>& to);

}  // namespace fluorosim::app
