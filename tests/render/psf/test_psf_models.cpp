// PSF models against independent expectations: the Airy pattern, the analytic Born & Wolf axial profile, the
// standard resolution formulas, energy conservation, symmetry, and the focal shift into water.
#include <catch2/catch.hpp>

#include <math.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/psf/psf_model.h"
#include "render/psf/psf_scalar.h"

using namespace fluorosim;

namespace {

constexpr double kPi = 3.14159265358979323846;

PsfSpec spec(const char* model, int nx, int nz, double dx, double dz) {
  PsfSpec s = defaultPsfSpec();
  s.model = parsePsfModel(model);
  s.size = {nx, nx, nz};
  s.voxelUm = {dx, dx, dz};
  return s;
}

// Full width at half maximum of samples at the given spacing (linear interpolation of the crossings).
double fwhm(const std::vector<double>& v, double spacing) {
  size_t p = std::max_element(v.begin(), v.end()) - v.begin();
  double half = v[p] / 2;
  size_t l = p, r = p;
  while (l > 0 && v[l] > half) --l;
  while (r + 1 < v.size() && v[r] > half) ++r;
  REQUIRE(v[l] <= half);
  REQUIRE(v[r] <= half);
  double xl = l + (half - v[l]) / (v[l + 1] - v[l]);
  double xr = r - (half - v[r]) / (v[r - 1] - v[r]);
  return (xr - xl) * spacing;
}

std::vector<double> row(const Psf& p, int k) {
  std::vector<double> v(p.nx);
  for (int i = 0; i < p.nx; ++i) v[i] = p.at(i, p.ny / 2, k);
  return v;
}

std::vector<double> column(const Psf& p) {
  std::vector<double> v(p.nz);
  for (int k = 0; k < p.nz; ++k) v[k] = p.at(p.nx / 2, p.ny / 2, k);
  return v;
}

double maxOf(const Psf& p) { return *std::max_element(p.data.begin(), p.data.end()); }

// The standard widefield axial FWHM 0.88 λ / (n - sqrt(n² - NA²)).
double axialFwhmFormula(const PsfSpec& s) {
  return 0.88 * s.wavelengthNm * 1e-3 / (s.ni - std::sqrt(s.ni * s.ni - s.na * s.na));
}

}  // namespace

TEST_CASE("widefield PSF: lateral FWHM 0.51 lambda/NA and the standard axial FWHM", "[psf]") {
  for (const char* model : {"gibson-lanni", "born-wolf"}) {
    INFO(model);
    PsfSpec s = spec(model, 41, 1, 0.01, 0.1);
    Psf p = generatePsf(s);
    double lateral = fwhm(row(p, 0), 0.01), expect = 0.51 * 0.52 / 1.4;
    CHECK(std::abs(lateral / expect - 1) < 0.05);
  }
  PsfSpec s = spec("gibson-lanni", 3, 101, 0.01, 0.02);
  double axial = fwhm(column(generatePsf(s)), 0.02);
  CHECK(std::abs(axial / axialFwhmFormula(s) - 1) < 0.10);
}

TEST_CASE("in focus the PSF is the voxel-averaged Airy pattern", "[psf]") {
  // Independent: (2 J1(v)/v)², v = k·NA·r, averaged over each 65 nm voxel with a 12 x 12 Gauss-Legendre rule.
  PsfSpec s = spec("gibson-lanni", 17, 1, 0.065, 0.1);
  s.normalize = "peak";
  Psf p = generatePsf(s);
  const double kna = 2 * kPi / 0.52 * 1.4;
  std::vector<double> gx, gw;
  gaussLegendre(12, gx, gw);
  auto airy = [&](double r) {
    double v = kna * r;
    return v < 1e-9 ? 1.0 : std::pow(2 * ::j1(v) / v, 2);
  };
  std::vector<double> ref(17 * 17);
  for (int j = 0; j < 17; ++j)
    for (int i = 0; i < 17; ++i) {
      double sum = 0;
      for (int a = 0; a < 12; ++a)
        for (int b = 0; b < 12; ++b)
          sum += gw[a] * gw[b] * airy(std::hypot((i - 8 + gx[a] / 2) * 0.065, (j - 8 + gx[b] / 2) * 0.065));
      ref[j * 17 + i] = sum / 4;
    }
  double peak = ref[8 * 17 + 8], err = 0;
  for (int n = 0; n < 17 * 17; ++n) err = std::max(err, std::abs(p.data[n] - ref[n] / peak));
  CHECK(err < 2e-5);
}

