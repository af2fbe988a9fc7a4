// The one pipeline (render/pipeline.h): its images against the stages run by hand, and its stage
// counters: each change re-runs only the stages that read it.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "render/base/error.h"
#include "render/base/json_util.h"
#include "render/camera/camera.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"
#include "render/pipeline/pipeline.h"
#include "render/psf/psf_model.h"
#include "render/scene/scene.h"

using namespace fluorosim;

namespace {

// Two small beads, a 32 x 24 image, a Gaussian PSF and the paper's Gaussian camera noise; the point-lookup
// model (the stage tests compare against the grid PSF by hand; the pixel-integrated case is its own test).
Scene twoBeads() {
  Json j = Json::parse(R"({
    "seed": 11,
    "image": {"width": 32, "height": 24, "pixel_um": 0.1, "model": "point-lookup"},
    "focus": {"z_um": 0.0},
    "psf": {"model": "gaussian", "size": [15, 15, 11], "voxel_um": [0.1, 0.1, 0.2]},
    "camera": {"model": "gaussian", "gaussian_sigma": 0.5},
    "specimens": [
      {"name": "a", "geometry": {"type": "sphere", "radius_um": 0.4, "resolution": 1}, "position_um": [-0.6, 0, 0],
       "labeling": {"mode": "surface", "count": 40}},
      {"name": "b", "geometry": {"type": "sphere", "radius_um": 0.3, "resolution": 1}, "position_um": [0.7, 0.2, 0],
       "labeling": {"mode": "surface", "count": 30}}]
  })");
  return parseScene(j, "", ".");
}

// The stages by hand: sampleScene, makePsf, the reference engine, the camera on the CPU.
ImageStack byHand(const Scene& s, bool camera) {
  Fluorophores f = sampleScene(s);
  Psf psf = makePsf(s.psf);
  RenderRequest rq;
  rq.fluorophores = &f;
  rq.psf = &psf;
  rq.geometry = s.image;
  rq.focalZUm = s.focusZUm;
  auto engine = makeEngine("reference", "cpu");
  ImageStack out = engine->render(rq).stack;
  if (camera) applyCameraToPlanes(*engine, out.planes, s.camera, s.seed);
  return out;
}

bool samePixels(const ImageStack& a, const ImageStack& b) {
  if (a.planes.size() != b.planes.size()) return false;
  for (size_t p = 0; p < a.planes.size(); ++p)
    if (a.planes[p].pixels != b.planes[p].pixels) return false;
  return true;
}

}  // namespace

TEST_CASE("pipeline: the images are the stages run by hand, bit for bit", "[pipeline]") {
  Scene s = twoBeads();
  Pipeline p;
  Expected e = p.expected(s, RenderSettings{});
  CHECK(e.engine == "reference/cpu");
  CHECK(samePixels(*e.stack, byHand(s, false)));
  auto frame = p.frame(e, s.camera, s.seed);
  CHECK(samePixels(*frame, byHand(s, true)));
  CHECK_FALSE(samePixels(*frame, *e.stack));  // the camera did something
  CHECK(p.fluorophores(s)->size() == 70);
}

TEST_CASE("pipeline: each change re-runs only the stages that read it", "[pipeline]") {
  Scene s = twoBeads();
  Pipeline p;
  RenderSettings rs;
  auto run = [&] { return p.frame(p.expected(s, rs), s.camera, s.seed); };
  run();
  StageCounters c = p.counters();
  CHECK(c.specimensSampled == 2);
  CHECK(c.psfsMade == 1);
  CHECK(c.renders == 1);
  CHECK(c.cameraPlanes == 1);

  run();  // nothing changed: nothing runs
  CHECK(p.counters().renders == 1);
  CHECK(p.counters().cameraPlanes == 1);

  s.focusZUm = {0.3};  // the focal plane: render and camera
  auto moved = run();
  c = p.counters();
  CHECK(c.specimensSampled == 2);
  CHECK(c.psfsMade == 1);
  CHECK(c.renders == 2);
  CHECK(c.cameraPlanes == 2);
  CHECK(samePixels(*moved, byHand(s, true)));

  s.camera.gaussianSigma = 2.0;  // the camera: camera only
  run();
  c = p.counters();
  CHECK(c.renders == 2);
  CHECK(c.cameraPlanes == 3);

  s.specimens[1].labeling.value = 50;  // one specimen: that specimen is re-sampled, nothing else
  auto edited = run();
  c = p.counters();
  CHECK(c.specimensSampled == 3);
  CHECK(c.psfsMade == 1);
  CHECK(c.renders == 3);
  CHECK(p.fluorophores(s)->size() == 90);
  CHECK(samePixels(*edited, byHand(s, true)));

  s.psf.voxelUm[2] = 0.25;  // the PSF: PSF, render and camera; no sampling
  run();
  c = p.counters();
  CHECK(c.specimensSampled == 3);
  CHECK(c.psfsMade == 2);
  CHECK(c.renders == 4);

  s.focusZUm = {0.0};  // back to an earlier variant... of a changed PSF: renders again
  run();
  CHECK(p.counters().renders == 5);
}

