// Primitives and scene geometry types: closed, consistently oriented, with the
// analytic volume (within the polygonal approximation's error).
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>

#include "render/base/error.h"
#include "render/base/rng.h"
#include "sampling/geometry.h"
#include "sampling/primitives.h"
#include "tests/sampling/mesh_test_support.h"

using namespace fluorosim;

namespace {
constexpr double kPi = 3.14159265358979323846;

Mesh fromJson(const std::string& text) { return test::geometryFromJson(text); }

void checkClosed(const Mesh& m, double volume, double relTol) {
  EdgeReport e = analyzeEdges(m);
  CHECK(e.boundaryEdges == 0);
  CHECK(e.nonManifoldEdges == 0);
  CHECK(e.misorientedEdges == 0);
  CHECK(enclosedVolume(m) > 0);
  CHECK(enclosedVolume(m) == Approx(volume).epsilon(relTol));
}

// Monte Carlo volume of {sdf < 0} in a box (n points, fixed seed).
double monteCarloVolume(const std::function<double(const Vec3&)>& sdf, const Vec3& lo, const Vec3& hi, int n) {
  Rng rng(17, 0, 0);
  int in = 0;
  for (int i = 0; i < n; ++i) {
    Vec3 p{lo[0] + (hi[0] - lo[0]) * rng.uniform(), lo[1] + (hi[1] - lo[1]) * rng.uniform(),
           lo[2] + (hi[2] - lo[2]) * rng.uniform()};
    in += sdf(p) < 0;
  }
  return (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]) * in / n;
}
}  // namespace

TEST_CASE("Every scene primitive is watertight with its analytic volume", "[sampling]") {
  // Polygon factor: an n-gon inscribed in a circle has area (n/2) sin(2π/n) r².
  auto poly = [](int n) { return n / (2 * kPi) * std::sin(2 * kPi / n); };
  SECTION("sphere and ellipsoid") {
    checkClosed(fromJson(R"({"type": "sphere", "radius_um": 1.5})"), 4.0 / 3 * kPi * 3.375, 3e-3);
    checkClosed(fromJson(R"({"type": "ellipsoid", "radii_um": [1, 2, 0.5], "resolution": 5})"), 4.0 / 3 * kPi, 1e-3);
  }
  SECTION("box") {
    checkClosed(fromJson(R"({"type": "box", "size_um": [1, 2, 3]})"), 6, 1e-12);
    Mesh fine = fromJson(R"({"type": "box", "size_um": [1, 2, 3], "resolution": 4})");
    CHECK(fine.triangles.size() == 6 * 16 * 2);
    checkClosed(fine, 6, 1e-12);
  }
  SECTION("tube: solid, hollow, capped and open") {
    checkClosed(fromJson(R"({"type": "tube", "radius_um": 0.5, "length_um": 3, "resolution": 32})"),
                kPi * 0.25 * 3 * poly(32), 1e-9);
    checkClosed(fromJson(R"({"type": "tube", "radius_um": 0.5, "length_um": 3, "inner_radius_um": 0.3})"),
                kPi * (0.25 - 0.09) * 3 * poly(24), 1e-9);
    Mesh open = fromJson(R"({"type": "tube", "radius_um": 0.5, "length_um": 3, "capped": false})");
    CHECK(analyzeEdges(open).boundaryEdges == 2 * 24);
    Mesh openHollow =
        fromJson(R"({"type": "tube", "radius_um": 0.5, "length_um": 3, "inner_radius_um": 0.3, "capped": false})");
    CHECK(analyzeEdges(openHollow).boundaryEdges == 4 * 24);
    // Axis along x, centred.
    auto b = bounds(open);
    CHECK(b[0][0] == Approx(-1.5));
    CHECK(b[1][0] == Approx(1.5));
  }
  SECTION("curve_tube: polyline (mitred: exact volume) and smooth spline") {
    Mesh p = fromJson(
        R"({"type": "curve_tube", "points_um": [[0,0,0],[2,0,0],[2,1,1],[0,2,1]], "radius_um": 0.2, "resolution": 16})");
    double len = 2 + std::sqrt(2.0) + std::sqrt(5.0);
    checkClosed(p, kPi * 0.04 * len * poly(16), 1e-9);
    Mesh s = fromJson(
        R"({"type": "curve_tube", "points_um": [[0,0,0],[2,0,0],[2,2,0],[4,2,1]], "radius_um": 0.1, "smooth": true})");
    // A spline through the points is longer than the polyline: between it and 1.3x it.
    EdgeReport e = analyzeEdges(s);
    CHECK(e.watertight());
    double lpoly = 2 + 2 + std::sqrt(5.0);
    CHECK(enclosedVolume(s) > kPi * 0.01 * lpoly * poly(24) * 0.99);
    CHECK(enclosedVolume(s) < kPi * 0.01 * lpoly * 1.3);
  }
  SECTION("helix: volume π r² × arc length") {
    Mesh h = fromJson(
        R"({"type": "helix", "helix_radius_um": 1, "pitch_um": 0.8, "turns": 3, "radius_um": 0.15, "resolution": 24})");
    double arc = 3 * std::sqrt(std::pow(2 * kPi * 1, 2) + 0.64);
    checkClosed(h, kPi * 0.0225 * arc * poly(24), 3e-3);
    auto b = bounds(h);
    CHECK(b[1][2] == Approx(1.2 + 0.15).epsilon(0.02));  // centred along z
  }
  SECTION("torus") {
    checkClosed(fromJson(R"({"type": "torus", "major_radius_um": 2, "minor_radius_um": 0.5, "resolution": 48})"),
                2 * kPi * kPi * 2 * 0.25, 5e-3);
  }
  SECTION("fiber_pair: two closed capsules that do not touch") {
    Mesh m = fromJson(R"({"type": "fiber_pair", "radius_um": 0.2, "length_um": 4, "angle_deg": 60, "resolution": 32})");
    double capsule = kPi * 0.04 * 4 + 4.0 / 3 * kPi * 0.008;
    checkClosed(m, 2 * capsule, 8e-3);
    auto b = bounds(m);
    CHECK(b[1][2] - b[0][2] == Approx(4 * 0.2 + 0.02 * 0.2).epsilon(1e-6));
  }
  SECTION("fiber_branch: one closed surface with the Y's volume") {
    Mesh m =
        fromJson(R"({"type": "fiber_branch", "radius_um": 0.3, "length_um": 2, "angle_deg": 60, "resolution": 24})");
    EdgeReport e = analyzeEdges(m);
    CHECK(e.watertight());
    // One connected surface: Euler characteristic V - E + F = 2 (a sphere's topology).
    CHECK(static_cast<long>(m.vertices.size()) - static_cast<long>(e.edges) + static_cast<long>(m.triangles.size()) ==
          2);
    const double h = 30 * kPi / 180;
    Vec3 o{0, 0, 0}, s{-2, 0, 0}, b1{2 * std::cos(h), 2 * std::sin(h), 0}, b2{2 * std::cos(h), -2 * std::sin(h), 0};
    auto sdf = [&](const Vec3& p) {
      return std::min({segmentDistance(p, s, o), segmentDistance(p, o, b1), segmentDistance(p, o, b2)}) - 0.3;
    };
    double mc = monteCarloVolume(sdf, {-2.4, -1.4, -0.35}, {2.1, 1.4, 0.35}, 400000);  // ±0.5% (1 sigma ~0.15%)
    CHECK(enclosedVolume(m) == Approx(mc).epsilon(0.03));  // marching tetrahedra cuts corners by ~1-2%
  }
}

