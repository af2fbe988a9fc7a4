// The CUDA engines under the pixel-integrated model (docs/accuracy.md): gather, splat, fourier and auto
// against reference/cpu (1e-5 relative L2) at random sub-pixel positions and depths for 30-200 nm pixels, a
// non-separable (gibson-lanni, vectorial) and the separable (gaussian) model; issue 18's table against the independent
// pupil quadrature of tests/render/physical_image.h; fourier split into slab groups by a small memory limit;
// a field that changes between renders. Runs only where a CUDA device exists (main.cpp exits 77 otherwise).
#include <catch2/catch.hpp>

#include <cmath>

#include "render/cuda/cuda_engines.h"
#include "render/engine/factory.h"
#include "render/pipeline/pipeline.h"
#include "render/psf/psf_field.h"
#include "tests/render/physical_image.h"
#include "tests/render/pixel_cases.h"

using namespace fluorosim;

namespace {

using pixel_test::pixelRequest;
using pixel_test::randomEmitters;

double relL2(const ImageStack& a, const ImageStack& b) {
  double num = 0, den = 0;
  for (size_t m = 0; m < b.planes.size(); ++m)
    for (size_t i = 0; i < b.planes[m].pixels.size(); ++i) {
      double d = static_cast<double>(a.planes[m].pixels[i]) - b.planes[m].pixels[i];
      num += d * d;
      den += static_cast<double>(b.planes[m].pixels[i]) * b.planes[m].pixels[i];
    }
  return std::sqrt(num / den);
}

}  // namespace

TEST_CASE("CUDA engines render the pixel-integrated model within 1e-5 of reference/cpu", "[cuda][pixel-integrated]") {
  auto gather = makeCudaEngine("gather"), splat = makeCudaEngine("splat"), fourier = makeCudaEngine("fourier"),
       autoEngine = makeCudaEngine("auto");
  for (PsfModel m : {PsfModel::GibsonLanni, PsfModel::Gaussian, PsfModel::Vectorial}) {
    PsfSpec s = defaultPsfSpec();
    s.model = m;
    for (double p : {0.03, 0.065, 0.1, 0.16, 0.2}) {
      const int n = static_cast<int>(std::lround(2.4 / p));
      ImageGeometry g = ImageGeometry::centred(n, n, p);
      Fluorophores f = randomEmitters(60, 0.35 * n * p, 0.5, 3);
      auto field = PsfField::make(s, 0.0 - 0.5, 0.237 + 0.5, 0, 2);
      RenderRequest rq = pixelRequest(f, *field, g, {0.0, 0.237});
      ImageStack ref = makeEngine("reference", "cpu")->render(rq).stack;
      for (Engine* e : {gather.get(), splat.get(), fourier.get(), autoEngine.get()}) {
        RenderResult r = e->render(rq);
        const double err = relL2(r.stack, ref);
        INFO(e->name() << " " << psfModelName(m) << " at " << p << " um: relL2 " << err << "; " << r.report.notes);
        CHECK(err <= 1e-5);
        CHECK(r.report.notes.find("pixel-integrated") != std::string::npos);
      }
    }
  }
}

TEST_CASE("CUDA engines render the physical image at every pixel size and emitter position", "[cuda][pixel-integrated]") {
  static const physics_test::Independent ind;
  auto field = PsfField::make(defaultPsfSpec(), -0.5, 0.5, 0);
  for (const char* algorithm : {"gather", "splat", "fourier"}) {
    auto engine = makeCudaEngine(algorithm);
    for (double p : {0.0325, 0.065, 0.1, 0.16}) {
      physics_test::Case c = physics_test::emitters(p, true, 17);
      RenderRequest rq = pixelRequest(c.f, *field, c.g, {0.0});
      double err = physics_test::relL2(engine->render(rq).stack.planes[0], physics_test::physicalImage(ind, c));
      INFO(algorithm << "/cuda at " << p << " um: " << err);
      CHECK(err < 1e-3);
    }
  }
}

