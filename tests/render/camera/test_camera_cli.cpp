// The camera through fluorosim-cli: scene key, flags overriding it, pure noise fields.
// Statistical checks at 5 standard errors (false-failure rate 5.7e-7 per check).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "render/io/tiff_io.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;
using namespace fluorosim::test;

namespace {

struct Stats {
  double mean = 0, var = 0, n = 0;
};

Stats stats(const float* x, size_t n) {
  Stats s;
  s.n = static_cast<double>(n);
  for (size_t i = 0; i < n; ++i) s.mean += x[i];
  s.mean /= s.n;
  for (size_t i = 0; i < n; ++i) s.var += (x[i] - s.mean) * (x[i] - s.mean);
  s.var /= s.n - 1;
  return s;
}

const char* kEmptyScene = R"({"seed": 3, "image": {"width": 256, "height": 128, "pixel_um": 0.1}, "specimens": [],
  "focus": {"stack_um": [0, 1, 1]},
  "camera": {"model": "scmos", "background_photons": 20}})";

}  // namespace

TEST_CASE("CLI: an empty scene with background_photons renders a pure noise field", "[camera]") {
  TempDir dir;
  writeText(dir.file("empty.json"), kEmptyScene);
  CliResult r = runCli("render '" + dir.file("empty.json") + "' -o '" + dir.file("n.tif") + "'", dir);
  REQUIRE(r.exitCode == 0);
  TiffVolume v = readTiff(dir.file("n.tif"));
  REQUIRE(v.depth == 2);
  const size_t n = static_cast<size_t>(v.width) * v.height;
  // sCMOS preset: mean 20·0.82/0.46 + 100 ADU, variance (20·0.82 + 1.6²)/0.46² + 1/12.
  const double mean = 20 * 0.82 / 0.46 + 100, var = (20 * 0.82 + 1.6 * 1.6) / (0.46 * 0.46) + 1.0 / 12;
  for (int k = 0; k < 2; ++k) {
    Stats s = stats(v.data.data() + k * n, n);
    CHECK(std::fabs(s.mean - mean) < 5 * std::sqrt(var / s.n));
    CHECK(s.var == Approx(var).epsilon(5 * std::sqrt(2.0 / s.n) * 1.2));  // Gaussian-like: se ≈ var·sqrt(2/n)
    for (size_t i = 0; i < n; ++i)
      if (v.data[k * n + i] != std::floor(v.data[k * n + i])) FAIL("non-integer ADU at " << i);
  }
  // The two planes are different frames.
  size_t same = 0;
  for (size_t i = 0; i < n; ++i) same += v.data[i] == v.data[n + i];
  CHECK(same < n / 4);  // equal ADU by chance: about 1/(sqrt(4π)·8.9) ≈ 3 %
}

TEST_CASE("CLI: camera flags override the scene's camera", "[camera]") {
  TempDir dir;
  writeText(dir.file("empty.json"), kEmptyScene);
  const std::string scene = "'" + dir.file("empty.json") + "'";
  CliResult r = runCli("render " + scene +
                           " --z 0 --camera emccd --background-photons 5 --em-gain 100 --units electrons"
                           " --read-noise-e 0 --qe 0.5 --frame 7 -o '" + dir.file("e.tif") + "'",
                       dir);
  REQUIRE(r.exitCode == 0);
  TiffVolume v = readTiff(dir.file("e.tif"));
  REQUIRE(v.depth == 1);
  Stats s = stats(v.data.data(), v.data.size());
  // Mean g·qe·B = 250 electrons, variance 2·g²·qe·B = 50000.
  CHECK(std::fabs(s.mean - 250) < 5 * std::sqrt(50000 / s.n));
  CHECK(s.var == Approx(50000).epsilon(0.06));  // 5 se of a variance with kurtosis 3 + 6/μ = 5.4 at n = 32768

  // Photons: the noise-free expectation, scaled.
  r = runCli("render " + scene + " --z 0 --units photons --photons-per-fluorophore 10 --background-photons 2.5 -o '" +
                 dir.file("p.tif") + "'",
             dir);
  REQUIRE(r.exitCode == 0);
  v = readTiff(dir.file("p.tif"));
  CHECK(stats(v.data.data(), v.data.size()).mean == 2.5);
  CHECK(stats(v.data.data(), v.data.size()).var == 0);

  // Gaussian flags on the paper's model.
  r = runCli("render " + scene + " --z 0 --camera gaussian --background-photons 0 --gaussian-sigma 2 --gaussian-mean 7 -o '" +
                 dir.file("g.tif") + "'",
             dir);
  REQUIRE(r.exitCode == 0);
  v = readTiff(dir.file("g.tif"));
  s = stats(v.data.data(), v.data.size());
  CHECK(std::fabs(s.mean - 7) < 5 * std::sqrt(4 / s.n));
  CHECK(s.var == Approx(4).epsilon(5 * std::sqrt(2.0 / s.n)));

  // Bad values are usage errors naming the flag.
  for (const char* bad : {"--camera film", "--qe 1.5", "--em-gain 0.5", "--bits 33", "--units volts",
                          "--gain-e-per-adu 0", "--background-photons -1", "--read-noise-e x"}) {
    INFO(bad);
    r = runCli("render " + scene + " " + bad + " -o '" + dir.file("x.tif") + "'", dir);
    CHECK(r.exitCode == 2);
    CHECK(r.err.find(std::string(bad).substr(0, std::string(bad).find(' '))) != std::string::npos);
  }
  // A bad scene camera key names its path.
  writeText(dir.file("bad.json"), R"({"camera": {"model": "scmos", "bits": 64}})");
  r = runCli("render '" + dir.file("bad.json") + "' -o '" + dir.file("x.tif") + "'", dir);
  CHECK(r.exitCode == 1);
  CHECK(r.err.find("camera.bits") != std::string::npos);
}

TEST_CASE("CLI: --format tiff16 keeps a 16-bit camera's ADU counts and other images are rescaled", "[camera]") {
  TempDir dir;
  writeText(dir.file("empty.json"), kEmptyScene);
  const std::string scene = "'" + dir.file("empty.json") + "'";
  REQUIRE(runCli("render " + scene + " -o '" + dir.file("f.tif") + "'", dir).exitCode == 0);
  REQUIRE(runCli("render " + scene + " --format tiff16 -o '" + dir.file("u.tif") + "'", dir).exitCode == 0);
  TiffVolume f = readTiff(dir.file("f.tif")), u = readTiff(dir.file("u.tif"));
  CHECK(u.scale == 1);
  CHECK(u.description.find("fluorosim_scale=1\n") != std::string::npos);
  REQUIRE(u.data.size() == f.data.size());
  CHECK(u.data == f.data);  // the counts themselves, bit for bit
  // Electrons are not counts: rescaled so the maximum is 65535.
  REQUIRE(runCli("render " + scene + " --units electrons --format tiff16 -o '" + dir.file("e.tif") + "'", dir).exitCode == 0);
  TiffVolume e = readTiff(dir.file("e.tif"));
  CHECK(e.scale != 1);
}
