// PSF files and specs: TIFF round trip, measured-PSF options and errors, the disk cache, scene keys, CLI flags.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>

#include "render/base/error.h"
#include "render/io/tiff_io.h"
#include "render/psf/psf_cache.h"
#include "render/psf/psf_measured.h"
#include "render/psf/psf_model.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;

namespace {

PsfSpec smallGl() {
  PsfSpec s = defaultPsfSpec();
  s.size = {15, 13, 5};
  s.voxelUm = {0.07, 0.07, 0.2};
  s.ns = 1.33;
  s.depthUm = 1;
  return s;
}

PsfSpec parse(const std::string& text) {
  Json j = parseJsonText(text, "scene.json");
  return parsePsfSpec(JsonNode(j, "scene.json", "psf"), "/scenes");
}

std::string parseError(const std::string& text) {
  try {
    parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A synthetic bead stack: a blob at voxel (6, 4, 3) on a constant background of 10.
Psf beadStack() {
  Psf p;
  p.resize(11, 9, 7, 0.1, 0.1, 0.3);
  for (int k = 0; k < 7; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 11; ++i)
        p.at(i, j, k) = 10.0f + 100.0f * std::exp(-0.5f * ((i - 6) * (i - 6) + (j - 4) * (j - 4) + (k - 3) * (k - 3)));
  return p;
}

}  // namespace

TEST_CASE("PSF TIFF round trip keeps the data and the voxel size", "[psf]") {
  test::TempDir dir;
  Psf p = generatePsf(smallGl());
  writePsfTiff(dir.file("psf.tif"), p);
  PsfSpec m;
  m.model = PsfModel::Measured;
  m.file = dir.file("psf.tif");
  m.normalize = "none";
  Psf q = importMeasuredPsf(m);
  REQUIRE(q.nx == 15);
  REQUIRE(q.ny == 13);
  REQUIRE(q.nz == 5);
  CHECK(q.dxUm == Approx(0.07).epsilon(1e-6));  // TIFF resolution is a float rational
  CHECK(q.dyUm == Approx(0.07).epsilon(1e-6));
  CHECK(q.dzUm == Approx(0.2).epsilon(1e-9));
  CHECK(q.data == p.data);
  CHECK(q.cx == p.cx);
  CHECK(q.cz == p.cz);
}

TEST_CASE("measured PSF: background, centring, normalisation and clear errors", "[psf]") {
  PsfSpec m;
  m.model = PsfModel::Measured;
  m.background = "edge";
  m.center = "peak";
  m.normalize = "peak";
  Psf p = beadStack();
  processMeasuredPsf(p, m, "bead.tif");
  CHECK(p.cx == 6);
  CHECK(p.cy == 4);
  CHECK(p.cz == 3);
  CHECK(p.at(0, 0, 0) == Approx(0).margin(1e-3));  // the background of 10 is gone
  CHECK(p.at(6, 4, 3) == Approx(1));
  Psf c = beadStack();
  m.center = "centroid";
  m.normalize = "slice";
  processMeasuredPsf(c, m, "bead.tif");
  CHECK(c.cx == Approx(6).margin(1e-3));
  CHECK(c.cy == Approx(4).margin(1e-3));
  CHECK(c.cz == Approx(3).margin(1e-3));
  CHECK(c.sliceSum(3) == Approx(1).epsilon(1e-5));
  Psf v = beadStack();
  m.background = "value";
  m.backgroundValue = 10;
  m.center = "none";
  processMeasuredPsf(v, m, "bead.tif");
  CHECK(v.cx == 5);
  CHECK(v.at(0, 0, 0) == 0);

  PsfSpec plain;
  plain.model = PsfModel::Measured;
  Psf flat;
  flat.resize(4, 4, 1, 0.1, 0.1, 0.1);
  flat.data.assign(16, 1.0f);
  CHECK_THROWS_WITH(processMeasuredPsf(flat, plain, "one.tif"),
                    Catch::Contains("one.tif") && Catch::Contains("not a z stack"));
  Psf noVoxel = beadStack();
  noVoxel.dzUm = 0;
  CHECK_THROWS_WITH(processMeasuredPsf(noVoxel, plain, "b.tif"),
                    Catch::Contains("b.tif") && Catch::Contains("voxel size"));
  PsfSpec given = plain;
  given.voxelGiven = true;
  given.voxelUm = {0.1, 0.1, 0.2};
  Psf fixed = beadStack();
  fixed.dzUm = 0;
  processMeasuredPsf(fixed, given, "b.tif");
  CHECK(fixed.dzUm == 0.2);
  Psf zeros = beadStack();
  zeros.data.assign(zeros.data.size(), 0.0f);
  CHECK_THROWS_WITH(processMeasuredPsf(zeros, plain, "z.tif"),
                    Catch::Contains("z.tif") && Catch::Contains("all voxels are zero"));
  Psf constant = beadStack();
  constant.data.assign(constant.data.size(), 10.0f);
  PsfSpec edge = plain;
  edge.background = "edge";
  CHECK_THROWS_WITH(processMeasuredPsf(constant, edge, "c.tif"), Catch::Contains("after subtracting the background"));
  test::TempDir dir;
  test::writeText(dir.file("not.tif"), "not a tiff");
  PsfSpec bad = plain;
  bad.file = dir.file("not.tif");
  CHECK_THROWS_WITH(importMeasuredPsf(bad), Catch::Contains("not.tif"));
}

TEST_CASE("PSF disk cache: keyed by every parameter, corrupt entries regenerated", "[psf]") {
  test::TempDir dir;
  PsfSpec s = smallGl();
  bool hit = true;
  Psf a = cachedPsf(s, dir.path, &hit);
  CHECK_FALSE(hit);
  std::string path = psfCachePath(s, dir.path);
  REQUIRE(test::fileExists(path));
  Psf b = cachedPsf(s, dir.path, &hit);
  CHECK(hit);
  CHECK(b.data == a.data);
  CHECK(b.dzUm == a.dzUm);
  for (auto change : {+[](PsfSpec& x) { x.depthUm = 1.5; }, +[](PsfSpec& x) { x.tg0Um = 171; },
                      +[](PsfSpec& x) { x.voxelUm[2] = 0.25; }, +[](PsfSpec& x) { x.normalize = "peak"; },
                      +[](PsfSpec& x) { x.model = PsfModel::BornWolf; }}) {
    PsfSpec t = s;
    change(t);
    CHECK(psfCacheKey(t) != psfCacheKey(s));
    CHECK(psfCachePath(t, dir.path) != path);
  }
  // Flip one data byte: the checksum rejects it and the entry is regenerated and rewritten.
  std::string bytes = test::readText(path);
  bytes[bytes.size() - 20] ^= 0x5a;
  test::writeText(path, bytes);
  Psf c = cachedPsf(s, dir.path, &hit);
  CHECK_FALSE(hit);
  CHECK(c.data == a.data);
  cachedPsf(s, dir.path, &hit);
  CHECK(hit);
  test::writeText(path, bytes.substr(0, 100));  // truncated
  CHECK(cachedPsf(s, dir.path, &hit).data == a.data);
  CHECK_FALSE(hit);
  // An unwritable folder is not an error.
  CHECK(cachedPsf(s, "/proc/fluorosim-no-such-dir", &hit).data == a.data);
}

TEST_CASE("PSF cache folder follows FLUOROSIM_CACHE_DIR, XDG_CACHE_HOME, HOME", "[psf]") {
  std::string saved = std::getenv("FLUOROSIM_CACHE_DIR") ? std::getenv("FLUOROSIM_CACHE_DIR") : "";
  bool had = std::getenv("FLUOROSIM_CACHE_DIR") != nullptr;
  setenv("FLUOROSIM_CACHE_DIR", "/tmp/x-cache", 1);
  CHECK(psfCacheDir() == "/tmp/x-cache");
  setenv("FLUOROSIM_CACHE_DIR", "off", 1);
  CHECK(psfCacheDir() == "");
  unsetenv("FLUOROSIM_CACHE_DIR");
  if (std::getenv("XDG_CACHE_HOME") && *std::getenv("XDG_CACHE_HOME"))
    CHECK(psfCacheDir() == std::string(std::getenv("XDG_CACHE_HOME")) + "/fluorosim");
  else if (std::getenv("HOME"))
    CHECK(psfCacheDir() == std::string(std::getenv("HOME")) + "/.cache/fluorosim");
  if (had) setenv("FLUOROSIM_CACHE_DIR", saved.c_str(), 1);
}

TEST_CASE("scene psf keys: every Gibson-Lanni parameter, confocal sub-models, key-path errors", "[psf]") {
  PsfSpec s = parse(R"({"model": "gibson-lanni", "na": 1.3, "wavelength_nm": 600, "ni": 1.518, "ni0": 1.515,
      "ns": 1.33, "ng": 1.52, "ng0": 1.515, "tg_um": 175, "tg0_um": 170, "ti0_um": 140, "depth_um": 4,
      "size": [9, 11, 5], "voxel_um": [0.1, 0.1, 0.2], "normalize": "peak"})");
  CHECK(s.model == PsfModel::GibsonLanni);
  CHECK(s.na == 1.3);
  CHECK(s.wavelengthNm == 600);
  CHECK(s.ni == 1.518);
  CHECK(s.ni0 == 1.515);
  CHECK(s.ns == 1.33);
  CHECK(s.ng == 1.52);
  CHECK(s.ng0 == 1.515);
  CHECK(s.tgUm == 175);
  CHECK(s.tg0Um == 170);
  CHECK(s.ti0Um == 140);
  CHECK(s.depthUm == 4);
  CHECK(s.size == std::array<int, 3>{9, 11, 5});
  CHECK(s.normalize == "peak");
  PsfSpec w = parse(R"({"model": "gibson-lanni", "ni": 1.33, "na": 1.2})");
  CHECK(w.ni0 == 1.33);  // design immersion and sample follow ni unless given
  CHECK(w.ns == 1.33);
  PsfSpec c = parse(R"({"model": "confocal", "na": 1.4, "pinhole_au": 0.5, "excitation_nm": 561,
      "emission": {"model": "born-wolf", "wavelength_nm": 600}})");
  CHECK(c.pinholeAu == 0.5);
  CHECK(confocalEmissionSpec(c).model == PsfModel::BornWolf);
  CHECK(confocalEmissionSpec(c).wavelengthNm == 600);
  CHECK(confocalExcitationSpec(c).model == PsfModel::BornWolf);
  CHECK(confocalExcitationSpec(c).wavelengthNm == 561);
  PsfSpec f = parse(R"({"model": "confocal", "ns": 1.33, "depth_um": 2})");
  CHECK(confocalEmissionSpec(f).model == PsfModel::GibsonLanni);
  CHECK(confocalExcitationSpec(f).depthUm == 2);
  CHECK(confocalExcitationSpec(f).wavelengthNm == 488);
  PsfSpec g = parse(R"({"model": "confocal", "excitation": {"model": "gaussian", "wavelength_nm": 640}})");
  CHECK(confocalExcitationSpec(g).model == PsfModel::Gaussian);
  CHECK(confocalExcitationSpec(g).wavelengthNm == 640);
  PsfSpec m = parse(R"({"file": "bead.tif", "background": "edge", "center": "centroid", "normalize": "none"})");
  CHECK(m.file == "/scenes/bead.tif");
  CHECK(m.background == "edge");
  CHECK(m.center == "centroid");
  PsfSpec mv = parse(R"({"file": "/abs/bead.tif", "background": 12.5})");
  CHECK(mv.file == "/abs/bead.tif");
  CHECK(mv.background == "value");
  CHECK(mv.backgroundValue == 12.5);

