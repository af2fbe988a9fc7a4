// The CPU engines against the accuracy contract (docs/accuracy.md): every shared case
// of engine_cases.h, thread-count independence, bad input, the PSF crop, auto.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "render/base/error.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"
#include "render/psf/psf_crop.h"
#include "tests/render/engine/engine_cases.h"

using namespace fluorosim;
using namespace fluorosim::engine_cases;

namespace {
RenderResult renderWith(const std::string& algorithm, const RenderRequest& rq) {
  return makeEngine(algorithm, "cpu")->render(rq);
}
// reference/cpu's result for shared case i, computed once for the whole executable.
const ImageStack& referenceFor(size_t i) {
  static std::vector<EngineCase> cases = engineCases();
  static std::vector<std::unique_ptr<ImageStack>> done(cases.size());
  if (!done[i]) done[i] = std::make_unique<ImageStack>(renderWith("reference", requestFor(cases[i])).stack);
  return *done[i];
}
bool allZero(const ImageStack& s) {
  for (const Image& im : s.planes)
    for (float v : im.pixels)
      if (v != 0) return false;
  return true;
}
}  // namespace

TEST_CASE("gather, splat and fourier meet 1e-5 relative L2 against reference on every shared case", "[engines]") {
  std::vector<EngineCase> cases = engineCases();
  for (size_t i = 0; i < cases.size(); ++i) {
    const EngineCase& c = cases[i];
    INFO("case: " << c.name);
    RenderRequest rq = requestFor(c);
    RenderResult ref;
    ref.stack = referenceFor(i);
    REQUIRE(ref.stack.planes.size() == c.focalZUm.size());
    if (c.expectBlack) CHECK(allZero(ref.stack));
    std::vector<RenderResult> fast;
    for (const char* alg : {"gather", "splat", "fourier"}) {
      INFO("engine: " << alg);
      RenderResult r = renderWith(alg, rq);
      REQUIRE(r.stack.planes.size() == c.focalZUm.size());
      CHECK(r.stack.planes[0].geometry.width == c.geometry.width);
      Comparison cmp = compareToReference(r.stack, ref.stack);
      INFO("relative L2 " << cmp.relL2 << ", max error / peak " << cmp.maxOverPeak << "; " << r.report.psfCrop << "; "
                          << r.report.notes);
      CHECK(cmp.relL2 <= c.maxRelL2);
      if (c.expectBlack) CHECK(allZero(r.stack));
      if (c.resampled) CHECK(r.report.psfCrop.find("resampled") != std::string::npos);
      fast.push_back(std::move(r));
    }
    // With a resampled PSF the three agree with each other to the exact contract.
    for (size_t e = 1; e < fast.size(); ++e) CHECK(compareToReference(fast[e].stack, fast[0].stack).relL2 <= kExactRelL2);
  }
}

TEST_CASE("fourier-paper stays below its documented error bound", "[engines]") {
  double worst = 0;
  std::vector<EngineCase> cases = engineCases();
  for (size_t i = 0; i < cases.size(); ++i) {
    const EngineCase& c = cases[i];
    if (c.resampled) continue;
    INFO("case: " << c.name);
    RenderRequest rq = requestFor(c);
    RenderResult paper = renderWith("fourier-paper", rq);
    Comparison cmp = compareToReference(paper.stack, referenceFor(i));
    INFO("relative L2 " << cmp.relL2 << ", max error / peak " << cmp.maxOverPeak);
    CHECK(cmp.relL2 <= kFourierPaperRelL2);
    if (c.expectBlack) CHECK(allZero(paper.stack));
    worst = std::max(worst, cmp.relL2);
    if (c.fluorophores.size()) CHECK(paper.report.slabsConvolved + paper.report.slabsSkipped > 0);
  }
  WARN("fourier-paper worst relative L2 over the shared cases: " << worst);
}

TEST_CASE("results do not depend on the thread count", "[engines]") {
  std::vector<EngineCase> cases = engineCases();
  for (size_t i : {size_t(0), size_t(3), size_t(7)}) {
    const EngineCase& c = cases[i];
    INFO("case: " << c.name);
    for (const char* alg : {"reference", "gather", "splat", "fourier", "fourier-paper"}) {
      INFO("engine: " << alg);
      if (i != 0 && std::string(alg) == "reference") continue;  // slow, and its rows are independent
      RenderResult one = renderWith(alg, requestFor(c, 1));
      CHECK(one.report.threads == 1);
      for (int t : {2, 3}) {
        RenderResult many = renderWith(alg, requestFor(c, t));
        CHECK(many.report.threads == t);
        bool same = true;
        for (size_t p = 0; p < one.stack.planes.size(); ++p) same = same && one.stack.planes[p].pixels == many.stack.planes[p].pixels;
        CHECK(same);
      }
    }
  }
}

