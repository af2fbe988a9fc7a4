#pragma once
// The focal plane shown (view state, not a document edit): where the image is rendered,
// the step of the -/+ buttons and keys, and the z sweep. Window-less.
#include <array>

#include "render/scene/scene.h"

namespace fluorosim::app {

struct FocalPlane {
  double zUm = 0;        // the plane rendered and drawn in the 3D view
  double stepUm = 0.1;   // -/+ and W/S step
  bool playing = false;  // z sweep through focusRange and back
  float playSpeedUmPerS = 1;
  int playDirection = 1;
};

// The plane a scene opens at: its focus z (the first plane of a z-stack scene).
double sceneFocusZUm(const Scene& scene);
// Moves the plane to where the scene opens (call whenever the document is replaced).
void resetFocalPlane(FocalPlane& focus, const Scene& scene);
// Advances the sweep by dt seconds within range (bouncing at its ends); returns the new z.
double sweepFocalPlane(FocalPlane& focus, const std::array<double, 2>& rangeUm, double dtS);

}  // namespace fluorosim::app
