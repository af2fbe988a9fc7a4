// fluorosim-cli plan: the report's contract keys, the evidence map, --parameter, and its errors.
#include <catch2/catch.hpp>

#include <cmath>

#include "render/base/json_util.h"
#include "render/io/tiff_io.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;

// Runs the CLI inside the temporary folder (the scenes' relative names in its messages).
test::CliResult cli(const std::string& args, const test::TempDir& dir) {
  return test::runCli(args, dir, "cd '" + dir.file("") + "' &&");
}

namespace {

std::string beads(double x2, const char* camera = "scmos") {
  Json s = Json::parse(R"({"seed": 4, "image": {"width": 20, "height": 20, "pixel_um": 0.08},
    "psf": {"model": "gaussian", "na": 1.3, "wavelength_nm": 550, "size": [21, 21, 7], "voxel_um": [0.08, 0.08, 0.2]}})");
  s["camera"] = {{"model", camera}, {"photons_per_fluorophore", 0.5}, {"background_photons", 3}};
  s["specimens"] = Json::array();
  for (double x : {-0.2, x2})
    s["specimens"].push_back({{"geometry", {{"type", "sphere"}, {"radius_um", 0.05}}},
                              {"position_um", {x, 0, 0}},
                              {"labeling", {{"mode", "surface"}, {"density_per_um2", 400}}}});
  return s.dump();
}

}  // namespace

TEST_CASE("plan writes the report's contract keys and the evidence map", "[plan][cli]") {
  test::TempDir dir;
  test::writeText(dir.file("a.json"), beads(0.2));
  test::writeText(dir.file("b.json"), beads(0.26));
  auto r = cli("plan a.json b.json --stack -0.3:0.3:0.3 --frames 4 --photons-sweep 0.05:5:5 --samplings 4 "
                  "--algorithm fourier --backend cpu -o report.json --map map.tif",
                  dir);
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  Json j = readJsonFile(dir.file("report.json"));
  for (const char* k : {"kl_a_b", "kl_b_a", "error_probability", "photons_per_fluorophore_for_target", "target",
                        "photons_sweep", "with_labeling_noise"})
    CHECK(j.contains(k));
  for (const char* k : {"image", "stack", "frames"}) CHECK(j["error_probability"].contains(k));
  // More observation, fewer errors: one image ≥ the stack ≥ four frames of it.
  CHECK(j["error_probability"]["image"].get<double>() >= j["error_probability"]["stack"].get<double>());
  CHECK(j["error_probability"]["stack"].get<double>() > j["error_probability"]["frames"].get<double>());
  CHECK(j["observation"] == "frames");
  CHECK(j["target"].get<double>() == 0.95);
  REQUIRE(j["photons_sweep"].size() == 5);
  CHECK(j["photons_sweep"][0]["photons_per_fluorophore"].get<double>() == Approx(0.05));
  CHECK(j["photons_sweep"][4]["photons_per_fluorophore"].get<double>() == Approx(5));
  CHECK(j["photons_sweep"][2]["photons_per_fluorophore"].get<double>() == Approx(0.5));  // log-spaced
  const Json& lab = j["with_labeling_noise"];
  for (const char* k : {"error_probability", "photons_per_fluorophore_for_target", "photons_sweep", "target"})
    CHECK(lab.contains(k));
  TiffVolume map = readTiff(dir.file("map.tif"));
  CHECK(map.depth == 3);
  double sum = 0;
  for (float v : map.data) sum += v;
  CHECK(sum > 0);
}

TEST_CASE("plan --parameter reports the Fisher information and the Cramér-Rao bound", "[plan][cli]") {
  test::TempDir dir;
  test::writeText(dir.file("a.json"), beads(0.2, "ideal"));
  auto r = cli("plan a.json --parameter 'specimens[1].position_um[0]' --algorithm fourier --backend cpu", dir);
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  Json j = Json::parse(r.out);
  CHECK(j["parameter"] == "specimens[1].position_um[0]");
  CHECK(j["value"].get<double>() == 0.2);
  CHECK(j["crlb_sd"].get<double>() == Approx(1 / std::sqrt(j["fisher_information"].get<double>())));
  CHECK(j["crlb_sd"].get<double>() > 0);
  CHECK(j["camera"].get<std::string>().find("Poisson") != std::string::npos);
}

TEST_CASE("plan's errors name the key or flag", "[plan][cli]") {
  test::TempDir dir;
  test::writeText(dir.file("a.json"), beads(0.2));
  test::writeText(dir.file("b.json"), beads(0.2, "emccd"));
  auto r = cli("plan a.json b.json", dir);
  CHECK(r.exitCode == 1);
  CHECK(r.err.find("camera.model differs") != std::string::npos);
  r = cli("plan a.json", dir);
  CHECK(r.exitCode == 2);
  r = cli("plan a.json a.json --photons-sweep 5:1:3", dir);
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--photons-sweep") != std::string::npos);
  r = cli("plan a.json a.json --target 1.5", dir);
  CHECK(r.exitCode == 2);
  r = cli("plan a.json --parameter 'camera.qe'", dir);
  CHECK(r.exitCode == 1);
  CHECK(r.err.find("a.json: camera.qe: not in the scene") != std::string::npos);
}
