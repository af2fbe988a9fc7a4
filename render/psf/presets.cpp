#include "render/psf/presets.h"

namespace fluorosim {

namespace {
// Objective catalogue values (docs/psf.md, "Presets"). Immersion indices: Nikon type NF oil 1.515, Olympus
// IMMOIL-F30CC 1.518 (each maker's own oil, at 23 C, e line), water 1.333, air 1.0.
const std::vector<ObjectivePreset> kObjectives{
    // Nikon CFI Plan Apochromat Lambda 100X Oil: 100x / NA 1.45, W.D. 0.13 mm.
    {"100x-1.45-oil", 100, 1.45, "oil", 1.515, 130, "Nikon CFI Plan Apochromat Lambda 100X Oil"},
    // Olympus UPLSAPO100XO (UPlanSApo 100x/1.40 Oil): 100x / NA 1.40, W.D. 0.13 mm.
    {"100x-1.4-oil", 100, 1.40, "oil", 1.518, 130, "Olympus UPlanSApo 100x/1.40 Oil (UPLSAPO100XO)"},
    // Nikon CFI Plan Apochromat Lambda 60X Oil: 60x / NA 1.40, W.D. 0.13 mm.
    {"60x-1.4-oil", 60, 1.40, "oil", 1.515, 130, "Nikon CFI Plan Apochromat Lambda 60X Oil"},
    // Olympus UPLSAPO60XW (UPlanSApo 60x/1.20 W): 60x / NA 1.20, W.D. 0.28 mm.
    {"60x-1.2-water", 60, 1.20, "water", 1.333, 280, "Olympus UPlanSApo 60x/1.20 W (UPLSAPO60XW)"},
    // Olympus UPLSAPO40X2 (UPlanSApo 40x/0.95): 40x / NA 0.95, W.D. 0.18 mm.
    {"40x-0.95-air", 40, 0.95, "air", 1.0, 180, "Olympus UPlanSApo 40x/0.95 (UPLSAPO40X2)"},
    // Nikon CFI Plan Apochromat Lambda 20X: 20x / NA 0.75, W.D. 1.00 mm.
    {"20x-0.75-air", 20, 0.75, "air", 1.0, 1000, "Nikon CFI Plan Apochromat Lambda 20X"},
    // Nikon CFI Plan Apochromat Lambda 10X: 10x / NA 0.45, W.D. 4.00 mm.
    {"10x-0.45-air", 10, 0.45, "air", 1.0, 4000, "Nikon CFI Plan Apochromat Lambda 10X"},
};

// Fluorophore peaks (docs/psf.md, "Presets"): excitation and emission maxima.
const std::vector<FluorophorePreset> kFluorophores{
    // FPbase, EGFP (fpbase.org/protein/egfp): ex 488, em 507.
    {"gfp", "EGFP", 488, 507, "FPbase: EGFP"},
    // FPbase, mNeonGreen (fpbase.org/protein/mneongreen): ex 506, em 517.
    {"mneongreen", "mNeonGreen", 506, 517, "FPbase: mNeonGreen"},
    // FPbase, mCherry (fpbase.org/protein/mcherry): ex 587, em 610.
    {"mcherry", "mCherry", 587, 610, "FPbase: mCherry"},
    // Thermo Fisher, Molecular Probes Handbook table 1.1 (also its SpectraViewer): abs 495, em 519.
    {"alexa488", "Alexa Fluor 488", 495, 519, "Thermo Fisher Molecular Probes Handbook, table 1.1"},
    // Thermo Fisher, Molecular Probes Handbook table 1.1: abs 578, em 603.
    {"alexa568", "Alexa Fluor 568", 578, 603, "Thermo Fisher Molecular Probes Handbook, table 1.1"},
    // Thermo Fisher, Molecular Probes Handbook table 1.1: abs 650, em 668.
    {"alexa647", "Alexa Fluor 647", 650, 668, "Thermo Fisher Molecular Probes Handbook, table 1.1"},
    // Thermo Fisher, DAPI (D1306) bound to dsDNA: ex 358, em 461.
    {"dapi", "DAPI (bound to DNA)", 358, 461, "Thermo Fisher: DAPI (D1306), bound to dsDNA"},
    // Cytiva (GE Healthcare) Amersham CyDye data: Cy3 abs 550, em 570.
    {"cy3", "Cy3", 550, 570, "Cytiva (GE Healthcare) Amersham CyDye data"},
    // Cytiva (GE Healthcare) Amersham CyDye data: Cy5 abs 649, em 670.
    {"cy5", "Cy5", 649, 670, "Cytiva (GE Healthcare) Amersham CyDye data"},
};

// Other names of a fluorophore row.
struct Alias {
  const char* alias;
  const char* id;
};
const Alias kAliases[] = {{"egfp", "gfp"}};

std::string quotedList(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "\"" : ", \"") + n + "\"";
  return list;
}
}  // namespace

const std::vector<ObjectivePreset>& objectivePresets() { return kObjectives; }
const std::vector<FluorophorePreset>& fluorophorePresets() { return kFluorophores; }

const ObjectivePreset* findObjectivePreset(const std::string& id) {
  for (const ObjectivePreset& o : kObjectives)
    if (id == o.id) return &o;
  return nullptr;
}

const FluorophorePreset* findFluorophorePreset(const std::string& id) {
  std::string name = id;
  for (const Alias& a : kAliases)
    if (name == a.alias) name = a.id;
  for (const FluorophorePreset& f : kFluorophores)
    if (name == f.id) return &f;
  return nullptr;
}

std::vector<std::string> objectivePresetNames() {
  std::vector<std::string> names;
  for (const ObjectivePreset& o : kObjectives) names.push_back(o.id);
  return names;
}

std::vector<std::string> fluorophorePresetNames() {
  std::vector<std::string> names;
  for (const FluorophorePreset& f : kFluorophores) {
    names.push_back(f.id);
    for (const Alias& a : kAliases)
      if (std::string(a.id) == f.id) names.push_back(a.alias);
  }
  return names;
}

std::string objectivePresetIds() { return quotedList(objectivePresetNames()); }

std::string fluorophorePresetIds() { return quotedList(fluorophorePresetNames()); }

const ObjectivePreset& objectivePreset(const JsonNode& node) {
  const ObjectivePreset* o = node.value().is_string() ? findObjectivePreset(node.string()) : nullptr;
  if (!o) node.expected("an objective preset, one of " + objectivePresetIds());
  return *o;
}

const FluorophorePreset& fluorophorePreset(const JsonNode& node) {
  const FluorophorePreset* f = node.value().is_string() ? findFluorophorePreset(node.string()) : nullptr;
  if (!f) node.expected("a fluorophore preset, one of " + fluorophorePresetIds());
  return *f;
}

}  // namespace fluorosim
