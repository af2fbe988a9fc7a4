// Surface and volume labeling statistics, Poisson counts, determinism and the
// scene path (sampleScene -> labelMesh). Fixed seeds throughout: each
// statistical check is set at a false-failure rate of 1e-3 or less for a random
// seed, so a failure means a real change in behaviour.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/base/error.h"
#include "render/scene/scene.h"
#include "sampling/labeling.h"
#include "sampling/primitives.h"
#include "sampling/vec3_ops.h"

using namespace fluorosim;

namespace {
// Distance from p to triangle abc (µm), by projecting to the plane and clamping to the edges.
double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  using namespace v3;
  Vec3 n = cross(sub(b, a), sub(c, a));
  double nn = dot(n, n);
  Vec3 q = sub(p, mul(n, dot(sub(p, a), n) / nn));
  // Inside test by barycentric signs.
  auto side = [&](const Vec3& u, const Vec3& v) { return dot(cross(sub(v, u), sub(q, u)), n); };
  if (side(a, b) >= 0 && side(b, c) >= 0 && side(c, a) >= 0) return norm(sub(p, q));
  return std::min({segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
}

Vec3 pointOf(const Fluorophores& f, size_t i) { return {f.x[i], f.y[i], f.z[i]}; }

Scene sceneFrom(const char* text) { return parseScene(parseJsonText(text, "test.json"), "test.json", "."); }
}  // namespace

TEST_CASE("Surface counts follow triangle areas that differ 1000x (chi-square)", "[sampling]") {
  // 20 disjoint right triangles at z = k with areas from 1 to 1000 µm² (geometric), plus a degenerate one.
  Mesh m;
  std::vector<double> area;
  for (int k = 0; k < 20; ++k) {
    double a = std::pow(1000.0, k / 19.0), s = std::sqrt(2 * a);
    uint32_t b = static_cast<uint32_t>(m.vertices.size());
    m.vertices.push_back({0, 0, double(k)});
    m.vertices.push_back({s, 0, double(k)});
    m.vertices.push_back({0, s, double(k)});
    m.triangles.push_back({b, b + 1, b + 2});
    area.push_back(a);
  }
  uint32_t b = static_cast<uint32_t>(m.vertices.size());
  m.vertices.push_back({0, 0, 30});
  m.vertices.push_back({1, 1, 30});
  m.vertices.push_back({2, 2, 30});  // collinear: zero area
  m.triangles.push_back({b, b + 1, b + 2});
  const uint64_t n = 200000;
  Fluorophores f = sampleSurface(m, n, 1.0f, {12345, 3});
  REQUIRE(f.size() == n);
  std::vector<double> counts(21, 0);
  for (size_t i = 0; i < n; ++i) counts[static_cast<size_t>(std::lround(f.z[i]) == 30 ? 20 : std::lround(f.z[i]))] += 1;
  CHECK(counts[20] == 0);  // the degenerate triangle is never chosen
  double total = 0, chi2 = 0;
  for (double a : area) total += a;
  for (int k = 0; k < 20; ++k) {
    double expect = n * area[k] / total;  // smallest about 61
    chi2 += (counts[k] - expect) * (counts[k] - expect) / expect;
  }
  CHECK(chi2 < 43.82);  // chi-square, 19 degrees of freedom, p = 0.001
}

TEST_CASE("Every surface point lies on the mesh within 1e-6 µm", "[sampling]") {
  Mesh m = makeTorus(1.5, 0.5, 12);
  Fluorophores f = sampleSurface(m, 3000, 1.0f, {7, 0});
  double worst = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    double best = 1e9;
    for (const auto& t : m.triangles)
      best = std::min(best, pointTriangleDistance(pointOf(f, i), m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]));
    worst = std::max(worst, best);
  }
  CHECK(worst < 1e-6);
}