TEST_CASE("Gibson-Lanni with matched indices equals Born & Wolf in the focal plane", "[psf]") {
  PsfSpec gl = spec("gibson-lanni", 33, 3, 0.05, 0.1), bw = spec("born-wolf", 33, 3, 0.05, 0.1);
  gl.normalize = bw.normalize = "peak";
  Psf a = generatePsf(gl), b = generatePsf(bw);
  double err = 0;
  for (int j = 0; j < 33; ++j)
    for (int i = 0; i < 33; ++i) err = std::max(err, static_cast<double>(std::abs(a.at(i, j, 1) - b.at(i, j, 1))));
  CHECK(err < 1e-3);
}

TEST_CASE("Born & Wolf's paraxial defocus overstates the axial FWHM at NA 1.4", "[psf]") {
  PsfSpec gl = spec("gibson-lanni", 3, 101, 0.01, 0.02), bw = spec("born-wolf", 3, 101, 0.01, 0.02);
  double fGl = fwhm(column(generatePsf(gl)), 0.02), fBw = fwhm(column(generatePsf(bw)), 0.02);
  // Born & Wolf on axis is exactly sinc²(k·NA²·z / (4n)): FWHM = 8·1.39156/(2π) · nλ/NA².
  CHECK(fBw == Approx(8 * 1.391557 / (2 * kPi) * 1.515 * 0.52 / 1.96).epsilon(0.01));
  INFO("GL " << fGl << " um, BW " << fBw << " um");
  CHECK(fBw / fGl > 1.3);
  CHECK(fBw / fGl < 1.6);
}

TEST_CASE("with matched indices the PSF is symmetric in z, also deep in the sample", "[psf]") {
  for (double depth : {0.0, 3.0}) {
    PsfSpec s = spec("gibson-lanni", 21, 21, 0.08, 0.1);
    s.depthUm = depth;
    s.normalize = "peak";
    Psf p = generatePsf(s);
    double err = 0;
    for (int k = 0; k < 21; ++k)
      for (int j = 0; j < 21; ++j)
        for (int i = 0; i < 21; ++i)
          err = std::max(err, static_cast<double>(std::abs(p.at(i, j, k) - p.at(i, j, 20 - k))));
    CHECK(err < 1e-6);
    CHECK(std::max_element(p.data.begin(), p.data.end()) - p.data.begin() == (10 * 21 + 10) * 21 + 10);
  }
}

TEST_CASE("an emitter 2 um deep in water under oil: peak at a positive offset, asymmetric in z", "[psf]") {
  PsfSpec s = spec("gibson-lanni", 3, 141, 0.02, 0.04);  // offsets -2.8 .. 2.8 um
  s.ns = 1.33;
  s.depthUm = 2;
  std::vector<double> c = column(generatePsf(s));
  size_t k = std::max_element(c.begin(), c.end()) - c.begin();
  double peakUm = (k - 70.0) * 0.04;
  INFO("peak at offset " << peakUm << " um");
  // The stage must go nominally deeper than the emitter: paraxially by depth·(ni/ns - 1) = 0.28 um; at NA 1.4
  // the literature's axial scaling factor of about 0.75-0.8 (actual/nominal) puts the peak at 0.5-0.7 um.
  CHECK(peakUm > 0.4);
  CHECK(peakUm < 0.8);
  // Marginal rays focus at larger nominal depths than paraxial ones: interference fringes (secondary maxima)
  // on the positive side, a smooth monotone tail on the negative side.
  bool secondary = false;
  for (size_t i = k + 5; i + 1 < c.size(); ++i)
    secondary = secondary || (c[i] > c[i - 1] && c[i] > c[i + 1] && c[i] > 0.05 * c[k]);
  CHECK(secondary);
  for (size_t i = 1; i < k; ++i) CHECK(c[i] > c[i - 1]);
  // Matched indices at the same depth stay symmetric: the asymmetry is the mismatch's.
  PsfSpec m = s;
  m.ns = 1.515;
  std::vector<double> cm = column(generatePsf(m));
  CHECK(std::max_element(cm.begin(), cm.end()) - cm.begin() == 70);
  CHECK(cm[60] == Approx(cm[80]).epsilon(1e-5));
}