TEST_CASE("Geometry keys are validated with key paths", "[sampling]") {
  auto err = [](const std::string& t) {
    try {
      fromJson(t);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(err(R"({"type": "cone"})"),
             Catch::Contains("specimens[0].geometry.type") && Catch::Contains("fiber_branch"));
  CHECK_THAT(err(R"({"type": "tube", "radius_um": 1, "length_um": 2, "inner_radius_um": 1.5})"),
             Catch::Contains("inner_radius_um") && Catch::Contains("smaller than radius_um"));
  CHECK_THAT(err(R"({"type": "torus", "major_radius_um": 1, "minor_radius_um": 2})"),
             Catch::Contains("minor_radius_um"));
  CHECK_THAT(err(R"({"type": "helix", "helix_radius_um": 1, "pitch_um": 0.1, "turns": 2, "radius_um": 0.1})"),
             Catch::Contains("pitch_um"));
  CHECK_THAT(err(R"({"type": "curve_tube", "points_um": [[0,0,0]], "radius_um": 0.1})"), Catch::Contains("points_um"));
  CHECK_THAT(err(R"({"type": "curve_tube", "points_um": [[0,0,0],[1,0,0],[0,0,0]], "radius_um": 0.1})"),
             Catch::Contains("points_um") && Catch::Contains("turns back"));
  CHECK_THAT(err(R"({"type": "fiber_pair", "radius_um": 0.1, "length_um": 2, "angle_deg": 180})"),
             Catch::Contains("angle_deg"));
  CHECK_THAT(err(R"({"type": "box", "size_um": [1, 0, 1]})"), Catch::Contains("size_um[1]"));
  CHECK_THAT(err(R"({"type": "sphere", "radius_um": 1, "resolution": 9})"), Catch::Contains("resolution"));
  CHECK_THAT(err(R"({"type": "tube", "radius_um": 1, "length_um": 2, "size_um": 3})"), Catch::Contains("size_um"));
}

TEST_CASE("Mirroring transforms keep closed primitives outward", "[sampling]") {
  Transform t;
  t.scale = {-1, 2, 0.5};
  t.rotationDeg = {10, 20, 30};
  Mesh m = transformed(makeTorus(2, 0.5, 16), t);
  CHECK(analyzeEdges(m).watertight());
  CHECK(enclosedVolume(m) > 0);
  CHECK(windingNumber(m, applyTransform(t, {2, 0, 0})) == Approx(1.0).margin(1e-9));
  CHECK(windingNumber(m, applyTransform(t, {0, 0, 0})) == Approx(0.0).margin(1e-9));
}
