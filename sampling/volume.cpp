#include "sampling/volume.h"

#include <cmath>
#include <vector>

#ifndef TETLIBRARY
#define TETLIBRARY
#endif
#include <tetgen.h>

#include "render/base/error.h"
#include "sampling/vec3_ops.h"

namespace fluorosim {

void requireClosedManifold(const Mesh& mesh, const std::string& what) {
  if (mesh.triangles.empty()) throw Error(what + ": the mesh has no triangles");
  EdgeReport e = analyzeEdges(mesh);
  if (e.closedManifold()) return;
  throw Error(what + ": the mesh is not closed and manifold (" + std::to_string(e.boundaryEdges) +
              " boundary edges used by one triangle, " + std::to_string(e.nonManifoldEdges) +
              " non-manifold edges used by more than two, of " + std::to_string(e.edges) +
              " edges); volume labeling needs a watertight surface");
}

TetMesh tetrahedralize(const Mesh& mesh, const std::string& what, const std::string& switches) {
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(mesh.vertices.size());
  in.pointlist = new REAL[3 * mesh.vertices.size()];
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int a = 0; a < 3; ++a) in.pointlist[3 * i + a] = mesh.vertices[i][a];
  in.numberoffacets = static_cast<int>(mesh.triangles.size());
  in.facetlist = new tetgenio::facet[mesh.triangles.size()];
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    tetgenio::facet& f = in.facetlist[t];
    f.numberofpolygons = 1;
    f.polygonlist = new tetgenio::polygon[1];
    f.numberofholes = 0;
    f.holelist = nullptr;
    f.polygonlist[0].numberofvertices = 3;
    f.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) f.polygonlist[0].vertexlist[k] = static_cast<int>(mesh.triangles[t][k]);
  }
  tetgenbehavior b;
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  if (!b.parse_commandline(sw.data())) throw Error(what + ": bad TetGen switches '" + switches + "'");
  try {
    ::tetrahedralize(&b, &in, &out);
  } catch (int code) {
    const char* why = code == 1    ? "out of memory"
                      : code == 3  ? "the surface intersects itself"
                      : code == 4  ? "the surface has a feature too small for TetGen's tolerance"
                      : code == 5  ? "two surface facets are too close"
                      : code == 10 ? "TetGen rejected the input surface"
                                   : "TetGen failed";
    throw Error(what + ": tetrahedralization failed: " + why + " (TetGen code " + std::to_string(code) + ")");
  }
  TetMesh tm;
  tm.vertices.resize(static_cast<size_t>(out.numberofpoints));
  for (size_t i = 0; i < tm.vertices.size(); ++i)
    tm.vertices[i] = {out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]};
  tm.tets.resize(static_cast<size_t>(out.numberoftetrahedra));
  for (size_t t = 0; t < tm.tets.size(); ++t)
    for (int k = 0; k < 4; ++k)
      tm.tets[t][k] = static_cast<uint32_t>(out.tetrahedronlist[t * out.numberofcorners + k] - out.firstnumber);
  if (tm.tets.empty()) throw Error(what + ": tetrahedralization produced no tetrahedra (no enclosed volume)");
  return tm;
}

double tetVolume(const TetMesh& tm, size_t t) {
  const auto& q = tm.tets[t];
  Vec3 a = v3::sub(tm.vertices[q[1]], tm.vertices[q[0]]), b = v3::sub(tm.vertices[q[2]], tm.vertices[q[0]]),
       c = v3::sub(tm.vertices[q[3]], tm.vertices[q[0]]);
  return std::fabs(v3::dot(a, v3::cross(b, c))) / 6.0;
}

double totalVolume(const TetMesh& tm) {
  double v = 0;
  for (size_t t = 0; t < tm.tets.size(); ++t) v += tetVolume(tm, t);
  return v;
}

}  // namespace fluorosim
