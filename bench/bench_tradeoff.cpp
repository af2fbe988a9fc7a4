// fluorosim_bench's suites beyond Table 1 (docs/benchmarks.md): speed against accuracy
// (`tradeoff`), where methods fail (`stability`) and `auto` against the Table 1 sweep (`auto`).
#include <algorithm>
#include <cstdlib>
#include <random>
#include <utility>

#include "bench_common.h"
#include "render/analysis/accuracy_metric.h"

namespace fluorosim::bench {

// ---- speed against accuracy ------------------------------------------------------------

void runTradeoff(Bench& b) {
  for (const std::string& sc : b.o.scenes) {
    const size_t n = b.o.smoke ? 2000 : 100000;
    Options wide = b.o;  // the sweep needs the reference on every variant: allow it more pairs
    wide.refPairs = std::max(b.o.refPairs, 5e8);
    std::swap(b.o, wide);
    // Engines at their defaults.
    Scene base = table1Scene(sc, n);
    b.runScene("tradeoff", base, {"gather", "splat", "fourier", "fourier-paper"}, "default");
    // PSF crop fraction (all fast engines).
    for (double keep : {0.99999, 0.9999, 0.999, 0.99, 0.95}) {
      Scene s = base;
      s.keepEnergy = keep;
      // (the GL engines crop only all-zero borders: psfKeepEnergy does not apply to them)
      b.runScene("tradeoff", s, {"gather", "splat", "fourier"}, "keep " + std::to_string(keep).substr(0, 7), 1, false);
    }
    // Slab thickness of fourier-paper: fixed at dz/4, so set through the PSF's z step
    // (reference on the same PSF: only the slab rounding is measured).
    for (double dz : {0.025, 0.05, 0.2, 0.4}) {
      Scene s = base;
      int nz = static_cast<int>(std::lround(4.0 / dz)) + 1;
      s.psf = table1Psf(dz, nz);
      s.crops = specimenCrops(s.f, *s.psf, s.g);
      char p[64];
      std::snprintf(p, sizeof p, "slab %.4g nm", dz * 250);
      b.runScene("tradeoff", s, {"fourier-paper"}, p);
    }
    // Fluorophore count vs sampling noise: same total brightness, error against the densest labelling.
    {
      const size_t dense = b.o.smoke ? 4000 : 800000;
      Scene d = table1Scene(sc, dense);
      Row dr;
      ImageStack denseImg;
      b.measure(dr, d, "fourier", "cpu", &denseImg);  // cannot fail: a plain sphere
      Reference ref = wholeImageAsReference(denseImg, "fourier/cpu at " + std::to_string(dense));
      for (size_t m : {dense / 160, dense / 80, dense / 32, dense / 16, dense / 8, dense / 4, dense / 2}) {
        Scene s = base;
        int count = sceneSphereCount(sc);
        s.f = spheres(m, count, static_cast<float>(dense) / m);
        Row row;
        row.suite = "tradeoff";
        row.param = "count (sampling noise)";
        ImageStack img;
        if (b.measure(row, s, "fourier", "cpu", &img)) row.err = compare(img, ref, true, ref.name);
        b.emit(row);
      }
    }
    // Resampled vs native PSF grid: 80 nm pixels from the 65 nm PSF (resampled once, cached),
    // against a PSF generated at 80 nm (native). Each against reference on the PSF it was given.
    {
      Scene s = base;
      s.g = ImageGeometry::centred(s.g.width, s.g.height, 0.08);
      s.crops = specimenCrops(s.f, *s.psf, s.g);
      b.runScene("tradeoff", s, {"gather", "fourier"}, "resampled 65->80 nm", 1, false);
      s.psf = table1Psf(0.1, 41, 0.08, 122);
      s.crops = specimenCrops(s.f, *s.psf, s.g);
      b.runScene("tradeoff", s, {"gather", "fourier"}, "native 80 nm", 1, false);
    }
    std::swap(b.o, wide);
  }
}

// ---- both image models side by side -----------------------------------------------------

// The Table 1 scenes at 100k fluorophores (2k with --smoke), every CPU-side exact engine under the
// point-lookup and the pixel-integrated model, each against the reference of its own model (param
// "point-lookup" or "pixel-integrated").
void runModels(Bench& b) {
  const ImageModel saved = b.o.imageModel;
  for (const std::string& sc : b.o.scenes) {
    Scene s = table1Scene(sc, b.o.smoke ? 2000 : 100000);
    for (ImageModel m : {ImageModel::PointLookup, ImageModel::PixelIntegrated}) {
      b.o.imageModel = m;
      b.runScene("models", s, {"gather", "splat", "fourier"}, imageModelName(m), 1, false);
    }
  }
  b.o.imageModel = saved;
}

// ---- where methods fail ----------------------------------------------------------------

namespace {

const std::vector<std::string> kStabilityEngines{"gather", "splat", "fourier", "fourier-paper", "auto"};

// Names the scene and measures every engine on it against its reference.
void runCase(Bench& b, Scene& s, const std::string& what) {
  s.name = what;
  b.runScene("stability", s, kStabilityEngines, "-");
}

// Calls f(algorithm, backend, row) for every engine on every backend (GL: gather and splat only),
// with a row of this suite.
template <class F>
void forEachEngine(const Bench& b, F f) {
  for (const std::string& backend : b.o.backends)
    for (const std::string& a : kStabilityEngines) {
      if (backend == "gl" && a != "gather" && a != "splat") continue;
      Row row;
      row.suite = "stability";
      row.param = "-";
      f(a, backend, row);
    }
}

// 10 million fluorophores at 10 points (1M each): reference by linearity on 10 emitters.
void casePoints(Bench& b) {
  size_t n = b.o.smoke ? 5000 : 10000000;
  Scene s = plainScene(64);
  static Fluorophores points;
  points = Fluorophores();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> xy(-1.5f, 1.5f), z(-0.8f, 0.8f);
  for (int p = 0; p < 10; ++p) points.push(xy(rng), xy(rng), z(rng), static_cast<float>(n / 10), 0);
  s.f.reserve(n);
  for (size_t k = 0; k < n; ++k) s.f.push(points.x[k % 10], points.y[k % 10], points.z[k % 10], 1.0f, 0);
  s.exactStandIn = &points;
  s.standInName = "10 emitters × n/10 brightness";
  runCase(b, s, std::to_string(n) + " at 10 points");
}

// All fluorophores in one pixel.
void casePixel(Bench& b) {
  size_t n = b.o.smoke ? 2000 : 1000000;
  Scene s = plainScene(64);
  static Fluorophores one;
  one = Fluorophores();
  one.push(0.01f, -0.02f, 0.03f, static_cast<float>(n), 0);
  for (size_t k = 0; k < n; ++k) s.f.push(0.01f, -0.02f, 0.03f, 1.0f, 0);
  s.exactStandIn = &one;
  s.standInName = "1 emitter × N";
  runCase(b, s, "all in one pixel");
}

// A 4096x4096 image of uniform emitters: reference on a 64x64 window only.
void caseLarge(Bench& b) {
  const bool smoke = b.o.smoke;
  int size = smoke ? 256 : 4096;
  Scene s;
  s.psf = table1Psf();
  s.g = ImageGeometry::centred(size, size, 0.065);
  s.f = uniformBox(smoke ? 500 : 20000, 0.5 * size * 0.065, 1.0, 11);
  ImageGeometry w = ImageGeometry::centred(64, 64, 0.065);
  w.originXUm = s.g.originXUm + (smoke ? 100 : 1000) * 0.065;
  w.originYUm = s.g.originYUm + (smoke ? 150 : 1500) * 0.065;
  s.crops = {w};
  s.cropsCoverAll = false;
  runCase(b, s, std::to_string(size) + "x" + std::to_string(size) + " (64x64 window checked)");
}

// PSF larger than the image, non-zero to its borders (a wide synthetic Gaussian).
void casePsf(Bench& b) {
  Scene s;
  auto p = std::make_shared<Psf>();
  p->resize(150, 150, 21, 0.065, 0.065, 0.1);
  for (int k = 0; k < p->nz; ++k)
    for (int j = 0; j < p->ny; ++j)
      for (int i = 0; i < p->nx; ++i) {
        double dx = (i - p->cx) * 0.065, dy = (j - p->cy) * 0.065, dz = (k - p->cz) * 0.1,
               sg = 2.0 + 0.5 * std::fabs(dz);
        p->at(i, j, k) =
            static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2 * sg * sg)) / (2 * M_PI * sg * sg / 0.065 / 0.065));
      }
  s.psf = p;
  s.g = ImageGeometry::centred(32, 32, 0.065);
  s.f = spheres(b.o.smoke ? 500 : 20000, 1);
  runCase(b, s, "PSF 150x150 > image 32x32");
}

