// OBJ loading through tinyobjloader (kept inside this file). A first pass checks
// vertex and face lines itself so that errors name the line.
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <tiny_obj_loader.h>

#include "render/base/error.h"
#include "render/base/json_util.h"
#include "render/base/limits.h"
#include "sampling/mesh.h"

namespace fluorosim {

namespace {
// Checks 'v' lines (three finite numbers) and 'f' lines (at least 3 corners, indices in range), and counts the
// triangles the faces will give (corners - 2 each) against max_triangles before tinyobjloader allocates any.
void checkObjText(const std::string& path, const std::string& text) {
  const ResourceLimits limits = resourceLimits();
  uint64_t triangles = 0;
  size_t total = 0;
  std::istringstream count(text);
  std::string ln;
  while (std::getline(count, ln))
    if (ln.size() > 1 && ln[0] == 'v' && std::isspace(static_cast<unsigned char>(ln[1]))) ++total;
  std::istringstream in(text);
  size_t lineNo = 0, seen = 0;
  while (std::getline(in, ln)) {
    ++lineNo;
    std::string place = "line " + std::to_string(lineNo);
    if (ln.size() < 2 || !std::isspace(static_cast<unsigned char>(ln[1]))) continue;
    std::istringstream ls(ln.substr(2));
    std::string tok;
    if (ln[0] == 'v') {
      ++seen;
      for (int a = 0; a < 3; ++a) {
        if (!(ls >> tok)) fail(path, place, "vertex with fewer than 3 coordinates");
        char* end = nullptr;
        double x = std::strtod(tok.c_str(), &end);
        if (*end != '\0' || !std::isfinite(x)) fail(path, place, "bad vertex coordinate '" + tok + "'");
      }
    } else if (ln[0] == 'f') {
      int corners = 0;
      while (ls >> tok) {
        char* end = nullptr;
        long long idx = std::strtoll(tok.c_str(), &end, 10);
        if (end == tok.c_str() || (*end != '\0' && *end != '/')) fail(path, place, "bad face index '" + tok + "'");
        long long resolved = idx < 0 ? static_cast<long long>(seen) + idx + 1 : idx;
        if (idx == 0 || resolved < 1 || resolved > static_cast<long long>(total))
          fail(path, place,
               "face index " + std::to_string(idx) + " out of range (" + std::to_string(total) + " vertices)");
        ++corners;
      }
      if (corners < 3) fail(path, place, "face with " + std::to_string(corners) + " vertices (at least 3 needed)");
      triangles += static_cast<uint64_t>(corners - 2);
      if (triangles > limits.maxTriangles) checkTriangles(triangles, path, place, limits);
    }
  }
}
}  // namespace

Mesh loadMeshObj(const std::string& path, double scale) {
  checkObjText(path, readFileBytes(path));
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    std::string err = reader.Error();
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    auto nl = err.find('\n');
    if (nl != std::string::npos) err = err.substr(0, nl);
    fail(path, "", err.empty() ? "cannot read OBJ file" : err);
  }
  const auto& attrib = reader.GetAttrib();
  Mesh m;
  size_t nv = attrib.vertices.size() / 3;
  m.vertices.reserve(nv);
  for (size_t i = 0; i < nv; ++i)
    m.vertices.push_back(
        {attrib.vertices[3 * i] * scale, attrib.vertices[3 * i + 1] * scale, attrib.vertices[3 * i + 2] * scale});
  for (const auto& shape : reader.GetShapes()) {
    const auto& idx = shape.mesh.indices;
    for (size_t f = 0, off = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      size_t fv = shape.mesh.num_face_vertices[f];
      if (fv != 3)
        fail(path, "face " + std::to_string(f), "face with " + std::to_string(fv) + " vertices after triangulation");
      std::array<uint32_t, 3> tri{};
      for (size_t k = 0; k < 3; ++k) {
        int vi = idx[off + k].vertex_index;
        if (vi < 0 || static_cast<size_t>(vi) >= nv)
          fail(path, "face " + std::to_string(f),
               "vertex index " + std::to_string(vi + 1) + " out of range (" + std::to_string(nv) + " vertices)");
        tri[k] = static_cast<uint32_t>(vi);
      }
      m.triangles.push_back(tri);
      off += fv;
    }
  }
  if (m.triangles.empty()) fail(path, "", "no triangles in OBJ file");
  return m;
}

}  // namespace fluorosim
