// Expectation mode (weighted quadrature points) and the sampling-noise estimate.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "render/analysis/sampling_noise.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"
#include "render/psf/psf_model.h"
#include "render/scene/scene.h"
#include "sampling/expectation.h"
#include "sampling/labeling.h"
#include "sampling/primitives.h"

using namespace fluorosim;

namespace {
double totalWeight(const Fluorophores& f) {
  double w = 0;
  for (float b : f.brightness) w += b;
  return w;
}

// Exact ∫ z² dA over a triangle mesh (quadratic over each triangle).
double exactSecondMomentZ(const Mesh& m) {
  double s = 0;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    double a = m.vertices[m.triangles[t][0]][2], b = m.vertices[m.triangles[t][1]][2],
           c = m.vertices[m.triangles[t][2]][2];
    s += triangleArea(m, t) * (a * a + b * b + c * c + a * b + b * c + c * a) / 6.0;
  }
  return s;
}

Psf smallPsf() {
  PsfSpec s;
  s.size = {41, 41, 21};
  return makeGaussianPsf(s);
}

Image render(const Fluorophores& f, const Psf& psf, const ImageGeometry& g, double z) {
  RenderRequest rq;
  rq.fluorophores = &f;
  rq.psf = &psf;
  rq.geometry = g;
  rq.focalZUm = {z};
  return makeEngine("reference", "cpu")->render(rq).stack.planes[0];
}
// The largest distance from a point (every stride-th) to its nearest neighbour.
double worstNearestNeighbour(const Fluorophores& f, size_t stride) {
  double worst = 0;
  for (size_t i = 0; i < f.size(); i += stride) {
    double best = 1e9;
    for (size_t j = 0; j < f.size(); ++j)
      if (j != i)
        best = std::min(best, std::hypot(double(f.x[i] - f.x[j]), double(f.y[i] - f.y[j]), double(f.z[i] - f.z[j])));
    worst = std::max(worst, best);
  }
  return worst;
}
}  // namespace

TEST_CASE("Surface expectation points carry density x area exactly and resolve below the spacing", "[sampling]") {
  Mesh m = makeIcosphere(1.0, 2);
  Fluorophores f = expectationSurface(m, 250.0, 2.0f, 0.1, 4);
  CHECK(totalWeight(f) == Approx(2.0 * 250.0 * surfaceArea(m)).epsilon(1e-6));
  CHECK(f.specimen[0] == 4);
  // Second moment of z: centroid rule error O(spacing²).
  double mz = 0;
  for (size_t i = 0; i < f.size(); ++i) mz += f.brightness[i] * f.z[i] * f.z[i];
  CHECK(mz / totalWeight(f) == Approx(exactSecondMomentZ(m) / surfaceArea(m)).epsilon(2e-3));
  // Every triangle was split until its sub-triangles' edges are at most 0.1 µm: the nearest
  // neighbour of a point is closer than the spacing.
  CHECK(worstNearestNeighbour(f, 37) < 0.1);
}

TEST_CASE("A sliver facet (a thin tube's) gets pieces at the spacing, not ever thinner slivers", "[sampling]") {
  // One 14 µm × 26 nm facet, as a 24-sided tube of radius 0.1 µm has: longest-edge bisection alone cut it into
  // 47 000 ever thinner pieces ((length/spacing)^1.6); strips at the spacing need about 2·length/√(s² − w²).
  Mesh m;
  m.vertices = {{0, 0, 0}, {14, 0, 0}, {14, 0.026, 0.004}};
  m.triangles = {{0, 1, 2}};
  const double s = 0.03, area = triangleArea(m, 0);
  Fluorophores f = expectationSurface(m, 100.0, 1.0f, s, 0);
  INFO(f.size() << " points");
  CHECK(f.size() < 2500);
  CHECK(totalWeight(f) == Approx(100.0 * area).epsilon(1e-9));
  // The centroid rule is exact for linear functions: first moments exactly; the second moment of x low by the
  // pieces' own variances, each at most (longest edge)²/18 ≤ s²/18.
  double mx = 0, mxx = 0, my = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    mx += f.brightness[i] * f.x[i];
    my += f.brightness[i] * f.y[i];
    mxx += f.brightness[i] * double(f.x[i]) * f.x[i];
  }
  const double w = totalWeight(f);
  CHECK(mx / w == Approx(28.0 / 3).epsilon(1e-6));
  CHECK(my / w == Approx(0.026 / 3).epsilon(1e-5));
  const double exactXX = (14.0 * 14 * 2 + 28.0 * 28) / 12;  // (Σ v vᵀ + S Sᵀ)/12 for x
  CHECK(exactXX - mxx / w > -1e-5);
  CHECK(exactXX - mxx / w < s * s / 18 + 1e-5);
  // Pieces' edges at most the spacing: every point's nearest neighbour is closer than the spacing.
  CHECK(worstNearestNeighbour(f, 7) < s);
}

