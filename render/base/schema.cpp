#include "render/base/schema.h"

#include <stdexcept>

namespace fluorosim {

bool SchemaKey::inRange(double v) const {
  if (exclusiveMinimum ? !(v > minimum) : !(v >= minimum)) return false;
  if (exclusiveMaximum ? !(v < maximum) : !(v <= maximum)) return false;
  return true;
}

std::string SchemaKey::integerRange() const {
  return "from " + std::to_string(static_cast<long long>(minimum)) + " to " +
         std::to_string(static_cast<long long>(maximum));
}

bool SchemaKey::appliesTo(const std::string& variant) const {
  if (onlyFor.empty()) return true;
  for (const auto& v : onlyFor)
    if (v == variant) return true;
  return false;
}

std::string SchemaKey::onlyMessage(const std::string& noun) const {
  std::string list;
  for (size_t i = 0; i < onlyFor.size(); ++i)
    list += (i == 0 ? "" : i + 1 == onlyFor.size() ? " and " : ", ") + onlyFor[i];
  return "only the " + list + " " + noun + (onlyFor.size() == 1 ? " uses" : "s use") + " this key";
}

SchemaKey schemaKey(std::string name, SchemaType type, std::string unit, std::string description) {
  SchemaKey k;
  k.name = std::move(name);
  k.type = type;
  k.unit = std::move(unit);
  k.description = std::move(description);
  return k;
}

const SchemaKey* SchemaObject::find(const std::string& name) const {
  for (const SchemaKey& k : keys)
    if (k.name == name) return &k;
  return nullptr;
}

const SchemaKey& SchemaObject::key(const std::string& name) const {
  if (const SchemaKey* k = find(name)) return *k;
  throw std::logic_error("schema table " + id + " has no key " + name);
}

std::vector<std::string> SchemaObject::keyNames() const {
  std::vector<std::string> out;
  for (const SchemaKey& k : keys) out.push_back(k.name);
  return out;
}

std::string joinNames(const std::vector<std::string>& names, const char* separator) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

void requireObject(const JsonNode& node, const SchemaObject& table) { requireObject(node, table.keyNames()); }

}  // namespace fluorosim
