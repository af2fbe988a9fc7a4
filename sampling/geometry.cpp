#include "sampling/geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "render/base/error.h"
#include "sampling/primitives.h"
#include "sampling/sampling_schema.h"

namespace fluorosim {

namespace {
std::string lowerExtension(const std::string& path) {
  auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

std::string joinPath(const std::string& dir, const std::string& file) {
  if (file.empty() || file[0] == '/' || dir.empty()) return file;
  return dir + "/" + file;
}

// "resolution" with the type table's default and range (what: the message's noun, "an icosphere subdivision level").
int resolution(const JsonNode& n, const std::string& type, const char* what) {
  const SchemaKey& k = geometryTypeSchema(type)->key("resolution");
  long long r = n.integer("resolution", k.defaultValue.get<long long>());
  if (!k.inRange(static_cast<double>(r))) n["resolution"].expected(std::string(what) + " " + k.integerRange());
  return static_cast<int>(r);
}

// Resolution: subdivision level for icospheres (default 4: 5120 triangles).
int sphereLevel(const JsonNode& n, const std::string& type) {
  return resolution(n, type, "an icosphere subdivision level");
}

// Resolution of tube-like shapes: polygon sides around the circumference.
int tubeSegments(const JsonNode& n, const std::string& type) {
  return resolution(n, type, "a number of segments around the tube");
}

// A positive number smaller than another key's value.
double smallerThan(const JsonNode& n, const char* key, double limit, const char* limitKey) {
  double v = n[key].positive();
  if (!(v < limit)) n[key].fail("must be smaller than " + std::string(limitKey) + " (" + std::to_string(limit) + ")");
  return v;
}

// Scales the mesh so that its largest bounding-box extent is fit µm, centred (bounding-box centre) at the origin.
void fitMesh(Mesh& m, double fit, const JsonNode& key) {
  auto [lo, hi] = bounds(m);
  double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(extent > 0) || !std::isfinite(extent))
    key.fail("the mesh has no finite extent to fit (largest bounding-box side " + std::to_string(extent) + ")");
  const double f = fit / extent;
  for (auto& v : m.vertices)
    for (int a = 0; a < 3; ++a) v[a] = (v[a] - (lo[a] + 0.5 * (hi[a] - lo[a]))) * f;
}

// Validates the keys of one geometry object and, when build is set, constructs its mesh.
Mesh geometryMesh(const JsonNode& n, const std::string& type, const std::string& baseDir, bool build) {
  Mesh m;
  requireObject(n, *geometryTypeSchema(type));  // every type has a table (sampling_schema.cpp)
  if (type == "sphere") {
    double r = n["radius_um"].positive();
    int level = sphereLevel(n, type);
    if (build) m = makeIcosphere(r, level);
  } else if (type == "ellipsoid") {
    Vec3 r = n["radii_um"].vec3();
    for (size_t a = 0; a < 3; ++a) n["radii_um"][a].positive();
    int level = sphereLevel(n, type);
    if (build) m = makeEllipsoid(r, level);
  } else if (type == "box") {
    Vec3 size = n["size_um"].vec3();
    for (size_t a = 0; a < 3; ++a) n["size_um"][a].positive();
    int seg = resolution(n, type, "a number of segments per edge");
    if (build) m = makeBox(size, seg);
  } else if (type == "tube") {
    double r = n["radius_um"].positive(), len = n["length_um"].positive();
    double inner = n.has("inner_radius_um") ? smallerThan(n, "inner_radius_um", r, "radius_um") : 0.0;
    bool capped = n.boolean("capped", true);
    int seg = tubeSegments(n, type);
    if (build) m = makeTube(r, len, inner, capped, seg);
  } else if (type == "curve_tube") {
    JsonNode pn = n["points_um"];
    if (!pn.value().is_array() || pn.size() < 2) pn.expected("an array of at least two [x, y, z] points");
    std::vector<Vec3> pts;
    for (size_t i = 0; i < pn.size(); ++i) pts.push_back(pn[i].vec3());
    double r = n["radius_um"].positive();
    bool smooth = n.boolean("smooth", false);
    int seg = tubeSegments(n, type);
    if (build) {
      try {
        m = makeSweptTube(smooth ? catmullRomSpline(pts, std::max(4, seg / 2)) : pts, r, seg);
      } catch (const std::invalid_argument& e) {
        pn.fail(e.what());
      }
    }
  } else if (type == "helix") {
    double r = n["radius_um"].positive();
    double hr = n["helix_radius_um"].positive(), pitch = n["pitch_um"].positive(), turns = n["turns"].positive();
    if (!(hr > r)) n["helix_radius_um"].fail("must be larger than radius_um");
    if (!(pitch > 2 * r)) n["pitch_um"].fail("must be larger than 2 × radius_um (the coils would overlap)");
    if (turns > 10000) n["turns"].expected("at most 10000 turns");
    int seg = tubeSegments(n, type);
    if (build) m = makeSweptTube(helixCentreline(hr, pitch, turns, std::max(16, 2 * seg)), r, seg);
  } else if (type == "torus") {
    double major = n["major_radius_um"].positive();
    double minor = smallerThan(n, "minor_radius_um", major, "major_radius_um");
    int seg = tubeSegments(n, type);
    if (build) m = makeTorus(major, minor, seg);
  } else if (type == "fiber_branch" || type == "fiber_pair") {
    const bool pair = type == "fiber_pair";
    double r = n["radius_um"].positive(), len = n["length_um"].positive();
    double angle = n["angle_deg"].number();
    if (!(angle > 0 && angle < 180)) n["angle_deg"].expected("an angle between 0 and 180 degrees (exclusive)");
    int seg = tubeSegments(n, type);
    // fiber_pair: "crossing" (an X, the default) or "adjacent" (the paper's figure 6: a Y, one fibre on the other).
    bool adjacent = pair && n.has("arrangement") && n["arrangement"].oneOf({"crossing", "adjacent"}) == "adjacent";
    // fiber_branch: "symmetric" arms (the default) or "through" (the stem runs on; one arm leaves at angle_deg).
    bool through = !pair && n.has("layout") && n["layout"].oneOf({"symmetric", "through"}) == "through";
    double rj = r;  // the junction ball's radius: radius_um (none beyond the fibres) up to 4 × radius_um
    if (!pair && n.has("junction_radius_um")) {
      rj = n["junction_radius_um"].positive();
      if (!(rj >= r && rj <= 4 * r)) n["junction_radius_um"].expected("a radius from radius_um to 4 × radius_um");
      if (!(rj < len)) n["junction_radius_um"].fail("must be smaller than length_um");
    }
    if (!pair && len / (2 * 3.14159265358979 * r / seg) > 4000)
      n["length_um"].fail("too long for its radius and resolution (over 4000 grid cells)");
    if (build)
      m = pair ? makeFiberPair(r, len, angle, seg, adjacent ? FiberArrangement::Adjacent : FiberArrangement::Crossing)
               : makeFiberBranch(r, len, angle, seg, through ? BranchLayout::Through : BranchLayout::Symmetric, rj);
  } else if (type == "mesh") {
    std::string file = n["file"].string();
    if (n.has("fit_um") && n.has("scale")) n["fit_um"].fail("give fit_um or scale, not both");
    double scale = n.positive("scale", 1.0);
    double fit = n.has("fit_um") ? n["fit_um"].positive() : 0.0;
    // The loader's error names the mesh file and its place; the scene's key path says who asked for it.
    if (build) {
      try {
        m = loadMesh(joinPath(baseDir, file), fit > 0 ? 1.0 : scale);
      } catch (const Error& e) {
        n["file"].fail(e.what());
      }
      if (fit > 0) fitMesh(m, fit, n["fit_um"]);
    }
  }
  return m;
}

// The geometry types, in the order of the "type" key's choices.
const std::vector<std::string>& geometryTypes() { return geometrySchemas().front().key("type").choices; }
}  // namespace

Mesh loadMeshObj(const std::string& path, double scale);  // mesh_obj.cpp
Mesh loadMeshPly(const std::string& path, double scale);  // mesh_ply.cpp
Mesh loadMeshVtk(const std::string& path, double scale);  // mesh_vtk.cpp
Mesh loadMeshStl(const std::string& path, double scale);  // mesh_stl.cpp
Mesh loadMeshOff(const std::string& path, double scale);  // mesh_off.cpp
Mesh loadMeshVtp(const std::string& path, double scale);  // mesh_vtp.cpp

Mesh loadMesh(const std::string& path, double scale) {
  std::string ext = lowerExtension(path);
  if (ext == "obj") return loadMeshObj(path, scale);
  if (ext == "ply") return loadMeshPly(path, scale);
  if (ext == "vtk") return loadMeshVtk(path, scale);
  if (ext == "stl") return loadMeshStl(path, scale);
  if (ext == "off") return loadMeshOff(path, scale);
  if (ext == "vtp") return loadMeshVtp(path, scale);
  fail(path, "", "unsupported mesh format '." + ext + "' (supported: .obj, .ply, .vtk, .stl, .off, .vtp)");
}

GeometrySpec parseGeometry(const JsonNode& node, const std::string& baseDir) {
  if (!node.value().is_object()) node.expected("an object");
  GeometrySpec spec;
  spec.type = oneOf(node["type"], geometryTypes());
  spec.baseDir = baseDir;
  spec.sourceFile = node.file();
  spec.keyPath = node.path();
  geometryMesh(node, spec.type, baseDir, false);
  spec.params = node.value();
  return spec;
}

Mesh buildGeometry(const GeometrySpec& spec) {
  JsonNode n(spec.params, spec.sourceFile, spec.keyPath);
  for (const std::string& t : geometryTypes())
    if (spec.type == t) return geometryMesh(n, spec.type, spec.baseDir, true);
  fail(spec.sourceFile, spec.keyPath + ".type", "unknown geometry type '" + spec.type + "'");
}

}  // namespace fluorosim