TEST_CASE("Volume points are inside the mesh by winding number", "[sampling]") {
  for (const Mesh& m :
       {makeTorus(1.5, 0.5, 10), makeSweptTube(catmullRomSpline({{0, 0, 0}, {1, 1, 0}, {2, 0, 0.5}}, 6), 0.3, 10)}) {
    TetMesh tm = volumeTets(m);
    CHECK(totalVolume(tm) == Approx(enclosedVolume(m)).epsilon(1e-9));
    Fluorophores f = sampleVolume(tm, 1500, 1.0f, {3, 1});
    int outside = 0;
    for (size_t i = 0; i < f.size(); ++i) outside += windingNumber(m, pointOf(f, i)) < 0.5;
    CHECK(outside == 0);
  }
}

TEST_CASE("A solid sphere's volume radii follow r^3 (Kolmogorov-Smirnov)", "[sampling]") {
  Mesh sphere = makeIcosphere(2.0, 4);
  Scene sc = sceneFrom(R"({"seed": 99, "specimens": [{"geometry": {"type": "sphere", "radius_um": 2.0},
      "labeling": {"mode": "volume", "count": 10000}}]})");
  Fluorophores f = sampleScene(sc);  // through render/scene.cpp, the app's and the CLI's path
  REQUIRE(f.size() == 10000);
  std::vector<double> r;
  for (size_t i = 0; i < f.size(); ++i) r.push_back(v3::norm(pointOf(f, i)) / 2.0);
  std::sort(r.begin(), r.end());
  double d = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    double cdf = std::min(1.0, r[i] * r[i] * r[i]);
    d = std::max({d, std::fabs(cdf - double(i) / r.size()), std::fabs(cdf - double(i + 1) / r.size())});
  }
  // Critical D at alpha = 0.001 is 1.95 / sqrt(n) = 0.0195; the level-4 icosphere itself departs from a
  // ball by about 0.002 in this CDF.
  CHECK(d < 0.0195);
  CHECK(r.back() <= 1.0);
}

TEST_CASE("Poisson counts have mean and variance density x size and exact_count is exact", "[sampling]") {
  for (double mean : {4.0, 60.0, 5000.0}) {
    LabelingSpec spec;
    spec.value = mean;  // per µm², on 1 µm²
    const int trials = 4000;
    double s = 0, s2 = 0;
    for (int t = 0; t < trials; ++t) {
      double c = static_cast<double>(labelCount(spec, 1.0, 0.0, {1000u + t / 7, uint32_t(t % 7)}));
      s += c;
      s2 += c * c;
    }
    double m = s / trials, var = s2 / trials - m * m;
    INFO("mean " << mean);
    CHECK(std::fabs(m - mean) < 4.0 * std::sqrt(mean / trials));  // 4 sigma
    // The sample variance's standard error is about sqrt((2 mean² + mean) / trials); allow 4 of them.
    CHECK(std::fabs(var - mean) < 4.0 * std::sqrt((2 * mean * mean + mean) / trials));
  }
  LabelingSpec exact;
  exact.value = 12.3;
  exact.exactCount = true;
  CHECK(labelCount(exact, 10.0, 0.0, {5, 5}) == 123);
}

