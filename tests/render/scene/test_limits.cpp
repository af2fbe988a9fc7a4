// Resource limits through their real entry points: a scene's "limits" key, the --max-* flags of
// fluorosim-cli (render, sample, psf, batch) overriding it, the pipeline, and the scene writer.
// Messages are the ones docs/bad-inputs.md lists (tests/render/io/test_bad_inputs.cpp holds the table).
#include <catch2/catch.hpp>

#include <sys/resource.h>

#include <string>

#include "render/base/error.h"
#include "render/engine/engine.h"
#include "render/io/tiff_io.h"
#include "render/pipeline/pipeline.h"
#include "render/scene/scene.h"
#include "render/scene/scene_limits.h"
#include "render/scene/scene_write.h"
#include "sampling/geometry.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;
using namespace fluorosim::test;

namespace {

// A 64 x 64 scene with one small bead of 300 fluorophores; extra is appended inside the top-level object.
std::string sceneJson(const std::string& extra = "") {
  return R"({"seed": 1, "image": {"width": 64, "height": 64, "pixel_um": 0.1},
  "psf": {"model": "gaussian", "size": [9, 9, 3], "voxel_um": [0.1, 0.1, 0.2]},
  "specimens": [{"geometry": {"type": "sphere", "radius_um": 0.5, "resolution": 2},
                 "labeling": {"mode": "surface", "count": 300}}])" +
         extra + "}";
}

// Peak resident memory of this process so far, in bytes.
double peakRssBytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("a scene's limits key parses over the limits in force and the defaults stay", "[limits]") {
  TempDir d;
  Scene none = parseScene(parseJsonText(sceneJson(), "s.json"), "s.json", d.path);
  CHECK(none.limits == defaultResourceLimits());
  Scene s =
      parseScene(parseJsonText(sceneJson(R"(, "limits": {"max_fluorophores": 10, "max_psf_voxels": 500})"), "s.json"),
                 "s.json", d.path);
  CHECK(s.limits.maxFluorophores == 10);
  CHECK(s.limits.maxPsfVoxels == 500);
  CHECK(s.limits.maxTriangles == defaultResourceLimits().maxTriangles);
  // A scene parsed while other limits are in force takes them as its base.
  {
    ResourceLimits low = defaultResourceLimits();
    low.maxTriangles = 77;
    ScopedResourceLimits scope(low);
    CHECK(resourceLimits().maxTriangles == 77);
    Scene t =
        parseScene(parseJsonText(sceneJson(R"(, "limits": {"max_fluorophores": 10})"), "s.json"), "s.json", d.path);
    CHECK(t.limits.maxTriangles == 77);
    CHECK(t.limits.maxFluorophores == 10);
  }
  CHECK(resourceLimits() == defaultResourceLimits());  // the scope is gone
}

TEST_CASE("the scene writer keeps only limits that differ from the defaults, and reads back", "[limits]") {
  TempDir d;
  Scene plain = parseScene(parseJsonText(sceneJson(), "s.json"), "s.json", d.path);
  CHECK_FALSE(sceneToJson(plain).contains("limits"));
  Scene s = parseScene(
      parseJsonText(sceneJson(R"(, "limits": {"max_triangles": 1234, "max_image_stack_bytes": 99999})"), "s.json"),
      "s.json", d.path);
  Json j = sceneToJson(s);
  REQUIRE(j.contains("limits"));
  CHECK(j["limits"] == Json{{"max_triangles", 1234}, {"max_image_stack_bytes", 99999}});
  writeScene(d.file("w.json"), s);
  Scene back = loadScene(d.file("w.json"));
  CHECK(back.limits == s.limits);
}

