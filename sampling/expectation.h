#pragma once
// Expectation-mode labeling: instead of random points, deterministic weighted
// quadrature points whose brightness carries the expected number of fluorophores
// of their patch, so a renderer gives the mean image of infinitely many samplings.
#include <cstdint>

#include "sampling/fluorophores.h"
#include "sampling/mesh.h"
#include "sampling/volume.h"

namespace fluorosim {

// Upper limit on the points one expectation labeling may create (beyond it: Error, raise spacing_um).
constexpr uint64_t kMaxExpectationPoints = 20000000;

// Each triangle is split by longest-edge bisection until every piece's longest edge is at most spacingUm;
// one point at each piece's centroid with brightness = brightness × densityPerUm2 × its area (µm²). A slender
// facet (a 14 µm tube's, 20 nm wide) needs about area / spacing² pieces, not (longest edge / spacing)².
Fluorophores expectationSurface(const Mesh& mesh, double densityPerUm2, float brightness, double spacingUm,
                                int32_t specimen);

// Each tetrahedron is split into m³ equal-volume sub-tetrahedra (edgewise Kuhn subdivision),
// m = ceil(longest edge / spacingUm); one point at each centroid with brightness = brightness ×
// densityPerUm3 × its volume (µm³).
Fluorophores expectationVolume(const TetMesh& tets, double densityPerUm3, float brightness, double spacingUm,
                               int32_t specimen);

}  // namespace fluorosim
