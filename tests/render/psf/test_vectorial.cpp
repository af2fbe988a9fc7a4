// The vectorial model (docs/psf.md, "The vectorial model"): Richards-Wolf focusing through Gibson-Lanni's
// stratified media, freely rotating dipoles. Checked against expectations computed here:
// - a second, independent computation of the image: the field of an x, a y and a z dipole built in the pupil
//   from the dipole's far field (its p and s components in the sample, the Fresnel transmissions sample →
//   coverslip → immersion interface by interface, the plane-wave weight kz,i/kz,s of the dipole's angular
//   spectrum, the aplanatic apodisation 1/sqrt(cos θi)), then focused by a direct two-dimensional
//   quadrature over the pupil (ρ and the azimuth ϕ), |Ex|² + |Ey|² averaged over the three dipoles. This does
//   not use the Bessel-order reduction (I0, I1, I2) the model's code is built on;
// - energy through focus: every plane carries the same light (Parseval), measured on the profiles;
// - the scalar limit: the difference from gibson-lanni falls as NA falls (stated at NA 0.5, 0.9, 1.4).
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>

#include "render/pipeline/pipeline.h"
#include "render/psf/psf_field.h"
#include "render/psf/psf_scalar.h"
#include "tests/render/physical_image.h"

using namespace fluorosim;

namespace {

constexpr double kPi = 3.14159265358979323846;
using cd = std::complex<double>;

cd root(double n, double s) {
  double d = n * n - s * s;
  return d >= 0 ? cd(std::sqrt(d), 0) : cd(0, std::sqrt(-d));
}

// The pupil-plane vector field of dipole mu, focused by direct 2-D quadrature: intensity at (r, φ) for an emitter
// at depth d with the focus at nominal depth F (no glass mismatch).
struct DipoleImage {
  double na = 1.4, ni = 1.515, ni0 = 1.515, ng = 1.515, ns = 1.515, ti0 = 150, k = 2 * kPi / 0.52;
  double intensity(double r, double phi, double d, double F) const {
    const int nphi = 96, panels = 400;
    const double rc = ns < na ? ns / na : 1.0;
    double total = 0;
    for (int dip = 0; dip < 3; ++dip) {
      const double mu[3] = {dip == 0 ? 1.0 : 0.0, dip == 1 ? 1.0 : 0.0, dip == 2 ? 1.0 : 0.0};
      cd ex = 0, ey = 0;
      for (int piece = 0; piece < (rc < 1 ? 2 : 1); ++piece)
        for (int i = 0; i <= panels; ++i) {
          // Simpson in t, ρ = rc (1 − (1 − t)²) below the critical angle, rc + (1 − rc) t² above it.
          double t = double(i) / panels, w = (i == 0 || i == panels) ? 1 : (i % 2 ? 4 : 2), rho, jac;
          if (piece == 0) rho = rc * (1 - (1 - t) * (1 - t)), jac = 2 * rc * (1 - t);
          else rho = rc + (1 - rc) * t * t, jac = 2 * (1 - rc) * t;
          const double wt = w / (3.0 * panels) * jac * rho;
          if (wt == 0) continue;  // the ends of the substitution (ρ = 0 and the critical angle, where cs = 0)
          const double s = na * rho;
          const cd ci = root(ni, s), cg = root(ng, s), cs = root(ns, s);
          // Interface by interface: s-polarised t = 2 n1 cos1 / (n1 cos1 + n2 cos2), p-polarised
          // t = 2 n1 cos1 / (n2 cos1 + n1 cos2), with n·cos = the roots above (cos = root / n).
          const cd tsSG = 2.0 * cs / (cs + cg), tsGI = 2.0 * cg / (cg + ci);
          const cd tpSG = 2.0 * cs / (ng * cs / ns + ns * cg / ng), tpGI = 2.0 * cg / (ni * cg / ng + ng * ci / ni);
          // The dipole's field as plane waves in the sample carries 1/kz,s (Weyl); far in the immersion each
          // plane wave gives kz,i (stationary phase): the angular spectrum arrives times ci/cs.
          const cd ts = tsSG * tsGI * ci / cs, tp = tpSG * tpGI * ci / cs;
          const cd cosS = cs / ns, sinS = s / ns, apod = 1.0 / std::sqrt(ci / ni);
          const cd phase = std::exp(cd(0, k) * (d * cs + (ti0 - F) * ci - ti0 * root(ni0, s)));
          for (int j = 0; j < nphi; ++j) {
            const double v = 2 * kPi * j / nphi, cv = std::cos(v), sv = std::sin(v);
            // Far field in the sample: p along (cos θs cos ϕ, cos θs sin ϕ, −sin θs), s along (−sin ϕ, cos ϕ, 0).
            const cd ep = mu[0] * cosS * cv + mu[1] * cosS * sv - mu[2] * sinS;
            const cd es = -mu[0] * sv + mu[1] * cv;
            // In the pupil: p radial, s azimuthal.
            const cd px = tp * ep * cv - ts * es * sv, py = tp * ep * sv + ts * es * cv;
            const cd kern = wt * (2 * kPi / nphi) * apod * phase * std::exp(cd(0, k * s * r * std::cos(v - phi)));
            ex += px * kern, ey += py * kern;
          }
        }
      total += std::norm(ex) + std::norm(ey);
    }
    return total / 3;
  }
};

PsfSpec vectorialSpec(double na, double ns, double depth) {
  PsfSpec s = defaultPsfSpec();
  s.model = PsfModel::Vectorial;
  s.na = na;
  s.ns = ns;
  s.depthUm = depth;
  return s;
}

}  // namespace

