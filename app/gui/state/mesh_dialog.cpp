#include "app/gui/state/mesh_dialog.h"

#include <algorithm>
#include <chrono>

#include "sampling/geometry.h"
#include "sampling/self_intersection.h"

namespace fluorosim::app {

Vec3 MeshInspection::extent() const {
  return {bounds[1][0] - bounds[0][0], bounds[1][1] - bounds[0][1], bounds[1][2] - bounds[0][2]};
}

double MeshInspection::largestExtent() const {
  Vec3 e = extent();
  return std::max({e[0], e[1], e[2]});
}

MeshInspection inspectMeshFile(const std::string& path) {
  MeshInspection r;
  r.path = path;
  try {
    Mesh m = loadMesh(path, 1.0);
    r.vertices = m.vertices.size(), r.triangles = m.triangles.size();
    if (!m.vertices.empty()) r.bounds = bounds(m);
    r.edges = analyzeEdges(m);
    r.selfIntersectingPairs = findSelfIntersections(m).pairs;
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

void openMeshDialog(MeshDialogState& d, const std::string& path) {
  d.open = true;
  d.path = path;
  auto slash = path.find_last_of('/');
  d.name = slash == std::string::npos ? path : path.substr(slash + 1);
  d.checked = false;
  d.mesh = MeshInspection{};
  d.volume = false;
  d.pending = std::async(std::launch::async, [path] { return inspectMeshFile(path); });
}

bool pollMeshDialog(MeshDialogState& d) {
  if (!d.pending.valid() || d.pending.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
  d.mesh = d.pending.get();
  d.checked = true;
  const double big = d.mesh.largestExtent();
  d.sizing = d.mesh.read() && (big < 0.01 || big > 1000) ? MeshDialogState::FitUm : MeshDialogState::Scale;
  if (d.sizing == MeshDialogState::Scale) d.scale = 1;
  return true;
}

double meshDialogLargestUm(const MeshDialogState& d) {
  if (!d.checked || !d.mesh.read()) return 0;
  return d.sizing == MeshDialogState::FitUm ? d.fitUm : d.mesh.largestExtent() * d.scale;
}

std::string meshDialogProblem(const MeshDialogState& d) {
  if (!d.checked) return "checking the mesh...";
  if (!d.mesh.read()) return d.mesh.error;
  if (d.mesh.triangles == 0) return d.path + ": the mesh has no triangles";
  if (d.sizing == MeshDialogState::FitUm && !(d.fitUm > 0)) return "fit to: the size must be positive";
  if (d.sizing == MeshDialogState::FitUm && !(d.mesh.largestExtent() > 0))
    return "fit to: the mesh has no extent to fit";
  if (d.sizing == MeshDialogState::Scale && !(d.scale > 0)) return "scale: must be positive";
  if (d.volume && !d.mesh.volumeLabellingPossible())
    return "volume labelling needs a closed, manifold surface that does not intersect itself";
  return "";
}

Json meshSpecimenJson(const MeshDialogState& d) {
  Json geo{{"type", "mesh"}, {"file", d.path}};
  if (d.sizing == MeshDialogState::FitUm)
    geo["fit_um"] = d.fitUm;
  else if (d.scale != 1)
    geo["scale"] = d.scale;
  Json s{{"name", d.name}, {"geometry", geo}};
  if (d.volume) s["labeling"] = Json{{"mode", "volume"}, {"density_per_um3", 1000}};
  return s;
}

}  // namespace fluorosim::app
