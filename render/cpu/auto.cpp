// auto/cpu: picks the cheapest CPU engine expected to meet the request's accuracy
// target, from a cost model (fluorophore count, image size, PSF footprint, slab count)
// whose constants are measured on this machine on first use (tens of ms, cached for
// the process), and says what it picked and why.
#include <chrono>
#include <algorithm>
#include <array>
#include <map>
#include <cmath>
#include <mutex>
#include <sstream>

#include "render/cpu/cpu_engines.h"
#include "render/engine/engine.h"

namespace fluorosim {

namespace {

// The relative L2 error fourier-paper is documented and tested to stay below (docs/accuracy.md).
constexpr double kFourierPaperErrorBound = 0.5;

struct CostModel {
  double splatNsPerTap = 0;      // per fluorophore x footprint pixel
  double gatherNsPerTap = 0;     // per fluorophore x pixel of the tiles its footprint reaches
  double fftNsPerPoint = 0;      // per padded point x log2(points), per transform
  double depositNsPerEntry = 0;  // per fluorophore deposit
  double calibrationMs = 0;
};

double elapsedMs(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double tilesTouched(int footprint) {
  double t = std::ceil(footprint / 16.0) + 1;
  return t * t * 256;
}

double fftWork(int w, int h, int nx, int ny) {
  double pts = static_cast<double>(w + nx - 1) * (h + ny - 1);
  return pts * std::log2(std::max(pts, 2.0));
}

// Times a render, best of two after a warm-up (plans and spectra cached).
double timeRender(Engine& e, const RenderRequest& rq) {
  e.render(rq);
  double best = 1e300;
  for (int r = 0; r < 2; ++r) best = std::min(best, e.render(rq).report.ms);
  return best;
}

const CostModel& costModel() {
  static std::once_flag once;
  static CostModel model;
  std::call_once(once, [] {
    auto t0 = std::chrono::steady_clock::now();
    Psf psf;
    psf.resize(21, 21, 5, 0.065, 0.065, 0.1);
    for (int k = 0; k < 5; ++k)
      for (int j = 0; j < 21; ++j)
        for (int i = 0; i < 21; ++i) psf.at(i, j, k) = std::exp(-((i - 10) * (i - 10) + (j - 10) * (j - 10)) / 8.0 - k * 0.1);
    auto cloud = [](size_t n, double halfUm) {
      Fluorophores f;
      uint64_t s = 0x9e3779b97f4a7c15ull;
      auto next = [&] {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<double>(s >> 11) / 9007199254740992.0;
      };
      for (size_t i = 0; i < n; ++i)
        f.push(static_cast<float>((next() * 2 - 1) * halfUm), static_cast<float>((next() * 2 - 1) * halfUm),
               static_cast<float>(next() * 0.1), 1.0f, 0);
      return f;
    };
    RenderRequest rq;
    rq.psf = &psf;
    rq.focalZUm = {0.15};
    Fluorophores small = cloud(4000, 1.0), one = cloud(2, 0.0);
    rq.fluorophores = &small;
    rq.geometry = ImageGeometry::centred(48, 48, 0.065);
    model.splatNsPerTap = timeRender(*makeSplatEngine(), rq) * 1e6 / (4000.0 * 21 * 21);
    Fluorophores tiny = cloud(400, 1.0);
    rq.fluorophores = &tiny;
    model.gatherNsPerTap = timeRender(*makeGatherEngine(), rq) * 1e6 / (400.0 * tilesTouched(21));
    auto fourier = makeFourierEngine(false);
    rq.fluorophores = &one;
    rq.geometry = ImageGeometry::centred(160, 160, 0.065);
    RenderResult r = fourier->render(rq);
    double tFft = timeRender(*fourier, rq);
    model.fftNsPerPoint = tFft * 1e6 / ((r.report.slabsConvolved + 1) * fftWork(160, 160, 21, 21));
    Fluorophores many = cloud(100000, 0.3);
    rq.fluorophores = &many;
    rq.geometry = ImageGeometry::centred(8, 8, 0.065);
    r = fourier->render(rq);
    double tDep = timeRender(*fourier, rq) - model.fftNsPerPoint * 1e-6 * (r.report.slabsConvolved + 1) * fftWork(8, 8, 21, 21);
    model.depositNsPerEntry = std::max(0.0, tDep) * 1e6 / 200000.0;
    model.calibrationMs = elapsedMs(t0);
  });
  return model;
}

class AutoEngine : public Engine {
 public:
  std::string name() const override { return "auto/cpu"; }
  RenderResult render(const RenderRequest& rq) override {
    validateRequest(rq);
    if (rq.imageModel == ImageModel::PixelIntegrated) {
      // fourier is the CPU's fast engine of the pixel-integrated model (within 1e-5 of reference).
      if (rq.accuracyTarget < 1e-5) return renderWith("reference", "the accuracy target is below 1e-5", rq, 0);
      return renderWith("fourier", "the CPU's pixel-integrated fast engine", rq, 0);
    }
    auto t0 = std::chrono::steady_clock::now();
    const CostModel& cm = costModel();
    const Fluorophores& f = *rq.fluorophores;
    const ImageGeometry& g = rq.geometry;
    // Only the prepared PSF's size and emptiness enter the cost model: remember them for an
    // unchanged request instead of preparing the PSF twice per frame (a stale entry could only
    // make the choice slower, never the image different: every candidate is exact).
    PrepKey key{rq.psf, rq.psf->data.data(), rq.psf->data.size(), 0, 0, rq.focalZUm, g.width, g.height,
                g.pixelUm, g.originXUm, g.originYUm, rq.psfKeepEnergy};
    if (!f.z.empty()) {
      auto mm = std::minmax_element(f.z.begin(), f.z.end());
      key.zMin = *mm.first;
      key.zMax = *mm.second;
    }
    if (!(haveLast_ && key == lastKey_)) {
      PreparedPsf prep = preparePsf(*rq.psf, f, g, rq.focalZUm, rq.psfKeepEnergy);
      lastDims_ = {prep.psf.nx, prep.psf.ny, prep.psf.nz};
      lastEmpty_ = prep.empty();
      lastKey_ = key;
      haveLast_ = true;
    }
    const double n = static_cast<double>(f.size()), planes = static_cast<double>(rq.focalZUm.size());
    const int threads = resolveThreads(rq.threads);
    std::string pick = "fourier", why;
    std::ostringstream s;
    s.precision(3);
    if (lastEmpty_) {
      pick = "splat";
      why = "nothing reaches the focal planes";
    } else if (rq.accuracyTarget < 1e-5) {
      pick = "reference";
      s << "the accuracy target " << rq.accuracyTarget << " is below the 1e-5 the fast engines guarantee";
      why = s.str();
    } else {
      struct { int nx, ny, nz; } p{lastDims_[0], lastDims_[1], lastDims_[2]};
      // Distinct PSF slices the fluorophores touch (an upper bound: the crop's slices).
      double slabs = p.nz;
      double splat = cm.splatNsPerTap * n * p.nx * p.ny * planes / threads * 1e-6;
      double gather = cm.gatherNsPerTap * n * tilesTouched(std::max(p.nx, p.ny)) * planes / threads * 1e-6;
      double fourier = (cm.fftNsPerPoint * (slabs + planes) * fftWork(g.width, g.height, p.nx, p.ny) +
                        cm.depositNsPerEntry * 2 * n * planes) * 1e-6;
      double paper = (cm.fftNsPerPoint * (4 * slabs + planes) * fftWork(g.width, g.height, p.nx, p.ny) +
                      cm.depositNsPerEntry * n * planes) * 1e-6;
      std::vector<std::pair<double, std::string>> options{{fourier, "fourier"}, {splat, "splat"}, {gather, "gather"}};
      if (rq.accuracyTarget >= kFourierPaperErrorBound) options.push_back({paper, "fourier-paper"});
      std::sort(options.begin(), options.end());
      pick = options[0].second;
      s << "predicted";
      for (auto& o : options) s << " " << o.second << " " << o.first << " ms";
      s << " (cost model calibrated on this machine in " << cm.calibrationMs << " ms; accuracy target "
        << rq.accuracyTarget << ")";
      why = s.str();
    }
    return renderWith(pick, why, rq, elapsedMs(t0));
  }

 private:
  // Renders with the picked engine and says why. The chosen engines are kept, so their caches (PSF
  // spectra, plans, crops) serve the next frame.
  RenderResult renderWith(const std::string& pick, const std::string& why, const RenderRequest& rq, double chooseMs) {
    std::unique_ptr<Engine>& slot = engines_[pick];
    if (!slot)
      slot = pick == "reference" ? makeReferenceEngine()
             : pick == "gather"  ? makeGatherEngine()
             : pick == "splat"   ? makeSplatEngine()
                                 : makeFourierEngine(pick == "fourier-paper");
    Engine* engine = slot.get();
    RenderResult out = engine->render(rq);
    out.report.notes = "auto picked " + pick + ": " + why + (out.report.notes.empty() ? "" : "; " + out.report.notes);
    out.report.engine = engine->name() + " (auto)";
    out.report.ms += chooseMs;
    return out;
  }

  struct PrepKey {
    const Psf* psf;
    const float* data;
    size_t size;
    float zMin, zMax;
    std::vector<double> focal;
    int width, height;
    double pixelUm, originX, originY, keepEnergy;
    bool operator==(const PrepKey& o) const {
      return psf == o.psf && data == o.data && size == o.size && zMin == o.zMin && zMax == o.zMax && focal == o.focal &&
             width == o.width && height == o.height && pixelUm == o.pixelUm && originX == o.originX &&
             originY == o.originY && keepEnergy == o.keepEnergy;
    }
  };
  std::map<std::string, std::unique_ptr<Engine>> engines_;
  bool haveLast_ = false, lastEmpty_ = false;
  PrepKey lastKey_{};
  std::array<int, 3> lastDims_{0, 0, 0};
};
}  // namespace

std::unique_ptr<Engine> makeAutoEngine() { return std::make_unique<AutoEngine>(); }

}  // namespace fluorosim
