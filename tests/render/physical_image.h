#pragma once
// The physical image computed from scratch for the tests (issue 18's table): the scalar pupil integral of a
// matched-medium objective
//   I(r, w) = 4 |∫₀¹ J0(k NA r ρ) exp(i k w (n − sqrt(n² − NA² ρ²))) ρ dρ|² · (k NA)² / 4π
// (composite Simpson, 2000 panels; a matched medium has no other aberration), integrated over each pixel by a
// 10 x 10 Gauss-Legendre rule. Shared by the CPU pipeline test and the GL test.
#include <math.h>  // ::j0

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "render/base/image.h"
#include "render/psf/psf_scalar.h"
#include "sampling/fluorophores.h"

namespace fluorosim::physics_test {
constexpr double kPi = 3.14159265358979323846;

// 4-point Lagrange in a profile tabulated at r = m · dr (even in r).
inline double profileAt(const std::vector<double>& p, double dr, double r) {
  double u = r / dr;
  int i = static_cast<int>(u);
  double t = u - i;
  auto v = [&](int m) { return p[std::abs(m)]; };
  return -t * (t - 1) * (t - 2) / 6 * v(i - 1) + (t + 1) * (t - 1) * (t - 2) / 2 * v(i) -
         (t + 1) * t * (t - 2) / 2 * v(i + 1) + (t + 1) * t * (t - 1) / 6 * v(i + 2);
}

struct Independent {
  double na = 1.4, n = 1.515, k = 2 * kPi / 0.52, dr = 0.002, rMax = 3.9;
  int panels = 2000;
  std::vector<double> rho, wr;   // Simpson nodes and weights (ρ dρ included)
  std::vector<double> bessel;    // J0(k NA r ρ) for every radius and node
  int nr = 0;
  Independent() {
    for (int i = 0; i <= panels; ++i) {
      double r = static_cast<double>(i) / panels, w = (i == 0 || i == panels) ? 1 : (i % 2 ? 4 : 2);
      rho.push_back(r);
      wr.push_back(w / (3.0 * panels) * r);
    }
    nr = static_cast<int>(rMax / dr) + 3;
    bessel.resize(static_cast<size_t>(nr) * rho.size());
    for (int m = 0; m < nr; ++m)
      for (size_t q = 0; q < rho.size(); ++q) bessel[m * rho.size() + q] = ::j0(k * na * m * dr * rho[q]);
  }
  // The normalised profile at offset w on the radius grid.
  std::vector<double> profile(double w) const {
    std::vector<std::complex<double>> pupil(rho.size());
    for (size_t q = 0; q < rho.size(); ++q) {
      double s = na * rho[q];
      pupil[q] = wr[q] * std::exp(std::complex<double>(0, k * w * (n - std::sqrt(n * n - s * s))));
    }
    std::vector<double> out(nr);
    const double norm = (k * na) * (k * na) / (4 * kPi);
    for (int m = 0; m < nr; ++m) {
      std::complex<double> a = 0;
      for (size_t q = 0; q < rho.size(); ++q) a += bessel[m * rho.size() + q] * pupil[q];
      out[m] = 4 * std::norm(a) * norm;
    }
    return out;
  }
  double at(const std::vector<double>& p, double r) const { return profileAt(p, dr, r); }
};

struct Case {
  Fluorophores f;
  ImageGeometry g;
};

inline Case emitters(double pixelUm, bool randomZ, uint32_t seed) {
  Case c;
  const int n = static_cast<int>(std::lround(2.6 / pixelUm));
  c.g = ImageGeometry::centred(n, n, pixelUm);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-0.8, 0.8), z(-0.5, 0.5);
  for (int e = 0; e < 60; ++e) c.f.push(static_cast<float>(xy(rng)), static_cast<float>(xy(rng)),
                                         randomZ ? static_cast<float>(z(rng)) : 0.0f, 1.0f, 0);
  return c;
}

inline std::vector<double> physicalImage(const Independent& ind, const Case& c) {
  std::vector<double> gx, gw, img(c.g.pixelCount(), 0.0);
  gaussLegendre(10, gx, gw);
  const double p = c.g.pixelUm;
  for (size_t e = 0; e < c.f.size(); ++e) {
    std::vector<double> prof = ind.profile(0.0 - c.f.z[e]);
    for (int j = 0; j < c.g.height; ++j)
      for (int i = 0; i < c.g.width; ++i) {
        double s = 0;
        for (int b = 0; b < 10; ++b)
          for (int a = 0; a < 10; ++a) {
            double x = c.g.pixelCentreX(i) + 0.5 * p * gx[a] - c.f.x[e], y = c.g.pixelCentreY(j) + 0.5 * p * gx[b] - c.f.y[e];
            s += gw[a] * gw[b] * ind.at(prof, std::sqrt(x * x + y * y));
          }
        img[static_cast<size_t>(j) * c.g.width + i] += s * p * p / 4;
      }
  }
  return img;
}

// Relative L2 difference of two images (b the reference).
inline double relL2(const Image& a, const Image& b) {
  double num = 0, den = 0;
  for (size_t i = 0; i < b.pixels.size(); ++i) {
    const double d = static_cast<double>(a.pixels[i]) - b.pixels[i];
    num += d * d, den += static_cast<double>(b.pixels[i]) * b.pixels[i];
  }
  return std::sqrt(num / den);
}

inline double relL2(const Image& a, const std::vector<double>& b) {
  double num = 0, den = 0;
  for (size_t i = 0; i < b.size(); ++i) num += (a.pixels[i] - b[i]) * (a.pixels[i] - b[i]), den += b[i] * b[i];
  return std::sqrt(num / den);
}

}  // namespace fluorosim::physics_test
