// CUDA engines against reference/cpu (docs/conventions.md image model, 1e-5 relative L2), and the
// CUDA-specific promises: results independent of chunking and memory splitting, clear memory errors,
// resident inputs, the factory. Runs only where a CUDA device exists (main.cpp exits 77 otherwise).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>

#include "render/base/error.h"
#include "render/camera/camera.h"
#include "render/cuda/cuda_engines.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"
#include "render/psf/psf_model.h"
#include "sampling/labeling.h"
#include "sampling/mesh.h"
#include "tests/render/engine/engine_cases.h"
#include "tests/support/camera_backend_cases.h"

using namespace fluorosim;

namespace {

struct Errors {
  double relL2 = 0, maxRelPeak = 0;
};

Errors compare(const Image& got, const Image& want) {
  double num = 0, den = 0, maxErr = 0, peak = 0;
  for (size_t k = 0; k < want.pixels.size(); ++k) {
    double d = static_cast<double>(got.pixels[k]) - want.pixels[k];
    num += d * d;
    den += static_cast<double>(want.pixels[k]) * want.pixels[k];
    maxErr = std::max(maxErr, std::fabs(d));
    peak = std::max(peak, std::fabs(static_cast<double>(want.pixels[k])));
  }
  Errors e;
  e.relL2 = den > 0 ? std::sqrt(num / den) : std::sqrt(num);
  e.maxRelPeak = peak > 0 ? maxErr / peak : maxErr;
  return e;
}

Psf gaussianPsf(int nx, int ny, int nz, double dxy = 0.065, double dz = 0.1) {
  PsfSpec s;
  s.size = {nx, ny, nz};
  s.voxelUm = {dxy, dxy, dz};
  s.wavelengthNm = 600;
  s.na = 0.9;  // wide enough that the lateral crop keeps a real footprint
  return makeGaussianPsf(s);
}

// A PSF of positive random voxels: non-zero up to its border, no symmetry, no crop possible.
Psf randomPsf(int nx, int ny, int nz, double dxy, double dz, uint32_t seed) {
  Psf p;
  p.resize(nx, ny, nz, dxy, dxy, dz);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.1f, 1.0f);
  for (float& v : p.data) v = u(rng);
  return p;
}

// n fluorophores uniform in a box, in two specimens (two index runs).
Fluorophores randomFluorophores(size_t n, double halfXUm, double halfYUm, double zLoUm, double zHiUm, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-halfXUm, halfXUm), uy(-halfYUm, halfYUm), uz(zLoUm, zHiUm),
      ub(0.5, 2.0);
  Fluorophores f;
  for (size_t k = 0; k < n; ++k)
    f.push(static_cast<float>(ux(rng)), static_cast<float>(uy(rng)), static_cast<float>(uz(rng)),
           static_cast<float>(ub(rng)), k < n / 2 ? 0 : 1);
  return f;
}

RenderResult run(Engine& e, const Fluorophores& f, const Psf& psf, const ImageGeometry& g, std::vector<double> z) {
  RenderRequest rq;
  rq.fluorophores = &f;
  rq.psf = &psf;
  rq.geometry = g;
  rq.focalZUm = std::move(z);
  return e.render(rq);
}

RenderResult reference(const Fluorophores& f, const Psf& psf, const ImageGeometry& g, std::vector<double> z) {
  auto ref = makeEngine("reference", "cpu");
  return run(*ref, f, psf, g, std::move(z));
}

void requireClose(const RenderResult& got, const RenderResult& want, double relL2, const std::string& what) {
  REQUIRE(got.stack.planes.size() == want.stack.planes.size());
  for (size_t m = 0; m < want.stack.planes.size(); ++m) {
    Errors e = compare(got.stack.planes[m], want.stack.planes[m]);
    INFO(what << " plane " << m << ": relL2 " << e.relL2 << ", max/peak " << e.maxRelPeak << " (" << got.report.notes
              << ")");
    CHECK(e.relL2 <= relL2);
    CHECK(e.maxRelPeak <= 10 * relL2);
  }
}

bool bitwiseEqual(const RenderResult& a, const RenderResult& b) {
  if (a.stack.planes.size() != b.stack.planes.size()) return false;
  for (size_t m = 0; m < a.stack.planes.size(); ++m)
    if (a.stack.planes[m].pixels != b.stack.planes[m].pixels) return false;
  return true;
}

const std::vector<std::string> kExact{"gather", "splat", "fourier", "auto"};

}  // namespace

