#pragma once
// The PSF volume (docs/conventions.md): voxel (i, j, k) holds the PSF at lateral
// offset ((i - cx)·dx, (j - cy)·dy) from the emitter and axial offset (k - cz)·dz
// = focal-plane z minus emitter z. Trilinear between voxels, zero outside [0, n-1].
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace fluorosim {

struct Psf {
  int nx = 0, ny = 0, nz = 0;
  double dxUm = 0, dyUm = 0, dzUm = 0;  // voxel size (µm)
  double cx = 0, cy = 0, cz = 0;        // centre voxel (fractional allowed)
  std::vector<float> data;              // data[(k * ny + j) * nx + i]

  // Allocates nx·ny·nz zeros with the default centre c = (n - 1) / 2.
  void resize(int nx, int ny, int nz, double dxUm, double dyUm, double dzUm);
  float at(int i, int j, int k) const { return data[(static_cast<size_t>(k) * ny + j) * nx + i]; }
  float& at(int i, int j, int k) { return data[(static_cast<size_t>(k) * ny + j) * nx + i]; }
  // Sum of slice k.
  double sliceSum(int k) const;
  // Trilinear value at an offset (µm) from the emitter; zero outside the grid.
  double sample(double dxOffsetUm, double dyOffsetUm, double dzOffsetUm) const;
  // Lateral reach (µm) from the emitter covered by the grid, per side.
  double reachXUm() const { return std::max(cx, nx - 1 - cx) * dxUm; }
  double reachYUm() const { return std::max(cy, ny - 1 - cy) * dyUm; }
  // Axial offsets (µm) covered: [(0 - cz)·dz, (nz - 1 - cz)·dz].
  double minZUm() const { return -cz * dzUm; }
  double maxZUm() const { return (nz - 1 - cz) * dzUm; }
};

// Linear interpolation weights along one axis for fractional index u on a grid
// of n samples: returns false when u is outside [0, n-1]; else i0 and the
// weight w of sample i0+1 (i0+1 may equal n only when w == 0).
inline bool axisWeights(double u, int n, int& i0, double& w) {
  if (!(u >= 0.0) || u > static_cast<double>(n - 1)) return false;
  double f = std::floor(u);
  i0 = static_cast<int>(f);
  w = u - f;
  if (i0 >= n - 1) { i0 = n - 1; w = 0.0; }
  return true;
}

}  // namespace fluorosim
