// fluorosim-cli fit: the report's contract keys, the fitted scene, model choice, and bad data refused with one
// line each and nothing written.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "render/base/json_util.h"
#include "render/io/tiff_io.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;

namespace {

test::CliResult cli(const std::string& args, const test::TempDir& dir) {
  return test::runCli(args, dir, "cd '" + dir.file("") + "' &&");
}

std::string bead(double x, double radius = 0.3) {
  Json d = Json::parse(R"({"seed": 5, "image": {"width": 16, "height": 16, "pixel_um": 0.1},
    "focus": {"stack_um": [-0.4, 0.4, 0.4]},
    "psf": {"model": "gaussian", "na": 1.2, "wavelength_nm": 550, "ni": 1.33, "size": [21, 21, 15], "voxel_um": [0.1, 0.1, 0.1]},
    "camera": {"model": "ideal", "photons_per_fluorophore": 2, "background_photons": 4},
    "specimens": [{"geometry": {"type": "sphere", "radius_um": 0.3}, "position_um": [0, 0, 0],
                   "labeling": {"mode": "surface", "density_per_um2": 300}}]})");
  d["specimens"][0]["position_um"][0] = x;
  d["specimens"][0]["geometry"]["radius_um"] = radius;
  return d.dump();
}

}  // namespace

TEST_CASE("fit writes the fitted scene and the report's contract keys, and --compare adds model choice", "[fit][cli]") {
  test::TempDir dir;
  test::writeText(dir.file("truth.json"), bead(0.05));
  test::writeText(dir.file("start.json"), bead(-0.1));
  test::writeText(dir.file("other.json"), bead(-0.1, 0.5));
  auto r = cli("render truth.json --algorithm fourier -o data.tif", dir);
  REQUIRE(r.exitCode == 0);
  TiffVolume data = readTiff(dir.file("data.tif"));  // a rendered stack carries its planes
  CHECK(data.firstZUm == Approx(-0.4));
  CHECK(data.spacingZUm == Approx(0.4));
  r = cli("fit start.json --data data.tif --free 'specimens[0].position_um[0]' --bounds 'specimens[0].position_um[0]=-0.5:0.5' "
          "--algorithm fourier --compare other.json -o fitted.json --report report.json --residual res.tif",
          dir);
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  Json j = readJsonFile(dir.file("report.json"));
  for (const char* k : {"estimates", "standard_errors", "intervals_95", "covariance", "neg_log_likelihood", "converged",
                        "evaluations", "deviance", "deviance_dof", "model_choice"})
    CHECK(j.contains(k));
  const std::string key = "specimens[0].position_um[0]";
  double x = j["estimates"][key].get<double>(), se = j["standard_errors"][key].get<double>();
  CHECK(std::abs(x - 0.05) < 5 * se);
  CHECK(j["covariance"][0][0].get<double>() == Approx(se * se).epsilon(1e-9));
  Json fitted = readJsonFile(dir.file("fitted.json"));
  CHECK(fitted["specimens"][0]["position_um"][0].get<double>() == x);
  // The true radius (A) explains the data better than a 0.5 µm bead (B).
  CHECK(j["model_choice"]["likelihood_ratio"].get<double>() > 10);
  CHECK(j["model_choice"]["aic_a"].get<double>() < j["model_choice"]["aic_b"].get<double>());
  TiffVolume res = readTiff(dir.file("res.tif"));
  CHECK(res.depth == 3);
  CHECK(res.firstZUm == Approx(-0.4));
}

