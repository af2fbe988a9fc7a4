// PSF files as their writers wrote them (tests/data/psf, made by make_psf_fixtures.py with tifffile): ImageJ
// units, OME-XML physical sizes, tiles, hyperstack channels and frames, and a PSF at the image's exact pitch
// used without resampling.
#include <catch2/catch.hpp>

#include <string>

#include "render/pipeline/pipeline.h"
#include "render/base/error.h"
#include "render/base/json_util.h"
#include "render/engine/factory.h"
#include "render/io/tiff_io.h"
#include "render/psf/psf_measured.h"
#include "render/psf/psf_model.h"
#include "render/scene/scene_write.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;

namespace {

const std::string kData = std::string(FLUOROSIM_SOURCE_DIR) + "/tests/data/psf/";

// The fixture script's stack: 1 / (1 + (i-4)^2 + (j-4)^2 + 2 (k-2)^2) in float64, then float32, then + a and
// + b in float32 (the script's b + 10 * c + 100 * t).
float fixtureValue(int i, int j, int k, float a = 0, float b = 0) {
  double v = 1.0 / (1.0 + (i - 4.0) * (i - 4.0) + (j - 4.0) * (j - 4.0) + 2.0 * (k - 2.0) * (k - 2.0));
  float x = static_cast<float>(v) + a;
  return x + b;
}

// Every voxel of psf equals the fixture formula with offsets a and b.
bool holdsFixture(const Psf& psf, float a = 0, float b = 0) {
  for (int k = 0; k < psf.nz; ++k)
    for (int j = 0; j < psf.ny; ++j)
      for (int i = 0; i < psf.nx; ++i)
        if (psf.at(i, j, k) != fixtureValue(i, j, k, a, b)) return false;
  return true;
}

}  // namespace

TEST_CASE("PSF TIFF units: ImageJ nm, micron, the micro sign, mm and OME-XML sizes are read exactly",
          "[psf][psf-files]") {
  struct Case {
    const char* file;
    const char* source;
  } cases[] = {
      {"imagej_nm.tif", "from ImageJ unit 'nm'"},
      {"imagej_micron.tif", "from ImageJ unit 'micron'"},
      {"imagej_um_utf8.tif", "from ImageJ unit '\xC2\xB5m'"},
      {"imagej_um_latin1.tif", "from ImageJ unit '\xC2\xB5m'"},
      {"imagej_um_escape.tif", "from ImageJ unit '\\u00B5m'"},
      {"imagej_mm.tif", "from ImageJ unit 'mm'"},
      {"ome_nm.ome.tif", "from OME-XML PhysicalSizeX/Y/Z (nm)"},
      {"ome_default_unit.ome.tif", "from OME-XML PhysicalSizeX/Y/Z (\xC2\xB5m, the OME default)"},
  };
  for (const Case& c : cases) {
    INFO(c.file);
    std::string note;
    Psf p = readPsfTiff(kData + c.file, {}, &note);
    REQUIRE(p.nx == 9);
    REQUIRE(p.ny == 9);
    REQUIRE(p.nz == 5);
    // The decimal the writer meant, to the last bit (65 nm is the double nearest 0.065 um). In mm, tifffile's
    // rational 4294967295 / 279173 holds 1/0.000065 to 5e-7 only (its numerator is capped at 2^32 - 1).
    const double tol = std::string(c.file) == "imagej_mm.tif" ? 1e-6 : 0;
    CHECK(p.dxUm == Approx(0.065).epsilon(tol).margin(0));
    CHECK(p.dyUm == Approx(0.065).epsilon(tol).margin(0));
    CHECK(p.dzUm == 0.1);
    CHECK(holdsFixture(p));
    if (tol == 0) CHECK(note == std::string("voxel 0.065 x 0.065 x 0.1 um ") + c.source);
    CHECK_THAT(note, Catch::EndsWith(c.source));
  }
  // The import reports it in one line naming the file.
  PsfSpec m;
  m.model = PsfModel::Measured;
  m.file = kData + "imagej_nm.tif";
  std::string report;
  importMeasuredPsf(m, &report);
  CHECK(report == kData + "imagej_nm.tif: voxel 0.065 x 0.065 x 0.1 um from ImageJ unit 'nm'");
  m.voxelGiven = true;
  m.voxelUm = {0.1, 0.1, 0.2};
  importMeasuredPsf(m, &report);
  CHECK(report == kData +
                      "imagej_nm.tif: voxel 0.1 x 0.1 x 0.2 um from psf.voxel_um (the file's: 0.065 x 0.065 x 0.1 um "
                      "from ImageJ unit 'nm')");
}

TEST_CASE("tiled PSF TIFFs are read", "[psf][psf-files]") {
  std::string note;
  Psf p = readPsfTiff(kData + "ome_tiled.ome.tif", {}, &note);
  REQUIRE(p.nx == 32);
  REQUIRE(p.ny == 32);
  REQUIRE(p.nz == 5);
  CHECK(p.dxUm == 0.065);
  CHECK(p.dzUm == 0.1);
  CHECK(holdsFixture(p));
}

