// The continuous PSF (render/psf/psf_field.h) against independent values: the analytic Airy pattern and
// Gaussian, Parseval's energy, direct pupil quadrature at offsets between the field's nodes, and the
// analytic pixel integral of a Gaussian.
#include <math.h>  // ::j1

#include <catch2/catch.hpp>
#include <cmath>

#include "render/psf/psf_field.h"
#include "render/psf/psf_model.h"
#include "render/psf/psf_scalar.h"

using namespace fluorosim;

namespace {
constexpr double kPi = 3.14159265358979323846;

PsfSpec spec(PsfModel m, double na = 1.4, double nm = 520, double n = 1.515) {
  PsfSpec s = defaultPsfSpec();
  s.model = m;
  s.na = na;
  s.wavelengthNm = nm;
  s.ni = s.ni0 = s.ns = s.ng = s.ng0 = n;
  return s;
}
}  // namespace

TEST_CASE("continuous PSF: born-wolf in focus is the normalised Airy pattern", "[psf-field]") {
  PsfSpec s = spec(PsfModel::BornWolf);
  auto f = PsfField::make(s, 0, 0, 0, 2);
  const double kna = 2 * kPi / 0.52 * 1.4;
  const double peak = kna * kna / (4 * kPi);  // (2 J1(v)/v)² = 1 at v = 0, over the plane's energy 4π/(k NA)²
  double worst = 0;
  for (double r = 0; r < 3; r += 0.0137) {
    double v = kna * r, airy = v < 1e-9 ? 1.0 : std::pow(2 * ::j1(v) / v, 2);
    worst = std::max(worst, std::fabs(f->at(r, 0) - peak * airy) / peak);
  }
  CHECK(worst < 1e-6);
}

TEST_CASE("continuous PSF: the gaussian model is the normalised 3D Gaussian", "[psf-field]") {
  PsfSpec s = spec(PsfModel::Gaussian);
  auto f = PsfField::make(s, -1, 1, 0, 2);
  GaussianSigmas g = widefieldGaussianSigmas(1.4, 520, 1.515);
  double worst = 0;
  for (double w : {-0.93, -0.31, 0.0, 0.0731, 0.58})
    for (double r = 0; r < 0.5; r += 0.011) {
      double e = std::exp(-r * r / (2 * g.lateralUm * g.lateralUm) - w * w / (2 * g.axialUm * g.axialUm)) /
                 (2 * kPi * g.lateralUm * g.lateralUm);
      worst = std::max(worst, std::fabs(f->at(r, w) - e) / f->at(0, 0));
    }
  CHECK(worst < 1e-6);
}

TEST_CASE("continuous PSF: every plane carries the model's light, whatever the depth", "[psf-field]") {
  // Gibson-Lanni, oil objective, emitter 5 µm deep in water: the plane integral of the field over its
  // reach (trapezoid on a fine radius grid) is 1 less the light beyond the reach, at every offset.
  PsfSpec s = spec(PsfModel::GibsonLanni);
  s.ns = 1.33;
  s.depthUm = 5;
  auto f = PsfField::make(s, -1, 1, 0, 2);
  for (double w : {-0.8, 0.0, 0.45}) {
    double e = 0, dr = 0.002;
    for (double r = dr / 2; r < f->reachUm(); r += dr) e += 2 * kPi * r * f->at(r, w) * dr;
    INFO("offset " << w << " energy " << e);
    CHECK(e > 0.97);
    CHECK(e < 1.0 + 1e-6);
  }
}

TEST_CASE("continuous PSF: between its offset nodes it matches direct pupil quadrature", "[psf-field]") {
  for (PsfModel m : {PsfModel::GibsonLanni, PsfModel::BornWolf}) {
    PsfSpec s = spec(m);
    if (m == PsfModel::GibsonLanni) s.ns = 1.33, s.depthUm = 3;
    auto f = PsfField::make(s, -1.5, 1.5, 0, 2);
    std::vector<double> offs{-1.234567, -0.3331, 0.0123, 0.777};
    RadialProfiles direct = radialProfiles(s, offs, 3.0);
    double worst = 0, peak = 0;
    for (size_t z = 0; z < offs.size(); ++z)
      for (double r = 0; r < 2.5; r += 0.0173) {
        double d = direct.at(z, r) / f->planeEnergy();
        peak = std::max(peak, d);
        worst = std::max(worst, std::fabs(f->at(r, offs[z]) - d));
      }
    INFO(psfModelName(m) << " worst " << worst / peak);
    CHECK(worst / peak < 2e-5);
  }
}

TEST_CASE("continuous PSF: the pixel rule integrates a Gaussian as the analytic erf product", "[psf-field]") {
  PsfSpec s = spec(PsfModel::Gaussian);
  auto f = PsfField::make(s, 0, 0, 0, 2);
  GaussianSigmas g = widefieldGaussianSigmas(1.4, 520, 1.515);
  std::vector<double> row;
  f->row(0, row);
  for (double p : {0.03, 0.065, 0.1, 0.16, 0.2}) {
    PixelRule rule = f->pixelRule(p);
    double worst = 0, peak = 0;
    for (double u = -0.31; u < 0.3; u += 0.0371)
      for (double v = -0.2; v < 0.3; v += 0.0533) {
        auto box = [&](double c) {
          double q = g.lateralUm * std::sqrt(2.0);
          return 0.5 * (std::erf((c + p / 2) / q) - std::erf((c - p / 2) / q));
        };
        double e = box(u) * box(v);
        peak = std::max(peak, e);
        worst = std::max(worst, std::fabs(f->pixelIntegral(row, u, v, rule) - e));
      }
    INFO("pixel " << p << " worst " << worst / peak);
    CHECK(worst / peak < 1e-6);
  }
}

TEST_CASE("continuous PSF: a scene too deep for it is refused before any work, with what to change", "[psf-field]") {
  PsfSpec s = spec(PsfModel::GibsonLanni);
  CHECK_THROWS_WITH(PsfField::make(s, -400, 400, 60, 2),
                    Catch::Contains("psf: the continuous PSF for this scene would hold") &&
                        Catch::Contains("--image-model point-lookup"));
}