TEST_CASE("CUDA engines meet the shared accuracy cases (tests/render/engine/engine_cases.h)", "[cuda]") {
  namespace ec = engine_cases;
  for (const ec::EngineCase& c : ec::engineCases()) {
    auto ref = makeEngine("reference", "cpu");
    RenderResult want = ref->render(ec::requestFor(c));
    for (const std::string algo : {"gather", "splat", "fourier", "fourier-paper", "auto"}) {
      auto e = makeCudaEngine(algo);
      RenderResult got = e->render(ec::requestFor(c));
      REQUIRE(got.stack.planes.size() == c.focalZUm.size());
      ec::Comparison r = ec::compareToReference(got.stack, want.stack);
      INFO(c.name << ", " << algo << "/cuda: relL2 " << r.relL2 << ", max/peak " << r.maxOverPeak << " ("
                  << got.report.notes << ")");
      if (c.expectBlack) {
        for (const Image& im : got.stack.planes)
          for (float v : im.pixels) REQUIRE(v == 0.0f);
      } else if (algo == "fourier-paper") {
        CHECK(r.relL2 <= ec::kFourierPaperRelL2);
        auto cpu = makeEngine("fourier-paper", "cpu");
        ec::Comparison same = ec::compareToReference(got.stack, cpu->render(ec::requestFor(c)).stack);
        INFO("vs fourier-paper/cpu: relL2 " << same.relL2);
        CHECK(same.relL2 <= ec::kExactRelL2);
      } else if (c.resampled && algo == "fourier") {
        // Resampled PSF: the case's bound against reference, and fourier/cpu's result to rounding.
        CHECK(r.relL2 <= c.maxRelL2);
        auto cpu = makeEngine("fourier", "cpu");
        ec::Comparison same = ec::compareToReference(got.stack, cpu->render(ec::requestFor(c)).stack);
        INFO("vs fourier/cpu: relL2 " << same.relL2);
        CHECK(same.relL2 <= ec::kExactRelL2);
      } else {
        // gather and splat look the original PSF up directly: exact even when pixels are off its grid.
        CHECK(r.relL2 <= ec::kExactRelL2);
        CHECK(r.maxOverPeak <= 10 * ec::kExactRelL2);
      }
    }
  }
  // Millions of terms per pixel: accumulation must not drift.
  ec::EngineCase many = ec::manyEmittersCase(3000000);
  RenderResult want = makeEngine("reference", "cpu")->render(ec::requestFor(many));
  for (const std::string algo : {"gather", "splat", "fourier"}) {
    RenderResult got = makeCudaEngine(algo)->render(ec::requestFor(many));
    ec::Comparison r = ec::compareToReference(got.stack, want.stack);
    INFO(algo << "/cuda, 3M emitters: relL2 " << r.relL2);
    CHECK(r.relL2 <= ec::kExactRelL2);
  }
}

TEST_CASE("CUDA engines match the reference on random scenes", "[cuda]") {
  Psf psf = gaussianPsf(61, 61, 21);
  // Field 64 x 48 pixels; fluorophores also outside it (within and beyond the PSF's reach) and
  // beyond the PSF's axial range.
  ImageGeometry g = ImageGeometry::centred(64, 48, 0.065);
  Fluorophores f = randomFluorophores(4000, 3.5, 3.0, -1.4, 1.2, 11);
  for (double zf : {0.0, 0.137}) {
    RenderResult want = reference(f, psf, g, {zf});
    for (const std::string& algo : kExact) {
      auto e = makeCudaEngine(algo);
      requireClose(run(*e, f, psf, g, {zf}), want, 1e-5, algo + "/cuda z " + std::to_string(zf));
    }
  }
}

TEST_CASE("CUDA gather and splat match the reference with a PSF non-zero to its border", "[cuda]") {
  Psf psf = randomPsf(21, 17, 9, 0.065, 0.1, 5);
  psf.cx = 10.3;  // fractional centre: lookups fall between voxels
  ImageGeometry g = ImageGeometry::centred(40, 36, 0.065);
  Fluorophores f = randomFluorophores(3000, 2.2, 2.0, -0.5, 0.5, 12);
  RenderResult want = reference(f, psf, g, {0.03});
  for (const std::string algo : {"gather", "splat"}) {
    auto e = makeCudaEngine(algo);
    requireClose(run(*e, f, psf, g, {0.03}), want, 1e-5, algo);
  }
}

