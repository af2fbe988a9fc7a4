#include "render/pipeline/pipeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <list>
#include <utility>

#include "render/base/error.h"
#include "render/camera/camera.h"
#include "render/psf/psf_crop.h"
#include "render/scene/scene_limits.h"
#include "render/scene/scene_write.h"

namespace fluorosim {

namespace {

// A small least-recently-used memo: find moves a hit to the front; put evicts from the back.
template <class V>
class Lru {
 public:
  explicit Lru(size_t capacity) : capacity_(capacity) {}
  V* find(const std::string& key) {
    for (auto it = items_.begin(); it != items_.end(); ++it)
      if (it->first == key) {
        items_.splice(items_.begin(), items_, it);
        return &items_.front().second;
      }
    return nullptr;
  }
  V& put(const std::string& key, V value) {
    items_.emplace_front(key, std::move(value));
    while (items_.size() > capacity_) items_.pop_back();
    return items_.front().second;
  }
  void clear() { items_.clear(); }
  // Evicts from the back, keeping the `keep` most recent entries, while the summed cost is over max.
  template <class Cost>
  void trim(double max, size_t keep, Cost cost) {
    double total = 0;
    for (const auto& it : items_) total += cost(it.second);
    while (items_.size() > keep && total > max) {
      total -= cost(items_.back().second);
      items_.pop_back();
    }
  }

