#pragma once
// The Add mesh dialog's state (window-less): after a mesh file is chosen (or dropped) the file is read and checked
// off the UI thread, and the dialog shows its bounding box (in the file's units), its triangle count and whether
// it is closed and manifold and free of self-intersections, which volume labelling needs (the sampling code's own
// checks: analyzeEdges, findSelfIntersections), before the specimen is added, sized by a scale or by
// geometry.fit_um.
#include <array>
#include <future>
#include <string>

#include "render/base/json_util.h"
#include "sampling/mesh.h"

namespace fluorosim::app {

// What the checks found in a mesh file (its own units: the loader's scale 1).
struct MeshInspection {
  std::string path;
  std::string error;  // the loader's one-line error ("" when it read)
  size_t vertices = 0, triangles = 0;
  std::array<Vec3, 2> bounds{};  // {min, max}
  EdgeReport edges;
  size_t selfIntersectingPairs = 0;
  bool read() const { return error.empty(); }
  // Each side of the bounding box, and the largest.
  Vec3 extent() const;
  double largestExtent() const;
  // Volume labelling needs a closed, manifold surface that does not pass through itself (labeling.cpp).
  bool volumeLabellingPossible() const { return read() && edges.closedManifold() && selfIntersectingPairs == 0; }
};

// Reads and checks the file (never throws: a failure is in error).
MeshInspection inspectMeshFile(const std::string& path);

struct MeshDialogState {
  enum Sizing { Scale = 0, FitUm = 1 };
  bool open = false;
  std::string path, name;
  std::future<MeshInspection> pending;  // the checks, running
  MeshInspection mesh;                  // the checks' result (once pending is done)
  bool checked = false;
  int sizing = Scale;
  double scale = 1, fitUm = 10;
  bool volume = false;  // label the volume (offered only when volumeLabellingPossible)
};

// Opens the dialog for path and starts its checks off the UI thread.
void openMeshDialog(MeshDialogState& d, const std::string& path);
// Takes the checks' result when it is ready (true once, when it arrived). Meshes whose largest side is outside
// 0.01 to 1000 file units are not likely µm, so the sizing then defaults to fit_um (10 µm).
bool pollMeshDialog(MeshDialogState& d);
// The largest side in µm as the specimen will have it (before rotation_deg), or 0 while unknown.
double meshDialogLargestUm(const MeshDialogState& d);
// Why the specimen cannot be added yet ("" when it can): still checking, unreadable, a size that is not positive.
std::string meshDialogProblem(const MeshDialogState& d);
// The specimen the dialog adds: {"name", "geometry": {"type": "mesh", "file", "scale" or "fit_um"}} and, for
// volume labelling, "labeling": {"mode": "volume", "density_per_um3": 1000}.
Json meshSpecimenJson(const MeshDialogState& d);

}  // namespace fluorosim::app