TEST_CASE("fourier/cuda pixel-integrated: slab groups under a memory limit and a changed field give the same image",
          "[cuda][pixel-integrated]") {
  PsfSpec s = defaultPsfSpec();
  ImageGeometry g = ImageGeometry::centred(48, 48, 0.065);
  Fluorophores f = randomEmitters(400, 1.2, 1.0, 9);
  auto field = PsfField::make(s, -1.2, 1.4, 0, 2);
  RenderRequest rq = pixelRequest(f, *field, g, {0.0, 0.2, 0.4});
  ImageStack ref = makeEngine("reference", "cpu")->render(rq).stack;
  CudaEngine::Options small;
  small.deviceMemoryLimitBytes = size_t(96) << 20;  // the multipliers (~30 MB) fit, fewer slabs than nodes per transform
  auto limited = makeCudaEngineWithOptions("fourier", small);
  RenderResult r = limited->render(rq);
  INFO(r.report.notes);
  CHECK(relL2(r.stack, ref) <= 1e-5);
  const size_t at = r.report.notes.find(" slab(s) per transform");
  REQUIRE(at != std::string::npos);
  const size_t from = r.report.notes.rfind(' ', at - 1) + 1;
  const int slots = std::stoi(r.report.notes.substr(from, at - from));
  CHECK(slots < r.report.slabsConvolved / 3);  // every plane took more than one group
  // The same engine, another field (Born-Wolf): its multipliers, not the old ones.
  PsfSpec bw = s;
  bw.model = PsfModel::BornWolf;
  auto field2 = PsfField::make(bw, -1.2, 1.4, 0, 2);
  RenderRequest rq2 = pixelRequest(f, *field2, g, {0.0, 0.2, 0.4});
  ImageStack ref2 = makeEngine("reference", "cpu")->render(rq2).stack;
  CHECK(relL2(limited->render(rq2).stack, ref2) <= 1e-5);
  CHECK(relL2(limited->render(rq).stack, ref) <= 1e-5);
  // fourier-paper is the paper's point-lookup method: it refuses the pixel-integrated model.
  CHECK_THROWS_WITH(makeCudaEngine("fourier-paper")->render(rq), Catch::Contains("pixel-integrated"));
}

TEST_CASE("CUDA engines under depth variance: within 1e-5 of reference/cpu, both image models", "[cuda][depth-variant]") {
  // Emitters through 6 um of water under NA 1.4 oil, every one with the PSF of its own depth (docs/psf.md,
  // "Depth-variant PSFs"): the pipeline makes each plane's PSF; the CUDA engines render it as any other.
  PsfSpec spec = defaultPsfSpec();
  spec.ns = 1.33;
  spec.depthVariant = true;
  spec.coverslipGiven = true;
  spec.coverslipZUm = 0;
  spec.voxelUm = {0.1, 0.1, 0.1};
  spec.size = {61, 61, 81};
  const ImageGeometry g = ImageGeometry::centred(48, 48, 0.1);
  Fluorophores deep = randomEmitters(300, 2.0, 3.0, 9);
  for (auto& z : deep.z) z += 3.0f;  // 0 to 6 um deep
  auto fd = std::make_shared<const Fluorophores>(deep);
  Pipeline cpu, gpu([](Algorithm a, Backend) { return makeCudaEngine(algorithmName(a)); });
  for (ImageModel model : {ImageModel::PixelIntegrated, ImageModel::PointLookup}) {
    RenderSettings rs;
    rs.imageModel = model;
    const ImageStack ref = *cpu.expected(fd, nullptr, g, {1.0, 4.5}, rs, &spec).stack;
    for (Algorithm a : {Algorithm::Gather, Algorithm::Splat, Algorithm::Fourier}) {
      RenderSettings ga = rs;
      ga.algorithm = a;
      ga.backend = Backend::Cuda;
      Expected e = gpu.expected(fd, nullptr, g, {1.0, 4.5}, ga, &spec);
      const double err = relL2(*e.stack, ref);
      INFO(imageModelName(model) << " " << e.engine << ": relL2 " << err << "; " << e.report.notes);
      CHECK(e.engine.find("/cuda") != std::string::npos);
      CHECK(err <= 1e-5);
    }
  }
}
