#pragma once
// Helpers shared by the mesh-loader tests (test_loaders.cpp, test_loaders_formats.cpp): a unit cube's corners and
// faces, byte writers, the cube check, and the error expectations; and a geometry object's mesh from JSON text
// (test_primitives.cpp, test_fibres.cpp).
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <string>

#include "render/base/error.h"
#include "sampling/geometry.h"

namespace fluorosim::test {

// Unit cube [0, 1]^3: 8 corners and 6 outward counter-clockwise quads.
inline const double kCorners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                      {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
inline const int kQuads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}};

template <typename T>
void put(std::string& out, T v, bool big) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big)
    for (size_t i = sizeof(T); i-- > 0;) out.push_back(static_cast<char>(b[i]));
  else
    for (size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>(b[i]));
}

// Checks a loaded cube: closed, outward, volume scale³, area 6·scale².
inline void checkCube(const Mesh& m, double scale = 1.0) {
  EdgeReport e = analyzeEdges(m);
  CHECK(e.watertight());
  CHECK(m.triangles.size() == 12);
  CHECK(enclosedVolume(m) == Approx(scale * scale * scale).epsilon(1e-6));
  CHECK(surfaceArea(m) == Approx(6 * scale * scale).epsilon(1e-6));
}

// The mesh of a scene geometry object given as JSON text (errors name scene.json, specimens[0].geometry).
inline Mesh geometryFromJson(const std::string& text) {
  Json j = Json::parse(text);
  return buildGeometry(parseGeometry(JsonNode(j, "scene.json", "specimens[0].geometry"), "."));
}

// Expects loading to throw an Error whose message contains every piece.
inline void expectLoadError(const std::string& path, std::initializer_list<std::string> pieces) {
  try {
    loadMesh(path);
    FAIL("no error for " << path);
  } catch (const Error& e) {
    std::string msg = e.what();
    INFO(msg);
    CHECK(msg.find('\n') == std::string::npos);
    CHECK(msg.rfind(path, 0) == 0);
    for (const auto& p : pieces) CHECK(msg.find(p) != std::string::npos);
  }
}

// The one-line message loading path throws, with path's folder written DIR ("" when it loads).
inline std::string loadMessage(const std::string& path) {
  try {
    loadMesh(path);
  } catch (const Error& e) {
    std::string msg = e.what(), dir = path.substr(0, path.rfind('/'));
    for (size_t at; (at = msg.find(dir)) != std::string::npos;) msg.replace(at, dir.size(), "DIR");
    return msg;
  }
  return "";
}

}  // namespace fluorosim::test
