// Benchmark of gather/gl and splat/gl (docs/gl.md): time per plane and error against
// reference/cpu, plus the error of hardware trilinear filtering and of pure float blending.
// Usage: bench_gl [--quick] [--n N,N,...]   (times in ms; run on the machine you report)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

#include "render/analysis/accuracy_metric.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"
#include "render/psf/psf_model.h"
#ifdef FLUOROSIM_WITH_GL
#include "render/gl/gl_context.h"
#include "render/gl/gl_engines.h"
#endif
#include "render/base/error.h"

using namespace fluorosim;

namespace {

// n emitters uniformly in a 256x256 field of 65 nm pixels, |z| < 1 µm.
Fluorophores randomEmitters(int n, unsigned seed) {
  Fluorophores f;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> xy(-8.0f, 8.0f), z(-1.0f, 1.0f), b(50.0f, 150.0f);
  for (int k = 0; k < n; ++k) f.push(xy(rng), xy(rng), z(rng), b(rng), k % 4);
  return f;
}

// Best of `repeats` renders (the first render also uploads the PSF and builds buffers).
RenderResult timed(Engine& e, const RenderRequest& rq, int repeats, double& bestMs) {
  RenderResult r = e.render(rq);
  bestMs = r.report.ms;
  for (int k = 1; k < repeats; ++k) {
    RenderResult again = e.render(rq);
    bestMs = std::min(bestMs, again.report.ms);
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
#ifndef FLUOROSIM_WITH_GL
  std::printf("bench_gl: this build has no OpenGL engines\n");
  return 0;
#else
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  bool quick = false;
  std::vector<int> counts{1000, 10000, 100000};
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--quick")) {
      quick = true;
      counts = {1000, 10000};
    } else if (!std::strcmp(argv[a], "--n") && a + 1 < argc) {
      counts.clear();
      std::stringstream ss(argv[++a]);
      std::string item;
      while (std::getline(ss, item, ',')) counts.push_back(std::stoi(item));
    }
  }
  try {
    std::shared_ptr<HeadlessGlContext> context = sharedHeadlessContext();
    std::printf("bench_gl on %s\n", context->description().c_str());
    PsfSpec spec;  // the default 150x150x41 Gaussian PSF, 65 nm x 65 nm x 100 nm voxels
    spec.size = {quick ? 63 : 150, quick ? 63 : 150, 41};
    Psf psf = makePsf(spec);
    RenderRequest rq;
    rq.psf = &psf;
    rq.geometry = ImageGeometry::centred(256, 256, 0.065);
    rq.focalZUm = {0.0};
    std::printf("image 256x256 px (65 nm), PSF %dx%dx%d, one focal plane; best of 3, ms\n", psf.nx, psf.ny, psf.nz);
    std::printf("%-10s %-16s %12s %12s %12s\n", "emitters", "engine", "ms", "relL2", "max/peak");
    auto reference = makeEngine("reference", "cpu");
    for (int n : counts) {
      Fluorophores f = randomEmitters(n, 7);
      rq.fluorophores = &f;
      // The reference is slow: only where it takes seconds, not minutes.
      bool withReference = static_cast<double>(n) * rq.geometry.pixelCount() <= 2.0e9;
      RenderResult ref;
      if (withReference) {
        ref = reference->render(rq);
        std::printf("%-10d %-16s %12.1f %12s %12s\n", n, "reference/cpu", ref.report.ms, "-", "-");
      }
      struct Variant {
        const char* label;
        const char* algorithm;
        GlEngineOptions options;
      };
      GlEngineOptions hw, oneBatch;
      hw.hardwareTrilinear = true;
      oneBatch.splatBatch = 0;
      for (const Variant& v : {Variant{"gather/gl", "gather", {}}, Variant{"splat/gl", "splat", {}},
                               Variant{"gather/gl hwtri", "gather", hw}, Variant{"splat/gl hwtri", "splat", hw},
                               Variant{"splat/gl 1batch", "splat", oneBatch}}) {
        auto engine = makeGlEngine(v.algorithm, v.options);
        double ms = 0;
        RenderResult r = timed(*engine, rq, 3, ms);
        static bool cropShown = false;
        if (!cropShown) std::printf("(%s)\n", r.report.psfCrop.c_str());
        cropShown = true;
        if (withReference) {
          // (the reference of n >= 1 emitters of brightness >= 50 is not all zero, so stackError's
          // sums are the earlier sqrt(Σd² / max(Σref², 1e-300)) and max|d| / max(peak, 1e-300))
          ImageError e = stackError(r.stack, ref.stack);
          std::printf("%-10d %-16s %12.1f %12.3g %12.3g\n", n, v.label, ms, e.relL2, e.maxOverPeak);
        } else {
          std::printf("%-10d %-16s %12.1f %12s %12s\n", n, v.label, ms, "-", "-");
        }
      }
    }
    std::printf(
        "hwtri: hardware texture filtering instead of software trilinear; 1batch: splat with "
        "pure float blending (no Kahan across batches)\n");
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_gl: %s\n", e.what());
    return 1;
  }
  return 0;
#endif
}
