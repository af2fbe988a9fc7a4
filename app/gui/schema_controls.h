#pragma once
// The app's editors from the scene schema (render/scene/scene_schema.h): each control's tooltip (description, unit,
// default, range) and the range its slider or drag shows. Window-less, so the tests can check them.
#include <string>

#include "render/base/schema.h"

namespace fluorosim::app {

// "numerical aperture (below ni and ni0)\nunit: um\ndefault: 1.4\nrange: > 0" (lines left out when absent).
std::string schemaTooltip(const SchemaKey& key);

// The range a numeric control allows: the key's bounds with an exclusive bound nudged inwards (a drag cannot reach
// 0 for a key that must be > 0); slider: both bounds are finite and close enough for a slider to show them.
struct ControlRange {
  double lo = 0, hi = 0;
  bool clamped = false;  // false: the key states no bound
  bool slider = false;
};
ControlRange controlRange(const SchemaKey& key);

}  // namespace fluorosim::app
