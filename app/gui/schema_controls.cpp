#include "app/gui/schema_controls.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fluorosim::app {

namespace {
constexpr double kLargest = 1e300;    // "no upper bound" for a clamped control (ImGui needs finite bounds)
constexpr double kSliderSpan = 1000;  // wider ranges are dragged, not slid

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
}  // namespace

std::string schemaTooltip(const SchemaKey& k) {
  std::string tip = k.description;
  if (!k.unit.empty()) tip += "\nunit: " + k.unit;
  if (!k.defaultValue.is_null()) tip += "\ndefault: " + k.defaultValue.dump();
  std::string range;
  if (std::isfinite(k.minimum)) range += (k.exclusiveMinimum ? "> " : ">= ") + number(k.minimum);
  if (std::isfinite(k.maximum))
    range += (range.empty() ? "" : ", ") + std::string(k.exclusiveMaximum ? "< " : "<= ") + number(k.maximum);
  if (!range.empty()) tip += "\nrange: " + range;
  if (!k.choices.empty()) tip += "\none of: " + joinNames(k.choices);
  return tip;
}

ControlRange controlRange(const SchemaKey& k) {
  ControlRange r;
  if (!k.hasRange()) return r;
  auto nudge = [](double bound) { return std::max(1e-9, 1e-9 * std::fabs(bound)); };
  const bool integral = k.type == SchemaType::Integer || k.type == SchemaType::IntVec3;
  r.clamped = true;
  r.lo = std::isfinite(k.minimum) ? k.minimum : -kLargest;
  r.hi = std::isfinite(k.maximum) ? k.maximum : kLargest;
  if (k.exclusiveMinimum) r.lo += integral ? 1 : nudge(r.lo);
  if (k.exclusiveMaximum) r.hi -= integral ? 1 : nudge(r.hi);
  r.slider = std::isfinite(k.minimum) && std::isfinite(k.maximum) && r.hi - r.lo <= kSliderSpan;
  return r;
}

}  // namespace fluorosim::app