TEST_CASE("every z slice of a widefield PSF carries the same energy over a large window", "[psf]") {
  for (double ns : {1.515, 1.33}) {
    for (const char* model : {"gibson-lanni", "born-wolf"}) {
      if (ns != 1.515 && std::string(model) == "born-wolf") continue;
      INFO(model << " ns " << ns);
      PsfSpec s = spec(model, 121, 21, 0.12, 0.1);  // a 14.5 um window, offsets -1 .. 1 um
      s.ns = ns;
      s.depthUm = ns == 1.515 ? 0 : 1;
      Psf p = generatePsf(s);
      double ref = p.sliceSum(10), worst = 0;
      for (int k = 0; k < p.nz; ++k) worst = std::max(worst, std::abs(p.sliceSum(k) / ref - 1));
      CHECK(worst < 0.02);
    }
  }
}

namespace {
// The largest difference between the default and a finer quadrature, in units of the peak, for a PSF 3 µm
// deep in water (peak-normalised).
double quadratureChange(const char* model, int n, int nz, double dz, const ScalarPsfOptions& finer) {
  PsfSpec s = spec(model, n, nz, 0.065, dz);
  s.ns = 1.33;
  s.depthUm = 3;
  s.normalize = "peak";
  Psf a = makeScalarPsf(s), b = makeScalarPsf(s, finer);
  double err = 0;
  for (size_t q = 0; q < a.data.size(); ++q) err = std::max(err, static_cast<double>(std::abs(a.data[q] - b.data[q])));
  return err;
}
}  // namespace

TEST_CASE("quadrature converges: doubling every node density changes the PSF by < 1e-5 of the peak", "[psf]") {
  ScalarPsfOptions fine;
  fine.nodeScale = 2;
  fine.radialStepScale = 0.5;
  fine.voxelNodes = 10;
  CHECK(quadratureChange("gibson-lanni", 25, 11, 0.3, fine) < 1e-5);
}

TEST_CASE("quadrature converges: the pupil panels of 8 rad agree with panels of 2 rad", "[psf]") {
  // The default pupil quadrature puts 16 Gauss-Legendre nodes on 8 rad of phase (exact to ~1e-16 for a pure
  // exponential); four times the density (the density used before the panels were widened) must agree with it
  // to far below the 1e-5 accuracy the PSF promises, for the aberrated widefield and the confocal models.
  ScalarPsfOptions dense;
  dense.nodeScale = 4;
  for (const char* model : {"gibson-lanni", "confocal"}) {
    const double err = quadratureChange(model, 41, 9, 0.4, dense);
    INFO(model << ": max difference " << err << " of the peak");
    CHECK(err < 1e-7);
  }
}