TEST_CASE("hyperstack PSFs: a channel and a frame are chosen (czt page order) or the file is refused",
          "[psf][psf-files]") {
  const std::string two = kData + "imagej_2channels.tif", three = kData + "imagej_3frames.tif",
                    both = kData + "imagej_2channels_3frames.tif", ome = kData + "ome_2channels.ome.tif";
  CHECK_THROWS_WITH(
      readPsfTiff(two),
      two +
          ": an ImageJ hyperstack of 2 channels x 5 slices x 1 frame: choose a channel with psf.channel (0 to 1) "
          "or --psf-channel");
  CHECK_THROWS_WITH(
      readPsfTiff(three),
      three +
          ": an ImageJ hyperstack of 1 channel x 5 slices x 3 frames: choose a frame with psf.frame (0 to 2) or "
          "--psf-frame");
  CHECK_THROWS_WITH(
      readPsfTiff(both),
      both +
          ": an ImageJ hyperstack of 2 channels x 5 slices x 3 frames: choose a channel with psf.channel (0 to 1) "
          "or --psf-channel and a frame with psf.frame (0 to 2) or --psf-frame");
  CHECK_THROWS_WITH(
      readPsfTiff(ome),
      ome +
          ": an OME-TIFF of 2 channels x 5 slices x 1 frame: choose a channel with psf.channel (0 to 1) or "
          "--psf-channel");
  CHECK_THROWS_WITH((readPsfTiff(two, PsfPlanes{2, -1})),
                    two + ": psf.channel: channel 2 out of range (the file has 2 channels)");
  CHECK_THROWS_WITH((readPsfTiff(kData + "imagej_nm.tif", PsfPlanes{-1, 1})),
                    kData + "imagej_nm.tif: psf.frame: frame 1 out of range (the file has 1 frame)");
  for (int c = 0; c < 2; ++c) {
    Psf p = readPsfTiff(two, {c, -1});
    REQUIRE(p.nz == 5);
    CHECK(p.dxUm == 0.065);
    CHECK(p.dzUm == 0.1);
    CHECK(holdsFixture(p, 10 * c));
    Psf o = readPsfTiff(ome, {c, -1});  // OME DimensionOrder XYZCT: slices fastest
    REQUIRE(o.nz == 5);
    CHECK(holdsFixture(o, 10 * c));
  }
  for (int t = 0; t < 3; ++t) {
    Psf p = readPsfTiff(three, {-1, t});
    REQUIRE(p.nz == 5);
    CHECK(holdsFixture(p, 100 * t));
    for (int c = 0; c < 2; ++c) {
      std::string note;
      Psf q = readPsfTiff(both, {c, t}, &note);
      REQUIRE(q.nz == 5);
      CHECK(holdsFixture(q, 10.0f * c, 100.0f * t));
      CHECK_THAT(note,
                 Catch::EndsWith("; channel " + std::to_string(c) + " of 2, frame " + std::to_string(t) + " of 3"));
    }
  }
  // Channel 0 of a plain stack is the stack.
  CHECK(holdsFixture(readPsfTiff(kData + "imagej_nm.tif", {0, 0})));
}

TEST_CASE("psf.channel and psf.frame: scene keys, written back, and the CLI flags", "[psf][psf-files]") {
  Json j = parseJsonText(R"({"file": "h.tif", "channel": 1, "frame": 2})", "scene.json");
  PsfSpec s = parsePsfSpec(JsonNode(j, "scene.json", "psf"), "/scenes");
  CHECK(s.channel == 1);
  CHECK(s.frame == 2);
  Json back = psfSpecToJson(s, "/scenes");
  CHECK(back["channel"] == 1);
  CHECK(back["frame"] == 2);
  CHECK_FALSE(
      psfSpecToJson(parsePsfSpec(JsonNode(parseJsonText(R"({"file": "h.tif"})", "s.json"), "s.json", "psf"), "/scenes"),
                    "/scenes")
          .contains("channel"));
  Json bad = parseJsonText(R"({"file": "h.tif", "channel": -1})", "scene.json");
  CHECK_THROWS_WITH(parsePsfSpec(JsonNode(bad, "scene.json", "psf"), "/s"),
                    "scene.json: psf.channel: expected an integer from 0 to 65535, got -1");
  Json frac = parseJsonText(R"({"file": "h.tif", "frame": 0.5})", "scene.json");
  CHECK_THROWS_WITH(parsePsfSpec(JsonNode(frac, "scene.json", "psf"), "/s"),
                    "scene.json: psf.frame: expected an integer, got 0.5");

  test::TempDir dir;
  const std::string both = kData + "imagej_2channels_3frames.tif";
  auto r = test::runCli(
      "psf --psf '" + both + "' --psf-channel 1 --psf-frame 2 --normalize none -o '" + dir.file("p.tif") + "'", dir);
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  CHECK_THAT(r.err, Catch::Contains(both + ": voxel 0.065 x 0.065 x 0.1 um from ImageJ unit 'nm'; channel 1 of 2, "
                                           "frame 2 of 3\n"));
  CHECK(holdsFixture(readPsfTiff(dir.file("p.tif")), 10, 200));
  test::writeText(dir.file("f.csv"), "x_um,y_um,z_um,brightness\n0,0,0,10\n");
  r = test::runCli("render --fluorophores '" + dir.file("f.csv") + "' --psf '" + both +
                       "' --psf-frame 1 --width 16 --height 16 --pixel-um 0.065 --z 0 --no-noise -o '" +
                       dir.file("o.tif") + "'",
                   dir);
  CHECK(r.exitCode == 1);
  CHECK(r.err == "fluorosim-cli: " + both +
                     ": an ImageJ hyperstack of 2 channels x 5 slices x 3 frames: choose a channel with psf.channel (0 "
                     "to 1) or --psf-channel\n");
  r = test::runCli("render --fluorophores '" + dir.file("f.csv") + "' --psf '" + both +
                       "' --psf-frame 1 --psf-channel 0 --width 16 --height 16 --pixel-um 0.065 --z 0 --no-noise -o '" +
                       dir.file("o.tif") + "'",
                   dir);
  CHECK(r.exitCode == 0);
  r = test::runCli("render --fluorophores '" + dir.file("f.csv") + "' --psf '" + both + "' --psf-channel x -o '" +
                       dir.file("o.tif") + "'",
                   dir);
  CHECK(r.exitCode == 2);
  CHECK_THAT(r.err, Catch::Contains("--psf-channel: 'x' is not an integer from 0 to 65535"));
}

