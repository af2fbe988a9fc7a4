#pragma once
// The interpolation rules of the continuous PSF (psf_field.h), written once for the host and the CUDA
// kernels (render/cuda/cuda_pixel.cu), so both evaluate the same field.
#ifdef __CUDACC__
#define FLUOROSIM_HD __host__ __device__
#else
#define FLUOROSIM_HD
#endif

namespace fluorosim {

// 6-point Lagrange weights for fraction t in [0, 1) on nodes -2 .. 3: w_j = Π_{m ≠ j} (t - m) / (j - m).
FLUOROSIM_HD inline void lagrange6(double t, double w[6]) {
  const double a = t + 2, b = t + 1, c = t, d = t - 1, e = t - 2, f = t - 3;
  w[0] = -(b * c * d * e * f) / 120;
  w[1] = (a * c * d * e * f) / 24;
  w[2] = -(a * b * d * e * f) / 12;
  w[3] = (a * b * c * e * f) / 12;
  w[4] = -(a * b * c * d * f) / 24;
  w[5] = (a * b * c * d * e) / 120;
}

// 4-point Lagrange in r of a radial profile row[m] = f(m·dr) at u = r/dr (the profile is even: negative
// indices mirror); 0 at u > nr - 3.
FLUOROSIM_HD inline double radialLagrange4(const double* row, int nr, double u) {
  if (u > nr - 3) return 0.0;
  int i = static_cast<int>(u);
  double t = u - i;
  auto v = [&](int m) { return row[m < 0 ? -m : m]; };
  double wm = -t * (t - 1) * (t - 2) / 6, w0 = (t + 1) * (t - 1) * (t - 2) / 2, w1 = -(t + 1) * t * (t - 2) / 2,
         w2 = (t + 1) * t * (t - 1) / 6;
  return wm * v(i - 1) + w0 * v(i) + w1 * v(i + 1) + w2 * v(i + 2);
}

}  // namespace fluorosim
