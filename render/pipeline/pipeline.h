#pragma once
// The one pipeline (docs/architecture.md): sample → PSF → render (prepare + engine) → camera.
// The CLI verbs, batch, lessons, the app's worker and the benchmarks all call it; none of them
// builds a stage of its own. Each stage is memoised by a key of exactly the inputs it reads:
//   sample   one specimen: its spec, its index, the seed, the scene's folder and limits
//   PSF      the PSF spec, the scene's folder and limits
//   render   the fluorophores and the PSF (by identity), the geometry, the focal planes, the settings
//   camera   the expected planes (by identity), the camera spec, the seed, the frame offset
// so moving the focal plane re-runs render and camera only, changing the camera re-runs camera
// only, and editing one specimen re-samples that specimen only. A Pipeline is used from one thread
// (GL engines need the thread of their context); results are shared, immutable values.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "render/engine/engine.h"
#include "render/engine/factory.h"
#include "render/io/tiff_io.h"
#include "render/scene/scene.h"

namespace fluorosim {

// How the render stage runs.
struct RenderSettings {
  Algorithm algorithm = Algorithm::Reference;
  Backend backend = Backend::Cpu;
  int threads = 0;               // CPU threads (0: all)
  double psfKeepEnergy = 1.0;    // RenderRequest::psfKeepEnergy
  double accuracyTarget = 1e-5;  // RenderRequest::accuracyTarget (algorithm auto)
  // The image model. A scene's render uses the scene's (Scene::imageModel) and records it here; a render
  // of given emitters and PSF uses this one (PixelIntegrated then needs the PSF's spec).
  ImageModel imageModel = ImageModel::PointLookup;
};

// How many times each stage did its work (memo hits are not counted): for tests and the app.
struct StageCounters {
  long long specimensSampled = 0;  // one specimen's sampling
  long long psfsMade = 0;
  long long fieldsMade = 0;    // continuous PSFs (the pixel-integrated model)
  long long renders = 0;       // engine render calls (one per stage run, any number of planes)
  long long cameraPlanes = 0;  // planes through the camera
};

// The render stage's output: expected photons per plane.
struct Expected {
  std::shared_ptr<const ImageStack> stack;
  RenderReport report;
  std::string engine;       // "algorithm/backend" that rendered
  std::string notes;        // why backend auto chose it
  std::string fallback;     // set when a GPU engine failed and the CPU rendered instead: why
  RenderSettings settings;  // what was asked, with the image model actually rendered (the camera stage runs on the same engine)
};

// Creates the engine for (algorithm, backend); throws Error when it is unavailable. The default
// is makeEngine; tests inject failing engines through it.
using EngineFactory = std::function<std::unique_ptr<Engine>(Algorithm, Backend)>;

class Pipeline {
 public:
  explicit Pipeline(EngineFactory factory = {});
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Sample stage: every specimen's fluorophores, in specimen order (specimen s keyed by
  // (seed, s, its spec)). Checks the scene's fluorophore total.
  std::shared_ptr<const Fluorophores> fluorophores(const Scene& scene);
  // The fluorophores of the specimens in shown only (all when empty); sampling covers every
  // specimen, so hiding one never re-samples the others.
  std::shared_ptr<const Fluorophores> fluorophores(const Scene& scene, const std::vector<int>& shown);
  // PSF stage: the scene's PSF (a generated model, or a measured TIFF).
  std::shared_ptr<const Psf> psf(const Scene& scene);
  // The spec made for one focal plane of a depth-variant render (spec.planeFocusUm = focalZUm), and its grid
  // (slice k: the emitter at z = focalZUm − (k − cz)·dz, at that emitter's depth; memoised).
  static PsfSpec planeSpec(const PsfSpec& spec, double focalZUm);
  std::shared_ptr<const Psf> planePsf(const PsfSpec& spec, double focalZUm);

  // Render stage for a scene: expected photons at focalZUm (the scene's planes when empty) from
  // the shown specimens. Checks the scene's limits (image, stack, PSF sizes) first.
  Expected expected(const Scene& scene, const RenderSettings& settings, const std::vector<double>& focalZUm = {},
                    const std::vector<int>& shown = {});
  // Render stage for given emitters and PSF (CLI --fluorophores, benchmarks). Under the pixel-integrated
  // model, spec is the PSF's generated model (its continuous field is rendered; psf may be null); a
  // measured PSF (no spec, or spec Measured) renders with point-lookup and the notes say so.
  Expected expected(std::shared_ptr<const Fluorophores> fluorophores, std::shared_ptr<const Psf> psf,
                    const ImageGeometry& geometry, const std::vector<double>& focalZUm, const RenderSettings& settings,
                    const PsfSpec* spec = nullptr);