TEST_CASE("accumulation does not drift with millions of fluorophores", "[engines]") {
  SECTION("1 million random emitters on a 4x4 image, against reference") {
    EngineCase c = manyEmittersCase(1000000);
    RenderRequest rq = requestFor(c);
    RenderResult ref = renderWith("reference", rq);
    for (const char* alg : {"gather", "splat", "fourier"}) {
      INFO("engine: " << alg);
      Comparison cmp = compareToReference(renderWith(alg, rq).stack, ref.stack);
      INFO("relative L2 " << cmp.relL2);
      CHECK(cmp.relL2 <= kExactRelL2);
    }
  }
  SECTION("10 million emitters at two points, against the analytic sum") {
    // 5M + 5M identical terms per pixel: a float running sum would stall near 2^24 terms.
    Fluorophores f;
    const size_t half = 5000000;
    f.reserve(2 * half);
    for (size_t n = 0; n < 2 * half; ++n) f.push(n < half ? 0.0113f : -0.0411f, n < half ? -0.0207f : 0.0302f, n < half ? 0.037f : -0.081f, 1, 0);
    Psf psf = gaussianPsf(21, 21, 11, 0.065, 0.1);
    ImageGeometry g = ImageGeometry::centred(4, 4, 0.065);
    Image expected(g);
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        expected.at(i, j) = static_cast<float>(
            half * (psf.sample(g.pixelCentreX(i) - f.x[0], g.pixelCentreY(j) - f.y[0], 0.0 - f.z[0]) +
                    psf.sample(g.pixelCentreX(i) - f.x[half], g.pixelCentreY(j) - f.y[half], 0.0 - f.z[half])));
    RenderRequest rq;
    rq.fluorophores = &f;
    rq.psf = &psf;
    rq.geometry = g;
    rq.focalZUm = {0.0};
    for (const char* alg : {"gather", "splat", "fourier"}) {
      INFO("engine: " << alg);
      Comparison cmp = compareToReference(renderWith(alg, rq).stack.planes[0], expected);
      INFO("relative L2 " << cmp.relL2);
      CHECK(cmp.relL2 <= kExactRelL2);
    }
  }
}

TEST_CASE("NaN or infinite coordinates are rejected before any work", "[engines]") {
  Psf psf = gaussianPsf(21, 21, 11, 0.065, 0.1);
  for (float bad : {NAN, INFINITY, -INFINITY}) {
    for (int axis = 0; axis < 4; ++axis) {
      Fluorophores f = randomBox(11, 10, 0.5, 0.5, -0.1, 0.1);
      (axis == 0 ? f.x : axis == 1 ? f.y : axis == 2 ? f.z : f.brightness)[7] = bad;
      RenderRequest rq;
      rq.fluorophores = &f;
      rq.psf = &psf;
      rq.geometry = ImageGeometry::centred(16, 16, 0.065);
      rq.focalZUm = {0.0};
      for (const std::string& alg : algorithmNames()) {
        INFO("engine " << alg << ", axis " << axis);
        try {
          makeEngine(alg, "cpu")->render(rq);
          FAIL("no error");
        } catch (const Error& e) {
          CHECK(std::string(e.what()).find("fluorophore 7") != std::string::npos);
        }
      }
    }
  }
  Fluorophores ok = randomBox(12, 10, 0.5, 0.5, -0.1, 0.1);
  RenderRequest rq;
  rq.fluorophores = &ok;
  rq.psf = &psf;
  rq.geometry = ImageGeometry::centred(16, 16, 0.065);
  rq.focalZUm = {NAN};
  CHECK_THROWS_AS(makeEngine("fourier", "cpu")->render(rq), Error);
}

TEST_CASE("zero fluorophores give black images of the requested size", "[engines]") {
  Fluorophores none;
  Psf psf = gaussianPsf(21, 21, 11, 0.065, 0.1);
  RenderRequest rq;
  rq.fluorophores = &none;
  rq.psf = &psf;
  rq.geometry = ImageGeometry::centred(20, 10, 0.065);
  rq.focalZUm = {0.0, 0.1, 0.2};
  for (const std::string& alg : algorithmNames()) {
    INFO(alg);
    RenderResult r = makeEngine(alg, "cpu")->render(rq);
    REQUIRE(r.stack.planes.size() == 3);
    CHECK(r.stack.zUm == rq.focalZUm);
    CHECK(r.stack.planes[2].pixels.size() == 200u);
    CHECK(allZero(r.stack));
  }
}