TEST_CASE("vectorial: the profile is the dipoles' image by an independent 2-D pupil quadrature", "[psf][vectorial]") {
  struct Case {
    double na, ns, depth, w;
  };
  for (const Case& c : {Case{1.4, 1.515, 0, 0}, Case{1.4, 1.515, 0, 0.6}, Case{1.4, 1.33, 0, 0.3},
                        Case{1.4, 1.33, 2.0, 0.8}, Case{0.9, 1.33, 1.0, -0.4}}) {
    DipoleImage ind;
    ind.na = c.na, ind.ns = c.ns;
    RadialProfiles P = radialProfiles(vectorialSpec(c.na, c.ns, c.depth), {c.w}, 1.5);
    const double F = c.depth + c.w;  // nominal focal depth: the emitter's depth plus the offset
    // The model is unnormalised in its own units: compare shapes, relative to r = 0.
    const double i0 = ind.intensity(0, 0, c.depth, F), p0 = P.at(0, 0);
    double worst = 0;
    for (double r : {0.05, 0.12, 0.2, 0.31, 0.45, 0.7, 1.1})
      for (double phi : {0.0, 0.7}) {
        const double a = ind.intensity(r, phi, c.depth, F) / i0, b = P.at(0, r) / p0;
        REQUIRE(std::isfinite(a));
        REQUIRE(std::isfinite(b));
        worst = std::max(worst, std::fabs(a - b));
      }
    INFO("NA " << c.na << ", ns " << c.ns << ", depth " << c.depth << ", offset " << c.w
               << ": worst |difference| relative to the centre " << worst);
    CHECK(worst < 2e-5);
  }
}

TEST_CASE("vectorial: every plane carries the same light, the normalised field integrates to 1", "[psf][vectorial]") {
  for (double ns : {1.515, 1.33}) {
    const PsfSpec spec = vectorialSpec(1.4, ns, ns < 1.5 ? 1.0 : 0.0);
    const std::vector<double> offs{-1.5, -0.4, 0.0, 0.7, 2.0};
    RadialProfiles P = radialProfiles(spec, offs, 80.0);
    const double e = planeEnergy(spec);
    for (size_t z = 0; z < offs.size(); ++z) {
      double acc = 0;
      for (int m = 1; m < P.nr; ++m) acc += 2 * kPi * m * P.drUm * P.intensity[z * P.nr + m] * P.drUm;
      INFO("ns " << ns << ", offset " << offs[z] << ": plane integral / Parseval energy " << acc / e);
      CHECK(acc / e == Approx(1).margin(2e-3));  // the light beyond 80 um (a widefield tail falls as 1/r³)
    }
  }
  // The continuous field is normalised by that energy: its in-focus plane integrates to 1 within its reach.
  auto field = PsfField::make(vectorialSpec(1.4, 1.515, 0), -1, 1, 0, 2);
  std::vector<double> row;
  field->row(0.0, row);
  double acc = 0;
  for (int m = 1; m < field->radii(); ++m) acc += 2 * kPi * m * field->drUm() * row[m] * field->drUm();
  CHECK(acc == Approx(1).margin(0.012));  // the reach keeps at least 99% of a plane
}

