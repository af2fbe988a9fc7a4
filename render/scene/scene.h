#pragma once
// A scene file (docs/scene-format.md): microscope and PSF, image, focal planes,
// specimens, camera and seed. Paths inside it are relative to the file.
#include <cstdint>
#include <string>
#include <vector>

#include "render/base/image.h"
#include "render/base/limits.h"
#include "render/camera/camera.h"
#include "render/engine/engine_types.h"
#include "render/psf/psf_model.h"
#include "sampling/fluorophores.h"
#include "sampling/geometry.h"
#include "sampling/labeling.h"
#include "sampling/mesh.h"

namespace fluorosim {

struct SpecimenSpec {
  std::string name;
  GeometrySpec geometry;
  Transform transform;
  LabelingSpec labeling;
  double brightness = 1.0;
};

struct Scene {
  std::string file;     // where it was read from ("" if built in code)
  std::string baseDir;  // folder for relative paths
  uint64_t seed = 0;
  ImageGeometry image;
  // "image": {"model": ...} (docs/conventions.md); point-lookup is the paper's model, kept for comparison.
  ImageModel imageModel = ImageModel::PixelIntegrated;
  // The focal planes, focus.offset_um included (it shifts every plane: a stack's unknown focal offset is a
  // parameter a fit can free); the CLI's --z / --stack planes get it added too.
  std::vector<double> focusZUm{0.0};
  double focusOffsetUm = 0;
  bool isStack = false;
  double stackStepUm = 0;
  PsfSpec psf;
  std::vector<SpecimenSpec> specimens;
  CameraSpec camera;
  // The scene's "limits" key over the limits in force when it was parsed (or built); sampleScene and
  // runPipeline put them in force while they run.
  ResourceLimits limits = resourceLimits();
};

// Parses and validates a scene; errors name file and key path.
// base: the limits the scene's "limits" key is read over (the CLI's --max-* flags over the defaults).
Scene parseScene(const Json& json, const std::string& file, const std::string& baseDir,
                 const ResourceLimits& base = resourceLimits());

// Reads a scene file.
Scene loadScene(const std::string& path, const ResourceLimits& base = resourceLimits());

// Focal planes from [from, to, step] (inclusive of to within 1e-9 µm).
std::vector<double> stackPlanes(double fromUm, double toUm, double stepUm);

// Builds specimen s's transformed mesh, with the scene's limits in force for the loaders.
Mesh specimenMesh(const Scene& scene, size_t s);

// Samples the fluorophores of every specimen: specimen s depends only on
// (scene.seed, s, its labeling), so editing one never re-samples the others.
Fluorophores sampleScene(const Scene& scene);

// The fluorophores of specimen s alone (the scene's limits in force); errors name the scene key.
Fluorophores sampleSpecimen(const Scene& scene, size_t s);

// Appends one specimen's fluorophores to the scene's running total, checking the total against
// the scene's max_fluorophores first.
void appendSpecimen(Fluorophores& all, const Fluorophores& specimen, const Scene& scene);

// Multiplies every specimen's density or count by factor (counts rounded to the nearest integer):
// the one density scaling of lessons, batch and the app.
void scaleDensity(Scene& scene, double factor);

// The fluorophores of the specimens listed in shown, in their order (all of them when shown is empty).
Fluorophores selectSpecimens(const Fluorophores& all, const std::vector<int>& shown);

// Fluorophore CSV (header x_um,y_um,z_um,brightness,specimen).
void writeFluorophoresCsv(const std::string& path, const Fluorophores& f);
// Rows are counted against limits.maxFluorophores as they are read.
Fluorophores readFluorophoresCsv(const std::string& path, const ResourceLimits& limits = resourceLimits());

}  // namespace fluorosim
