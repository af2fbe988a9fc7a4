// Depth-variant PSFs (docs/psf.md, "Depth-variant PSFs"): every emitter sees the Gibson-Lanni PSF of its own
// depth z − coverslip. Checked against expectations computed here, not by the code under test:
// - the pixel-integrated image of emitters at random depths in water under an NA 1.4 oil objective, against
//   the textbook Gibson & Lanni (1991) optical path evaluated per emitter,
//     OPD(ρ) = d·sqrt(ns² − s²) + (ti0 − F)·sqrt(ni² − s²) − ti0·sqrt(ni0² − s²),  s = NA·ρ,
//   (d the emitter's depth, F = focal z − coverslip z the nominal focal depth; the decaying branch beyond the
//   critical angle), the pupil integral by composite Simpson split at the branch point ρ = ns/NA with a
//   square-root substitution, the pixels by 10 x 10 Gauss-Legendre, normalised to the plane energy of an
//   emitter at the coverslip, 4π/(k NA)²;
// - a matched medium, where depth cannot matter: the depth-variant image is the depth-invariant one;
// - the paraxial focal shift: at low NA an emitter at depth d is brightest at nominal focal depth d·ni/ns;
// - every CPU engine against the reference under depth variance (the accuracy contract, 1e-5);
// - the scene keys' rules (both keys, an emitter above the coverslip, a measured PSF).
#include <catch2/catch.hpp>

#include <math.h>  // ::j0

#include <cmath>
#include <complex>
#include <random>

#include "render/base/error.h"
#include "render/pipeline/pipeline.h"
#include "render/scene/scene_write.h"
#include "render/io/tiff_io.h"
#include "tests/render/physical_image.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;
using physics_test::kPi;
using physics_test::relL2;

namespace {

using cd = std::complex<double>;

cd decaying(double n, double s) {
  double d = n * n - s * s;
  return d >= 0 ? cd(std::sqrt(d), 0) : cd(0, std::sqrt(-d));
}

// The Gibson-Lanni pupil integral of one emitter, tabulated on r = m · dr (no glass mismatch).
struct GibsonLanni {
  double na = 1.4, ni = 1.515, ni0 = 1.515, ns = 1.33, ti0 = 150, k = 2 * kPi / 0.52, dr = 0.002, rMax = 3.9;
  std::vector<double> rho, wr;  // ρ nodes and weights (ρ dρ and the substitution's Jacobian included)

  void nodes(int panels) {
    rho.clear(), wr.clear();
    const double rc = ns < na ? ns / na : 1.0;
    // [0, rc]: ρ = rc (1 − (1 − t)²); [rc, 1]: ρ = rc + (1 − rc) t²; t in [0, 1], Simpson in t.
    for (int piece = 0; piece < (rc < 1 ? 2 : 1); ++piece)
      for (int i = 0; i <= panels; ++i) {
        double t = static_cast<double>(i) / panels, w = (i == 0 || i == panels) ? 1 : (i % 2 ? 4 : 2);
        double r, jac;
        if (piece == 0) r = rc * (1 - (1 - t) * (1 - t)), jac = 2 * rc * (1 - t);
        else r = rc + (1 - rc) * t * t, jac = 2 * (1 - rc) * t;
        rho.push_back(r);
        wr.push_back(w / (3.0 * panels) * jac * r);
      }
  }
  // The normalised intensity profile of an emitter at depth d with the focus at nominal depth F.
  std::vector<double> profile(double d, double F) const {
    std::vector<cd> pupil(rho.size());
    for (size_t q = 0; q < rho.size(); ++q) {
      double s = na * rho[q];
      cd opd = d * decaying(ns, s) + (ti0 - F) * decaying(ni, s) - ti0 * decaying(ni0, s);
      pupil[q] = wr[q] * std::exp(cd(0, k) * opd);
    }
    const int nr = static_cast<int>(rMax / dr) + 3;
    std::vector<double> out(nr);
    const double norm = (k * na) * (k * na) / (4 * kPi);  // 1 / the plane energy at the coverslip
    for (int m = 0; m < nr; ++m) {
      cd a = 0;
      const double x = k * na * m * dr;
      for (size_t q = 0; q < rho.size(); ++q) a += ::j0(x * rho[q]) * pupil[q];
      out[m] = 4 * std::norm(a) * norm;
    }
    return out;
  }
};

// The pixel-integrated image of f at focal z, coverslip at c, every emitter with its own depth.
std::vector<double> truthImage(const GibsonLanni& gl, const Fluorophores& f, const ImageGeometry& g, double focus,
                               double c) {
  std::vector<double> gx, gw, img(g.pixelCount(), 0.0);
  gaussLegendre(10, gx, gw);
  const double p = g.pixelUm;
  for (size_t e = 0; e < f.size(); ++e) {
    std::vector<double> prof = gl.profile(f.z[e] - c, focus - c);
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i) {
        double s = 0;
        for (int b = 0; b < 10; ++b)
          for (int a = 0; a < 10; ++a) {
            double x = g.pixelCentreX(i) + 0.5 * p * gx[a] - f.x[e], y = g.pixelCentreY(j) + 0.5 * p * gx[b] - f.y[e];
            s += gw[a] * gw[b] * physics_test::profileAt(prof, gl.dr, std::sqrt(x * x + y * y));
          }
        img[static_cast<size_t>(j) * g.width + i] += f.brightness[e] * s * p * p / 4;
      }
  }
  return img;
}