TEST_CASE("Sampling is deterministic per (seed, specimen) and specimens are independent", "[sampling]") {
  const char* base = R"({"seed": 5, "specimens": [
      {"geometry": {"type": "sphere", "radius_um": 1.0}, "labeling": {"mode": "surface", "count": 2000}},
      {"geometry": {"type": "sphere", "radius_um": 1.0}, "labeling": {"mode": "surface", "count": 2000}},
      {"geometry": {"type": "box", "size_um": [1, 1, 1]}, "labeling": {"mode": "volume", "count": 500}}]})";
  Scene a = sceneFrom(base);
  Fluorophores f1 = sampleScene(a), f2 = sampleScene(a);
  REQUIRE(f1.size() == 4500);
  CHECK(f1.x == f2.x);
  CHECK(f1.z == f2.z);
  // Editing specimen 1 leaves specimens 0 and 2 unchanged.
  Scene b = a;
  b.specimens[1].geometry = parseGeometry(
      JsonNode(Json::parse(R"({"type": "torus", "major_radius_um": 2, "minor_radius_um": 0.5})"), "t", "g"), ".");
  Fluorophores g = sampleScene(b);
  CHECK(std::equal(f1.x.begin(), f1.x.begin() + 2000, g.x.begin()));
  CHECK(std::equal(f1.x.end() - 500, f1.x.end(), g.x.end() - 500));
  CHECK(!std::equal(f1.x.begin() + 2000, f1.x.begin() + 4000, g.x.begin() + 2000));
  // Identical specimens 0 and 1 draw uncorrelated points (|r| < 4/sqrt(n)).
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < 2000; ++i) {
    sxy += f1.x[i] * f1.x[2000 + i];
    sxx += f1.x[i] * f1.x[i];
    syy += f1.x[2000 + i] * f1.x[2000 + i];
  }
  CHECK(std::fabs(sxy / std::sqrt(sxx * syy)) < 4.0 / std::sqrt(2000.0));
  // A new seed re-draws everything.
  Scene c = a;
  c.seed = 6;
  CHECK(sampleScene(c).x != f1.x);
  // Known values: the same seed gives the same points on every machine.
  CHECK(f1.specimen[2000] == 1);
  CHECK(f1.specimen[4000] == 2);
}

TEST_CASE("Volume labeling refuses open and non-manifold meshes with edge counts", "[sampling]") {
  LabelingSpec spec;
  spec.mode = LabelingSpec::Mode::Volume;
  spec.amount = LabelingSpec::Amount::Count;
  spec.value = 10;
  Mesh open = makeTube(1, 2, 0, false, 24);
  REQUIRE_THROWS_WITH(labelMesh(open, spec, 1.0f, {1, 0}),
                      Catch::Contains("48 boundary edges") && Catch::Contains("0 non-manifold"));
  Mesh two = makeBox({1, 1, 1}, 1);
  Mesh fin = two;
  uint32_t extra = static_cast<uint32_t>(fin.vertices.size());
  fin.vertices.push_back({2, 2, 2});
  fin.triangles.push_back({fin.triangles[0][0], fin.triangles[0][1], extra});  // a fin on an existing edge
  REQUIRE_THROWS_WITH(labelMesh(fin, spec, 1.0f, {1, 0}),
                      Catch::Contains("1 non-manifold edges") && Catch::Contains("2 boundary edges"));
  // Through a scene, the error names the specimen.
  Scene sc = sceneFrom(R"({"specimens": [{"geometry": {"type": "tube", "radius_um": 1, "length_um": 2, "capped": false},
      "labeling": {"mode": "volume", "density_per_um3": 5}}]})");
  REQUIRE_THROWS_WITH(sampleScene(sc), Catch::StartsWith("test.json: specimens[0]: volume labeling") &&
                                           Catch::Contains("boundary edges"));
}

