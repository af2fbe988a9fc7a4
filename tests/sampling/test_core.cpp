// Core sampling pieces the foundation relies on: RNG, JSON errors, meshes, transforms.
#include <catch2/catch.hpp>

#include <cmath>

#include "render/base/error.h"
#include "render/base/json_util.h"
#include "render/base/rng.h"
#include "sampling/labeling.h"
#include "sampling/mesh.h"

using namespace fluorosim;

TEST_CASE("Philox4x32-10 matches the Random123 known-answer vectors", "[core]") {
  Philox4 a = philox4x32(0, 0, 0, 0, 0, 0);
  CHECK(a.v[0] == 0x6627e8d5u);
  CHECK(a.v[1] == 0xe169c58du);
  CHECK(a.v[2] == 0xbc57ac4cu);
  CHECK(a.v[3] == 0x9b00dbd8u);
  Philox4 b = philox4x32(0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu);
  CHECK(b.v[0] == 0x408f276du);
  CHECK(b.v[1] == 0x41c83b0eu);
  CHECK(b.v[2] == 0xa20bc7c6u);
  CHECK(b.v[3] == 0x6d5451fdu);
  Philox4 c = philox4x32(0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u, 0xa4093822u, 0x299f31d0u);
  CHECK(c.v[0] == 0xd16cfe09u);
  CHECK(c.v[1] == 0x94fdccebu);
  CHECK(c.v[2] == 0x5001e420u);
  CHECK(c.v[3] == 0x24126ea1u);
}

TEST_CASE("JSON errors name the file and the key path", "[core]") {
  Json j = parseJsonText(R"({"labeling": {"density_per_um2": "high"}, "extra": 1})", "scene.json");
  JsonNode root(j, "scene.json", "");
  try {
    root["labeling"]["density_per_um2"].number();
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(std::string(e.what()) == "scene.json: labeling.density_per_um2: expected a number, got \"high\"");
  }
  CHECK_THROWS_WITH(root.requireObject({"labeling"}), Catch::Contains("scene.json: extra: unknown key"));
  CHECK_THROWS_WITH(root["missing"], Catch::Contains("scene.json: missing: missing required key"));
  CHECK_THROWS_WITH(parseJsonText("{\n  \"a\": ,\n}", "bad.json"), Catch::Contains("bad.json: line 2, column"));
}

TEST_CASE("Icosphere is closed, outward, and near the sphere's area and volume", "[core]") {
  const double r = 1.0;
  Mesh m = makeIcosphere(r, 4);
  CHECK(m.triangles.size() == 5120);
  double area = surfaceArea(m), vol = enclosedVolume(m);
  // Inscribed polyhedron: slightly below, within 0.5% at level 4.
  CHECK(area < 4 * M_PI * r * r);
  CHECK(area > 0.995 * 4 * M_PI * r * r);
  CHECK(vol > 0.99 * 4.0 / 3.0 * M_PI);
  CHECK(vol < 4.0 / 3.0 * M_PI);
  for (const auto& v : m.vertices) CHECK(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) == Approx(r).epsilon(1e-12));
}

TEST_CASE("Transforms scale, then rotate x, y, z, then translate", "[core]") {
  Transform t;
  t.scale = {2, 1, 1};
  t.rotationDeg = {0, 0, 90};
  t.translationUm = {0, 0, 5};
  Vec3 p = applyTransform(t, {1, 0, 0});
  CHECK(p[0] == Approx(0).margin(1e-12));
  CHECK(p[1] == Approx(2));
  CHECK(p[2] == Approx(5));
  Transform rx;
  rx.rotationDeg = {90, 90, 0};  // x first: (0,1,0) -> (0,0,1) -> (1,0,0)
  Vec3 q = applyTransform(rx, {0, 1, 0});
  CHECK(q[0] == Approx(1));
  CHECK(q[1] == Approx(0).margin(1e-12));
  CHECK(q[2] == Approx(0).margin(1e-12));
}

TEST_CASE("Surface samples of a sphere lie on it and depend only on (seed, specimen)", "[core]") {
  Mesh m = makeIcosphere(1.0, 3);
  auto a = sampleSurface(m, 2000, 1.0f, SampleKey{7, 0});
  auto b = sampleSurface(m, 2000, 1.0f, SampleKey{7, 0});
  auto c = sampleSurface(m, 2000, 1.0f, SampleKey{7, 1});
  REQUIRE(a.size() == 2000);
  CHECK(a.x == b.x);
  CHECK(a.x != c.x);
  for (size_t n = 0; n < a.size(); ++n) {
    double r = std::sqrt(double(a.x[n]) * a.x[n] + double(a.y[n]) * a.y[n] + double(a.z[n]) * a.z[n]);
    CHECK(r <= 1.0 + 1e-6);
    CHECK(r >= 0.98);  // level 3: flat facets sit within 2% of the radius
  }
}
