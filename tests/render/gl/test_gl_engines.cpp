// gather/gl and splat/gl against reference/cpu on small random scenes with fixed seeds.
#include <catch2/catch.hpp>

#include <limits>

#include "render/base/error.h"
#include "render/engine/factory.h"
#include "render/gl/gl_context.h"
#include "render/gl/gl_engines.h"
#include "render/gl/gl_program.h"
#include "tests/render/gl/gl_test_scenes.h"
#include "tests/render/physical_image.h"

using namespace fluorosim;
using namespace fluorosim::gltest;

namespace {

// The scenes: a fine PSF whose edges are ~0 on the image's grid, and a cropped wide PSF with
// large edge values sampled by pixels off its grid (fractional lookups on both lateral axes).
struct Case {
  const char* label;
  Scene scene;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  out.push_back({"aligned grid, fine PSF", randomScene(11, 300, 3, 40, 32, 0.065, gaussianPsf(25, 11, 0.065, 0.1))});
  {
    PsfSpec wide;
    wide.na = 0.5;
    wide.size = {9, 9, 7};
    wide.voxelUm = {0.065, 0.065, 0.2};
    wide.voxelGiven = true;
    Psf psf = makeGaussianPsf(wide);
    psf.cx = 3.7;  // off-centre on x: exercises the centre convention
    out.push_back({"off-grid pixels, cropped wide PSF", randomScene(12, 240, 2, 33, 29, 0.1, psf)});
  }
  {
    Scene one;
    one.psf = gaussianPsf(15, 9, 0.05, 0.1);
    one.geometry = ImageGeometry::centred(24, 24, 0.05);
    one.fluorophores.push(0.0123f, -0.031f, 0.02f, 1000.0f, 0);
    one.fluorophores.push(0.6f, 0.6f, -0.4f, 10.0f, 7);  // at the edge of the axial reach
    one.focalZUm = {0.0, 0.05};
    out.push_back({"two emitters", one});
  }
  return out;
}

ImageStack referenceOf(const Scene& s) { return makeEngine("reference", "cpu")->render(s.request()).stack; }

}  // namespace

TEST_CASE("GL engines match reference/cpu within 1e-5 relative L2", "[gl]") {
  for (const std::string algorithm : {"gather", "splat"}) {
    auto engine = makeEngine(algorithm, "gl");
    CHECK(engine->name() == algorithm + "/gl");
    for (const Case& c : cases()) {
      ImageStack ref = referenceOf(c.scene);
      RenderResult r = engine->render(c.scene.request());
      REQUIRE(r.stack.planes.size() == c.scene.focalZUm.size());
      CHECK(r.stack.zUm == c.scene.focalZUm);
      Difference d = compare(r.stack, ref);
      INFO(algorithm << " on " << c.label << ": relL2 " << d.relL2 << ", max/peak " << d.maxRel);
      CHECK(d.relL2 <= 1e-5);
      CHECK(d.maxRel <= 1e-5);
      CHECK(r.report.engine == algorithm + "/gl");
      CHECK(r.report.notes.find("trilinear: software") != std::string::npos);
    }
  }
}

TEST_CASE("GL engines give the same image however the work is split into passes", "[gl]") {
  Case c = cases()[0];
  ImageStack ref = referenceOf(c.scene);
  GlEngineOptions manyPasses;
  manyPasses.gatherPairsPerPass = 500;  // about one emitter per dispatch
  manyPasses.splatBatch = 3;
  for (const std::string algorithm : {"gather", "splat"}) {
    RenderResult r = makeGlEngine(algorithm, manyPasses)->render(c.scene.request());
    Difference d = compare(r.stack, ref);
    INFO(algorithm << " with many passes: relL2 " << d.relL2 << "; " << r.report.notes);
    CHECK(d.relL2 <= 1e-5);
  }
  GlEngineOptions oneBatch;
  oneBatch.splatBatch = 0;  // pure float blending: still within 1e-5 at this overlap
  Difference d = compare(makeGlEngine("splat", oneBatch)->render(c.scene.request()).stack, ref);
  INFO("splat, one blended batch: relL2 " << d.relL2);
  CHECK(d.relL2 <= 1e-5);
}

