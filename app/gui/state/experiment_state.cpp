#include "app/gui/state/experiment_state.h"

#include <cstdio>

#include "app/gui/analysis.h"

namespace fluorosim::app {

const char* const kCompareModes[4] = {"off", "side by side", "blend", "difference"};

namespace {
std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
}  // namespace

void loadExperimentStack(ExperimentState& e, const std::string& path) {
  e.stack = readTiff(path);
  e.path = path;
  if (e.stack.pixelXUm > 0) e.pixelUm = e.stack.pixelXUm;
  if (e.stack.spacingZUm > 0) e.spacingUm = e.stack.spacingZUm;
  e.firstZUm = -0.5 * (e.stack.depth - 1) * e.spacingUm;
  if (e.compareMode == 0) e.compareMode = 1;
  e.key.clear();
}

void updateExperimentPlane(ExperimentState& e, uint64_t jobId, double focusZUm, const ImageGeometry& geometry,
                           const std::vector<float>& simulated) {
  std::string key = std::to_string(jobId) + "|" + e.path + fmt("|%.9g", e.pixelUm) + fmt("|%.9g", e.spacingUm) +
                    fmt("|%.9g", e.firstZUm) + (e.rescale ? "r" : "-");
  if (key == e.key) return;
  e.key = key;
  e.plane = experimentPlane(e.stack, e.pixelUm, e.spacingUm, e.firstZUm, focusZUm, geometry, &e.planeIndex);
  e.ncc = normalizedCrossCorrelation(simulated, e.plane.pixels);
}

}  // namespace fluorosim::app