TEST_CASE("Volume expectation points carry density x volume, centroid and second moment", "[sampling]") {
  // A single tetrahedron: exact moments are known.
  TetMesh one;
  one.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
  one.tets = {{0, 1, 2, 3}};
  for (double spacing : {1.0, 0.4, 0.13}) {
    Fluorophores f = expectationVolume(one, 10.0, 1.0f, spacing, 0);
    int mLevel = static_cast<int>(std::ceil(std::sqrt(13.0) / spacing));
    CHECK(f.size() == static_cast<size_t>(mLevel) * mLevel * mLevel);  // m³ equal sub-tetrahedra
    CHECK(totalWeight(f) == Approx(10.0 * 1.0).epsilon(1e-6));         // volume 1·2·3/6 = 1
    double cx = 0, cz = 0, zz = 0;
    for (size_t i = 0; i < f.size(); ++i) {
      cx += f.brightness[i] * f.x[i];
      cz += f.brightness[i] * f.z[i];
      zz += f.brightness[i] * f.z[i] * f.z[i];
    }
    CHECK(cx / 10 == Approx(0.25).epsilon(1e-5));
    CHECK(cz / 10 == Approx(0.75).epsilon(1e-5));
    // E[z²] over the tetrahedron = (Σ z_i² + Σ_{i<j} z_i z_j) / 10 = 9 / 10; centroid rule error O(1/m²).
    CHECK(zz / 10 == Approx(0.9).epsilon(1.0 / (mLevel * mLevel)));
  }
}

TEST_CASE("The expectation image is the mean of random images", "[sampling]") {
  Psf psf = smallPsf();
  ImageGeometry g = ImageGeometry::centred(24, 24, 0.065);
  auto scene = [](const char* labeling, int seed) {
    std::string t =
        std::string(R"({"seed": )") + std::to_string(seed) +
        R"(, "specimens": [{"geometry": {"type": "sphere", "radius_um": 0.5, "resolution": 3}, "labeling": )" +
        labeling + "}]}";
    return parseScene(Json::parse(t), "s.json", ".");
  };
  Fluorophores e = sampleScene(scene(R"({"density_per_um2": 400, "expectation": true, "spacing_um": 0.04})", 0));
  Image expect = render(e, psf, g, 0.2);
  const int runs = 8;
  std::vector<double> mean(expect.pixels.size(), 0);
  double noise = 0;
  for (int s = 0; s < runs; ++s) {
    Fluorophores f = sampleScene(scene(R"({"density_per_um2": 400})", 100 + s));
    Image img = render(f, psf, g, 0.2);
    for (size_t i = 0; i < mean.size(); ++i) mean[i] += img.pixels[i] / runs;
    if (s == 0) noise = estimateSamplingNoise(f, psf, g, {0.2}).imageRelativeNoise;
  }
  double d2 = 0, n2 = 0;
  for (size_t i = 0; i < mean.size(); ++i) {
    d2 += (mean[i] - expect.pixels[i]) * (mean[i] - expect.pixels[i]);
    n2 += double(expect.pixels[i]) * expect.pixels[i];
  }
  double rel = std::sqrt(d2 / n2);
  INFO("mean-vs-expectation " << rel << ", one sampling's noise estimate " << noise);
  CHECK(noise > 0.005);
  // The mean of 8 samplings is noise / sqrt(8) from the expectation; allow a factor 2.5 for chance.
  CHECK(rel < 2.5 * noise / std::sqrt(double(runs)));
}

TEST_CASE("The sampling-noise estimate falls as 1/sqrt(density)", "[sampling]") {
  Psf psf = smallPsf();
  ImageGeometry g = ImageGeometry::centred(20, 20, 0.065);
  Mesh m = makeIcosphere(0.4, 3);
  double low = estimateSamplingNoise(sampleSurface(m, 1000, 1.0f, {9, 0}), psf, g, {0.0}).imageRelativeNoise;
  SamplingNoise highNoise = estimateSamplingNoise(sampleSurface(m, 16000, 1.0f, {9, 0}), psf, g, {0.0});
  double high = highNoise.imageRelativeNoise;
  INFO("noise at 1000: " << low << ", at 16000: " << high);
  CHECK(low / high == Approx(4.0).epsilon(0.3));
  CHECK(highNoise.halvesRelativeL2 == Approx(2 * high));
  CHECK(highNoise.fluorophores == 16000);
  // The density factor to reach half the noise is 4.
  CHECK(highNoise.densityFactorFor(high / 2) == Approx(4.0));
  CHECK(highNoise.densityFactorFor(1.0) == 1.0);
}

TEST_CASE("Expectation mode through a scene: volume and count", "[sampling]") {
  Scene sc = parseScene(Json::parse(R"({"specimens": [{"geometry": {"type": "box", "size_um": [1, 2, 0.5]},
      "labeling": {"mode": "volume", "count": 300, "expectation": true, "spacing_um": 0.2}, "brightness": 3}]})"),
                        "s.json", ".");
  Fluorophores f = sampleScene(sc);
  CHECK(totalWeight(f) == Approx(900.0).epsilon(1e-5));
  for (size_t i = 0; i < f.size(); ++i) {
    CHECK(std::fabs(f.x[i]) < 0.5);
    CHECK(std::fabs(f.y[i]) < 1.0);
    CHECK(std::fabs(f.z[i]) < 0.25);
  }
  // A spacing that would need too many points is refused, not attempted.
  LabelingSpec spec;
  spec.expectation = true;
  spec.spacingUm = 1e-4;
  REQUIRE_THROWS_WITH(labelMesh(makeIcosphere(1, 1), spec, 1.0f, {0, 0}), Catch::Contains("spacing_um"));
}
