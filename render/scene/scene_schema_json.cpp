// The JSON Schema (draft 2020-12) of a scene file, written from the key tables of scene_schema.cpp.
#include <cmath>

#include "render/scene/scene_schema.h"

namespace fluorosim {

namespace {
using OJson = nlohmann::ordered_json;  // keeps the tables' order in the output

OJson toOrdered(const Json& j) { return OJson::parse(j.dump()); }

// A number with the key's bounds.
OJson boundedNumber(const SchemaKey& k, const char* type = "number") {
  OJson s{{"type", type}};
  if (std::isfinite(k.minimum)) s[k.exclusiveMinimum ? "exclusiveMinimum" : "minimum"] = k.minimum;
  if (std::isfinite(k.maximum)) s[k.exclusiveMaximum ? "exclusiveMaximum" : "maximum"] = k.maximum;
  for (auto& [name, v] : s.items())  // integral bounds as integers (bits: 32, not 32.0)
    if (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>() && std::fabs(v.get<double>()) < 1e15)
      v = static_cast<long long>(v.get<double>());
  return s;
}

OJson fixedArray(OJson items, int n) { return {{"type", "array"}, {"items", items}, {"minItems", n}, {"maxItems", n}}; }

OJson defRef(const std::string& id) {
  OJson r = OJson::object();
  r["$ref"] = "#/$defs/" + id;
  return r;
}

OJson valueSchema(const SchemaKey& k) {
  switch (k.type) {
    case SchemaType::Number:
      return boundedNumber(k);
    case SchemaType::Integer:
      return boundedNumber(k, "integer");
    case SchemaType::Boolean:
      return {{"type", "boolean"}};
    case SchemaType::String: {
      OJson s{{"type", "string"}};
      if (!k.choices.empty()) s["enum"] = k.choices;
      return s;
    }
    case SchemaType::Vec2:
      return fixedArray(boundedNumber(k), 2);
    case SchemaType::Vec3:
      return fixedArray(boundedNumber(k), 3);
    case SchemaType::IntVec3:
      return fixedArray(boundedNumber(k, "integer"), 3);
    case SchemaType::Points:
      return {{"type", "array"}, {"items", fixedArray({{"type", "number"}}, 3)}, {"minItems", 2}};
    case SchemaType::Object: {
      if (k.objects.size() == 1) return defRef(k.objects[0]);
      OJson alternatives = OJson::array();
      for (const auto& id : k.objects) alternatives.push_back(defRef(id));
      return {{"oneOf", alternatives}};
    }
    case SchemaType::ObjectArray:
      return {{"type", "array"}, {"items", defRef(k.objects.at(0))}};
    case SchemaType::NumberOrVec3:
      return {{"oneOf", {boundedNumber(k), fixedArray({{"type", "number"}, {"not", {{"const", 0}}}}, 3)}}};
    case SchemaType::NumberOrString:
      return {{"oneOf", {boundedNumber(k), {{"enum", k.choices}}}}};
    case SchemaType::Any:
      return OJson::object();
  }
  return OJson::object();
}

OJson keySchema(const SchemaKey& k) {
  OJson s = valueSchema(k);
  s["description"] = k.description + (k.unit.empty() ? "" : " (" + k.unit + ")");
  if (!k.unit.empty()) s["x-unit"] = k.unit;
  if (!k.defaultValue.is_null()) s["default"] = toOrdered(k.defaultValue);
  if (k.defaultValue.is_null() && !k.example.is_null()) s["examples"] = OJson::array({toOrdered(k.example)});
  return s;
}

// "if the discriminator has value v" (absent counts as its default).
OJson variantIs(const SchemaObject& t, const std::string& v) {
  const SchemaKey& d = t.key(t.discriminator);
  OJson cond{{"properties", {{d.name, {{"const", v}}}}}};
  if (d.defaultValue != v) cond["required"] = {d.name};
  return cond;
}

// The object-wide rules: groups, keys that need other keys' values, variants.
OJson objectRules(const SchemaObject& t) {
  OJson all = OJson::array();
  for (const auto& group : t.exactlyOne) {
    OJson one = OJson::array();
    for (const auto& k : group) one.push_back({{"required", {k}}});
    all.push_back({{"oneOf", one}});
  }
  for (const auto& group : t.atMostOne) all.push_back({{"not", {{"required", group}}}});
  for (const SchemaKey& k : t.keys) {
    if (k.variantFrom.empty()) continue;
    // Without its own discriminator, k's object takes the keys of the sibling's variant.
    const SchemaObject& held = sceneSchemaObject(k.objects.at(0));
    const std::string& d = held.discriminator;
    for (const std::string& v : held.key(d).choices) {
      OJson sibling{{"required", {d}}, {"properties", {{d, {{"const", v}}}}}};
      OJson cond{{"required", {k.variantFrom, k.name}},
                 {"properties", {{k.variantFrom, sibling}, {k.name, {{"not", {{"required", {d}}}}}}}}};
      OJson then{
          {"properties", {{k.name, {{"propertyNames", {{"enum", schemaView(held.id, Json{{d, v}}).keyNames()}}}}}}}};
      all.push_back({{"if", cond}, {"then", then}});
    }
  }
  if (t.discriminator.empty()) return all;
  for (const std::string& v : t.key(t.discriminator).choices) {
    OJson then;
    std::string variantId;
    for (const auto& [value, id] : t.variants)
      if (value == v) variantId = id;
    if (!variantId.empty()) {
      then = defRef(variantId);
    } else {
      SchemaObject view = schemaView(t.id, Json{{t.discriminator, v}});
      if (view.keys.size() != t.keys.size()) then["propertyNames"] = {{"enum", view.keyNames()}};
      for (const auto& [value, defaults] : t.variantDefaults)
        if (value == v)
          for (auto& [name, d] : defaults.items()) then["properties"][name] = {{"default", toOrdered(d)}};
    }
    if (!then.is_null()) all.push_back({{"if", variantIs(t, v)}, {"then", then}});
  }
  return all;
}

OJson objectSchema(const SchemaObject& t) {
  OJson s{{"title", t.title}, {"description", t.description}, {"type", "object"}};
  OJson props = OJson::object(), required = OJson::array(), needs = OJson::object();
  for (const SchemaKey& k : t.keys) {
    props[k.name] = keySchema(k);
    if (k.required) required.push_back(k.name);
    if (k.needs.is_null()) continue;
    OJson need{{"properties", OJson::object()}};
    for (auto& [name, v] : k.needs.items()) {
      need["properties"][name] = {{"const", toOrdered(v)}};
      if (t.key(name).defaultValue != v) need["required"].push_back(name);
    }
    needs[k.name] = need;
  }
  s["properties"] = props;
  if (t.variants.empty()) s["additionalProperties"] = false;  // variants: each variant's schema closes the object
  if (!required.empty()) s["required"] = required;
  if (!needs.empty()) s["dependentSchemas"] = needs;
  OJson rules = objectRules(t);
  if (!rules.empty()) s["allOf"] = rules;
  return s;
}
}  // namespace

std::string sceneJsonSchemaText() {
  const auto& all = sceneSchemaObjects();
  OJson root{{"$schema", "https://json-schema.org/draft/2020-12/schema"}};
  const OJson top = objectSchema(all.front());
  for (auto it = top.begin(); it != top.end(); ++it) root[it.key()] = it.value();
  OJson defs = OJson::object();
  for (size_t i = 1; i < all.size(); ++i) defs[all[i].id] = objectSchema(all[i]);
  root["$defs"] = defs;
  return root.dump(2) + "\n";
}

}  // namespace fluorosim
