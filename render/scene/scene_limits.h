#pragma once
// Resource limits (sampling/limits.h: ResourceLimits, the process-wide and scoped
// limits, the check* functions) and the checks of a whole parsed scene.
#include "render/base/limits.h"

namespace fluorosim {

struct Scene;

// Image size, stack depth (and image-stack memory) and PSF size of a parsed scene, before anything is allocated.
void checkSceneLimits(const Scene& scene, const ResourceLimits& limits = resourceLimits());

}  // namespace fluorosim