TEST_CASE("CUDA gather and splat are exact when pixels are off the PSF grid and fourier resamples", "[cuda]") {
  Psf psf = gaussianPsf(61, 61, 21);
  ImageGeometry g = ImageGeometry::centred(50, 40, 0.05);
  Fluorophores f = randomFluorophores(3000, 1.5, 1.2, -0.6, 0.6, 13);
  RenderResult want = reference(f, psf, g, {0.02});
  for (const std::string algo : {"gather", "splat"}) {
    auto e = makeCudaEngine(algo);
    requireClose(run(*e, f, psf, g, {0.02}), want, 1e-5, algo);
  }
  // fourier works on the PSF resampled onto the pixel grid, like fourier/cpu.
  auto cpu = makeEngine("fourier", "cpu");
  auto gpu = makeCudaEngine("fourier");
  RenderResult c = run(*cpu, f, psf, g, {0.02}), d = run(*gpu, f, psf, g, {0.02});
  requireClose(d, c, 1e-5, "fourier/cuda vs fourier/cpu, resampled");
  CHECK(d.report.notes.find("resampled") != std::string::npos);
}

TEST_CASE("CUDA fourier-paper computes what fourier-paper/cpu computes", "[cuda]") {
  Psf psf = gaussianPsf(61, 61, 21);
  ImageGeometry g = ImageGeometry::centred(64, 64, 0.065);
  Fluorophores f = randomFluorophores(5000, 1.5, 1.5, -0.8, 0.8, 14);
  auto cpu = makeEngine("fourier-paper", "cpu");
  auto gpu = makeCudaEngine("fourier-paper");
  for (double zf : {0.0, 0.061}) {
    RenderResult c = run(*cpu, f, psf, g, {zf}), d = run(*gpu, f, psf, g, {zf});
    requireClose(d, c, 1e-5, "fourier-paper cuda vs cpu");
    // And it is the approximation it is documented to be: visibly off the reference.
    Errors e = compare(d.stack.planes[0], reference(f, psf, g, {zf}).stack.planes[0]);
    std::printf("fourier-paper/cuda vs reference: relL2 %.3g\n", e.relL2);
    CHECK(e.relL2 > 1e-4);
    CHECK(e.relL2 < 0.5);
  }
}

TEST_CASE("CUDA z-stacks match the reference plane by plane", "[cuda]") {
  Psf psf = gaussianPsf(41, 41, 17);
  ImageGeometry g = ImageGeometry::centred(32, 32, 0.065);
  Fluorophores f = randomFluorophores(2500, 1.0, 1.0, -0.5, 0.5, 15);
  // Whole PSF steps apart (one shared deposit) plus one plane off the step.
  std::vector<double> z{-0.3, -0.1, 0.0, 0.2, 0.45, 0.137};
  RenderResult want = reference(f, psf, g, z);
  for (const std::string& algo : kExact) {
    auto e = makeCudaEngine(algo);
    requireClose(run(*e, f, psf, g, z), want, 1e-5, algo + " stack");
  }
}

TEST_CASE("CUDA accumulation does not drift with a million fluorophores", "[cuda]") {
  Psf psf = gaussianPsf(41, 41, 17);
  ImageGeometry g = ImageGeometry::centred(24, 24, 0.065);
  Fluorophores f = randomFluorophores(1000000, 0.4, 0.4, -0.3, 0.3, 16);
  RenderResult want = reference(f, psf, g, {0.0});
  for (const std::string algo : {"gather", "splat", "fourier"}) {
    auto e = makeCudaEngine(algo);
    requireClose(run(*e, f, psf, g, {0.0}), want, 1e-5, algo + " 1M");
  }
}

TEST_CASE("CUDA engines on the paper's sphere scene", "[cuda]") {
  PsfSpec spec;  // the paper's 150 x 150 x 41 PSF at 65 x 65 x 100 nm
  Psf psf = makeGaussianPsf(spec);
  Mesh sphere = makeIcosphere(0.5, 4);
  Fluorophores f = sampleSurface(sphere, 50000, 1.0f, SampleKey{7, 0});
  ImageGeometry g = ImageGeometry::centred(64, 64, 0.065);
  RenderResult want = reference(f, psf, g, {0.1});
  for (const std::string& algo : kExact) {
    auto e = makeCudaEngine(algo);
    RenderResult r = run(*e, f, psf, g, {0.1});
    requireClose(r, want, 1e-5, algo + " sphere");
    CHECK(!r.report.psfCrop.empty());
  }
}