// Fluorophores exactly on the PSF borders (lateral and axial edges of the grid).
void caseBorders(Bench& b) {
  Scene s = plainScene(64);
  const Psf& p = *s.psf;
  for (int a = 0; a < 8; ++a) {
    // Pixel centre (i + 0.5) px minus the PSF reach: the lookup index is exactly 0 or n-1.
    float x = static_cast<float>(s.g.pixelCentreX(8 * a) + (a % 2 ? 1 : -1) * p.cx * p.dxUm);
    float y = static_cast<float>(s.g.pixelCentreY(8 * a));
    float z = static_cast<float>((a % 3 == 0 ? 1 : -1) * p.cz * p.dzUm * (a % 4 == 0 ? 1.0 : 0.5));
    s.f.push(x, y, z, 1.0f, 0);
    s.f.push(static_cast<float>(s.g.pixelCentreX(8 * a)), y, static_cast<float>(p.maxZUm()), 1.0f, 0);
  }
  runCase(b, s, "on PSF borders");
}

// Very thin slabs: PSF z step 5 nm (fourier-paper slab 1.25 nm).
void caseThin(Bench& b) {
  Scene s;
  s.psf = table1Psf(0.005, b.o.smoke ? 201 : 801);
  s.g = ImageGeometry::centred(64, 64, 0.065);
  s.f = spheres(b.o.smoke ? 500 : 50000, 1);
  s.crops = specimenCrops(s.f, *s.psf, s.g);
  runCase(b, s, "PSF dz 5 nm (slab 1.25 nm)");
}