// n emitters of brightness 1, x and y uniform in [-half, half], z uniform in [z0, z1].
Fluorophores emittersIn(int n, double half, double z0, double z1, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-half, half), z(z0, z1);
  Fluorophores f;
  for (int e = 0; e < n; ++e) {
    const double x = xy(rng), y = xy(rng);
    f.push(float(x), float(y), float(z(rng)), 1.0f, 0);
  }
  return f;
}

PsfSpec waterUnderOil(double coverslipZ) {
  PsfSpec s = defaultPsfSpec();
  s.ns = 1.33;
  s.depthVariant = true;
  s.coverslipGiven = true;
  s.coverslipZUm = coverslipZ;
  return s;
}

Image render(Pipeline& p, const Fluorophores& f, const ImageGeometry& g, double focus, const PsfSpec& spec,
             Algorithm a, ImageModel model = ImageModel::PixelIntegrated) {
  RenderSettings rs;
  rs.algorithm = a;
  rs.imageModel = model;
  auto fp = std::make_shared<const Fluorophores>(f);
  std::shared_ptr<const Psf> grid;
  if (model == ImageModel::PointLookup && !spec.depthVariant) grid = std::make_shared<const Psf>(makePsf(spec));
  return p.expected(fp, grid, g, {focus}, rs, &spec).stack->planes.at(0);
}


}  // namespace