TEST_CASE("the pipeline honours the scene's limits: fluorophores, image, measured PSF", "[limits]") {
  TempDir d;
  RenderSettings settings;
  settings.threads = 1;
  // A fresh pipeline each time: nothing memoised from an earlier file of the same name.
  auto runScene = [&](const std::string& file) { Pipeline().expected(loadScene(file), settings); };
  auto run = [&](const std::string& extra) {
    return messageOf([&] {
      writeText(d.file("s.json"), sceneJson(extra));
      runScene(d.file("s.json"));
    });
  };
  CHECK(run("") == "(no error)");
  CHECK(run(R"(, "limits": {"max_fluorophores": 10})") ==
        d.file("s.json") +
            ": specimens[0]: surface labeling: 300 fluorophores needs 5.9 KiB (limit 10 fluorophores; raise "
            "max_fluorophores)");
  CHECK(run(R"(, "limits": {"max_image_pixels": 4095})") ==
        d.file("s.json") +
            ": image: image of 64 x 64 pixels needs 16.0 KiB (limit 4095 pixels; raise max_image_pixels)");
  CHECK(run(R"(, "limits": {"max_psf_voxels": 200})") ==
        d.file("s.json") + ": psf.size: PSF of 9 x 9 x 3 voxels needs 972 B (limit 200 voxels; raise max_psf_voxels)");
  // A measured PSF is checked from its TIFF header on import, under the scene's limits.
  Psf p;
  p.resize(9, 9, 3, 0.1, 0.1, 0.2);
  for (size_t n = 0; n < p.data.size(); ++n) p.data[n] = 1.0f + static_cast<float>(n % 7);
  writePsfTiff(d.file("psf.tif"), p);
  std::string measured =
      R"({"seed": 1, "image": {"width": 16, "height": 16, "pixel_um": 0.1}, "psf": {"file": "psf.tif"},
    "specimens": [{"geometry": {"type": "sphere", "radius_um": 0.3, "resolution": 1}, "labeling": {"count": 5}}])";
  writeText(d.file("m.json"), measured + "}");
  CHECK(messageOf([&] { runScene(d.file("m.json")); }) == "(no error)");
  writeText(d.file("m.json"), measured + R"(, "limits": {"max_psf_voxels": 200}})");
  CHECK(messageOf([&] { runScene(d.file("m.json")); }) ==
        d.file("psf.tif") + ": page 0: PSF of 9 x 9 x 3 voxels needs 972 B (limit 200 voxels; raise max_psf_voxels)");
  CHECK(resourceLimits() == defaultResourceLimits());
}

TEST_CASE("huge header counts and densities fail before allocating", "[limits]") {
  TempDir d;
  double before = peakRssBytes();
  // A PLY header claiming 3e9 faces (about 100 GiB of mesh) in a 200-byte file.
  writeText(d.file("big.ply"),
            "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 3000000000\nproperty list uchar int vertex_indices\nend_header\n");
  CHECK_THROWS_WITH(loadMesh(d.file("big.ply")), Catch::Contains("mesh of 3000000000 triangles needs 100.6 GiB"));
  // A labeling density asking for 3e12 fluorophores (56 TiB).
  writeText(d.file("s.json"), R"({"specimens": [{"geometry": {"type": "sphere", "radius_um": 0.5, "resolution": 2},
    "labeling": {"density_per_um2": 1e12}}]})");
  CHECK_THROWS_WITH(sampleScene(loadScene(d.file("s.json"))),
                    Catch::Contains("3082462148809 fluorophores needs 56.1 TiB"));
  // Neither grew the process's peak memory by anything like what they asked for (1 GiB is a loose bound).
  CHECK(peakRssBytes() - before < 1024.0 * 1024 * 1024);
}