  CHECK_THAT(parseError(R"({"model": "gaussian", "ns": 1.33})"),
             Catch::Contains("psf.ns") && Catch::Contains("gibson-lanni"));
  CHECK_THAT(parseError(R"({"model": "gibson-lanni", "pinhole_au": 1})"), Catch::Contains("psf.pinhole_au"));
  CHECK_THAT(parseError(R"({"model": "gibson-lanni", "na": 1.6})"),
             Catch::Contains("psf.na") && Catch::Contains("below"));
  CHECK_THAT(parseError(R"({"model": "airy"})"), Catch::Contains("psf.model"));
  CHECK_THAT(parseError(R"({"model": "gibson-lanni", "depth_um": -1})"), Catch::Contains("psf.depth_um"));
  CHECK_THAT(parseError(R"({"model": "confocal", "emission": {"model": "born-wolf", "ns": 1.33}})"),
             Catch::Contains("psf.emission.ns"));
  CHECK_THAT(parseError(R"({"model": "confocal", "excitation_nm": 488, "excitation": {"wavelength_nm": 488}})"),
             Catch::Contains("psf.excitation.wavelength_nm"));
  CHECK_THAT(parseError(R"({"model": "confocal", "emission": {"na": 1.6}})"), Catch::Contains("psf.emission.na"));
  CHECK_THAT(parseError(R"({"file": "a.tif", "center": "middle"})"), Catch::Contains("psf.center"));
  CHECK_THAT(parseError(R"({"model": "gibson-lanni", "tg_um": 200, "ng": 1.3})"), Catch::Contains("psf.ng"));
  for (PsfModel m : generatedPsfModels()) CHECK(parsePsfModel(psfModelName(m)) == m);
  CHECK_THROWS_WITH(parsePsfModel("airy"), "unknown PSF model 'airy' (gaussian, born-wolf, gibson-lanni, confocal, vectorial)");
}

