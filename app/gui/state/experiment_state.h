#pragma once
// The comparison with an experimental TIFF stack: the stack, its voxel size and z placement,
// how it is shown, and its plane nearest the focal plane on the simulated grid. Window-less.
#include <cstdint>
#include <string>

#include "render/base/image.h"
#include "render/io/tiff_io.h"

namespace fluorosim::app {

struct ExperimentState {
  TiffVolume stack;
  std::string path;
  double pixelUm = 0.065, spacingUm = 0.1, firstZUm = 0;
  int compareMode = 0;  // 0 off, 1 side by side, 2 blend, 3 difference
  float blend = 0.5f;
  bool rescale = true;  // map the simulated range onto the experiment's
  Image plane;          // on the simulated image's grid (NaN outside the stack)
  int planeIndex = 0;
  double ncc = 0;
  std::string key;  // what plane was picked for ("" forces a new pick)
  bool loaded() const { return !stack.data.empty(); }
  bool shown() const { return loaded() && compareMode > 0; }
};

// The names of the compare modes, by compareMode.
extern const char* const kCompareModes[4];

// Reads the stack (voxel size from its ImageJ metadata when present, centred on z = 0); throws Error.
void loadExperimentStack(ExperimentState& e, const std::string& path);
// Picks the plane for result jobId at focusZUm on geometry and its NCC with simulated, when
// the result, the file or the settings changed since the last pick.
void updateExperimentPlane(ExperimentState& e, uint64_t jobId, double focusZUm, const ImageGeometry& geometry,
                           const std::vector<float>& simulated);

}  // namespace fluorosim::app
