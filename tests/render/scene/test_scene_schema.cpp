// The scene schema against the parser's behaviour (issue 23): for every object and variant of the schema, the
// "known keys here" list of an unknown key equals the schema's properties, every property is accepted with a
// value from its default, example or range, keys of other variants are refused, a value just outside a stated
// range is refused, and the choices the parser names are the schema's. The expectations come from parseScene's
// answers; the tables only say what to ask.
#include <catch2/catch.hpp>

#include <cmath>

#include "render/base/error.h"
#include "render/scene/scene.h"
#include "render/scene/scene_schema.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;

namespace {
const Json kSphere{{"type", "sphere"}, {"radius_um", 1.0}};

// Where each object of the schema sits in a scene (written here, not read from the schema), and its key path.
struct Place {
  Json scene;
  std::string path;
};
Place placeOf(const std::string& id, const Json& obj) {
  if (id == "scene") return {obj, ""};
  if (id == "image" || id == "focus" || id == "camera" || id == "limits") return {Json{{id, obj}}, id + "."};
  if (id == "psf.generated" || id == "psf.measured") return {Json{{"psf", obj}}, "psf."};
  if (id == "psf.submodel") return {Json{{"psf", {{"model", "confocal"}, {"emission", obj}}}}, "psf.emission."};
  if (id == "specimen") return {Json{{"specimens", {obj}}}, "specimens[0]."};
  if (id == "geometry" || id.rfind("geometry.", 0) == 0)
    return {Json{{"specimens", {{{"geometry", obj}}}}}, "specimens[0].geometry."};
  if (id == "labeling")
    return {Json{{"specimens", {{{"geometry", kSphere}, {"labeling", obj}}}}}, "specimens[0].labeling."};
  FAIL("the test does not know where the schema object " << id << " sits in a scene");
  return {};
}

// The parser's error for obj at the place of id ("" when the scene is accepted).
std::string parseError(const std::string& id, const Json& obj) {
  try {
    parseScene(placeOf(id, obj).scene, "scene.json", ".");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

Json minimalObject(const SchemaObject& t);

// A valid value of a key: its default, else its example, else (objects) the smallest valid object it holds.
Json valueFor(const SchemaKey& k) {
  if (!k.defaultValue.is_null()) return k.defaultValue;
  if (!k.example.is_null()) return k.example;
  if (k.type == SchemaType::Object) return minimalObject(sceneSchemaObject(k.objects.at(0)));
  if (k.type == SchemaType::ObjectArray) return Json::array({minimalObject(sceneSchemaObject(k.objects.at(0)))});
  if (!k.choices.empty()) return k.choices.front();
  return Json();
}

// The required keys and the first key of each exactly-one group; a dispatching object: its first variant's.
Json minimalObject(const SchemaObject& t) {
  if (!t.variants.empty()) return minimalObject(sceneSchemaObject(t.variants.front().second));
  Json obj = Json::object();
  for (const SchemaKey& k : t.keys)
    if (k.required) obj[k.name] = valueFor(k);
  for (const auto& group : t.exactlyOne) obj[group.front()] = valueFor(t.key(group.front()));
  return obj;
}

// The views of a table: one per value of its discriminator when its keys depend on it, else the table.
std::vector<std::pair<std::string, SchemaObject>> viewsOf(const SchemaObject& t) {
  if (t.discriminator.empty() || !t.variants.empty()) return {{"", t}};
  std::vector<std::pair<std::string, SchemaObject>> out;
  for (const std::string& v : t.key(t.discriminator).choices)
    out.push_back({v, schemaView(t.id, Json{{t.discriminator, v}})});
  return out;
}

// obj with key set to value: the other keys of its groups removed and the values it needs set.
Json withKey(const SchemaObject& t, Json obj, const SchemaKey& k, const Json& value) {
  for (const auto* groups : {&t.exactlyOne, &t.atMostOne})
    for (const auto& g : *groups)
      if (std::find(g.begin(), g.end(), k.name) != g.end())
        for (const auto& other : g) obj.erase(other);
  obj[k.name] = value;
  if (!k.needs.is_null())
    for (auto& [name, v] : k.needs.items()) obj[name] = v;
  // Keys whose needs the new value breaks go; an exactly-one group left empty gets a member whose needs hold.
  auto needsHold = [&](const SchemaKey& o) {
    if (o.needs.is_null()) return true;
    for (auto& [name, v] : o.needs.items())
      if (obj.value(name, t.key(name).defaultValue) != v) return false;
    return true;
  };
  for (const SchemaKey& o : t.keys)
    if (o.name != k.name && obj.contains(o.name) && !needsHold(o)) obj.erase(o.name);
  for (const auto& g : t.exactlyOne) {
    if (std::any_of(g.begin(), g.end(), [&](const std::string& m) { return obj.contains(m); })) continue;
    for (const auto& m : g)
      if (needsHold(t.key(m))) {
        obj[m] = valueFor(t.key(m));
        break;
      }
  }
  return obj;
}

// The number x put where the key's value has its numbers (the first element of an array).
Json numberAt(const SchemaKey& k, double x) {
  const bool integral = k.type == SchemaType::Integer || k.type == SchemaType::IntVec3;
  Json n = integral ? Json(static_cast<long long>(x)) : Json(x);
  if (k.type != SchemaType::Vec2 && k.type != SchemaType::Vec3 && k.type != SchemaType::IntVec3) return n;
  Json arr = valueFor(k);
  arr[0] = n;
  return arr;
}

// inside: the stated bounds themselves, or just inside an exclusive one; else values just outside the range.
std::vector<Json> boundValues(const SchemaKey& k, bool inside) {
  const bool integral = k.type == SchemaType::Integer || k.type == SchemaType::IntVec3;
  auto step = [&](double bound) { return integral ? 1.0 : std::max(1e-9, 1e-9 * std::fabs(bound)); };
  // The value at a bound: just inside (+-1 step), at it, or just outside.
  auto at = [&](double bound, bool exclusive, double inward) {
    const double shift = inside ? (exclusive ? 1 : 0) : (exclusive ? 0 : -1);
    return numberAt(k, bound + shift * inward * step(bound));
  };
  std::vector<Json> out;
  if (std::isfinite(k.minimum)) out.push_back(at(k.minimum, k.exclusiveMinimum, +1));
  if (std::isfinite(k.maximum)) out.push_back(at(k.maximum, k.exclusiveMaximum, -1));
  return out;
}

// f(table, variant, view, the view's smallest valid object) for every view of every table but the dispatching ones
// ("geometry": its variants are tables of their own).
template <class F>
void forEachView(F f) {
  for (const SchemaObject& t : sceneSchemaObjects()) {
    if (!t.variants.empty()) continue;
    for (const auto& [variant, view] : viewsOf(t)) {
      Json base = minimalObject(view);
      if (!variant.empty()) base[t.discriminator] = variant;
      f(t, variant, view, base);
    }
  }
}

std::string quotedChoices(const std::vector<std::string>& choices) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  return list;
}
}  // namespace

TEST_CASE("scene schema: every object's known keys, as the parser names them, are the schema's properties",
          "[schema]") {
  for (const SchemaObject& t : sceneSchemaObjects()) {
    if (!t.variants.empty()) continue;  // a dispatching object ("geometry"): its variants are tables of their own
    INFO("schema object " << t.id);
    Json obj = minimalObject(t);
    CHECK(parseError(t.id, obj) == "");
    obj["zz_unknown"] = 1;
    const std::string expected = "scene.json: " + placeOf(t.id, obj).path +
                                 "zz_unknown: unknown key (known keys here: " + joinNames(t.keyNames()) + ")";
    CHECK(parseError(t.id, obj) == expected);
  }
}

TEST_CASE("scene schema: the parser accepts every property of every variant and refuses other variants' keys",
          "[schema]") {
  int accepted = 0, refused = 0;
  forEachView([&](const SchemaObject& t, const std::string& variant, const SchemaObject& view, const Json& base) {
    for (const SchemaKey& k : t.keys) {
      INFO("schema object " << t.id << " " << variant << ", key " << k.name);
      Json value = valueFor(k);
      REQUIRE(!value.is_null());  // every key has a default, an example or a derivable value
      Json obj = withKey(view, base, k, value);
      if (view.find(k.name)) {
        CHECK(parseError(t.id, obj) == "");
        ++accepted;
        if (k.name != t.discriminator && k.type == SchemaType::String)  // every choice (variants: their own views)
          for (const std::string& c : k.choices) {
            INFO("choice " << c);
            CHECK(parseError(t.id, withKey(view, base, k, c)) == "");
          }
      } else {
        CHECK_THAT(parseError(t.id, obj), Catch::Contains(k.name + ": only the "));
        ++refused;
      }
    }
  });
  CHECK(accepted > 150);
  CHECK(refused > 20);
}

TEST_CASE("scene schema: the parser reads every key of the schema (a value of the wrong type is refused there)",
          "[schema]") {
  int tried = 0;
  forEachView([&](const SchemaObject& t, const std::string& variant, const SchemaObject& view, const Json& base) {
    for (const SchemaKey& k : view.keys) {
      if (k.type == SchemaType::Any) continue;  // a key the parser takes and ignores (geometry.mesh.resolution)
      const bool textual = k.type == SchemaType::String;
      INFO("schema object " << t.id << " " << variant << ", key " << k.name);
      const std::string err = parseError(t.id, withKey(view, base, k, textual ? Json(7) : Json("zz_wrong")));
      CHECK_THAT(err, Catch::StartsWith("scene.json: " + placeOf(t.id, base).path + k.name + ": "));
      ++tried;
    }
  });
  CHECK(tried > 150);
}

TEST_CASE("scene schema: a value just outside a stated range is refused by the parser", "[schema]") {
  int tried = 0;
  forEachView([&](const SchemaObject& t, const std::string& variant, const SchemaObject& view, const Json& base) {
    for (const SchemaKey& k : view.keys) {
      if (!k.hasRange()) continue;
      for (const Json& v : boundValues(k, false)) {
        INFO("schema object " << t.id << " " << variant << ", key " << k.name << " = " << v.dump());
        CHECK_THAT(parseError(t.id, withKey(view, base, k, v)), Catch::StartsWith("scene.json: "));
        ++tried;
      }
    }
  });
  CHECK(tried > 80);
}

TEST_CASE("scene schema: the bounds of a stated range are accepted by the parser", "[schema]") {
  // Bounds that depend on another key of the object (stated in the description only): the smallest valid value
  // is above another key's, so the table's own bound is not reachable with the other keys at their examples.
  // The refractive indices are above na (1.4 in the examples).
  std::vector<std::string> relative{"geometry.helix.helix_radius_um", "geometry.helix.pitch_um",
                                    "geometry.torus.major_radius_um", "geometry.fiber_branch.radius_um"};
  for (const char* psf : {"psf.generated.", "psf.submodel."})
    for (const char* index : {"ni", "ni0", "ng", "ng0"}) relative.push_back(std::string(psf) + index);
  int tried = 0;
  forEachView([&](const SchemaObject& t, const std::string& variant, const SchemaObject& view, const Json& base) {
    for (const SchemaKey& k : view.keys) {
      if (!k.hasRange() || std::find(relative.begin(), relative.end(), t.id + "." + k.name) != relative.end()) continue;
      for (const Json& v : boundValues(k, true)) {
        INFO("schema object " << t.id << " " << variant << ", key " << k.name << " = " << v.dump());
        CHECK(parseError(t.id, withKey(view, base, k, v)) == "");
        ++tried;
      }
    }
  });
  CHECK(tried > 80);
}

TEST_CASE("scene schema: the choices the parser names are the schema's enums", "[schema]") {
  int tried = 0;
  for (const SchemaObject& t : sceneSchemaObjects()) {
    if (t.id.rfind("geometry.", 0) == 0) continue;  // their "type" is the one of "geometry", tried there
    for (const SchemaKey& k : t.keys) {
      if (k.choices.empty()) continue;
      INFO("schema object " << t.id << ", key " << k.name);
      Json obj = withKey(t, minimalObject(t), k, "zz_bad");
      if (t.id == "geometry") obj = Json{{"type", "zz_bad"}};
      const std::string err = parseError(t.id, obj);
      CHECK_THAT(err, Catch::Contains(k.name + ": expected ") &&
                          Catch::Contains("one of " + quotedChoices(k.choices) + ", got \"zz_bad\""));
      ++tried;
    }
  }
  CHECK(tried >= 15);
}

TEST_CASE("scene schema: tables give every key a description and the camera presets their defaults", "[schema]") {
  for (const SchemaObject& t : sceneSchemaObjects())
    for (const SchemaKey& k : t.keys) {
      INFO(t.id << "." << k.name);
      CHECK(!k.description.empty());
    }
  // The emccd preset (docs/camera.md): EM gain 300, 16 bits, read noise 40 e-.
  SchemaObject emccd = schemaView("camera", Json{{"model", "emccd"}});
  CHECK(emccd.key("em_gain").defaultValue == 300.0);
  CHECK(emccd.key("bits").defaultValue == 16);
  CHECK(emccd.key("read_noise_e").defaultValue == 40.0);
  CHECK(schemaView("camera", Json::object()).key("em_gain").defaultValue == 1.0);
  // A geometry view is its type's table; a PSF with a file is the measured one.
  CHECK(schemaView("geometry", Json{{"type", "torus"}}).id == "geometry.torus");
  CHECK(schemaView("psf", Json{{"file", "a.tif"}}).id == "psf.measured");
  CHECK(schemaView("psf", Json{{"model", "gaussian"}}).find("ni0") == nullptr);
  CHECK(schemaView("psf", Json{{"model", "gibson-lanni"}}).find("ni0") != nullptr);
}

TEST_CASE("scene schema: docs/scene.schema.json is what fluorosim-cli schema prints", "[schema][cli]") {
  test::TempDir dir;
  test::CliResult r = test::runCli("schema", dir);
  REQUIRE(r.exitCode == 0);
  CHECK(r.out == sceneJsonSchemaText());
  const std::string committed = test::readText(FLUOROSIM_SOURCE_DIR "/docs/scene.schema.json");
  CHECK(committed == r.out);  // regenerate: fluorosim-cli schema > docs/scene.schema.json
  Json schema = Json::parse(r.out);
  CHECK(schema["$schema"] == "https://json-schema.org/draft/2020-12/schema");
  CHECK(schema["$defs"]["image"]["properties"]["pixel_um"]["x-unit"] == "um");
  CHECK(schema["$defs"]["camera"]["properties"]["qe"]["maximum"] == 1);
  r = test::runCli("schema -o '" + dir.file("s.json") + "'", dir);
  CHECK(r.exitCode == 0);
  CHECK(test::readText(dir.file("s.json")) == committed);
}