TEST_CASE("depth variance: each emitter's PSF is the Gibson-Lanni PSF of its own depth", "[psf][depth-variant]") {
  GibsonLanni gl;
  gl.nodes(1500);
  const ImageGeometry g = ImageGeometry::centred(26, 26, 0.1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(-0.6, 0.6), depth(0.0, 6.0);
  for (double c : {0.0, -2.5}) {
    Fluorophores f;
    for (int e = 0; e < 8; ++e) f.push(float(xy(rng)), float(xy(rng)), float(c + depth(rng)), 1.0f, 0);
    f.push(0.1f, -0.2f, float(c), 1.0f, 0);  // on the coverslip: the evanescent light is there
    Pipeline p;
    for (double focus : {c + 0.5, c + 3.0}) {
      std::vector<double> t = truthImage(gl, f, g, focus, c);
      Image truth(g);
      for (size_t i = 0; i < t.size(); ++i) truth.pixels[i] = static_cast<float>(t[i]);
      Image ref = render(p, f, g, focus, waterUnderOil(c), Algorithm::Reference);
      double err = relL2(ref, truth);
      INFO("coverslip " << c << ", focus " << focus << ": reference against the per-emitter Gibson-Lanni image "
                        << err);
      CHECK(err < 2e-5);
      // And the depth-invariant PSF (every emitter at depth_um = 0) is a different image: the check can fail.
      PsfSpec inv = waterUnderOil(c);
      inv.depthVariant = false;
      inv.coverslipGiven = false;
      CHECK(relL2(render(p, f, g, focus, inv, Algorithm::Reference), truth) > 0.05);
    }
  }
}

TEST_CASE("depth variance in a matched medium changes nothing", "[psf][depth-variant]") {
  const ImageGeometry g = ImageGeometry::centred(24, 24, 0.08);
  const Fluorophores f = emittersIn(30, 0.7, 0.0, 4.0, 3);
  PsfSpec matched = defaultPsfSpec(), variant = matched;
  variant.depthVariant = true;  // coverslip at -depth_um = 0
  Pipeline p;
  for (double focus : {0.4, 2.0}) {
    double d = relL2(render(p, f, g, focus, variant, Algorithm::Reference),
                     render(p, f, g, focus, matched, Algorithm::Reference));
    INFO("focus " << focus << ": " << d);
    CHECK(d < 2e-6);
  }
}

TEST_CASE("depth variance at low NA: an emitter at depth d is brightest at nominal depth d ni / ns",
          "[psf][depth-variant]") {
  // Paraxial optics through a flat interface: moving the focus by Δ in the immersion moves it by Δ ns/ni in the
  // sample. At NA 0.5 the marginal rays' ratio (tan θi / tan θs = 0.862) and the paraxial one (0.878) bracket it.
  PsfSpec s = defaultPsfSpec();
  s.na = 0.5;
  s.ns = 1.33;
  s.depthVariant = true;
  const ImageGeometry g = ImageGeometry::centred(5, 5, 0.2);
  Fluorophores f;
  const double d = 20;
  f.push(0, 0, float(d), 1.0f, 0);
  Pipeline p;
  double best = 0, bestF = 0;
  for (double focus = 20; focus <= 25; focus += 0.05) {
    double v = render(p, f, g, focus, s, Algorithm::Reference).pixels[12];
    if (v > best) best = v, bestF = focus;
  }
  const double ratio = d / bestF;  // true / apparent depth
  INFO("brightest at nominal depth " << bestF << " um: true / apparent " << ratio);
  CHECK(ratio > 0.855);
  CHECK(ratio < 0.885);
}

TEST_CASE("depth variance: every CPU engine meets the contract against the reference", "[psf][depth-variant]") {
  // A thick specimen: emitters through 6 um of water under oil, a 48 x 48 image of 0.1 um pixels.
  const ImageGeometry g = ImageGeometry::centred(48, 48, 0.1);
  const Fluorophores f = emittersIn(200, 2.0, 0.0, 6.0, 11);
  const PsfSpec spec = waterUnderOil(0.0);
  Pipeline p;
  for (double focus : {1.0, 4.5}) {
    Image ref = render(p, f, g, focus, spec, Algorithm::Reference);
    for (Algorithm a : {Algorithm::Gather, Algorithm::Splat, Algorithm::Fourier}) {
      double err = relL2(render(p, f, g, focus, spec, a), ref);
      INFO(algorithmName(a) << " at focus " << focus << ": " << err);
      CHECK(err < 1e-5);
    }
    // Point-lookup (the paper's model) under depth variance, on a grid at the pixel pitch (the fast engines
    // resample others, the reference does not): every engine against its reference too.
    PsfSpec grid = spec;
    grid.voxelUm = {0.1, 0.1, 0.1};
    grid.size = {61, 61, 81};
    Image plRef = render(p, f, g, focus, grid, Algorithm::Reference, ImageModel::PointLookup);
    for (Algorithm a : {Algorithm::Gather, Algorithm::Splat, Algorithm::Fourier}) {
      double err = relL2(render(p, f, g, focus, grid, a, ImageModel::PointLookup), plRef);
      INFO("point-lookup " << algorithmName(a) << " at focus " << focus << ": " << err);
      CHECK(err < 1e-5);
    }
  }
}

TEST_CASE("depth variance: a deeper emitter is dimmer, by the light beyond the critical angle", "[psf][depth-variant]") {
  // At the coverslip the supercritical (evanescent) part of the pupil, NA ρ > ns, reaches the objective; a few
  // wavelengths deep it has decayed: the plane's light falls by the pupil's share beyond ρ = ns/NA, 1 − (ns/NA)².
  const ImageGeometry g = ImageGeometry::centred(200, 200, 0.1);
  const PsfSpec spec = waterUnderOil(0.0);
  Pipeline p;
  auto total = [&](double z) {
    Fluorophores f;
    f.push(0, 0, float(z), 1.0f, 0);
    Image im = render(p, f, g, z, spec, Algorithm::Reference);
    double s = 0;
    for (float v : im.pixels) s += v;
    return s;
  };
  const double atCoverslip = total(0.0), deep = total(3.0);
  const double expected = 1 - (1.33 / 1.4) * (1.33 / 1.4);
  INFO("light at the coverslip " << atCoverslip << ", 3 um deep " << deep);
  // The plane's whole light (Parseval over the pupil) falls by exactly that share.
  PsfSpec deepSpec = spec, surface = spec;
  deepSpec.depthVariant = surface.depthVariant = false;
  deepSpec.depthUm = 3;
  // What is left of the evanescent part at depth d: ∫ exp(−2kd·sqrt(NA²ρ² − ns²)) 2ρ dρ over ρ > ns/NA, which is
  // 2 / ((2kd)² NA²) once kd >> 1.
  const double k = 2 * kPi / 0.52, left = 2 / ((2 * k * 3) * (2 * k * 3) * 1.4 * 1.4);
  CHECK(planeEnergy(deepSpec) / planeEnergy(surface) == Approx(1 - expected + left).epsilon(1e-5));
  // In the image: at the coverslip the 20 um window holds the plane's light but for what the PSF's reach drops (at
  // most 1%, psf_field.h); deep in water the rays near grazing incidence also carry some light beyond the window.
  CHECK(atCoverslip == Approx(1).margin(0.01));
  CHECK(deep / atCoverslip < 1 - expected + 0.005);
  CHECK(deep / atCoverslip > 1 - expected - 0.04);
}

TEST_CASE("depth-variant scene keys", "[psf][depth-variant][scene]") {
  auto parse = [](const std::string& psf) {
    return parsePsfSpec(JsonNode(Json::parse(psf), "s.json", "psf"), "");
  };
  PsfSpec a = parse(R"({"model": "gibson-lanni", "ns": 1.33, "depth_variant": true, "coverslip_z_um": -1.5})");
  CHECK(a.depthVariant);
  CHECK(coverslipZ(a) == -1.5);
  PsfSpec b = parse(R"({"model": "gibson-lanni", "depth_variant": true, "depth_um": 4})");
  CHECK(coverslipZ(b) == -4);
  // coverslip_z_um is legal without depth variance (and with any model); then depth_um keeps its meaning.
  PsfSpec c = parse(R"({"model": "gaussian", "coverslip_z_um": 2})");
  CHECK(!c.depthVariant);
  CHECK(c.coverslipGiven);
  try {
    parse(R"({"model": "gibson-lanni", "depth_variant": true, "depth_um": 4, "coverslip_z_um": 1})");
    FAIL("both keys were accepted");
  } catch (const Error& e) {
    CHECK_THAT(e.what(), Catch::Contains("s.json") && Catch::Contains("psf.depth_um") &&
                             Catch::Contains("coverslip_z_um"));
  }
  CHECK_THROWS_WITH(parse(R"({"file": "x.tif", "depth_variant": true})"), Catch::Contains("psf.depth_variant"));
  // A written scene reads back the same.
  for (const PsfSpec& s : {a, b, c}) {
    PsfSpec r = parse(psfSpecToJson(s, "").dump());
    CHECK(r.depthVariant == s.depthVariant);
    CHECK(coverslipZ(r) == coverslipZ(s));
    CHECK(r.coverslipGiven == s.coverslipGiven);
  }
}

TEST_CASE("depth variance: a fluorophore above the coverslip is an error naming its specimen",
          "[psf][depth-variant][scene]") {
  Json j = Json::parse(R"({"image": {"width": 8, "height": 8, "pixel_um": 0.1}, "focus": {"z_um": 1},
    "psf": {"model": "gibson-lanni", "ns": 1.33, "depth_variant": true, "coverslip_z_um": 0, "size": [9, 9, 5]},
    "specimens": [
      {"name": "deep", "position_um": [0, 0, 2], "geometry": {"type": "sphere", "radius_um": 0.5},
       "labeling": {"mode": "surface", "count": 20}},
      {"name": "straddles", "position_um": [0, 0, 0.2], "geometry": {"type": "sphere", "radius_um": 0.5},
       "labeling": {"mode": "surface", "count": 200}}]})");
  Scene scene = parseScene(j, "cell.json", "");
  Pipeline p;
  RenderSettings rs;
  CHECK_THROWS_WITH(p.expected(scene, rs), Catch::Contains("cell.json") && Catch::Contains("specimens[1]") &&
                                               Catch::Contains("coverslip"));
  scene.specimens[1].transform.translationUm[2] = 0.6;  // now below it: renders
  CHECK(p.expected(scene, rs).stack->planes.size() == 1);
}

