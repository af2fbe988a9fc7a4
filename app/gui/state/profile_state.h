#pragma once
// The line profile tool: its endpoints (µm on the image plane) and the profiles and
// Gaussian fits of the simulated and experimental images along it. Window-less.
#include "app/gui/analysis.h"
#include "lessons/lesson.h"
#include "render/base/image.h"

namespace fluorosim::app {

struct ProfileState {
  bool tool = false;      // dragging on the image draws a line
  bool has = false;       // a line is set
  bool dragging = false;  // its end follows the mouse
  double p0[2] = {0, 0}, p1[2] = {0, 0};
  Profile simulated, experiment;
  GaussianFit fit, fitExperiment;
};

// Samples the line on shown (and on experimentPlane when given); clears them when there is no line.
void computeProfile(ProfileState& profile, const Image* shown, const Image* experimentPlane);

}  // namespace fluorosim::app
