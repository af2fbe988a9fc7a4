#include "sampling/sampling_schema.h"

namespace fluorosim {

namespace {
constexpr SchemaType kNum = SchemaType::Number, kInt = SchemaType::Integer;

SchemaKey typeKey(const std::string& type) {
  return schemaKey("type", SchemaType::String, "", "the shape").oneOf({type}).req();
}

// resolution: an icosphere's subdivision level, or the polygon sides around a tube.
SchemaKey sphereLevel() {
  return schemaKey("resolution", kInt, "", "icosphere subdivision level (4: 5120 triangles)").def(4).min(0).max(8);
}
SchemaKey tubeSides(int def) {
  return schemaKey("resolution", kInt, "", "polygon sides around the circumference").def(def).min(3).max(512);
}
SchemaKey radius(const char* what) { return schemaKey("radius_um", kNum, "um", what).positive().eg(1.0).req(); }

SchemaObject shape(const std::string& type, const std::string& description, std::vector<SchemaKey> keys) {
  SchemaObject o;
  o.id = "geometry." + type;
  o.title = "geometry " + type;
  o.description = description;
  o.keys.push_back(typeKey(type));
  for (auto& k : keys) o.keys.push_back(std::move(k));
  return o;
}

// The fibres' common keys, then their own (in the parser's order), then resolution.
SchemaObject fiber(const std::string& type, const std::string& description, std::vector<SchemaKey> own) {
  std::vector<SchemaKey> keys{
      radius("fibre radius"), schemaKey("length_um", kNum, "um", "length of each centre line").positive().eg(4.0).req(),
      schemaKey("angle_deg", kNum, "deg", "angle between the two fibres or branches in plan view")
          .min(0, true)
          .max(180, true)
          .eg(40.0)
          .req()};
  for (auto& k : own) keys.push_back(std::move(k));
  keys.push_back(tubeSides(16));
  return shape(type, description, std::move(keys));
}

std::vector<SchemaObject> buildGeometrySchemas() {
  std::vector<SchemaObject> types{
      shape("sphere", "a sphere (an icosphere) centred on the origin", {radius("sphere radius"), sphereLevel()}),
      shape("ellipsoid", "an ellipsoid with semi-axes along x, y, z",
            {schemaKey("radii_um", SchemaType::Vec3, "um", "semi-axes [a, b, c]").positive().eg({1.0, 0.5, 0.5}).req(),
             sphereLevel()}),
      shape(
          "box", "a box centred on the origin",
          {schemaKey("size_um", SchemaType::Vec3, "um", "edge lengths [x, y, z]").positive().eg({1.0, 1.0, 1.0}).req(),
           schemaKey("resolution", kInt, "", "squares per face edge").def(1).min(1).max(256)}),
      shape("tube", "a straight tube along x from -length/2 to +length/2, solid or hollow",
            {radius("outer radius"), schemaKey("length_um", kNum, "um", "length along x").positive().eg(4.0).req(),
             schemaKey("inner_radius_um", kNum, "um", "inner radius of a hollow tube (below radius_um; absent: solid)")
                 .positive()
                 .eg(0.5),
             schemaKey("capped", SchemaType::Boolean, "", "close the ends (false: open ends, surface labeling only)")
                 .def(true),
             tubeSides(24)}),
      shape("curve_tube",
            "a tube with flat end caps swept along the polyline through the points (mitred joints), or a "
            "centripetal Catmull-Rom spline through them",
            {schemaKey("points_um", SchemaType::Points, "um", "the centre line's points [[x, y, z], ...] (at least 2)")
                 .eg({{0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}})
                 .req(),
             radius("tube radius"),
             schemaKey("smooth", SchemaType::Boolean, "", "sweep along a Catmull-Rom spline through the points")
                 .def(false),
             tubeSides(24)}),
      shape("helix", "a tube swept along a helix about z, centred on the origin",
            {schemaKey("helix_radius_um", kNum, "um", "radius of the helix (above radius_um)").positive().eg(2.0).req(),
             schemaKey("pitch_um", kNum, "um", "rise per turn (above 2 x radius_um)").positive().eg(3.0).req(),
             schemaKey("turns", kNum, "", "number of turns").positive().max(10000).eg(2.0).req(),
             schemaKey("radius_um", kNum, "um", "tube radius").positive().eg(0.5).req(), tubeSides(24)}),
      shape("torus", "a torus about z in the xy-plane",
            {schemaKey("major_radius_um", kNum, "um", "radius of the centre circle").positive().eg(2.0).req(),
             schemaKey("minor_radius_um", kNum, "um", "tube radius (below major_radius_um)").positive().eg(0.5).req(),
             tubeSides(24)}),
      fiber("fiber_branch",
            "one Y-branching fibre: a stem from (-length, 0, 0) to the origin and two branches (at +-angle/2 from +x, "
            "or with layout through the stem running on along +x and one branch at angle_deg), fused and meshed by "
            "marching tetrahedra",
            {schemaKey("layout", SchemaType::String, "",
                       "symmetric: two branches at +-angle/2; through: the stem runs on, one branch leaves at angle_deg")
                 .oneOf({"symmetric", "through"})
                 .def("symmetric"),
             schemaKey("junction_radius_um", kNum, "um",
                       "radius of a fused ball at the junction, from radius_um (no ball) to 4 x radius_um, below "
                       "length_um (default: radius_um); a bound relative to other keys, so stated here only")
                 .eg(1.5)}),
      fiber("fiber_pair",
            "two straight fibres with hemispherical ends, one above the other: crossing at angle_deg in plan view "
            "(an X), or adjacent (a Y: one along x, the other lying on it from the junction, leaving at angle_deg)",
            {schemaKey("arrangement", SchemaType::String, "",
                       "crossing: an X, one fibre on the other; adjacent: the paper's figure 6, a Y")
                 .oneOf({"crossing", "adjacent"})
                 .def("crossing")}),
      shape(
          "mesh", "a mesh file (.obj, .ply, .vtk, .stl, .off, .vtp) in um x scale, or fitted to fit_um",
          {schemaKey("file", SchemaType::String, "", "the mesh file, relative to the scene file").eg("cell.obj").req(),
           schemaKey("scale", kNum, "", "factor from the file's units to um").positive().def(1.0),
           schemaKey("fit_um", kNum, "um",
                     "scale the mesh so that its largest bounding-box side is this long, centred on the origin")
               .positive()
               .eg(5.0),
           schemaKey("resolution", SchemaType::Any, "", "ignored (kept for scenes that give it)").eg(0)}),
  };
  types.back().atMostOne = {{"scale", "fit_um"}};
  SchemaObject g;
  g.id = "geometry";
  g.title = "geometry";
  g.description =
      "the specimen's shape, built closed in its own frame, centred on the origin, then scaled, rotated "
      "and translated by the specimen's keys";
  g.discriminator = "type";
  std::vector<std::string> names;
  for (const SchemaObject& t : types) {
    names.push_back(t.keys.front().choices.front());
    g.variants.push_back({names.back(), t.id});
  }
  g.keys.push_back(schemaKey("type", SchemaType::String, "", "the shape").oneOf(names).req());
  std::vector<SchemaObject> all{g};
  for (auto& t : types) all.push_back(std::move(t));
  return all;
}
}  // namespace

const std::vector<SchemaObject>& geometrySchemas() {
  static const std::vector<SchemaObject> all = buildGeometrySchemas();
  return all;
}

const SchemaObject* geometryTypeSchema(const std::string& type) {
  for (const SchemaObject& o : geometrySchemas())
    if (o.id == "geometry." + type) return &o;
  return nullptr;
}

const SchemaObject& labelingSchema() {
  static const SchemaObject table = [] {
    SchemaObject t;
    t.id = "labeling";
    t.title = "labeling";
    t.description = "where the specimen's fluorophores go (absent: surface, 1000 per um^2)";
    t.keys = {
        schemaKey("mode", SchemaType::String, "",
                  "on the surface, or through the enclosed volume (the mesh must be closed and manifold)")
            .oneOf({"surface", "volume"})
            .def("surface"),
        schemaKey("density_per_um2", kNum, "1/um^2", "surface density")
            .nonNegative()
            .eg(1000.0)
            .need({{"mode", "surface"}}),
        schemaKey("density_per_um3", kNum, "1/um^3", "volume density")
            .nonNegative()
            .eg(100.0)
            .need({{"mode", "volume"}}),
        schemaKey("count", kInt, "fluorophores", "an exact number of fluorophores").nonNegative().eg(100),
        schemaKey("exact_count", SchemaType::Boolean, "",
                  "true: the count is the rounded density x size; false: Poisson around it")
            .def(false),
        schemaKey("expectation", SchemaType::Boolean, "",
                  "true: deterministic weighted points, so the image is the mean of infinitely many samplings")
            .def(false),
        schemaKey("spacing_um", kNum, "um",
                  "expectation mode: pieces are split until every longest edge is at most this")
            .positive()
            .def(0.03)
            .need({{"expectation", true}}),
    };
    t.exactlyOne = {{"density_per_um2", "density_per_um3", "count"}};
    return t;
  }();
  return table;
}

}  // namespace fluorosim