  // Continuous-PSF stage: the field of a generated spec made for these emitters, planes and image (the
  // axial offsets they use, rounded out to 0.5 µm so a focus drag reuses it, and no more reach than
  // the image can see).
  // The continuous PSF of a measured stack (PsfField::fromMeasured), made once per stack and samples kind.
  std::shared_ptr<const PsfField> measuredField(const std::shared_ptr<const Psf>& stack, PsfSpec::Samples samples);
  std::shared_ptr<const PsfField> field(const PsfSpec& spec, const Fluorophores& fluorophores,
                                        const std::vector<double>& focalZUm, const ImageGeometry& geometry);

  // Camera stage: the planes through the camera on the backend that rendered them; plane p gets
  // frame camera.frame + frameOffset + p (a new noise draw per plane). A GPU camera that fails
  // falls back to the CPU's (the same image), and the returned note says so.
  std::shared_ptr<const ImageStack> frame(const Expected& expected, const CameraSpec& camera, uint64_t seed,
                                          uint32_t frameOffset = 0, std::string* fallback = nullptr);

  // The engine of (algorithm, backend), made once by the factory and kept (its caches serve the
  // next call). notes: why backend auto chose it.
  Engine& engine(Algorithm algorithm, Backend backend, std::string* notes = nullptr);

  StageCounters counters() const { return counters_; }
  // Forgets every memoised result (a mesh or PSF file changed on disk) but keeps the engines.
  void clearResults();
  // Releases the engines too (on the thread that made them: GL objects belong to its context).
  void releaseEngines();

 private:
  struct Memo;
  // A PSF whose lateral spacing is the pixel's to within 1e-6 relative, with the spacing set to the
  // pixel exactly (so every engine, the reference included, uses it unresampled); others as given.
  std::shared_ptr<const Psf> atPixelPitch(std::shared_ptr<const Psf> psf, double pixelUm);
  Expected renderStage(std::shared_ptr<const Fluorophores> f, std::shared_ptr<const Psf> psf,
                       const ImageGeometry& geometry, const std::vector<double>& focalZUm,
                       RenderSettings settings, const PsfSpec* spec);
  // Depth variance (docs/psf.md): each focal plane rendered with the PSF made for it (its rows are the depths
  // of the emitters its offsets stand for), by any engine, one plane at a time.
  Expected depthVariantStage(std::shared_ptr<const Fluorophores> f, const ImageGeometry& geometry,
                             const std::vector<double>& focalZUm, const RenderSettings& settings, const PsfSpec& spec);
  EngineFactory factory_;
  std::unique_ptr<Memo> memo_;
  StageCounters counters_;
};

// Under depth variance (spec.depthVariant), an Error naming the file (when given) and the specimen of the first
// fluorophore above the coverslip (z below coverslipZ by more than a float's rounding); nothing otherwise.
void requireBelowCoverslip(const Fluorophores& f, const PsfSpec& spec, const std::string& file = "");

// True when a render with this model, PSF and algorithm reads the PSF grid (the point-lookup model, a measured
// PSF, or fourier-paper, which always renders the paper's point-lookup model); false when only the continuous
// PSF is read (then callers need not make the grid).
bool rendersPsfGrid(ImageModel model, const PsfSpec& psf, Algorithm algorithm);

// Applies the scene's camera to rendered planes on the engine's backend: plane p with
// frame = camera.frame + frameOffset + p (a new noise draw per plane).
void applyCameraToPlanes(Engine& engine, std::vector<Image>& planes, const CameraSpec& camera, uint64_t seed,
                         uint32_t frameOffset = 0, int threads = 0);

// The uint16 TIFF format for images from this camera: the counts themselves (UInt16Counts) when the
// camera was applied with units adu and an ADC of 1-16 bits, so every value is already an integer
// in 0-65535; otherwise rescaled to the maximum (UInt16).
TiffFormat tiff16FormatFor(const CameraSpec& camera, bool cameraApplied);

// The camera a view shows: the scene's with noise on; the noise-free expectation in photons
// (photons_per_fluorophore × value + background) with noise off.
CameraSpec shownCamera(const CameraSpec& camera, bool noise);
// True when the camera changes nothing (photons, one photon per unit, no background or offset).
bool identityCamera(const CameraSpec& camera);

}  // namespace fluorosim