 private:
  size_t capacity_;
  std::list<std::pair<std::string, V>> items_;
};

std::string limitsKey(const ResourceLimits& l) {
  char b[160];
  std::snprintf(b, sizeof b, "%llu,%llu,%llu,%llu,%llu,%llu", (unsigned long long)l.maxTriangles,
                (unsigned long long)l.maxFluorophores, (unsigned long long)l.maxImagePixels,
                (unsigned long long)l.maxPsfVoxels, (unsigned long long)l.maxStackPlanes,
                (unsigned long long)l.maxImageStackBytes);
  return b;
}

std::string exact(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string addressKey(const void* p) {
  char b[32];
  std::snprintf(b, sizeof b, "%p", p);
  return b;
}

std::string geometryKey(const ImageGeometry& g) {
  return std::to_string(g.width) + "x" + std::to_string(g.height) + "@" + exact(g.pixelUm) + "," + exact(g.originXUm) +
         "," + exact(g.originYUm);
}

std::string settingsKey(const RenderSettings& s) {
  return std::string(algorithmName(s.algorithm)) + "/" + backendName(s.backend) + "/" + std::to_string(s.threads) +
         "/" + exact(s.psfKeepEnergy) + "/" + exact(s.accuracyTarget) + "/" + imageModelName(s.imageModel);
}

bool isCpuEngine(const Engine& e) {
  const std::string name = e.name();
  return name.size() >= 4 && name.compare(name.size() - 4, 4, "/cpu") == 0;
}

}  // namespace

struct Pipeline::Memo {
  // Specimens of recent scenes: a fit or a lesson returns to earlier variants.
  Lru<std::shared_ptr<const Fluorophores>> specimens{64};
  struct CombinedEntry {
    std::vector<std::shared_ptr<const Fluorophores>> parts;  // held, so their addresses in the key stay theirs
    std::shared_ptr<const Fluorophores> out;
  };
  Lru<CombinedEntry> combined{8};
  Lru<std::shared_ptr<const Psf>> psfs{4};
  Lru<std::shared_ptr<const PsfField>> fields{4};
  Lru<std::shared_ptr<const Psf>> measuredStacks{4};
  struct FieldRange {
    double loUm, hiUm;  // the offsets the field spans
    std::string key;    // its entry in fields
  };
  Lru<FieldRange> fieldRanges{4};  // the last field per spec and reach cap
  struct SnapEntry {
    std::shared_ptr<const Psf> in, out;
  };
  Lru<SnapEntry> snapped{4};
  struct RenderEntry {
    std::shared_ptr<const Fluorophores> f;  // held, so their addresses in the key stay theirs
    std::shared_ptr<const Psf> psf;
    std::shared_ptr<const PsfField> field;
    Expected out;
  };
  Lru<RenderEntry> renders{4};
  struct CameraEntry {
    std::shared_ptr<const ImageStack> in;
    std::shared_ptr<const ImageStack> out;
    std::string fallback;
  };
  Lru<CameraEntry> frames{4};
  struct EngineEntry {
    std::unique_ptr<Engine> engine;
    std::string notes;
  };
  std::map<std::pair<Algorithm, Backend>, EngineEntry> engines;
};

Pipeline::Pipeline(EngineFactory factory) : factory_(std::move(factory)), memo_(std::make_unique<Memo>()) {
  if (!factory_) factory_ = [](Algorithm a, Backend b) { return makeEngine(algorithmName(a), backendName(b)); };
}

Pipeline::~Pipeline() = default;

void Pipeline::clearResults() {
  memo_->specimens.clear();
  memo_->combined.clear();
  memo_->psfs.clear();
  memo_->fields.clear();
  memo_->measuredStacks.clear();
  memo_->fieldRanges.clear();
  memo_->snapped.clear();
  memo_->renders.clear();
  memo_->frames.clear();
}

void Pipeline::releaseEngines() { memo_->engines.clear(); }

std::shared_ptr<const Fluorophores> Pipeline::fluorophores(const Scene& scene) { return fluorophores(scene, {}); }

std::shared_ptr<const Fluorophores> Pipeline::fluorophores(const Scene& scene, const std::vector<int>& shown) {
  const std::string common = "|" + std::to_string(scene.seed) + "|" + scene.file + "|" + limitsKey(scene.limits);
  std::vector<std::shared_ptr<const Fluorophores>> parts;
  std::string combinedKey;
  for (size_t s = 0; s < scene.specimens.size(); ++s) {
    const SpecimenSpec& sp = scene.specimens[s];
    std::string key = std::to_string(s) + "|" + specimenToJson(sp).dump() + "|" + sp.geometry.baseDir + common;
    std::shared_ptr<const Fluorophores>* hit = memo_->specimens.find(key);
    if (!hit) {
      hit = &memo_->specimens.put(key, std::make_shared<const Fluorophores>(sampleSpecimen(scene, s)));
      counters_.specimensSampled++;
    }
    parts.push_back(*hit);
    combinedKey += addressKey(hit->get()) + ",";
  }
  // Earlier variants are kept for a fit or a lesson to come back to, up to 2^25 fluorophores
  // (about 640 MB) beside the scene at hand.
  memo_->specimens.trim(33554432.0, parts.size(),
                        [](const std::shared_ptr<const Fluorophores>& f) { return static_cast<double>(f->size()); });
  combinedKey += "|shown:";
  for (int s : shown) combinedKey += std::to_string(s) + ",";
  if (auto* hit = memo_->combined.find(combinedKey)) return hit->out;
  Fluorophores all;
  for (const auto& p : parts) appendSpecimen(all, *p, scene);  // the total is checked as it grows
  auto out = std::make_shared<const Fluorophores>(selectSpecimens(all, shown));
  memo_->combined.put(combinedKey, Memo::CombinedEntry{parts, out});
  return out;
}

std::shared_ptr<const Psf> Pipeline::psf(const Scene& scene) {
  const std::string key = psfSpecToJson(scene.psf, "").dump() + "|" + limitsKey(scene.limits);
  if (auto* hit = memo_->psfs.find(key)) return *hit;
  ScopedResourceLimits scope(scene.limits);  // a measured PSF's TIFF is checked on import
  auto p = std::make_shared<const Psf>(makePsf(scene.psf));
  counters_.psfsMade++;
  return memo_->psfs.put(key, p);
}

PsfSpec Pipeline::planeSpec(const PsfSpec& spec, double focalZUm) {
  PsfSpec plane = spec;
  plane.planeFocusUm = focalZUm;
  return plane;
}

std::shared_ptr<const Psf> Pipeline::planePsf(const PsfSpec& spec, double focalZUm) {
  const PsfSpec plane = planeSpec(spec, focalZUm);
  const std::string key = psfSpecToJson(plane, "").dump() + "|focus:" + exact(focalZUm);
  if (auto* hit = memo_->psfs.find(key)) return *hit;
  auto p = std::make_shared<const Psf>(makePsf(plane));
  counters_.psfsMade++;
  return memo_->psfs.put(key, p);
}

Engine& Pipeline::engine(Algorithm algorithm, Backend backend, std::string* notes) {
  auto it = memo_->engines.find({algorithm, backend});
  if (it == memo_->engines.end()) {
    Memo::EngineEntry e;
    e.engine = backend == Backend::Auto ? makeAutoBackendEngine(algorithm, factory_) : factory_(algorithm, backend);
    e.notes = autoBackendChoice(*e.engine);
    it = memo_->engines.emplace(std::make_pair(algorithm, backend), std::move(e)).first;
  }
  if (notes) *notes = it->second.notes;
  return *it->second.engine;
}

Expected Pipeline::expected(const Scene& scene, const RenderSettings& settings, const std::vector<double>& focalZUm,
                            const std::vector<int>& shown) {
  checkSceneLimits(scene, scene.limits);  // image, stack and PSF sizes before anything is allocated
  auto f = fluorophores(scene, shown);
  requireBelowCoverslip(*f, scene.psf, scene.file);
  RenderSettings s = settings;
  s.imageModel = scene.imageModel;
  // The pixel-integrated model of a generated PSF never reads the grid.
  // Under depth variance each plane makes its own (depthVariantStage).
  auto p = rendersPsfGrid(s.imageModel, scene.psf, s.algorithm) && !scene.psf.depthVariant ? psf(scene)
                                                                                            : std::shared_ptr<const Psf>();
  return renderStage(std::move(f), std::move(p), scene.image, focalZUm.empty() ? scene.focusZUm : focalZUm, s,
                     &scene.psf);
}

Expected Pipeline::expected(std::shared_ptr<const Fluorophores> f, std::shared_ptr<const Psf> psf,
                            const ImageGeometry& geometry, const std::vector<double>& focalZUm,
                            const RenderSettings& settings, const PsfSpec* spec) {
  return renderStage(std::move(f), std::move(psf), geometry, focalZUm, settings, spec);
}

void requireBelowCoverslip(const Fluorophores& f, const PsfSpec& spec, const std::string& file) {
  if (!spec.depthVariant) return;
  const double c = coverslipZ(spec);
  const double slack = 1e-6 * std::max(1.0, std::fabs(c));  // a float z rounded from a z on the coverslip
  for (size_t n = 0; n < f.size(); ++n)
    if (f.z[n] < c - slack) {
      char m[200];
      std::snprintf(m, sizeof m, "has a fluorophore at z = %.6g um, above the coverslip at z = %.6g um (psf.%s)",
                    f.z[n], c, spec.coverslipGiven ? "coverslip_z_um" : "depth_um");
      const std::string place = f.specimen[n] >= 0 ? "specimens[" + std::to_string(f.specimen[n]) + "]" : "fluorophores";
      if (file.empty()) throw Error(place + ": " + m);
      fail(file, place, m);
    }
}

bool rendersPsfGrid(ImageModel model, const PsfSpec& psf, Algorithm algorithm) {
  return model == ImageModel::PointLookup || psf.model == PsfModel::Measured || algorithm == Algorithm::FourierPaper;
}

std::shared_ptr<const PsfField> Pipeline::field(const PsfSpec& spec, const Fluorophores& f,
                                                const std::vector<double>& focalZUm, const ImageGeometry& g) {
  double zLo = INFINITY, zHi = -INFINITY, xLo = INFINITY, xHi = -INFINITY, yLo = INFINITY, yHi = -INFINITY;
  for (size_t n = 0; n < f.size(); ++n) {
    zLo = std::min<double>(zLo, f.z[n]), zHi = std::max<double>(zHi, f.z[n]);
    xLo = std::min<double>(xLo, f.x[n]), xHi = std::max<double>(xHi, f.x[n]);
    yLo = std::min<double>(yLo, f.y[n]), yHi = std::max<double>(yHi, f.y[n]);
  }
  double fLo = INFINITY, fHi = -INFINITY;
  for (double z : focalZUm) fLo = std::min(fLo, z), fHi = std::max(fHi, z);
  if (f.size() == 0) zLo = zHi = fLo, xLo = xHi = g.originXUm, yLo = yHi = g.originYUm;
  const double needLo = fLo - zHi, needHi = fHi - zLo;
  // The farthest any pixel corner lies from any emitter: no reach beyond it is ever seen.
  const double gx1 = g.originXUm + g.width * g.pixelUm, gy1 = g.originYUm + g.height * g.pixelUm;
  const double dx = std::max(std::fabs(gx1 - xLo), std::fabs(xHi - g.originXUm));
  const double dy = std::max(std::fabs(gy1 - yLo), std::fabs(yHi - g.originYUm));
  const double cap = std::ceil(std::hypot(dx, dy) + 1);
  // A field covering the offsets needed serves again (so a focal-plane drag keeps the field, and every engine
  // its per-field caches); a new one is made with a margin of 1 µm each side, rounded out to 0.5 µm.
  const bool plane = rowsVaryInDepth(spec);
  const std::string specKey =
      psfSpecToJson(spec, "").dump() + "|" + exact(cap) + (plane ? "|focus:" + exact(spec.planeFocusUm) : "");
  if (auto* last = memo_->fieldRanges.find(specKey))
    if (last->loUm <= needLo && last->hiUm >= needHi)
      if (auto* hit = memo_->fields.find(last->key)) return *hit;
  double wLo = std::floor(2 * (needLo - 1)) / 2, wHi = std::ceil(2 * (needHi + 1)) / 2;
  // A plane's rows beyond the coverslip (offsets above focus − coverslip) would be emitters above it: none
  // exist, so only the interpolation margin of PsfField::make goes there.
  if (plane) wHi = std::max(needHi, std::min(wHi, spec.planeFocusUm - coverslipZ(spec)));
  const std::string key = specKey + "|" + exact(wLo) + "," + exact(wHi);
  if (auto* hit = memo_->fields.find(key)) return *hit;
  auto made = PsfField::make(spec, wLo, wHi, cap);
  counters_.fieldsMade++;
  memo_->fieldRanges.put(specKey, Memo::FieldRange{wLo, wHi, key});
  return memo_->fields.put(key, made);
}

std::shared_ptr<const PsfField> Pipeline::measuredField(const std::shared_ptr<const Psf>& stack,
                                                       PsfSpec::Samples samples) {
  const std::string key = "measured|" + addressKey(stack.get()) + (samples == PsfSpec::Samples::Point ? "|point" : "|area");
  auto* held = memo_->measuredStacks.find(key);
  if (auto* hit = memo_->fields.find(key); hit && held && held->get() == stack.get()) return *hit;
  auto made = PsfField::fromMeasured(*stack, samples);
  counters_.fieldsMade++;
  memo_->measuredStacks.put(key, stack);  // the address in the key stays this stack's
  return memo_->fields.put(key, made);
}

std::shared_ptr<const Psf> Pipeline::atPixelPitch(std::shared_ptr<const Psf> psf, double pixelUm) {
  if (!psf || (psf->dxUm == pixelUm && psf->dyUm == pixelUm) || !psfMatchesPixel(*psf, pixelUm)) return psf;
  const std::string key = addressKey(psf.get()) + "|" + exact(pixelUm);
  if (auto* hit = memo_->snapped.find(key)) return hit->out;
  auto copy = std::make_shared<Psf>(*psf);
  copy->dxUm = copy->dyUm = pixelUm;  // within 1e-6 of it: the file's rational, read as a float
  return memo_->snapped.put(key, Memo::SnapEntry{psf, copy}).out;
}

Expected Pipeline::depthVariantStage(std::shared_ptr<const Fluorophores> f, const ImageGeometry& geometry,
                                     const std::vector<double>& focalZUm, const RenderSettings& settings,
                                     const PsfSpec& spec) {
  std::string key = "depth-variant|" + addressKey(f.get()) + "|" + psfSpecToJson(spec, "").dump() + "|" +
                    geometryKey(geometry) + "|" + settingsKey(settings) + "|z:";
  for (double z : focalZUm) key += exact(z) + ",";
  if (auto* hit = memo_->renders.find(key)) return hit->out;  // these fluorophores passed the check below
  requireBelowCoverslip(*f, spec);
  Expected out;
  ImageStack stack;
  for (size_t p = 0; p < focalZUm.size(); ++p) {
    const PsfSpec plane = planeSpec(spec, focalZUm[p]);
    std::shared_ptr<const Psf> grid;
    if (rendersPsfGrid(settings.imageModel, plane, settings.algorithm)) grid = planePsf(spec, focalZUm[p]);
    Expected e = renderStage(f, grid, geometry, {focalZUm[p]}, settings, &plane);
    if (p == 0) {
      out = e;
    } else {
      out.report.ms += e.report.ms;
      out.report.slabsConvolved += e.report.slabsConvolved, out.report.slabsSkipped += e.report.slabsSkipped;
      if (out.fallback.empty()) out.fallback = e.fallback;
    }
    stack.planes.push_back(e.stack->planes.at(0));
    stack.zUm.push_back(e.stack->zUm.at(0));
  }
  const std::string note = "depth-variant PSF: one PSF per focal plane";
  out.report.notes = out.report.notes.empty() ? note : note + "; " + out.report.notes;
  out.stack = std::make_shared<const ImageStack>(std::move(stack));
  Memo::RenderEntry entry{std::move(f), nullptr, nullptr, out};
  return memo_->renders.put(key, std::move(entry)).out;
}

Expected Pipeline::renderStage(std::shared_ptr<const Fluorophores> f, std::shared_ptr<const Psf> psf,
                               const ImageGeometry& geometry, const std::vector<double>& focalZUm,
                               RenderSettings settings, const PsfSpec* spec) {
  if (spec && spec->depthVariant && !rowsVaryInDepth(*spec) && spec->model != PsfModel::Measured)
    return depthVariantStage(std::move(f), geometry, focalZUm, settings, *spec);
  std::string modelNote;
  std::shared_ptr<const PsfField> fieldPtr;
  if (settings.imageModel == ImageModel::PixelIntegrated && settings.algorithm == Algorithm::FourierPaper) {
    settings.imageModel = ImageModel::PointLookup;
    modelNote = "fourier-paper computes the paper's point-lookup model";
  }
  if (settings.imageModel == ImageModel::PixelIntegrated) {
    if (spec && spec->model != PsfModel::Measured) {
      fieldPtr = field(*spec, *f, focalZUm, geometry);
    } else if (psf && PsfField::measuredProblem(*psf).empty()) {
      fieldPtr = measuredField(psf, spec ? spec->samples : PsfSpec::Samples::Area);
    } else if (psf) {
      settings.imageModel = ImageModel::PointLookup;
      modelNote = PsfField::measuredProblem(*psf) + ": rendered with point-lookup";
    }
  }
  if (!fieldPtr) {
    if (!psf) throw Error("render: no PSF");
    psf = atPixelPitch(std::move(psf), geometry.pixelUm);
  }
  std::string key = addressKey(f.get()) + "|" + addressKey(psf.get()) + "|" + addressKey(fieldPtr.get()) + "|" +
                    geometryKey(geometry) + "|" + settingsKey(settings) + "|z:";
  for (double z : focalZUm) key += exact(z) + ",";
  if (auto* hit = memo_->renders.find(key)) return hit->out;

  RenderRequest rq;
  rq.fluorophores = f.get();
  rq.psf = psf.get();
  rq.imageModel = settings.imageModel;
  rq.field = fieldPtr.get();
  rq.geometry = geometry;
  rq.focalZUm = focalZUm;
  rq.threads = settings.threads;
  rq.psfKeepEnergy = settings.psfKeepEnergy;
  rq.accuracyTarget = settings.accuracyTarget;
  Expected out;
  out.settings = settings;
  Engine& chosen = engine(settings.algorithm, settings.backend, &out.notes);
  RenderResult r;
  std::string usedName;
  // The GPU engines integrate radial (generated) fields only; a measured field's planes render on the CPU.
  const bool measuredOnGpu = fieldPtr && !fieldPtr->radial() && !isCpuEngine(chosen);
  if (!chosen.computes(settings.imageModel) || measuredOnGpu) {
    // Not a failure: this backend does not compute the model (yet). The CPU's engine renders this request;
    // the chosen engine stays for the models it computes.
    Engine& cpu = engine(settings.algorithm, Backend::Cpu);
    r = cpu.render(rq);
    usedName = cpu.name();
    const std::string why = chosen.name() + " does not compute the " + imageModelName(settings.imageModel) +
                            " model" + (measuredOnGpu ? " of a measured PSF" : "") + " yet; " + cpu.name() +
                            " rendered it";
    modelNote = modelNote.empty() ? why : modelNote + "; " + why;
  } else if (isCpuEngine(chosen)) {
    Engine& first = chosen;
    r = first.render(rq);
  } else {
    Engine& first = chosen;
    try {
      r = first.render(rq);
    } catch (const std::exception& e) {
      // The CPU runs the same request; when it fails too (bad input both share), its error is the
      // request's and the GPU engine stays chosen.
      const std::string why = first.name() + " failed (" + e.what() + "); the CPU renders instead";
      std::unique_ptr<Engine> cpu = factory_(settings.algorithm, Backend::Cpu);
      r = cpu->render(rq);
      Memo::EngineEntry& entry = memo_->engines[{settings.algorithm, settings.backend}];
      entry.engine = std::move(cpu);  // releases the GPU engine: later calls stay on the CPU
      entry.notes = entry.notes.empty() ? why : entry.notes + "; " + why;
      out.notes = entry.notes;
      out.fallback = why;
    }
  }
  counters_.renders++;
  if (r.stack.planes.size() != focalZUm.size()) throw Error("render: the engine returned the wrong number of planes");
  out.stack = std::make_shared<const ImageStack>(std::move(r.stack));
  out.report = r.report;
  out.engine = usedName.empty() ? engine(settings.algorithm, settings.backend).name() : usedName;
  if (!modelNote.empty()) out.report.notes = out.report.notes.empty() ? modelNote : out.report.notes + "; " + modelNote;
  Memo::RenderEntry entry{std::move(f), std::move(psf), fieldPtr, out};
  return memo_->renders.put(key, std::move(entry)).out;
}

std::shared_ptr<const ImageStack> Pipeline::frame(const Expected& expected, const CameraSpec& camera, uint64_t seed,
                                                  uint32_t frameOffset, std::string* fallback) {
  if (!expected.stack) throw Error("camera: nothing was rendered");
  if (fallback) fallback->clear();
  if (identityCamera(camera)) return expected.stack;
  const std::string key = addressKey(expected.stack.get()) + "|" + cameraSpecToJson(camera).dump() + "|" +
                          std::to_string(seed) + "|" + std::to_string(frameOffset);
  if (auto* hit = memo_->frames.find(key)) {
    if (fallback) *fallback = hit->fallback;
    return hit->out;
  }
  std::vector<Image> planes = expected.stack->planes;
  std::string why;
  const int threads = expected.settings.threads;
  Engine& e = engine(expected.settings.algorithm, expected.settings.backend);
  try {
    applyCameraToPlanes(e, planes, camera, seed, frameOffset, threads);
  } catch (const std::exception& ex) {
    if (isCpuEngine(e)) throw;
    // The camera alone falls back: the GPU engine keeps rendering.
    why = e.name() + " camera failed (" + ex.what() + "); the CPU applies it";
    planes = expected.stack->planes;
    applyCameraToPlanes(*factory_(Algorithm::Reference, Backend::Cpu), planes, camera, seed, frameOffset, threads);
  }
  counters_.cameraPlanes += static_cast<long long>(planes.size());
  auto out = std::make_shared<const ImageStack>(ImageStack{std::move(planes), expected.stack->zUm});
  if (fallback) *fallback = why;
  memo_->frames.put(key, Memo::CameraEntry{expected.stack, out, why});
  return out;
}

void applyCameraToPlanes(Engine& engine, std::vector<Image>& planes, const CameraSpec& camera, uint64_t seed,
                         uint32_t frameOffset, int threads) {
  const CameraKernelParams base = cameraKernelParams(camera, seed);
  for (size_t p = 0; p < planes.size(); ++p) {
    CameraKernelParams params = base;
    params.frame += frameOffset + static_cast<uint32_t>(p);
    engine.applyCamera(planes[p], params, threads);
  }
}

TiffFormat tiff16FormatFor(const CameraSpec& camera, bool cameraApplied) {
  return cameraApplied && camera.units == CameraUnits::Adu && camera.bits >= 1 && camera.bits <= 16
             ? TiffFormat::UInt16Counts
             : TiffFormat::UInt16;
}

CameraSpec shownCamera(const CameraSpec& camera, bool noise) {
  CameraSpec c = camera;
  if (!noise) {
    c.units = CameraUnits::Photons;
    c.gaussianSigma = 0;
    c.gaussianMean = 0;
  }
  return c;
}

bool identityCamera(const CameraSpec& c) {
  return c.units == CameraUnits::Photons && c.photonsPerFluorophore == 1 && c.backgroundPhotons == 0 &&
         c.gaussianSigma == 0 && c.gaussianMean == 0;
}

}  // namespace fluorosim
