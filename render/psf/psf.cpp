#include "render/psf/psf.h"

#include <algorithm>

namespace fluorosim {

void Psf::resize(int nx_, int ny_, int nz_, double dx, double dy, double dz) {
  nx = nx_; ny = ny_; nz = nz_;
  dxUm = dx; dyUm = dy; dzUm = dz;
  cx = (nx - 1) / 2.0; cy = (ny - 1) / 2.0; cz = (nz - 1) / 2.0;
  data.assign(static_cast<size_t>(nx) * ny * nz, 0.0f);
}

double Psf::sliceSum(int k) const {
  double s = 0;
  const float* p = &data[static_cast<size_t>(k) * nx * ny];
  for (size_t n = 0; n < static_cast<size_t>(nx) * ny; ++n) s += p[n];
  return s;
}

double Psf::sample(double ox, double oy, double oz) const {
  int i0, j0, k0;
  double wx, wy, wz;
  if (!axisWeights(ox / dxUm + cx, nx, i0, wx)) return 0.0;
  if (!axisWeights(oy / dyUm + cy, ny, j0, wy)) return 0.0;
  if (!axisWeights(oz / dzUm + cz, nz, k0, wz)) return 0.0;
  double sum = 0;
  for (int c = 0; c < 8; ++c) {
    int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    double w = (di ? wx : 1 - wx) * (dj ? wy : 1 - wy) * (dk ? wz : 1 - wz);
    if (w == 0.0) continue;
    sum += w * at(i0 + di, j0 + dj, k0 + dk);
  }
  return sum;
}

}  // namespace fluorosim
