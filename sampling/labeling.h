#pragma once
// Fluorophore labeling of a specimen mesh: uniform random points on its surface
// (the paper's area CDF + binary search + Turk's square-root barycentrics) or in
// its enclosed volume (TetGen tetrahedra, volume CDF, uniform point in a
// tetrahedron), or expectation-mode weighted points (sampling/expectation.h).
#include <cstdint>
#include <string>

#include "render/base/json_util.h"
#include "sampling/fluorophores.h"
#include "sampling/mesh.h"
#include "sampling/volume.h"

namespace fluorosim {

struct LabelingSpec {
  enum class Mode { Surface, Volume };
  enum class Amount { DensityPerUm2, DensityPerUm3, Count };
  Mode mode = Mode::Surface;
  Amount amount = Amount::DensityPerUm2;
  double value = 1000;       // the density (per µm² or µm³) or the count
  bool exactCount = false;   // false: the count is Poisson around density × size
  bool expectation = false;  // true: deterministic weighted points (brightness × expected count)
  double spacingUm = 0.03;   // expectation mode: quadrature points closer than this (µm)
};

// Validates a "labeling" object: mode, one of density_per_um2 / density_per_um3 / count, exact_count.
LabelingSpec parseLabeling(const JsonNode& node);

// Random streams of one specimen: everything it draws is keyed by (seed, specimen).
struct SampleKey {
  uint64_t seed = 0;
  uint32_t specimen = 0;
};

// Number of fluorophores for a mesh of the given area (µm²) and volume (µm³).
uint64_t labelCount(const LabelingSpec& spec, double areaUm2, double volumeUm3, const SampleKey& key);

// count uniform random points on the mesh surface with the given brightness.
// Point n depends only on (key, n) and the mesh; degenerate triangles get none.
Fluorophores sampleSurface(const Mesh& mesh, uint64_t count, float brightness, const SampleKey& key);

// count uniform random points inside the tetrahedra (volume CDF, then Rocchini & Cignoni's folding
// of the unit cube into the tetrahedron). Point n depends only on (key, n) and the tetrahedra.
Fluorophores sampleVolume(const TetMesh& tets, uint64_t count, float brightness, const SampleKey& key);

// The tetrahedra of a closed mesh (requireClosedManifold, then tetrahedralize with "pQ"); the last
// few results are cached by mesh content so re-labeling an unchanged specimen does not re-mesh it.
TetMesh volumeTets(const Mesh& mesh);

// Labels a mesh as the spec says: surface or volume (which needs a closed, manifold mesh), random or
// expectation mode. Throws Error for an open mesh in volume mode, naming its bad edge counts.
Fluorophores labelMesh(const Mesh& mesh, const LabelingSpec& spec, float brightness, const SampleKey& key);

}  // namespace fluorosim