TEST_CASE("depth variance from the command line: --depth-variant and --coverslip-z-um", "[psf][depth-variant][cli]") {
  test::TempDir dir;
  // One emitter 3 um deep in water; the scene is depth-invariant until the flags turn depth variance on.
  test::writeText(dir.file("s.json"), R"({"image": {"width": 16, "height": 16, "pixel_um": 0.1}, "focus": {"z_um": 3.4},
    "psf": {"model": "gibson-lanni", "ns": 1.33, "size": [31, 31, 41], "voxel_um": [0.1, 0.1, 0.1]},
    "specimens": [{"position_um": [0, 0, 3], "geometry": {"type": "sphere", "radius_um": 0.001, "resolution": 0},
                   "labeling": {"mode": "surface", "count": 1}}]})");
  auto render = [&](const std::string& flags, const std::string& out) {
    auto r = test::runCli("render '" + dir.file("s.json") + "' --no-noise " + flags + " -o '" + dir.file(out) + "'", dir);
    INFO(r.err);
    REQUIRE(r.exitCode == 0);
    return readTiff(dir.file(out)).data;
  };
  // --coverslip-z-um 0 with depth variance equals the depth-invariant PSF at depth_um 3 with the emitter moved to the
  // coverslip's z (offsets are kept: focus 0.4 above it), but for the normalisation (depth 0's light).
  auto dv = render("--depth-variant true --coverslip-z-um 0", "dv.tif");
  test::writeText(dir.file("inv.json"), R"({"image": {"width": 16, "height": 16, "pixel_um": 0.1}, "focus": {"z_um": 0.4},
    "psf": {"model": "gibson-lanni", "ns": 1.33, "depth_um": 3, "size": [31, 31, 41], "voxel_um": [0.1, 0.1, 0.1]},
    "specimens": [{"geometry": {"type": "sphere", "radius_um": 0.001, "resolution": 0},
                   "labeling": {"mode": "surface", "count": 1}}]})");
  auto r = test::runCli("render '" + dir.file("inv.json") + "' --no-noise -o '" + dir.file("inv.tif") + "'", dir);
  REQUIRE(r.exitCode == 0);
  auto inv = readTiff(dir.file("inv.tif")).data;
  double dot = 0, a2 = 0, b2 = 0;
  for (size_t i = 0; i < inv.size(); ++i) dot += dv[i] * inv[i], a2 += dv[i] * dv[i], b2 += inv[i] * inv[i];
  CHECK(dot / std::sqrt(a2 * b2) > 1 - 1e-6);  // the same shape
  auto off = render("", "off.tif");           // depth_um 0 for every emitter: another image
  double d2 = 0;
  for (size_t i = 0; i < off.size(); ++i) d2 += (off[i] - dv[i]) * (off[i] - dv[i]);
  CHECK(std::sqrt(d2 / a2) > 0.05);
  auto bad = test::runCli("render '" + dir.file("s.json") + "' --depth-variant true --coverslip-z-um 3.5 -o '" +
                              dir.file("x.tif") + "'",
                          dir);
  CHECK(bad.exitCode == 1);
  CHECK_THAT(bad.err, Catch::Contains("specimens[0]") && Catch::Contains("above the coverslip"));
  CHECK(!test::fileExists(dir.file("x.tif")));
  auto both = test::runCli("psf --model gibson-lanni --depth-variant true --depth-um 1 --coverslip-z-um 0 -o '" +
                               dir.file("p.tif") + "'",
                           dir);
  CHECK(both.exitCode == 2);
  CHECK_THAT(both.err, Catch::Contains("--depth-um") && Catch::Contains("--coverslip-z-um"));
}