TEST_CASE("the PSF crop keeps every non-zero voxel by default and reports itself", "[engines]") {
  Psf psf;
  psf.resize(15, 13, 9, 0.065, 0.065, 0.1);
  // Non-zero only in a 3x5 window of slices 2..6 offset from the centre.
  for (int k = 2; k <= 6; ++k)
    for (int j = 4; j <= 8; ++j)
      for (int i = 8; i <= 10; ++i) psf.at(i, j, k) = 1.0f + i + j + k;
  PsfBox box = lateralCrop(psf, 0, 8, 1.0);
  CHECK(box.i0 == 7);  // one zero voxel kept on each side
  CHECK(box.i1 == 11);
  CHECK(box.j0 == 3);
  CHECK(box.j1 == 9);
  int k0, k1;
  axialReach(psf, -0.05, 0.05, 0.0, 0.0, k0, k1);  // u in [3.5, 4.5]
  CHECK(k0 == 2);
  CHECK(k1 == 6);
  Fluorophores f = randomBox(13, 200, 0.3, 0.3, -0.05, 0.05);
  PreparedPsf prep = preparePsf(psf, f, ImageGeometry::centred(32, 32, 0.065), {0.0}, 1.0);
  CHECK(prep.report == "psf 15x13x9 -> 5x7x5 for this scene");
  CHECK_FALSE(prep.resampled);
  CHECK_FALSE(prep.edgeNonzero);
  // Every lookup is unchanged by the crop.
  for (double ox : {-0.4, -0.2, -0.13, 0.0, 0.051, 0.2, 0.31})
    for (double oy : {-0.3, -0.07, 0.0, 0.11, 0.26})
      for (double oz : {-0.1, -0.03, 0.0, 0.04, 0.1}) {
        double a = psf.sample(ox, oy, oz), b = prep.psf.sample(ox, oy, oz);
        CHECK(a == Approx(b).margin(1e-12));
      }
  // Beyond the scene's reach nothing is needed.
  Fluorophores far;
  far.push(0, 0, 5.0f, 1, 0);
  CHECK(preparePsf(psf, far, ImageGeometry::centred(8, 8, 0.065), {0.0}, 1.0).empty());
}

TEST_CASE("the approximate lateral crop (0.999 of the energy) is measured", "[engines]") {
  EngineCase c = engineCases()[2];  // the sphere
  RenderRequest rq = requestFor(c);
  RenderResult ref;
  ref.stack = referenceFor(2);
  rq.psfKeepEnergy = kPsfApproxKeepEnergy;
  for (const char* alg : {"gather", "splat", "fourier"}) {
    RenderResult r = renderWith(alg, rq);
    Comparison cmp = compareToReference(r.stack, ref.stack);
    INFO(alg << ": relative L2 " << cmp.relL2 << "; " << r.report.psfCrop);
    CHECK(r.report.psfCrop.find("keeps 0.999") != std::string::npos);
    // Dropping 1e-3 of each slice's energy: documented bound 2e-3 relative L2.
    CHECK(cmp.relL2 <= 2e-3);
  }
}

TEST_CASE("fourier reports slabs, reuses z-stack deposits and resamples when pixels differ", "[engines]") {
  std::vector<EngineCase> cases = engineCases();
  RenderResult stack = renderWith("fourier", requestFor(cases[3]));
  INFO(stack.report.notes);
  CHECK(stack.report.notes.find("9 planes from 1 deposit set") != std::string::npos);
  CHECK(stack.report.slabsConvolved > 0);
  CHECK(stack.report.slabsSkipped > 0);  // the gap between the two spheres
  RenderResult off = renderWith("fourier", requestFor(cases[4]));
  CHECK(off.report.notes.find("4 planes from 3 deposit sets") != std::string::npos);
  RenderResult edge = renderWith("fourier", requestFor(cases[7]));
  CHECK(edge.report.notes.find("edge strips corrected") != std::string::npos);
  RenderResult res = renderWith("fourier", requestFor(cases[10]));
  CHECK(res.report.psfCrop.find("resampled laterally") != std::string::npos);
}

TEST_CASE("the factory names engines and refuses what it cannot run", "[engines]") {
  for (const char* alg : {"reference", "gather", "splat", "fourier", "fourier-paper", "auto"})
    CHECK_NOTHROW(makeEngine(alg, "cpu"));
  CHECK(makeEngine("splat", "cpu")->name() == "splat/cpu");
  CHECK_THROWS_AS(makeEngine("raytrace", "cpu"), Error);
  CHECK_THROWS_AS(makeEngine("gather", "vulkan"), Error);
#ifndef FLUOROSIM_WITH_CUDA
  CHECK_THROWS_WITH(makeEngine("gather", "cuda"), Catch::Contains("not available"));
#endif
  EngineCase c = engineCases()[0];
  RenderResult r = makeEngine("fourier", "auto")->render(requestFor(c));
  CHECK(r.report.notes.find("backend auto chose") != std::string::npos);
}

TEST_CASE("auto picks an engine that meets the target and says why", "[engines]") {
  EngineCase c = engineCases()[2];
  RenderRequest rq = requestFor(c);
  RenderResult ref;
  ref.stack = referenceFor(2);
  RenderResult a = renderWith("auto", rq);
  INFO(a.report.notes);
  CHECK(a.report.notes.find("auto picked ") == 0);
  CHECK(a.report.notes.find("predicted") != std::string::npos);
  CHECK(a.report.engine.find("(auto)") != std::string::npos);
  CHECK(compareToReference(a.stack, ref.stack).relL2 <= kExactRelL2);
  EngineCase small = engineCases()[5];
  RenderRequest rq2 = requestFor(small);
  rq2.accuracyTarget = 1e-9;
  CHECK(renderWith("auto", rq2).report.notes.find("auto picked reference") == 0);
}
