// The pixel-integrated model of a measured PSF (PsfField::fromMeasured, docs/psf.md): a synthetic stack made
// from the Gibson-Lanni model (area samples, as `fluorosim-cli psf` exports) reconstructs the model's own
// pixel-integrated image at another pixel size; point samples need psf.samples "point"; every CPU engine
// meets the contract against reference on a measured PSF at another pitch than the pixel.
#include <catch2/catch.hpp>

#include <cmath>

#include "render/engine/factory.h"
#include "render/io/tiff_io.h"
#include "render/pipeline/pipeline.h"
#include "render/scene/scene.h"
#include "render/scene/scene_write.h"
#include "render/psf/psf_field.h"
#include "render/psf/psf_model.h"
#include "tests/render/pixel_cases.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;
using pixel_test::pixelRequest;
using pixel_test::randomEmitters;

namespace {

// The default optics (NA 1.4, 520 nm, matched oil) sampled as a stack of area samples.
Psf syntheticStack(double voxelUm, double dzUm, int n, int nz) {
  PsfSpec s = defaultPsfSpec();
  s.size = {n, n, nz};
  s.voxelUm = {voxelUm, voxelUm, dzUm};
  return generatePsf(s);
}

// Relative L2 of a against b after the best scalar fit (a measured stack holds the light of its window only:
// the scale is reported apart), and that scale.
double shapeError(const Image& a, const Image& b, double* scale = nullptr) {
  double ab = 0, aa = 0, bb = 0;
  for (size_t i = 0; i < b.pixels.size(); ++i)
    ab += double(a.pixels[i]) * b.pixels[i], aa += double(a.pixels[i]) * a.pixels[i], bb += double(b.pixels[i]) * b.pixels[i];
  const double c = ab / aa;
  if (scale) *scale = c;
  double num = 0;
  for (size_t i = 0; i < b.pixels.size(); ++i) num += std::pow(c * a.pixels[i] - b.pixels[i], 2);
  return std::sqrt(num / bb);
}

}  // namespace

TEST_CASE("measured PSF: a synthetic stack reconstructs the model's pixel-integrated image", "[measured]") {
  // The model's own image (its field, integrated over each pixel by reference) against the image of a stack of
  // its area samples: laterally at Nyquist (λ/4NA = 92.9 nm) and finer, axially 50 nm (Nyquist / 5.6) and
  // 100 nm (Nyquist / 2.8), pixels of 100 and 160 nm (neither the voxel). Shapes after the best scale: a
  // stack holds only the light of its window (6 µm here: 98.9% in focus), which the scale shows: the stack's
  // in-focus slice sums to 1, so its image is brighter than the model's by 1/0.989.
  auto model = PsfField::make(defaultPsfSpec(), -1.0, 1.0, 0, 2);
  struct Row {
    double voxel, dz, bound;
  };
  for (Row r : {Row{0.0929, 0.05, 3e-5}, Row{0.065, 0.05, 1e-5}, Row{0.065, 0.1, 3e-4}}) {
    Psf stack = syntheticStack(r.voxel, r.dz, static_cast<int>(std::lround(6.0 / r.voxel)) | 1,
                               static_cast<int>(std::lround(2.6 / r.dz)) | 1);
    auto measured = PsfField::fromMeasured(stack, PsfSpec::Samples::Area, 2);
    for (double p : {0.1, 0.16}) {
      ImageGeometry g = ImageGeometry::centred(24, 24, p);
      Fluorophores f = randomEmitters(30, 0.3 * 24 * p, 0.4, 5);
      for (double zf : {0.0, 0.3}) {
        Image want = makeEngine("reference", "cpu")->render(pixelRequest(f, *model, g, {zf})).stack.planes[0];
        Image got = makeEngine("reference", "cpu")->render(pixelRequest(f, *measured, g, {zf})).stack.planes[0];
        double scale = 0, err = shapeError(got, want, &scale);
        INFO("voxel " << r.voxel << " dz " << r.dz << " pixel " << p << " focus " << zf << ": " << err << ", scale " << scale);
        CHECK(err < r.bound);
        CHECK(scale > 0.98);  // the model's light inside the stack's window: 98.9% (Airy's 1 - 2/(π k NA R))
        CHECK(scale < 1.0);
      }
    }
  }
}

TEST_CASE("measured PSF: below Nyquist the reconstruction aliases, and point samples need psf.samples point", "[measured]") {
  auto model = PsfField::make(defaultPsfSpec(), -1.0, 1.0, 0, 2);
  ImageGeometry g = ImageGeometry::centred(24, 24, 0.1);
  Fluorophores f = randomEmitters(30, 0.7, 0.3, 8);
  Image want = makeEngine("reference", "cpu")->render(pixelRequest(f, *model, g, {0.0})).stack.planes[0];
  auto imageOf = [&](const PsfField& field) {
    return makeEngine("reference", "cpu")->render(pixelRequest(f, field, g, {0.0})).stack.planes[0];
  };
  // 130 nm voxels: 1.4x coarser than Nyquist: several percent off.
  Psf coarse = syntheticStack(0.13, 0.05, 47, 53);
  CHECK(shapeError(imageOf(*PsfField::fromMeasured(coarse, PsfSpec::Samples::Area, 2)), want) > 1e-2);
  // Point samples: the model's intensity at each voxel centre (times the voxel's area, so a slice sums to ~1).
  const double d = 0.065;
  Psf point;
  point.resize(93, 93, 53, d, d, 0.05);
  point.cx = point.cy = 46, point.cz = 26;
  for (int k = 0; k < point.nz; ++k)
    for (int j = 0; j < point.ny; ++j)
      for (int i = 0; i < point.nx; ++i)
        point.at(i, j, k) = static_cast<float>(model->at(std::hypot((i - 46) * d, (j - 46) * d), (k - 26) * 0.05) * d * d);
  const double asPoint = shapeError(imageOf(*PsfField::fromMeasured(point, PsfSpec::Samples::Point, 2)), want);
  const double asArea = shapeError(imageOf(*PsfField::fromMeasured(point, PsfSpec::Samples::Area, 2)), want);
  INFO("point samples read as point: " << asPoint << ", as area: " << asArea);
  CHECK(asPoint < 2e-5);
  CHECK(asArea > 100 * asPoint);
  // Fewer than 6 slices, or non-square voxels: a clear refusal.
  Psf thin = syntheticStack(0.065, 0.1, 31, 5);
  CHECK_THROWS_WITH(PsfField::fromMeasured(thin, PsfSpec::Samples::Area), Catch::Contains("at least 6 slices"));
}

