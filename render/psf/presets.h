#pragma once
// Presets a microscopist recognises (docs/psf.md, "Presets"): catalogue objectives (the scene key psf.objective) and
// fluorophores (the scene key fluorophore). These tables are the one place their values live: the scene parser and
// writer, the app's combo boxes and the docs' tables all read them.
#include <string>
#include <vector>

#include "render/base/json_util.h"

namespace fluorosim {

struct ObjectivePreset {
  const char* id;              // "<mag>x-<na>-<immersion>", e.g. "60x-1.4-oil"
  double magnification;        // 60: image.pixel_um = camera.pixel_pitch_um / magnification
  double na;                   // numerical aperture (psf.na)
  const char* immersion;       // "oil", "water" or "air"
  double ni;                   // immersion index: psf.ni and the design index psf.ni0
  double workingDistanceUm;    // catalogued working distance: Gibson-Lanni's design immersion thickness psf.ti0_um
  const char* source;          // the catalogue the values come from
};

struct FluorophorePreset {
  const char* id;              // "alexa488"
  const char* name;            // "Alexa Fluor 488"
  double excitationNm;         // excitation peak: psf.excitation_nm of the confocal model
  double emissionNm;           // emission peak: psf.wavelength_nm
  const char* source;          // where the peaks come from
};

// Every objective / fluorophore, in documentation order (aliases not repeated).
const std::vector<ObjectivePreset>& objectivePresets();
const std::vector<FluorophorePreset>& fluorophorePresets();

// The row of an id (fluorophores: also an alias, "egfp" for "gfp"); null when unknown.
const ObjectivePreset* findObjectivePreset(const std::string& id);
const FluorophorePreset* findFluorophorePreset(const std::string& id);

// The ids a scene accepts, quoted and comma-separated as in messages: "\"100x-1.45-oil\", ..." (fluorophores
// with the alias "egfp" after "gfp").
std::string objectivePresetIds();
std::string fluorophorePresetIds();
// The same ids, unquoted (fluorophores: each alias after its row's id).
std::vector<std::string> objectivePresetNames();
std::vector<std::string> fluorophorePresetNames();

// The row named by a scene key (psf.objective, fluorophore); an unknown id or a non-string fails at the key:
// "scene.json: psf.objective: expected an objective preset, one of \"100x-1.45-oil\", ..., got \"63x-1.4-oil\"".
const ObjectivePreset& objectivePreset(const JsonNode& node);
const FluorophorePreset& fluorophorePreset(const JsonNode& node);

}  // namespace fluorosim
