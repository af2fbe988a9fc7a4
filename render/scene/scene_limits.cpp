#include "render/scene/scene_limits.h"

#include "render/scene/scene.h"

namespace fluorosim {

void checkSceneLimits(const Scene& scene, const ResourceLimits& limits) {
  const std::string& file = scene.file.empty() ? std::string("scene") : scene.file;
  uint64_t w = scene.image.width > 0 ? static_cast<uint64_t>(scene.image.width) : 0;
  uint64_t h = scene.image.height > 0 ? static_cast<uint64_t>(scene.image.height) : 0;
  checkImageSize(w, h, file, "image", limits);
  checkStackDepth(scene.focusZUm.size(), w, h, file, "focus", limits);
  auto n = [](int v) { return v > 0 ? static_cast<uint64_t>(v) : 0; };
  if (scene.psf.model != PsfModel::Measured)  // a measured PSF (file) is checked by its size on import
    checkPsfSize(n(scene.psf.size[0]), n(scene.psf.size[1]), n(scene.psf.size[2]), file, "psf.size", limits);
}

}  // namespace fluorosim