// The relative L2 over the pixels of a 64x64 image the bright emitter at its centre does not
// reach (> 13 px away). The faint emitters reach that region, so Σ ref² > 0 there (and is at least
// the square of the smallest float, > 1e-300): the same value as the earlier sqrt(Σ d² / max(Σ ref², 1e-300)).
double faintRegionRelL2(const Image& im, const Image& r) {
  ErrorAccumulator acc;
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i)
      if (std::hypot(i - 31.5, j - 31.5) > 13) acc.add(im.at(i, j), r.at(i, j));
  return acc.result().relL2;
}

// High dynamic range: one emitter 1e7 times brighter than each of many faint ones.
void caseHdr(Bench& b) {
  Scene s = plainScene(64);
  s.f = uniformBox(b.o.smoke ? 500 : 48000, 2.0, 1.0, 13);  // 48001 x 4096 pairs: within --ref-pairs
  s.f.push(0.0f, 0.0f, 0.0f, 1e7f, 0);
  Reference ref = computeReference(s, b.o, 0);
  s.name = "HDR 1e7 beside " + std::to_string(s.f.size() - 1) + " faint";
  forEachEngine(b, [&](const std::string& a, const std::string& backend, Row& row) {
    if (backend == "gl" && s.f.size() * 576.0 > b.o.glPairs) {
      b.emitSkipped(row, s, a, backend, "bounded time");
      return;
    }
    ImageStack img;
    if (b.measure(row, s, a, backend, &img) && ref.available()) {
      row.err = compare(img, ref, true, ref.name);
      char t[96];
      std::snprintf(t, sizeof t, "faint-region relL2 %.3g; ", faintRegionRelL2(img.planes[0], ref.parts[0].planes[0]));
      row.notes = t + row.notes;
    }
    b.emit(row);
  });
}