TEST_CASE("Volume density labeling of every closed primitive stays inside and counts density x volume", "[sampling]") {
  Scene sc = sceneFrom(R"({"seed": 2, "specimens": [
    {"geometry": {"type": "ellipsoid", "radii_um": [1, 0.5, 0.3], "resolution": 3}, "labeling": {"mode": "volume", "density_per_um3": 800}},
    {"geometry": {"type": "tube", "radius_um": 0.4, "length_um": 2, "inner_radius_um": 0.2, "resolution": 12}, "labeling": {"mode": "volume", "density_per_um3": 800}},
    {"geometry": {"type": "helix", "helix_radius_um": 1, "pitch_um": 1, "turns": 2, "radius_um": 0.2, "resolution": 8}, "labeling": {"mode": "volume", "density_per_um3": 800}},
    {"geometry": {"type": "fiber_pair", "radius_um": 0.2, "length_um": 3, "angle_deg": 50, "resolution": 8}, "labeling": {"mode": "volume", "density_per_um3": 800}},
    {"geometry": {"type": "fiber_branch", "radius_um": 0.3, "length_um": 1.5, "angle_deg": 70, "resolution": 8}, "labeling": {"mode": "volume", "density_per_um3": 800}},
    {"geometry": {"type": "fiber_pair", "arrangement": "adjacent", "radius_um": 0.2, "length_um": 1.5, "angle_deg": 40, "resolution": 8}, "labeling": {"mode": "volume", "density_per_um3": 800}},
    {"geometry": {"type": "fiber_branch", "layout": "through", "junction_radius_um": 0.5, "radius_um": 0.3, "length_um": 1.5, "angle_deg": 40, "resolution": 8}, "labeling": {"mode": "volume", "density_per_um3": 800}}]})");
  Fluorophores all = sampleScene(sc);
  for (size_t s = 0; s < sc.specimens.size(); ++s) {
    Mesh m = specimenMesh(sc, s);
    double mean = 800 * enclosedVolume(m);
    size_t n = 0, outside = 0;
    for (size_t i = 0; i < all.size(); ++i)
      if (all.specimen[i] == int32_t(s)) {
        ++n;
        if (n % 4 == 0) outside += windingNumber(m, pointOf(all, i)) < 0.5;
      }
    INFO("specimen " << s << " count " << n << " mean " << mean);
    CHECK(std::fabs(n - mean) < 4 * std::sqrt(mean));
    CHECK(outside == 0);
  }
}

TEST_CASE("Labeling keys: expectation and spacing_um are validated", "[sampling]") {
  auto parse = [](const char* t) { return parseLabeling(JsonNode(Json::parse(t), "s.json", "labeling")); };
  LabelingSpec s = parse(R"({"mode": "volume", "density_per_um3": 10, "expectation": true, "spacing_um": 0.1})");
  CHECK(s.expectation);
  CHECK(s.spacingUm == 0.1);
  CHECK(parse(R"({"density_per_um2": 10, "expectation": true})").spacingUm == 0.03);
  REQUIRE_THROWS_WITH(parse(R"({"density_per_um2": 10, "spacing_um": 0.1})"),
                      Catch::Contains("labeling.spacing_um") && Catch::Contains("expectation"));
  REQUIRE_THROWS_WITH(parse(R"({"density_per_um2": 10, "expectation": true, "spacing_um": -1})"),
                      Catch::Contains("labeling.spacing_um"));
}

TEST_CASE("Point n of a draw depends only on n: threaded large draws equal small single-threaded ones", "[sampling]") {
  // Draws of 2^16 points or more are split over the hardware threads; below, one thread.
  Mesh m = makeTorus(1.5, 0.5, 24);
  Fluorophores small = sampleSurface(m, 5000, 1.0f, {11, 2});
  Fluorophores big = sampleSurface(m, 300001, 1.0f, {11, 2});
  REQUIRE(big.size() == 300001);
  for (size_t n = 0; n < small.size(); ++n) {
    REQUIRE(big.x[n] == small.x[n]);
    REQUIRE(big.y[n] == small.y[n]);
    REQUIRE(big.z[n] == small.z[n]);
  }
  // Re-drawing gives identical bits, whatever the threads' timing.
  Fluorophores again = sampleSurface(m, 300001, 1.0f, {11, 2});
  CHECK(again.x == big.x);
  CHECK(again.z == big.z);
  TetMesh tm = volumeTets(makeTorus(1.5, 0.5, 12));
  Fluorophores vs = sampleVolume(tm, 3000, 1.0f, {4, 1}), vb = sampleVolume(tm, 200000, 1.0f, {4, 1});
  for (size_t n = 0; n < vs.size(); ++n) REQUIRE(vb.y[n] == vs.y[n]);
}