TEST_CASE("a PSF TIFF at the image's exact pitch is used as is: no resampling, the in-memory PSF's image",
          "[psf][psf-files]") {
  // The PSF in memory: the fixture stack at 65 x 65 x 100 nm, normalised as an import would.
  Psf mem;
  mem.resize(9, 9, 5, 0.065, 0.065, 0.1);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i) mem.at(i, j, k) = fixtureValue(i, j, k);
  test::TempDir dir;
  writePsfTiff(dir.file("ours.tif"), mem);  // our writer: a float resolution, as a rational
  normalizePsf(mem, "slice");
  Fluorophores f;
  f.push(0.01f, -0.02f, 0.03f, 10, -1);
  f.push(0.2f, 0.1f, -0.05f, 5, -1);
  ImageGeometry g;
  g.width = g.height = 12;
  g.pixelUm = 0.065;
  g.originXUm = g.originYUm = -6 * 0.065;
  auto render = [&](const Psf& psf, std::string& crop) {
    RenderRequest rq;
    rq.fluorophores = &f;
    rq.psf = &psf;
    rq.geometry = g;
    rq.focalZUm = {0.0};
    rq.threads = 1;
    auto engine = makeEngine("gather", "cpu");
    RenderResult res = engine->render(rq);
    crop = res.report.psfCrop;
    return res.stack.planes.at(0).pixels;
  };
  std::string memCrop;
  const auto expect = render(mem, memCrop);
  CHECK(memCrop.find("resampled") == std::string::npos);
  // 1 / float(1 / 0.065), the voxel read before: off by 3e-8 relative, within the 1e-6 that counts as
  // the pixel's pitch: not resampled, and through the pipeline (which sets the spacing to the pixel)
  // exactly the in-memory PSF's image.
  Psf before = mem;
  before.dxUm = before.dyUm = 1.0 / static_cast<float>(1.0 / 0.065);
  std::string beforeCrop;
  render(before, beforeCrop);
  CHECK(beforeCrop.find("resampled") == std::string::npos);
  RenderSettings gather;
  gather.algorithm = Algorithm::Gather;
  gather.threads = 1;
  const std::shared_ptr<const Fluorophores> fp(std::shared_ptr<const Fluorophores>(), &f);
  CHECK(Pipeline().expected(fp, std::make_shared<const Psf>(before), g, {0.0}, gather).stack->planes.at(0).pixels ==
        expect);
  // 1e-5 off is another pitch: resampled, and the report says so.
  Psf other = mem;
  other.dxUm = other.dyUm = 0.065 * (1 + 1e-5);
  std::string otherCrop;
  CHECK(render(other, otherCrop) != expect);
  CHECK(otherCrop.find("resampled laterally") != std::string::npos);
  for (const std::string& file : {dir.file("ours.tif"), kData + "imagej_micron.tif", kData + "imagej_nm.tif"}) {
    INFO(file);
    PsfSpec m;
    m.model = PsfModel::Measured;
    m.file = file;
    std::string report;
    Psf read = importMeasuredPsf(m, &report);
    CHECK(read.dxUm == 0.065);
    CHECK(read.dyUm == 0.065);
    std::string crop;
    auto got = render(read, crop);
    CHECK(crop.find("resampled") == std::string::npos);
    CHECK(got == expect);
  }
}