TEST_CASE("GL engines crop all-zero PSF borders without changing the image", "[gl]") {
  Case c = cases()[2];
  Psf padded;
  const int pad = 10;
  padded.resize(c.scene.psf.nx + 2 * pad, c.scene.psf.ny + 2 * pad, c.scene.psf.nz, c.scene.psf.dxUm,
                c.scene.psf.dyUm, c.scene.psf.dzUm);
  for (int k = 0; k < c.scene.psf.nz; ++k)
    for (int j = 0; j < c.scene.psf.ny; ++j)
      for (int i = 0; i < c.scene.psf.nx; ++i) padded.at(i + pad, j + pad, k) = c.scene.psf.at(i, j, k);
  c.scene.psf = padded;
  ImageStack ref = referenceOf(c.scene);
  for (const std::string algorithm : {"gather", "splat"}) {
    RenderResult r = makeEngine(algorithm, "gl")->render(c.scene.request());
    INFO(r.report.psfCrop);
    CHECK(r.report.psfCrop.find("35x35x9 -> ") != std::string::npos);
    CHECK(r.report.psfCrop.find("-> 35x35") == std::string::npos);
    CHECK(compare(r.stack, ref).relL2 <= 1e-5);
  }
}

TEST_CASE("GL engines render empty and out-of-reach scenes as zeros", "[gl]") {
  Scene s;
  s.psf = gaussianPsf(9, 5, 0.065, 0.1);
  s.geometry = ImageGeometry::centred(16, 12, 0.065);
  s.focalZUm = {0.0};
  for (const std::string algorithm : {"gather", "splat"}) {
    auto engine = makeEngine(algorithm, "gl");
    RenderResult empty = engine->render(s.request());
    REQUIRE(empty.stack.planes.size() == 1);
    CHECK(empty.stack.planes[0].pixels == std::vector<float>(16 * 12, 0.0f));
    Scene far = s;
    far.fluorophores.push(50.0f, 0.0f, 0.0f, 100.0f, 0);     // laterally far
    far.fluorophores.push(0.0f, 0.0f, 5.0f, 100.0f, 0);      // axially beyond the PSF
    far.fluorophores.push(-1e7f, 3e7f, 0.0f, 100.0f, 1);     // would overflow pixel indices
    RenderResult r = engine->render(far.request());
    CHECK(r.stack.planes[0].pixels == std::vector<float>(16 * 12, 0.0f));
  }
}

TEST_CASE("GL engines reject bad requests and unknown algorithms with clear errors", "[gl]") {
  CHECK_THROWS_WITH(makeEngine("fourier", "gl"), Catch::Contains("not available on backend 'gl'"));
  CHECK_THROWS_WITH(makeGlEngine("reference"), Catch::Contains("choose gather or splat"));
  Scene s;
  s.psf = gaussianPsf(9, 5, 0.065, 0.1);
  s.geometry = ImageGeometry::centred(8, 8, 0.065);
  s.focalZUm = {0.0};
  s.fluorophores.push(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f, 1.0f, 0);
  CHECK_THROWS_AS(makeEngine("gather", "gl")->render(s.request()), Error);
  CHECK_THROWS_AS(makeEngine("splat", "gl")->render(s.request()), Error);
}

TEST_CASE("GL shader compile errors name the shader file and line", "[gl]") {
  ScopedGlContext use(sharedHeadlessContext().get());
  std::string message;
  try {
    compileShaderSources(GL_COMPUTE_SHADER, {{"shaders/good.glsl", "float twice(float x) { return 2.0 * x; }"},
                                             {"shaders/broken.glsl", "layout(local_size_x = 1) in;\nvoid main() {\n"
                                                                     "  float y = undefinedThing;\n}"}});
  } catch (const Error& e) {
    message = e.what();
  }
  INFO(message);
  CHECK(message.find("shaders/broken.glsl:3") != std::string::npos);
  CHECK(message.find('\n') == std::string::npos);  // one line
  for (const char* f : {"psf_lookup.glsl", "gather.comp.glsl", "splat.vert.glsl", "splat.frag.glsl",
                        "splat_accumulate.comp.glsl"})
    CHECK(embeddedShaders().count(f) == 1);
}

TEST_CASE("GL engines run on the caller's current context", "[gl]") {
  // What the app does inside its GLFW window: its own context is current, the engine uses it.
  std::shared_ptr<HeadlessGlContext> own = HeadlessGlContext::create();  // left current
  GlEngineOptions current;
  current.useCurrentContext = true;
  Case c = cases()[2];
  ImageStack ref = referenceOf(c.scene);
  for (const std::string algorithm : {"gather", "splat"}) {
    auto engine = makeGlEngine(algorithm, current);
    RenderResult r = engine->render(c.scene.request());
    CHECK(compare(r.stack, ref).relL2 <= 1e-5);
    CHECK(r.report.notes.find("current context") != std::string::npos);
    // A headless engine used meanwhile restores the caller's context afterwards.
    makeEngine(algorithm, "gl")->render(c.scene.request());
    CHECK(compare(engine->render(c.scene.request()).stack, ref).relL2 <= 1e-5);
  }
  own->releaseCurrent();
  GlEngineOptions none;
  none.useCurrentContext = true;
  CHECK_THROWS_WITH(makeGlEngine("gather", none), Catch::Contains("no OpenGL context is current"));
}

