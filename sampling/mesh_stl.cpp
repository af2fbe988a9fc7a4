// STL loading, ASCII and binary. STL stores each triangle's corners separately;
// identical corners are merged so closed surfaces come out watertight.
#include <cstring>
#include <string>

#include "render/base/error.h"
#include "render/base/limits.h"
#include "sampling/mesh.h"
#include "sampling/mesh_reader.h"

namespace fluorosim {

namespace {
void expectWord(MeshReader& r, const char* word) {
  std::string t = r.token(word);
  if (t != word) r.fail(std::string("expected '") + word + "', got '" + t + "'");
}
}  // namespace

Mesh loadMeshStl(const std::string& path, double scale) {
  MeshReader r(path);
  Mesh m;
  const std::string& b = r.bytes();
  size_t start = 0;
  while (start < b.size() && std::isspace(static_cast<unsigned char>(b[start]))) ++start;
  bool asciiStart = b.compare(start, 5, "solid") == 0;
  uint32_t declared = 0;
  if (b.size() >= 84) std::memcpy(&declared, b.data() + 80, 4);  // little-endian host assumed
  bool binary = b.size() >= 84 && b.size() == 84 + 50ull * declared;
  const ResourceLimits limits = resourceLimits();
  if (binary) {
    // The header's count, before any triangle (and its 3 corner points) is allocated.
    checkTriangles(declared, path, "byte 80", limits);
    m.triangles.reserve(declared);
    m.vertices.reserve(3ull * declared);
    r.binaryPlaces();
    r.restore({84, 1, 1, true});
    for (uint32_t t = 0; t < declared; ++t) {
      for (int k = 0; k < 3; ++k) r.f32le("a normal component");
      std::array<uint32_t, 3> tri{};
      for (int c = 0; c < 3; ++c) {
        Vec3 v;
        for (int a = 0; a < 3; ++a) v[a] = r.f32le("a vertex coordinate") * scale;
        tri[c] = static_cast<uint32_t>(m.vertices.size());
        m.vertices.push_back(v);
      }
      r.restore({r.offset() + 2, 1, 1, true});  // attribute byte count
      m.triangles.push_back(tri);
    }
  } else if (asciiStart) {
    std::string t, name;
    r.token(t);    // solid
    r.line(name);  // the rest of the line is the name
    for (;;) {
      std::string w = r.token("'facet' or 'endsolid'");
      if (w == "endsolid") {
        r.line(name);
        std::string more;
        if (!r.token(more)) break;
        if (more != "solid") r.fail("expected 'solid' or the end of the file, got '" + more + "'");
        r.line(name);
        continue;
      }
      if (w != "facet") r.fail("expected 'facet' or 'endsolid', got '" + w + "'");
      expectWord(r, "normal");
      for (int k = 0; k < 3; ++k) r.number("a normal component");
      expectWord(r, "outer");
      expectWord(r, "loop");
      std::array<uint32_t, 3> tri{};
      for (int c = 0; c < 3; ++c) {
        expectWord(r, "vertex");
        Vec3 v;
        for (int a = 0; a < 3; ++a) v[a] = r.number("a vertex coordinate") * scale;
        tri[c] = static_cast<uint32_t>(m.vertices.size());
        m.vertices.push_back(v);
      }
      expectWord(r, "endloop");
      expectWord(r, "endfacet");
      if (m.triangles.size() >= limits.maxTriangles) checkTriangles(m.triangles.size() + 1, path, r.place(), limits);
      m.triangles.push_back(tri);
    }
  } else if (b.size() >= 84) {
    r.failAt(80, "binary STL header declares " + std::to_string(declared) + " triangles (" +
                     std::to_string(84 + 50ull * declared) + " bytes) but the file has " + std::to_string(b.size()) +
                     " bytes");
  } else {
    r.failAt(0, "not an STL file (neither 'solid ...' text nor an 84-byte binary header)");
  }
  weldVertices(m);
  if (m.triangles.empty()) fail(path, "", "no non-degenerate triangles in STL file");
  return m;
}

}  // namespace fluorosim