TEST_CASE("fluorosim-cli psf takes the model flags and writes the same PSF", "[psf]") {
  test::TempDir dir;
  auto r = test::runCli(
      "psf --model gibson-lanni --na 1.4 --wavelength-nm 520 --ni 1.515 --ns 1.33 --depth-um 2 "
      "--size 17,15,7 --voxel-um 0.05,0.05,0.1 -o '" +
          dir.file("psf.tif") + "'",
      dir, "FLUOROSIM_CACHE_DIR=off");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  PsfSpec s = defaultPsfSpec();
  s.ns = 1.33;
  s.depthUm = 2;
  s.size = {17, 15, 7};
  s.voxelUm = {0.05, 0.05, 0.1};
  Psf expect = generatePsf(s), got = readPsfTiff(dir.file("psf.tif"));
  CHECK(got.dzUm == Approx(0.1).epsilon(1e-9));
  CHECK(got.data == expect.data);
  auto c = test::runCli(
      "psf --model confocal --emission-model gaussian --pinhole-au 0.5 --excitation-nm 488 --size 9,9,3 "
      "-o '" +
          dir.file("c.tif") + "'",
      dir, "FLUOROSIM_CACHE_DIR=off");
  CHECK(c.exitCode == 0);
  auto m = test::runCli(
      "psf --psf '" + dir.file("psf.tif") + "' --psf-center peak --normalize peak -o '" + dir.file("m.tif") + "'", dir);
  CHECK(m.exitCode == 0);
  auto bad = test::runCli("psf --model gibson-lanni --ng 1.2 --tg-um 100 -o '" + dir.file("x.tif") + "'", dir);
  CHECK(bad.exitCode == 2);
  CHECK_THAT(bad.err, Catch::Contains("--ng"));
  auto badModel = test::runCli("psf --model airy -o '" + dir.file("x.tif") + "'", dir);
  CHECK(badModel.exitCode == 2);
  CHECK_THAT(badModel.err, Catch::Contains("born-wolf"));
}