TEST_CASE("confocal PSF is narrower than widefield and close to the Gaussian approximation", "[psf]") {
  PsfSpec wf = spec("gibson-lanni", 41, 1, 0.01, 0.1), cf = wf;
  cf.model = PsfModel::Confocal;
  cf.pinholeAu = 1;
  cf.excitationNm = 488;
  double lw = fwhm(row(generatePsf(wf), 0), 0.01), lc = fwhm(row(generatePsf(cf), 0), 0.01);
  CHECK(lc < 0.95 * lw);  // at 1 AU the lateral gain is small; a 0.25 AU pinhole approaches 1/sqrt(2)
  PsfSpec closed = cf;
  closed.pinholeAu = 0.25;
  CHECK(fwhm(row(generatePsf(closed), 0), 0.01) < 0.8 * lw);
  GaussianSigmas g = confocalGaussianSigmas(1.4, 520, 488, 1.515, 1);
  INFO("widefield FWHM " << lw << " um, confocal FWHM " << lc << " um, Gaussian sigma " << g.lateralUm << " um");
  CHECK(std::abs(lc / 2.35482 / g.lateralUm - 1) < 0.10);
  PsfSpec wz = spec("gibson-lanni", 3, 81, 0.01, 0.02), cz = wz;
  cz.model = PsfModel::Confocal;
  double aw = fwhm(column(generatePsf(wz)), 0.02), ac = fwhm(column(generatePsf(cz)), 0.02);
  CHECK(ac < 0.9 * aw);
  // Both sub-models Gaussian: exactly Zhang et al.'s confocal sigmas.
  PsfSpec gg = spec("confocal", 41, 1, 0.01, 0.1);
  auto sub = std::make_shared<PsfSpec>(gg);
  sub->model = PsfModel::Gaussian;
  gg.emission = sub;
  double lg = fwhm(row(generatePsf(gg), 0), 0.01);
  CHECK(lg == Approx(2.35482 * g.lateralUm).epsilon(0.01));
}

TEST_CASE("Gaussian confocal sigmas tend to their limits for small and large pinholes", "[psf]") {
  const double kem = 2 * kPi / 0.52, kex = 2 * kPi / 0.488;
  GaussianSigmas small = confocalGaussianSigmas(1.4, 520, 488, 1.515, 0.07);
  CHECK(small.lateralUm == Approx(std::sqrt(2.0) / (1.4 * std::hypot(kem, kex))).epsilon(0.01));
  CHECK(small.axialUm == Approx(2 * std::sqrt(6.0) * 1.515 / (1.96 * std::hypot(kem, kex))).epsilon(0.02));
  GaussianSigmas tiny = confocalGaussianSigmas(1.4, 520, 488, 1.515, 0.01);
  CHECK(tiny.lateralUm == Approx(small.lateralUm).epsilon(0.01));
  GaussianSigmas wide = confocalGaussianSigmas(1.4, 520, 488, 1.515, 60);
  CHECK(wide.lateralUm == Approx(widefieldGaussianSigmas(1.4, 488, 1.515).lateralUm).epsilon(0.03));
  GaussianSigmas one = confocalGaussianSigmas(1.4, 520, 488, 1.515, 1);
  CHECK(one.lateralUm < widefieldGaussianSigmas(1.4, 520, 1.515).lateralUm);
  CHECK(one.lateralUm > small.lateralUm);
}

TEST_CASE("normalisation: slice at offset 0 sums to 1, or peak 1 and the default spec is the paper's", "[psf]") {
  PsfSpec s = spec("gibson-lanni", 15, 6, 0.1, 0.2);  // even nz: offset 0 lies between slices 2 and 3
  Psf p = generatePsf(s);
  CHECK(0.5 * (p.sliceSum(2) + p.sliceSum(3)) == Approx(1).epsilon(1e-6));
  s.normalize = "peak";
  CHECK(maxOf(generatePsf(s)) == Approx(1).epsilon(1e-6));
  PsfSpec d = defaultPsfSpec();
  CHECK(d.model == PsfModel::GibsonLanni);
  CHECK(d.size == std::array<int, 3>{150, 150, 41});
  CHECK(d.voxelUm[0] == 0.065);
  CHECK(d.voxelUm[2] == 0.1);
  CHECK(d.na == 1.4);
  CHECK(d.ni == 1.515);
  CHECK(d.ns == 1.515);
  CHECK(d.wavelengthNm == 520);
  CHECK(d.depthUm == 0);
}