TEST_CASE("CUDA results do not depend on chunking or memory splitting", "[cuda]") {
  Psf psf = gaussianPsf(61, 61, 21);
  ImageGeometry g = ImageGeometry::centred(64, 64, 0.065);
  Fluorophores f = randomFluorophores(20000, 1.5, 1.5, -0.8, 0.8, 17);
  for (const std::string algo : {"gather", "splat", "fourier", "fourier-paper"}) {
    auto base = makeCudaEngineWithOptions(algo, {});
    CudaEngine::Options small;
    small.maxPairsPerLaunch = 1;           // one 256-fluorophore batch per launch
    small.maxFluorophoresPerLaunch = 999;  // many deposit launches
    auto chunked = makeCudaEngineWithOptions(algo, small);
    RenderResult a = run(*base, f, psf, g, {0.05}), b = run(*chunked, f, psf, g, {0.05});
    INFO(algo << ": " << b.report.notes);
    CHECK(bitwiseEqual(a, b));
    if (algo.rfind("fourier", 0) == 0) {
      // Room for a few slabs only: the slabs are transformed in several groups. Deposits are identical;
      // cuFFT may pick other kernels for another batch size, so equal to float rounding.
      CudaEngine::Options tight;
      tight.deviceMemoryLimitBytes = 4u << 20;
      auto split = makeCudaEngineWithOptions(algo, tight);
      RenderResult c = run(*split, f, psf, g, {0.05});
      INFO(c.report.notes);
      CHECK(c.report.notes.find(" 1 slab group") == std::string::npos);
      requireClose(c, a, 1e-6, algo + " split into slab groups");
    }
  }
}

TEST_CASE("CUDA engines say how much memory they needed when the work cannot fit", "[cuda]") {
  Psf psf = gaussianPsf(61, 61, 21);
  ImageGeometry g = ImageGeometry::centred(256, 256, 0.065);
  Fluorophores f = randomFluorophores(1000, 1.0, 1.0, -0.5, 0.5, 18);
  for (const std::string algo : {"gather", "fourier"}) {
    CudaEngine::Options o;
    o.deviceMemoryLimitBytes = 200000;
    auto e = makeCudaEngineWithOptions(algo, o);
    try {
      run(*e, f, psf, g, {0.0});
      FAIL("expected an out-of-memory Error");
    } catch (const Error& err) {
      std::string msg = err.what();
      INFO(msg);
      CHECK(msg.find("needs") != std::string::npos);
      CHECK(msg.find("bytes") != std::string::npos);
    }
  }
}

TEST_CASE("CUDA engines: empty scenes, out-of-reach emitters, bad input", "[cuda]") {
  Psf psf = gaussianPsf(41, 41, 17);
  ImageGeometry g = ImageGeometry::centred(32, 32, 0.065);
  Fluorophores none;
  Fluorophores far;
  far.push(50.0f, 0.0f, 0.0f, 1.0f, 0);   // laterally beyond the PSF
  far.push(0.0f, 0.0f, 30.0f, 1.0f, 1);   // axially beyond the PSF
  Fluorophores bad;
  bad.push(0.0f, std::nanf(""), 0.0f, 1.0f, 0);
  for (const std::string algo : {"gather", "splat", "fourier", "fourier-paper"}) {
    auto e = makeCudaEngine(algo);
    for (const Fluorophores* f : {&none, &far}) {
      RenderResult r = run(*e, *f, psf, g, {0.0, 0.1});
      REQUIRE(r.stack.planes.size() == 2);
      for (const Image& im : r.stack.planes)
        for (float v : im.pixels) REQUIRE(v == 0.0f);
    }
    CHECK_THROWS_AS(run(*e, bad, psf, g, {0.0}), Error);
  }
}

TEST_CASE("CUDA resident inputs: moving the focal plane re-uploads nothing and changes nothing", "[cuda]") {
  Psf psf = gaussianPsf(61, 61, 21);
  ImageGeometry g = ImageGeometry::centred(48, 48, 0.065);
  Fluorophores f = randomFluorophores(5000, 1.0, 1.0, -0.5, 0.5, 19);
  for (const std::string algo : {"gather", "fourier"}) {
    CudaEngine::Options o;
    o.assumeInputsUnchanged = true;
    auto resident = makeCudaEngineWithOptions(algo, o);
    for (double zf : {0.0, 0.2, -0.15}) {
      auto fresh = makeCudaEngine(algo);
      CHECK(bitwiseEqual(run(*resident, f, psf, g, {zf}), run(*fresh, f, psf, g, {zf})));
    }
  }
}

