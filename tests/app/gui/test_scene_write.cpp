// render/scene_write: a Scene written back to JSON parses to the same Scene.
#include <catch2/catch.hpp>

#include "render/scene/scene_write.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;

TEST_CASE("scene_write: every key round-trips through parseScene", "[appstate]") {
  Json j = Json::parse(R"({
    "seed": 12345678901,
    "image": {"width": 100, "height": 60, "pixel_um": 0.0731, "origin_um": [-1.25, 3.5]},
    "focus": {"stack_um": [-0.5, 0.7, 0.3]},
    "psf": {"model": "gaussian", "na": 1.1, "wavelength_nm": 610, "ni": 1.33, "size": [31, 29, 17],
            "voxel_um": [0.07, 0.08, 0.15], "normalize": "peak"},
    "specimens": [
      {"name": "s0", "geometry": {"type": "sphere", "radius_um": 0.8, "resolution": 2},
       "position_um": [0.1, -0.2, 0.3], "rotation_deg": [10, 20, 30], "scale": [1.5, 0.5, 2],
       "labeling": {"mode": "surface", "density_per_um2": 321.5}, "brightness": 2.5},
      {"geometry": {"type": "sphere", "radius_um": 0.4},
       "labeling": {"mode": "volume", "count": 77, "exact_count": true}},
      {"geometry": {"type": "sphere", "radius_um": 0.4}, "scale": 3,
       "labeling": {"mode": "volume", "density_per_um3": 12.5}}
    ],
    "camera": {"model": "gaussian", "gaussian_sigma": 2.5, "gaussian_mean": 10, "frame": 4}
  })");
  Scene a = parseScene(j, "in.json", "/base");
  Json written = sceneToJson(a);
  Scene b = parseScene(written, "out.json", "/base");
  CHECK(b.seed == a.seed);
  CHECK(b.image.width == 100);
  CHECK(b.image.height == 60);
  CHECK(b.image.pixelUm == a.image.pixelUm);
  CHECK(b.image.originXUm == -1.25);
  CHECK(b.image.originYUm == 3.5);
  CHECK(b.isStack);
  CHECK(b.focusZUm == a.focusZUm);
  CHECK(b.stackStepUm == a.stackStepUm);
  CHECK(b.psf.model == a.psf.model);
  CHECK(b.psf.na == a.psf.na);
  CHECK(b.psf.wavelengthNm == a.psf.wavelengthNm);
  CHECK(b.psf.ni == a.psf.ni);
  CHECK(b.psf.size == a.psf.size);
  CHECK(b.psf.voxelUm == a.psf.voxelUm);
  CHECK(b.psf.normalize == "peak");
  REQUIRE(b.specimens.size() == 3);
  for (size_t s = 0; s < 3; ++s) {
    CHECK(b.specimens[s].name == a.specimens[s].name);
    CHECK(b.specimens[s].geometry.params == a.specimens[s].geometry.params);  // as given
    CHECK(b.specimens[s].transform.translationUm == a.specimens[s].transform.translationUm);
    CHECK(b.specimens[s].transform.rotationDeg == a.specimens[s].transform.rotationDeg);
    CHECK(b.specimens[s].transform.scale == a.specimens[s].transform.scale);
    CHECK(b.specimens[s].labeling.mode == a.specimens[s].labeling.mode);
    CHECK(b.specimens[s].labeling.amount == a.specimens[s].labeling.amount);
    CHECK(b.specimens[s].labeling.value == a.specimens[s].labeling.value);
    CHECK(b.specimens[s].labeling.exactCount == a.specimens[s].labeling.exactCount);
    CHECK(b.specimens[s].brightness == a.specimens[s].brightness);
  }
  CHECK(b.camera.model == CameraModel::Gaussian);
  CHECK(b.camera.gaussianSigma == 2.5);
  CHECK(b.camera.gaussianMean == 10);
  CHECK(b.camera.frame == 4);
  // Writing the re-read scene gives the same JSON (a fixed point).
  CHECK(sceneToJson(b) == written);
  // The same fluorophores come out.
  CHECK(sampleScene(b).x == sampleScene(a).x);
}

TEST_CASE("scene_write: a single plane, a PSF file and writeScene", "[appstate]") {
  test::TempDir dir;
  Json j = Json::parse(R"({"focus": {"z_um": 0.25}, "psf": {"file": "psf.tif", "voxel_um": [0.1, 0.1, 0.2]}})");
  Scene a = parseScene(j, dir.file("s.json"), dir.path);
  Json w = sceneToJson(a);
  CHECK(w["psf"]["file"] == "psf.tif");  // relative again
  CHECK(w["focus"] == Json{{"z_um", 0.25}});
  writeScene(dir.file("w.json"), a);
  Scene b = loadScene(dir.file("w.json"));
  CHECK(b.psf.file == a.psf.file);
  CHECK(b.psf.voxelUm == a.psf.voxelUm);
  CHECK(b.focusZUm == std::vector<double>{0.25});
  CHECK_FALSE(b.isStack);
}

TEST_CASE("scene_write: Gibson-Lanni optics, camera presets overridden, expectation labeling", "[appstate]") {
  Json j = Json::parse(R"({
    "psf": {"model": "gibson-lanni", "na": 1.3, "wavelength_nm": 580, "ni": 1.518, "ni0": 1.515, "ns": 1.33,
            "ng": 1.52, "ng0": 1.515, "tg_um": 171, "tg0_um": 170, "ti0_um": 140, "depth_um": 4,
            "size": [21, 21, 9], "voxel_um": [0.1, 0.1, 0.25]},
    "specimens": [{"geometry": {"type": "sphere", "radius_um": 0.5},
                   "labeling": {"mode": "surface", "density_per_um2": 50, "expectation": true, "spacing_um": 0.05}}],
    "camera": {"model": "emccd", "qe": 0.8, "em_gain": 150, "read_noise_e": 40, "background_photons": 3,
               "photons_per_fluorophore": 200, "frame": 2}
  })");
  Scene a = parseScene(j, "in.json", ".");
  Scene b = parseScene(sceneToJson(a), "out.json", ".");
  CHECK(b.psf.model == PsfModel::GibsonLanni);
  CHECK(b.psf.ns == a.psf.ns);
  CHECK(b.psf.ng == a.psf.ng);
  CHECK(b.psf.tgUm == a.psf.tgUm);
  CHECK(b.psf.ti0Um == a.psf.ti0Um);
  CHECK(b.psf.depthUm == a.psf.depthUm);
  CHECK(b.camera.model == CameraModel::Emccd);
  CHECK(b.camera.qe == a.camera.qe);
  CHECK(b.camera.emGain == a.camera.emGain);
  CHECK(b.camera.readNoiseE == a.camera.readNoiseE);
  CHECK(b.camera.gainEPerAdu == a.camera.gainEPerAdu);
  CHECK(b.camera.bits == a.camera.bits);
  CHECK(b.camera.units == a.camera.units);
  CHECK(b.camera.backgroundPhotons == 3);
  CHECK(b.camera.photonsPerFluorophore == 200);
  CHECK(b.specimens[0].labeling.expectation);
  CHECK(b.specimens[0].labeling.spacingUm == a.specimens[0].labeling.spacingUm);
}