TEST_CASE("pipeline: shown specimens are a selection of one sampling", "[pipeline]") {
  Scene s = twoBeads();
  Pipeline p;
  auto all = p.fluorophores(s);
  auto b = p.fluorophores(s, {1});
  CHECK(p.counters().specimensSampled == 2);  // hiding one samples nothing
  REQUIRE(b->size() == 30);
  for (size_t n = 0; n < b->size(); ++n) CHECK(b->specimen[n] == 1);
  Scene onlyB = s;
  onlyB.specimens[0].labeling.value = 0;  // specimen a empty, b untouched: the same b
  auto b2 = p.fluorophores(onlyB);
  REQUIRE(b2->size() == 30);
  CHECK(b2->x == b->x);
  CHECK(b2->y == b->y);
}

namespace {
// A GPU engine whose device is gone: every call throws.
class LostDevice : public Engine {
 public:
  std::string name() const override { return "reference/cuda"; }
  RenderResult render(const RenderRequest&) override { throw Error("CUDA: out of memory"); }
};
}  // namespace

TEST_CASE("pipeline: a GPU engine that fails falls back to the CPU and says why", "[pipeline]") {
  Scene s = twoBeads();
  int gpuMade = 0;
  Pipeline p([&](Algorithm a, Backend b) -> std::unique_ptr<Engine> {
    if (b == Backend::Cuda) {
      ++gpuMade;
      return std::make_unique<LostDevice>();
    }
    return makeEngine(a, b);
  });
  RenderSettings rs;
  rs.backend = Backend::Cuda;
  Expected e = p.expected(s, rs);
  CHECK(e.engine == "reference/cpu");
  CHECK(e.fallback.find("reference/cuda failed (CUDA: out of memory)") != std::string::npos);
  CHECK(samePixels(*e.stack, byHand(s, false)));
  s.focusZUm = {0.2};
  Expected again = p.expected(s, rs);  // stays on the CPU: the GPU engine is not made again
  CHECK(again.engine == "reference/cpu");
  CHECK(gpuMade == 1);

  RenderSettings autoRs;
  autoRs.backend = Backend::Auto;
  Pipeline q([&](Algorithm a, Backend b) -> std::unique_ptr<Engine> {
    if (b != Backend::Cpu) throw Error(std::string(backendName(b)) + " absent");
    return makeEngine(a, b);
  });
  Expected viaAuto = q.expected(s, autoRs);
  CHECK(viaAuto.engine == "reference/cpu");
  CHECK(viaAuto.notes == "backend auto chose cpu (cuda unavailable: cuda absent; gl unavailable: gl absent)");
}

TEST_CASE("pipeline: bad names are refused where text enters, with the users' messages", "[pipeline]") {
  CHECK_THROWS_WITH(parseAlgorithm("fast"),
                    "unknown algorithm 'fast' (choose reference, gather, splat, fourier, fourier-paper or auto)");
  CHECK_THROWS_WITH(parseBackend("tpu"), "unknown backend 'tpu' (choose cpu, cuda, gl or auto)");
  for (Algorithm a : allAlgorithms()) CHECK(parseAlgorithm(algorithmName(a)) == a);
  for (Backend b : allBackends()) CHECK(parseBackend(backendName(b)) == b);
}