TEST_CASE("fluorosim-cli --max-* flags override the scene's limits and name the key", "[limits]") {
  TempDir d;
  writeText(d.file("s.json"), sceneJson());
  std::string s = "'" + d.file("s.json") + "'";
  auto r = runCli("render " + s + " --max-image-pixels 100 -o '" + d.file("o.tif") + "'", d);
  CHECK(r.exitCode == 1);
  CHECK(r.err == "fluorosim-cli: " + d.file("s.json") +
                     ": image: image of 64 x 64 pixels needs 16.0 KiB (limit 100 pixels; raise max_image_pixels)\n");
  CHECK_FALSE(fileExists(d.file("o.tif")));

  // The scene's key limits; a flag raises it again.
  writeText(d.file("k.json"), sceneJson(R"(, "limits": {"max_fluorophores": 10})"));
  std::string k = "'" + d.file("k.json") + "'";
  r = runCli("sample " + k + " -o '" + d.file("f.csv") + "'", d);
  CHECK(r.exitCode == 1);
  CHECK(r.err == "fluorosim-cli: " + d.file("k.json") +
                     ": specimens[0]: surface labeling: 300 fluorophores needs 5.9 KiB (limit 10 fluorophores; raise "
                     "max_fluorophores)\n");
  r = runCli("sample " + k + " --max-fluorophores 1000 -o '" + d.file("f.csv") + "'", d);
  INFO(r.err);
  CHECK(r.exitCode == 0);
  r = runCli("render " + k + " --max-fluorophores=1000 --no-noise -o '" + d.file("k.tif") + "'", d);
  CHECK(r.exitCode == 0);

  // --fluorophores CSV under a flag.
  r = runCli(
      "render " + s + " --fluorophores '" + d.file("f.csv") + "' --max-fluorophores 299 -o '" + d.file("c.tif") + "'",
      d);
  CHECK(r.exitCode == 1);
  CHECK(r.err == "fluorosim-cli: " + d.file("f.csv") +
                     ": line 301: 300 fluorophores needs 5.9 KiB (limit 299 fluorophores; raise max_fluorophores)\n");

  // psf verb: a flag-only PSF and one from the scene.
  r = runCli("psf --model gaussian --size 33,33,9 --max-psf-voxels 1000 -o '" + d.file("p.tif") + "'", d);
  CHECK(r.exitCode == 1);
  CHECK(
      r.err ==
      "fluorosim-cli: psf.size: PSF of 33 x 33 x 9 voxels needs 38.3 KiB (limit 1000 voxels; raise max_psf_voxels)\n");
  r = runCli("psf " + s + " --max-psf-voxels 242 -o '" + d.file("p.tif") + "'", d);
  CHECK(r.exitCode == 1);
  CHECK_THAT(r.err, Catch::Contains("PSF of 9 x 9 x 3 voxels needs 972 B (limit 242 voxels"));
  r = runCli("psf " + s + " --max-psf-voxels 243 -o '" + d.file("p.tif") + "'", d);
  CHECK(r.exitCode == 0);

  // Bad values are usage errors naming the flag; every verb lists the flags in --help.
  r = runCli("render " + s + " --max-triangles 0 -o '" + d.file("o.tif") + "'", d);
  CHECK(r.exitCode == 2);
  CHECK_THAT(r.err,
             Catch::StartsWith("fluorosim-cli: --max-triangles: '0' is not an integer from 1 to 9223372036854775807"));
  for (const char* verb : {"render", "sample", "psf", "batch"}) {
    r = runCli(std::string(verb) + " --help", d);
    INFO(verb);
    CHECK(r.exitCode == 0);
    for (const char* flag : {"--max-triangles N", "--max-fluorophores N", "--max-image-pixels N", "--max-psf-voxels N",
                             "--max-stack-planes N", "--max-image-stack-bytes N"})
      CHECK_THAT(r.out, Catch::Contains(flag));
  }
}

TEST_CASE("fluorosim-cli batch applies --max-* flags to every item's scene", "[limits]") {
  TempDir d;
  writeText(d.file("s.json"), sceneJson());
  writeText(d.file("m.json"),
            R"({"scene": "s.json", "sweep": {"seeds": [1, 2]}, "algorithm": "reference", "backend": "cpu"})");
  auto r = runCli(
      "batch '" + d.file("m.json") + "' --max-stack-planes 1 --max-image-stack-bytes 16383 -o '" + d.file("out") + "'",
      d);
  CHECK(r.exitCode == 1);
  CHECK(r.err == "fluorosim-cli: " + d.file("s.json") +
                     ": focus: stack of 1 planes of 64 x 64 pixels needs 16.0 KiB (limit 16383 bytes; raise "
                     "max_image_stack_bytes)\n");
  r = runCli("batch '" + d.file("m.json") + "' --max-stack-planes 1 -o '" + d.file("out") + "'", d);
  INFO(r.err);
  CHECK(r.exitCode == 0);
}
