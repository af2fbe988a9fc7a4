#include "app/gui/state/profile_state.h"

#include <cmath>

namespace fluorosim::app {

namespace {
GaussianFit fitOrNone(const Profile& p) {
  try {
    return fitGaussian(p.positionUm, p.value);
  } catch (const std::exception&) {
    return GaussianFit{};
  }
}
}  // namespace

void computeProfile(ProfileState& pr, const Image* shown, const Image* experimentPlane) {
  pr.simulated = {}, pr.experiment = {}, pr.fit = {}, pr.fitExperiment = {};
  if (!pr.has || !shown) return;
  LineSpec line{{pr.p0[0], pr.p0[1]}, {pr.p1[0], pr.p1[1]}};
  double spacing = shown->geometry.pixelUm;
  if (std::hypot(pr.p1[0] - pr.p0[0], pr.p1[1] - pr.p0[1]) < spacing) return;  // a click, not a line yet
  pr.simulated = lineProfile(*shown, line, spacing);
  pr.fit = fitOrNone(pr.simulated);
  if (experimentPlane && !experimentPlane->pixels.empty()) {
    pr.experiment = lineProfile(*experimentPlane, line, spacing);
    pr.fitExperiment = fitOrNone(pr.experiment);
  }
}

}  // namespace fluorosim::app