TEST_CASE("pipeline: a focal-plane drag keeps the continuous PSF, a far jump makes a new one", "[pipeline]") {
  Scene s = twoBeads();
  s.imageModel = ImageModel::PixelIntegrated;
  Pipeline pipeline;
  RenderSettings rs;
  Expected first = pipeline.expected(s, rs, {0.0});
  for (double z : {0.05, 0.1, 0.3, -0.4, 0.9}) pipeline.expected(s, rs, {z});
  CHECK(pipeline.counters().fieldsMade == 1);  // within the 1 µm margin: the same field
  Expected far = pipeline.expected(s, rs, {3.0});
  CHECK(pipeline.counters().fieldsMade == 2);
  // The reused field renders what a field made for that plane alone renders (reference, to rounding).
  Expected again = pipeline.expected(s, rs, {0.3});
  Fluorophores f = sampleScene(s);
  auto own = PsfField::make(s.psf, 0.3 - 0.5, 0.3 + 0.5, 0);
  RenderRequest rq;
  rq.fluorophores = &f;
  rq.imageModel = ImageModel::PixelIntegrated;
  rq.field = own.get();
  rq.geometry = s.image;
  rq.focalZUm = {0.3};
  ImageStack alone = makeEngine("reference", "cpu")->render(rq).stack;
  double num = 0, den = 0;
  for (size_t i = 0; i < alone.planes[0].pixels.size(); ++i)
    num += std::pow(again.stack->planes[0].pixels[i] - alone.planes[0].pixels[i], 2), den += std::pow(alone.planes[0].pixels[i], 2);
  CHECK(std::sqrt(num / den) < 1e-5);
  CHECK(first.stack != far.stack);
}

TEST_CASE("pipeline: the pixel-integrated image is the reference engine on the field stage", "[pipeline]") {
  Scene s = twoBeads();
  s.imageModel = ImageModel::PixelIntegrated;
  Pipeline pipeline;
  RenderSettings rs;
  Expected e = pipeline.expected(s, rs);
  CHECK(e.settings.imageModel == ImageModel::PixelIntegrated);
  CHECK(pipeline.counters().psfsMade == 0);  // the grid is never made for the pixel-integrated model
  CHECK(pipeline.counters().fieldsMade == 1);
  Fluorophores f = sampleScene(s);
  RenderRequest rq;
  rq.fluorophores = &f;
  rq.imageModel = ImageModel::PixelIntegrated;
  rq.field = pipeline.field(s.psf, f, s.focusZUm, s.image).get();
  rq.geometry = s.image;
  rq.focalZUm = s.focusZUm;
  ImageStack byHandPi = makeEngine("reference", "cpu")->render(rq).stack;
  CHECK(samePixels(*e.stack, byHandPi));
  // The model differs from the point lookup of the grid by more than rounding, less than 10%.
  s.imageModel = ImageModel::PointLookup;
  Expected pl = pipeline.expected(s, rs);
  double num = 0, den = 0;
  for (size_t i = 0; i < pl.stack->planes[0].pixels.size(); ++i) {
    double d = pl.stack->planes[0].pixels[i] - e.stack->planes[0].pixels[i];
    num += d * d, den += e.stack->planes[0].pixels[i] * e.stack->planes[0].pixels[i];
  }
  CHECK(std::sqrt(num / den) > 1e-3);
  CHECK(std::sqrt(num / den) < 0.1);
  // fourier-paper renders the paper's point-lookup model from a pixel-integrated scene, and says so.
  s.imageModel = ImageModel::PixelIntegrated;
  RenderSettings paper;
  paper.algorithm = Algorithm::FourierPaper;
  Expected fp = pipeline.expected(s, paper);
  CHECK(fp.settings.imageModel == ImageModel::PointLookup);  // the model it rendered
  CHECK(fp.report.notes.find("fourier-paper computes the paper's point-lookup model") != std::string::npos);
  // A focus move inside the field's offsets re-renders without a new field.
  pipeline.expected(s, rs, {0.05});
  CHECK(pipeline.counters().fieldsMade == 1);
  CHECK(pipeline.counters().renders == 4);
}