TEST_CASE("GL hardware trilinear filtering is reported and stays close", "[gl]") {
  // Hardware filtering quantises weights (~8 bits on common GPUs): only a loose bound holds.
  Case c = cases()[1];
  ImageStack ref = referenceOf(c.scene);
  GlEngineOptions hw;
  hw.hardwareTrilinear = true;
  for (const std::string algorithm : {"gather", "splat"}) {
    RenderResult r = makeGlEngine(algorithm, hw)->render(c.scene.request());
    Difference d = compare(r.stack, ref);
    INFO(algorithm << " hardware trilinear: relL2 " << d.relL2 << ", max/peak " << d.maxRel);
    CHECK(d.relL2 <= 2e-2);
    CHECK(r.report.notes.find("trilinear: hardware") != std::string::npos);
  }
}

TEST_CASE("GL engines render the pixel-integrated model within 1e-5 of reference/cpu", "[gl]") {
  // Random sub-pixel positions and depths, pixels of 65 and 160 nm, a non-separable (gibson-lanni) and the
  // separable (gaussian) model; the field spans exactly the offsets in use.
  auto gather = makeEngine("gather", "gl"), splat = makeEngine("splat", "gl");
  GlEngineOptions batches;
  batches.splatBatch = 7;  // several batches through the Kahan accumulator
  auto splatBatched = makeGlEngine("splat", batches);
  for (PsfModel model : {PsfModel::GibsonLanni, PsfModel::Gaussian})
    for (double p : {0.065, 0.16}) {
      PsfSpec spec = defaultPsfSpec();
      spec.model = model;
      Scene s;
      const int n = static_cast<int>(std::lround(2.0 / p));
      s.geometry = ImageGeometry::centred(n, n, p);
      std::mt19937 rng(21);
      std::uniform_real_distribution<double> xy(-0.7, 0.7), z(-0.4, 0.4);
      for (int e = 0; e < 25; ++e)
        s.fluorophores.push(static_cast<float>(xy(rng)), static_cast<float>(xy(rng)), static_cast<float>(z(rng)),
                            1.0f + e % 3, 0);
      s.focalZUm = {0.0, 0.1};
      auto field = PsfField::make(spec, -0.4, 0.5, 0);
      RenderRequest rq = s.request();
      rq.psf = nullptr;
      rq.imageModel = ImageModel::PixelIntegrated;
      rq.field = field.get();
      ImageStack ref = makeEngine("reference", "cpu")->render(rq).stack;
      for (Engine* e : {gather.get(), splat.get(), splatBatched.get()}) {
        RenderResult r = e->render(rq);
        Difference d = compare(r.stack, ref);
        INFO(e->name() << " " << psfModelName(model) << " at " << p << " um: relL2 " << d.relL2 << "; "
                       << r.report.notes);
        CHECK(d.relL2 <= 1e-5);
        CHECK(r.report.notes.find("pixel-integrated") != std::string::npos);
      }
    }
}

TEST_CASE("GL engines render the physical image at every pixel size and emitter position", "[gl]") {
  // Issue 18's table on the GL backend: 60 emitters at random sub-pixel positions and depths, the default PSF
  // (gibson-lanni, NA 1.4, matched oil), against the independent pupil quadrature of tests/render/physical_image.h.
  static const physics_test::Independent ind;
  auto field = PsfField::make(defaultPsfSpec(), -0.5, 0.5, 0);
  for (const char* algorithm : {"gather", "splat"}) {
    auto engine = makeEngine(algorithm, "gl");
    for (double p : {0.0325, 0.065, 0.1, 0.16}) {
      physics_test::Case c = physics_test::emitters(p, true, 17);
      RenderRequest rq;
      rq.fluorophores = &c.f;
      rq.imageModel = ImageModel::PixelIntegrated;
      rq.field = field.get();
      rq.geometry = c.g;
      rq.focalZUm = {0.0};
      double err = physics_test::relL2(engine->render(rq).stack.planes[0], physics_test::physicalImage(ind, c));
      INFO(algorithm << "/gl at " << p << " um: " << err);
      CHECK(err < 1e-3);
    }
  }
}
