#pragma once
// Writing a Scene back to the scene JSON format (docs/scene-format.md) so that
// parseScene reads it back identically: for saving, autosave and scenes built in code.
#include <string>

#include "render/base/json_util.h"
#include "render/scene/scene.h"

namespace fluorosim {

// The scene as a JSON object. Geometry params are kept exactly as given; paths
// (PSF file) are written relative to scene.baseDir when they lie under it.
Json sceneToJson(const Scene& scene);

// The PSF, camera, labeling and transform parts on their own (same keys as in a scene).
Json psfSpecToJson(const PsfSpec& psf, const std::string& baseDir);
Json cameraSpecToJson(const CameraSpec& camera);
Json labelingToJson(const LabelingSpec& labeling);
Json specimenToJson(const SpecimenSpec& specimen);

// Writes sceneToJson(scene) (pretty-printed) atomically to path.
void writeScene(const std::string& path, const Scene& scene);

}  // namespace fluorosim