TEST_CASE("measured PSF: every CPU engine matches reference on an asymmetric stack at another pitch", "[measured]") {
  // Off-centre (a fractional centre) and lopsided (brighter towards +x), voxel 65 nm, pixels 100 nm.
  Psf stack = syntheticStack(0.065, 0.05, 61, 25);
  stack.cx += 0.3, stack.cy -= 0.2;
  for (int k = 0; k < stack.nz; ++k)
    for (int j = 0; j < stack.ny; ++j)
      for (int i = 0; i < stack.nx; ++i) stack.at(i, j, k) *= static_cast<float>(1 + 0.4 * (i - 30) / 30.0);
  auto field = PsfField::fromMeasured(stack, PsfSpec::Samples::Area, 2);
  ImageGeometry g = ImageGeometry::centred(32, 32, 0.1);
  Fluorophores f = randomEmitters(40, 1.2, 0.3, 4);
  RenderRequest rq = pixelRequest(f, *field, g, {0.0, 0.1});
  ImageStack ref = makeEngine("reference", "cpu")->render(rq).stack;
  // The asymmetry shows: the image is not its own mirror.
  double mirror = 0, total = 0;
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i)
      mirror += std::fabs(ref.planes[0].at(i, j) - ref.planes[0].at(g.width - 1 - i, j)), total += ref.planes[0].at(i, j);
  CHECK(mirror > 0.05 * total);
  for (const char* alg : {"fourier", "gather", "splat", "auto"}) {
    RenderResult r = makeEngine(alg, "cpu")->render(rq);
    double num = 0, den = 0;
    for (size_t m = 0; m < 2; ++m)
      for (size_t i = 0; i < ref.planes[m].pixels.size(); ++i)
        num += std::pow(r.stack.planes[m].pixels[i] - ref.planes[m].pixels[i], 2), den += std::pow(ref.planes[m].pixels[i], 2);
    INFO(alg << ": " << std::sqrt(num / den) << "; " << r.report.notes);
    CHECK(std::sqrt(num / den) <= 1e-5);
  }
}

TEST_CASE("measured PSF in a scene: pixel-integrated by default, psf.samples read and written", "[measured]") {
  test::TempDir dir;
  Psf stack = syntheticStack(0.065, 0.05, 61, 25);
  writePsfTiff(dir.file("psf.tif"), stack);
  auto sceneWith = [&](const std::string& psfExtra) {
    return parseScene(Json::parse(R"({"seed": 3, "image": {"width": 24, "height": 24, "pixel_um": 0.1},
      "focus": {"z_um": 0.0}, "psf": {"file": "psf.tif")" + psfExtra + R"(},
      "specimens": [{"name": "a", "geometry": {"type": "sphere", "radius_um": 0.5, "resolution": 1},
                     "labeling": {"mode": "surface", "count": 30}}]})"),
                      "", dir.path);
  };
  Scene s = sceneWith("");
  CHECK(s.psf.samples == PsfSpec::Samples::Area);
  Pipeline pipeline;
  Expected e = pipeline.expected(s, RenderSettings{});
  CHECK(e.settings.imageModel == ImageModel::PixelIntegrated);
  CHECK(pipeline.counters().fieldsMade == 1);
  // The same image as reference on the field made by hand.
  Fluorophores f = sampleScene(s);
  auto field = PsfField::fromMeasured(readPsfTiff(dir.file("psf.tif")), PsfSpec::Samples::Area);
  Image byHand = makeEngine("reference", "cpu")->render(pixelRequest(f, *field, s.image, {0.0})).stack.planes[0];
  double num = 0, den = 0;
  for (size_t i = 0; i < byHand.pixels.size(); ++i)
    num += std::pow(e.stack->planes[0].pixels[i] - byHand.pixels[i], 2), den += std::pow(byHand.pixels[i], 2);
  CHECK(std::sqrt(num / den) <= 1e-5);
  // Point samples are a different reconstruction (and the key survives a write and a re-read).
  Scene sp = sceneWith(R"(, "samples": "point")");
  CHECK(sp.psf.samples == PsfSpec::Samples::Point);
  CHECK(psfSpecToJson(sp.psf, dir.path)["samples"] == "point");
  CHECK(pipeline.expected(sp, RenderSettings{}).stack != e.stack);
  CHECK_THROWS_WITH(sceneWith(R"(, "samples": "voxel")"), Catch::Contains("psf.samples"));
  // Five slices: point-lookup, and the report says why.
  writePsfTiff(dir.file("psf.tif"), syntheticStack(0.065, 0.1, 31, 5));
  Pipeline again;
  Expected thin = again.expected(sceneWith(""), RenderSettings{});
  CHECK(thin.settings.imageModel == ImageModel::PointLookup);
  CHECK_THAT(thin.report.notes, Catch::Contains("at least 6 slices"));
}