// A clear error: NaN coordinates must throw before any work.
void caseNan(Bench& b) {
  Scene s = plainScene(64);
  s.f = spheres(100, 1);
  s.f.x[7] = NAN;
  s.name = "NaN coordinate";
  forEachEngine(b, [&](const std::string& a, const std::string& backend, Row& row) {
    if (b.measure(row, s, a, backend, nullptr)) row.status = "WRONG: no error for NaN";
    b.emit(row);
  });
}

}  // namespace

void runStability(Bench& b) {
  struct Case {
    const char* key;  // the name --only selects it by
    void (*run)(Bench&);
  };
  const Case cases[] = {{"points", casePoints},   {"pixel", casePixel}, {"large", caseLarge}, {"psf", casePsf},
                        {"borders", caseBorders}, {"thin", caseThin},   {"hdr", caseHdr},     {"nan", caseNan}};
  for (const Case& c : cases)
    if (b.o.only.empty() || std::find(b.o.only.begin(), b.o.only.end(), c.key) != b.o.only.end()) c.run(b);
}

// ---- auto against the sweep ------------------------------------------------------------

void checkAuto(Bench& b) {
  std::printf("\nauto against the Table 1 sweep (CPU backend, target 1e-5 relative L2, CPU ms):\n");
  int bad = 0, checked = 0;
  for (const std::string& sc : b.o.scenes)
    for (size_t n : b.o.counts) {
      const Row* a = findRow(b, "table1", sc, n, "auto", "cpu");
      if (!a) continue;
      const Row* best = nullptr;
      for (const char* e : {"gather", "splat", "fourier"}) {
        const Row* r = findRow(b, "table1", sc, n, e, "cpu");
        if (r && !(r->err.relL2 > 1e-5) && (!best || r->cpuMsMedian < best->cpuMsMedian)) best = r;
      }
      if (!best) continue;
      // The rule is about the choice: the engine auto picked, timed in the same sweep, against the
      // fastest one that meets the target. auto's own time over its pick (the choice, shared
      // caches) is reported beside it.
      std::string picked;
      size_t at = a->notes.rfind("picked ");
      if (at != std::string::npos) picked = a->notes.substr(at + 7, a->notes.find_first_of(" ;:", at + 7) - at - 7);
      const Row* pickedRow = picked.empty() ? nullptr : findRow(b, "table1", sc, n, picked, "cpu");
      double ratio = pickedRow ? pickedRow->cpuMsMedian / best->cpuMsMedian : a->cpuMsMedian / best->cpuMsMedian;
      ++checked;
      bool ok = ratio <= 1.2 && pickedRow && !(pickedRow->err.relL2 > 1e-5);
      bad += !ok;
      Row row;
      row.suite = "autocheck";
      row.engine = "auto";
      row.backend = "cpu";
      row.scene = sc;
      row.width = a->width;
      row.height = a->height;
      row.n = n;
      row.param = "fastest " + best->engine;
      row.wallMs = a->wallMs;
      row.cpuMsMedian = a->cpuMsMedian;
      row.runs = a->runs;
      row.err = a->err;
      row.status = ok ? "ok" : "SLOW";
      char t[240];
      std::snprintf(
          t, sizeof t, "picked %s: %.2f ms = %.3f x the fastest (%s %.2f ms); auto itself %.2f ms (%.3f x its pick)",
          picked.empty() ? "?" : picked.c_str(), pickedRow ? pickedRow->cpuMsMedian : 0.0, ratio, best->engine.c_str(),
          best->cpuMsMedian, a->cpuMsMedian, pickedRow ? a->cpuMsMedian / pickedRow->cpuMsMedian : 0.0);
      row.notes = t;
      b.emit(row);
    }
  std::printf("auto check: %d of %d within 20%% of the fastest engine meeting 1e-5\n", checked - bad, checked);
}

}  // namespace fluorosim::bench