TEST_CASE("vectorial: converges to the scalar model as NA falls", "[psf][vectorial]") {
  // Matched oil: the difference is the vectorial physics (the z field, the apodisation 1/sqrt(cos θ)); it falls
  // with NA. docs/psf.md states the values.
  double last = 1;
  for (double na : {1.4, 0.9, 0.5, 0.25}) {
    PsfSpec v = vectorialSpec(na, 1.515, 0), g = v;
    g.model = PsfModel::GibsonLanni;
    const double reach = 3 * 0.52 / na;
    RadialProfiles a = radialProfiles(v, {0.0, 0.5}, reach), b = radialProfiles(g, {0.0, 0.5}, reach);
    const double ea = planeEnergy(v), eb = planeEnergy(g);
    double num = 0, den = 0;
    for (size_t z = 0; z < 2; ++z)
      for (int m = 0; m < a.nr && m < b.nr; ++m) {
        const double r = m * a.drUm, x = a.intensity[z * a.nr + m] / ea, y = b.intensity[z * b.nr + m] / eb;
        num += r * (x - y) * (x - y), den += r * y * y;
      }
    const double d = std::sqrt(num / den);
    INFO("NA " << na << ": relative L2 difference from gibson-lanni " << d);
    CHECK(d < last);
    last = d;
  }
  CHECK(last < 0.01);
}

TEST_CASE("vectorial: the engines meet the contract, as widefield and as a confocal emission sub-model", "[psf][vectorial]") {
  const ImageGeometry g = ImageGeometry::centred(40, 40, 0.08);
  Fluorophores f;
  for (int e = 0; e < 60; ++e)
    f.push(float(-1.2 + 0.04 * e), float(1.1 - 0.037 * e), float(0.6 * std::sin(0.7 * e)), 1.0f, 0);
  auto fp = std::make_shared<const Fluorophores>(f);
  PsfSpec widefield = vectorialSpec(1.4, 1.33, 1.0), confocal = defaultPsfSpec();
  confocal.model = PsfModel::Confocal;
  confocal.emission = std::make_shared<PsfSpec>(vectorialSpec(1.4, 1.515, 0));
  Pipeline p;
  for (const PsfSpec& spec : {widefield, confocal}) {
    RenderSettings rs;
    rs.imageModel = ImageModel::PixelIntegrated;
    const Image ref = p.expected(fp, nullptr, g, {0.2}, rs, &spec).stack->planes.at(0);
    for (Algorithm a : {Algorithm::Gather, Algorithm::Fourier}) {
      rs.algorithm = a;
      const Image im = p.expected(fp, nullptr, g, {0.2}, rs, &spec).stack->planes.at(0);
      const double err = physics_test::relL2(im, ref);
      INFO(psfModelName(spec.model) << " " << algorithmName(a) << ": " << err);
      CHECK(err < 1e-5);
    }
  }
  // The vectorial image differs from the scalar one by what the scalar model leaves out (at NA 1.4, a lot).
  PsfSpec scalar = widefield;
  scalar.model = PsfModel::GibsonLanni;
  RenderSettings rs;
  rs.imageModel = ImageModel::PixelIntegrated;
  const Image v = p.expected(fp, nullptr, g, {0.2}, rs, &widefield).stack->planes.at(0);
  const Image s = p.expected(fp, nullptr, g, {0.2}, rs, &scalar).stack->planes.at(0);
  CHECK(physics_test::relL2(v, s) > 0.03);
}