TEST_CASE("Hardware texture trilinear is measured against the 1e-5 contract", "[cuda]") {
  Psf psf = gaussianPsf(61, 61, 21);
  ImageGeometry g = ImageGeometry::centred(48, 48, 0.065);
  Fluorophores f = randomFluorophores(3000, 1.0, 1.0, -0.5, 0.5, 20);
  RenderResult want = reference(f, psf, g, {0.037});
  CudaEngine::Options o;
  o.hardwareTexture = true;
  auto tex = makeCudaEngineWithOptions("gather", o);
  RenderResult r = run(*tex, f, psf, g, {0.037});
  Errors e = compare(r.stack.planes[0], want.stack.planes[0]);
  std::printf("gather with hardware texture trilinear: relL2 %.3g, max/peak %.3g\n", e.relL2, e.maxRelPeak);
  CHECK(r.report.notes.find("hardware texture") != std::string::npos);
  // 8-bit weights (1/256 of a voxel) bound the error well below 1e-2 of the signal.
  CHECK(e.relL2 < 1e-2);
}

TEST_CASE("The engine factory reaches the CUDA engines", "[cuda]") {
  for (const std::string algo : {"gather", "splat", "fourier", "fourier-paper", "auto"})
    CHECK(makeEngine(algo, "cuda")->name() == algo + "/cuda");
  CHECK_THROWS_AS(makeEngine("reference", "cuda"), Error);
}

TEST_CASE("The CUDA camera draws the CPU's noise image (every model and unit)", "[cuda]") {
  // docs/camera.md: the same Philox words per (seed, frame, pixel); cuda_camera.cu is compiled
  // without FMA contraction, so a pixel differs only where a device log/exp/cos rounds otherwise.
  const Image expected = testing::cameraBackendImage();
  auto engine = makeCudaEngine("gather");
  for (const auto& c : testing::cameraBackendCases()) {
    INFO(c.label);
    Image cpu = expected, gpu = expected;
    const CameraKernelParams p = cameraKernelParams(c.spec, 0x5eed5eedull);
    applyCamera(cpu, p, 1);
    engine->applyCamera(gpu, p);
    const auto a = testing::compareCameraImages(gpu, cpu);
    std::printf("camera %-16s %zu of %zu pixels bit-identical, max difference elsewhere %g\n", c.label.c_str(),
                a.identical, a.pixels, a.maxDifference);
    CHECK(a.identical >= a.pixels - a.pixels / 1000);
    CHECK(a.maxDifference <= c.aduTolerance);
  }
  // A new frame is a new draw, on the GPU as on the CPU.
  Image f0 = expected, f1 = expected;
  CameraSpec s;
  applyCameraPreset(s, CameraModel::Scmos);
  CameraKernelParams p = cameraKernelParams(s, 1);
  engine->applyCamera(f0, p);
  p.frame = 1;
  engine->applyCamera(f1, p);
  CHECK(testing::compareCameraImages(f0, f1).identical < f0.pixels.size() / 2);
}

TEST_CASE("CUDA auto renders with gather, exactly, when fourier's PSF spectra do not fit", "[cuda]") {
  // Gibson-Lanni, 150 x 150 x 41 at 65 nm, light to its borders (a Gaussian's zero borders are cropped, and its
  // spectra then fit): fourier keeps 41 spectra of ~420^2 (about 29 MB) on the device.
  Psf psf = makePsf(defaultPsfSpec());
  Fluorophores f;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f), uz(-0.5f, 0.5f);
  for (int i = 0; i < 20000; ++i) f.push(u(rng), u(rng), uz(rng), 1.0f, 0);
  RenderRequest rq;
  rq.fluorophores = &f;
  rq.psf = &psf;
  rq.geometry = ImageGeometry::centred(256, 256, 0.065);
  rq.focalZUm = {0.0};
  CudaEngine::Options o;
  o.deviceMemoryLimitBytes = size_t(16) << 20;
  auto fourier = makeCudaEngineWithOptions("fourier", o);
  try {
    fourier->render(rq);
    FAIL("fourier fitted in 16 MB");
  } catch (const Error& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("not enough GPU memory") && Catch::Contains("needs"));
  }
  auto autoEngine = makeCudaEngineWithOptions("auto", o);
  RenderResult r = autoEngine->render(rq);
  CHECK_THAT(r.report.notes, Catch::Contains("auto chose gather (fourier did not fit"));
  Image want = makeEngine("reference", "cpu")->render(rq).stack.planes.at(0);
  CHECK(compare(r.stack.planes.at(0), want).relL2 < 1e-5);
  // With room, auto is fourier again.
  CHECK_THAT(makeCudaEngine("auto")->render(rq).report.notes, Catch::Contains("auto chose fourier"));
}
