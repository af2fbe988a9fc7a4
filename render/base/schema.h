#pragma once
// The scene file's key tables (docs/scene-format.md, docs/scene.schema.json): for each object the keys it accepts,
// in the parser's order, with type, unit, description, default, range and choices. The parsers take their key lists
// from these tables (requireObject(node, table)), so a key cannot be accepted without being
// described; render/scene/scene_schema.h gathers them into a JSON Schema, and the app builds its editors from them.
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "render/base/json_util.h"

namespace fluorosim {

// The JSON shape of a key's value.
enum class SchemaType {
  Number,
  Integer,
  Boolean,
  String,          // free text, or one of choices when they are given
  Vec2,            // [x, y]
  Vec3,            // [x, y, z]; minimum/maximum bound each element
  IntVec3,         // three integers
  Points,          // an array of at least two [x, y, z]
  Object,          // the object(s) named by objects (several: exactly one of them matches)
  ObjectArray,     // an array of objects[0]
  NumberOrVec3,    // a number (bounded by minimum/maximum) or [x, y, z] of non-zero numbers
  NumberOrString,  // a number (bounded by minimum/maximum) or one of choices
  Any,             // any value (a key the parser accepts and ignores)
};

// One key of an object.
struct SchemaKey {
  std::string name;
  SchemaType type = SchemaType::Number;
  std::string unit;         // "um", "nm", "deg", "photons", "e-", "ADU", "Airy units", "" (none)
  std::string description;  // one or two sentences (the default's rule when it is derived)
  Json defaultValue;        // null: no fixed default (required, or derived: the description says how)
  Json example;             // a valid value (for keys without a default)
  double minimum = -std::numeric_limits<double>::infinity();
  double maximum = std::numeric_limits<double>::infinity();
  bool exclusiveMinimum = false, exclusiveMaximum = false;
  std::vector<std::string> choices;  // String / NumberOrString: the accepted strings, in the parser's order
  std::vector<std::string> objects;  // Object / ObjectArray: ids of the SchemaObjects it holds
  std::vector<std::string> onlyFor;  // values of the object's discriminator that take this key (empty: all)
  Json needs;                        // other keys' values this key needs, e.g. {"mode": "volume"} (null: none)
  // Object: a sibling key whose object's variant is this object's default variant (a confocal PSF's excitation
  // follows the emission's model); "" when the held object's own default applies.
  std::string variantFrom;
  bool required = false;

  // Builders for the tables.
  SchemaKey& def(Json v) { return defaultValue = std::move(v), *this; }
  SchemaKey& eg(Json v) { return example = std::move(v), *this; }
  SchemaKey& min(double v, bool exclusive = false) { return minimum = v, exclusiveMinimum = exclusive, *this; }
  SchemaKey& max(double v, bool exclusive = false) { return maximum = v, exclusiveMaximum = exclusive, *this; }
  SchemaKey& positive() { return min(0, true); }
  SchemaKey& nonNegative() { return min(0); }
  SchemaKey& oneOf(std::vector<std::string> c) { return choices = std::move(c), *this; }
  SchemaKey& holds(std::vector<std::string> ids) { return objects = std::move(ids), *this; }
  SchemaKey& only(std::vector<std::string> values) { return onlyFor = std::move(values), *this; }
  SchemaKey& need(Json v) { return needs = std::move(v), *this; }
  SchemaKey& follows(std::string sibling) { return variantFrom = std::move(sibling), *this; }
  SchemaKey& req() { return required = true, *this; }

  bool hasRange() const {
    return minimum > -std::numeric_limits<double>::infinity() || maximum < std::numeric_limits<double>::infinity();
  }
  // Whether a value passes minimum/maximum.
  bool inRange(double v) const;
  // "from 1 to 16384": an integer key's inclusive bounds, for messages.
  std::string integerRange() const;
  // Whether the object's discriminator value (e.g. the PSF model) takes this key.
  bool appliesTo(const std::string& variant) const;
  // "only the A, B and C models use this key" (noun: "model"), from onlyFor.
  std::string onlyMessage(const std::string& noun) const;
};

// A key in a table: name, type, unit, description.
SchemaKey schemaKey(std::string name, SchemaType type, std::string unit, std::string description);

// One object of a scene file (top level, image, focus, a geometry type, a PSF kind, camera, ...).
struct SchemaObject {
  std::string id;  // "scene", "image", "geometry", "geometry.sphere", "psf.generated", ...
  std::string title, description;
  std::vector<SchemaKey> keys;  // the accepted keys in the parser's order ("known keys here")
  // Groups of keys of which exactly one must be given / at most one may be given.
  std::vector<std::vector<std::string>> exactlyOne, atMostOne;
  // Variants chosen by a key's value: the key (e.g. "type") and, per value, the id of the object that describes it
  // (empty when the variants are this object's keys filtered by onlyFor, as the PSF models are).
  std::string discriminator;
  std::vector<std::pair<std::string, std::string>> variants;
  // Defaults that depend on the discriminator's value (camera presets): per value, an object of key -> default.
  std::vector<std::pair<std::string, Json>> variantDefaults;

  const SchemaKey* find(const std::string& name) const;
  const SchemaKey& key(const std::string& name) const;  // must exist (a programmer error otherwise)
  std::vector<std::string> keyNames() const;
};

// JsonNode::requireObject and JsonNode::oneOf for lists held at run time (json_util.cpp): the same messages.
void requireObject(const JsonNode& node, const std::vector<std::string>& allowed);
std::string oneOf(const JsonNode& node, const std::vector<std::string>& choices);
// requireObject with the table's keys, in the table's order.
void requireObject(const JsonNode& node, const SchemaObject& table);

// The table of the scene's "limits" object: resourceLimitKeys() with their defaults (limits.cpp).
const SchemaObject& limitsSchema();

// The choices of a key as a comma-separated list ("a, b") for messages.
std::string joinNames(const std::vector<std::string>& names, const char* separator = ", ");

}  // namespace fluorosim
