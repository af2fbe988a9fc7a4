#include "app/gui/state/focal_plane.h"

namespace fluorosim::app {

double sceneFocusZUm(const Scene& scene) { return scene.focusZUm.empty() ? 0 : scene.focusZUm.front(); }

void resetFocalPlane(FocalPlane& focus, const Scene& scene) { focus.zUm = sceneFocusZUm(scene); }

double sweepFocalPlane(FocalPlane& focus, const std::array<double, 2>& rangeUm, double dtS) {
  double z = focus.zUm + focus.playDirection * focus.playSpeedUmPerS * dtS;
  if (z > rangeUm[1]) z = rangeUm[1], focus.playDirection = -1;
  if (z < rangeUm[0]) z = rangeUm[0], focus.playDirection = 1;
  return z;
}

}  // namespace fluorosim::app