TEST_CASE("fit takes the data's planes from the TIFF that render wrote", "[fit][cli]") {
  // Data rendered at z = 0.2, 0.6, 1.0 (a --stack flag, not the scene's); the start scene has a single plane at 0.
  test::TempDir dir;
  Json truth = Json::parse(bead(0.05)), start = Json::parse(bead(-0.1));
  start["focus"] = Json{{"z_um", 0.0}};
  test::writeText(dir.file("truth.json"), truth.dump());
  test::writeText(dir.file("start.json"), start.dump());
  auto r = cli("render truth.json --stack 0.2:1.0:0.4 --algorithm fourier -o data.tif", dir);
  REQUIRE(r.exitCode == 0);
  CHECK(readTiff(dir.file("data.tif")).firstZUm == Approx(0.2));
  r = cli("fit start.json --data data.tif --free 'specimens[0].position_um[0]' --algorithm fourier --no-profile "
          "--bootstrap 3 --report report.json --residual res.tif",
          dir);
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  TiffVolume res = readTiff(dir.file("res.tif"));
  CHECK(res.depth == 3);
  CHECK(res.firstZUm == Approx(0.2));
  CHECK(res.spacingZUm == Approx(0.4));
  Json j = readJsonFile(dir.file("report.json"));
  const std::string key = "specimens[0].position_um[0]";
  CHECK(std::abs(j["estimates"][key].get<double>() - 0.05) < 5 * j["standard_errors"][key].get<double>());
  CHECK(j["bootstrap"]["replicates"].get<int>() == 3);
  CHECK(j["bootstrap"]["standard_errors"][key].get<double>() > 0);
}

TEST_CASE("fit refuses bad data with one line and writes nothing", "[fit][cli]") {
  test::TempDir dir;
  test::writeText(dir.file("s.json"), bead(0.0));
  test::writeText(dir.file("wide.json"), Json::parse(bead(0.0)).dump());
  Json wide = Json::parse(bead(0.0));
  wide["image"]["width"] = 20;
  test::writeText(dir.file("wide.json"), wide.dump());
  Json one = Json::parse(bead(0.0));
  one["focus"] = {{"z_um", 0}};
  test::writeText(dir.file("one.json"), one.dump());
  REQUIRE(cli("render wide.json --algorithm fourier -o wide.tif", dir).exitCode == 0);
  REQUIRE(cli("render one.json --algorithm fourier -o one.tif", dir).exitCode == 0);
  {
    ImageGeometry g;
    g.width = g.height = 16;
    g.pixelUm = 0.1;
    std::vector<Image> planes(3, Image(g));
    for (Image& im : planes)
      for (float& v : im.pixels) v = 4;
    planes[1].at(3, 5) = std::nanf("");
    writeImageTiff(dir.file("nan.tif"), planes, 0.4, TiffFormat::Float32);
    for (Image& im : planes)
      for (float& v : im.pixels) v = 0;
    writeImageTiff(dir.file("zero.tif"), planes, 0.4, TiffFormat::Float32);
  }
  const std::string tail = " --free 'specimens[0].position_um[0]' --algorithm fourier -o out.json --report rep.json";
  struct Case {
    std::string args, message;
  };
  for (const Case& c : {Case{"fit s.json --data wide.tif" + tail, "20x16 pixels, the scene's image is 16x16"},
                        Case{"fit s.json --data one.tif" + tail, "1 plane(s), but the focal planes are 3"},
                        Case{"fit s.json --data zero.tif" + tail, "every pixel is zero"},
                        Case{"fit s.json --data nan.tif" + tail, "pixel (3, 5) of plane 1 is not a finite number"},
                        Case{"fit s.json --data one.tif --z 0 --free 'specimens[0].labeling.mode' -o out.json",
                             "expected a number"},
                        Case{"fit s.json --data one.tif --z 0 --free 'specimens[3].position_um[0]' -o out.json",
                             "no element [3]"}}) {
    auto r = cli(c.args, dir);
    INFO(c.args << "\n" << r.err);
    CHECK(r.exitCode == 1);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(!test::fileExists(dir.file("out.json")));
    CHECK(!test::fileExists(dir.file("rep.json")));
  }
  CHECK(cli("fit s.json --data one.tif", dir).exitCode == 2);  // no --free
}
