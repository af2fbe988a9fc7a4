// Tooltips with units on every control (issue 23): each schema key's tooltip names its unit, and every key the
// panels show a tooltip for (sceneSchemaObject("obj").key("name") in app/gui/panels and app/gui/views) exists and
// names its unit. That every control has a tooltip at all is scripts/check_tooltips.py (ctest house_rules_tooltips).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "app/gui/schema_controls.h"
#include "render/scene/scene_schema.h"

using namespace fluorosim;
using namespace fluorosim::app;

namespace {
bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST_CASE("tooltips: a schema key's tooltip names its unit, the one its name ends with", "[appstate]") {
  // The unit a key's name spells (pixel_um, wavelength_nm, rotation_deg), independent of the tables' unit field.
  const std::vector<std::pair<std::string, std::string>> suffixUnit{
      {"_per_um2", "1/um^2"}, {"_per_um3", "1/um^3"}, {"_um", "um"}, {"_nm", "nm"}, {"_deg", "deg"}};
  int withUnit = 0, named = 0;
  for (const SchemaObject& o : sceneSchemaObjects())
    for (const SchemaKey& k : o.keys) {
      const std::string tip = schemaTooltip(k);
      INFO(o.id << "." << k.name << ": " << tip);
      if (!k.unit.empty()) {
        ++withUnit;
        CHECK(contains(tip, "unit: " + k.unit));
      }
      for (const auto& [suffix, unit] : suffixUnit)
        if (endsWith(k.name, suffix)) {
          ++named;
          CHECK(contains(tip, "unit: " + unit));
          break;
        }
    }
  // The tables hold dozens of keys with units (pixel_um, wavelength_nm, brightness in photons, ...).
  CHECK(withUnit >= 30);
  CHECK(named >= 20);
}

TEST_CASE("tooltips: the schema keys the panels show exist and their tooltips name their units", "[appstate]") {
  const std::regex use(R"re(sceneSchemaObject\("([^"]+)"\)\.key\("([^"]+)"\))re");
  std::set<std::pair<std::string, std::string>> keys;
  for (const char* dir : {"app/gui/panels", "app/gui/views"})
    for (const auto& f : std::filesystem::directory_iterator(std::string(FLUOROSIM_SOURCE_DIR) + "/" + dir)) {
      if (f.path().extension() != ".cpp") continue;
      std::stringstream text;
      text << std::ifstream(f.path()).rdbuf();
      const std::string s = text.str();
      for (std::sregex_iterator m(s.begin(), s.end(), use), end; m != end; ++m) keys.insert({(*m)[1], (*m)[2]});
    }
  // focus.z_um, image.pixel_um, specimen.brightness, labeling.exact_count, the combos' keys, ...
  CHECK(keys.size() >= 12);
  CHECK(keys.count({"focus", "z_um"}));
  CHECK(keys.count({"specimen", "brightness"}));
  for (const auto& [id, name] : keys) {
    INFO(id << "." << name);
    const SchemaKey* k = sceneSchemaObject(id).find(name);
    REQUIRE(k);
    if (!k->unit.empty()) CHECK(contains(schemaTooltip(*k), "unit: " + k->unit));
  }
  // The specimen editor's position and rotation (their keys are passed through a lambda): µm and degrees.
  CHECK(contains(schemaTooltip(sceneSchemaObject("specimen").key("position_um")), "unit: um"));
  CHECK(contains(schemaTooltip(sceneSchemaObject("specimen").key("rotation_deg")), "unit: deg"));
  CHECK(contains(schemaTooltip(sceneSchemaObject("specimen").key("brightness")), "unit: photons"));
}
