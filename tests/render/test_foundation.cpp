// The foundation's render pieces: PSF lookups, the reference engine's totals,
// TIFF round trips and atomic writes.
#include <catch2/catch.hpp>

#include <cmath>

#include "render/base/error.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"
#include "render/io/atomic_file.h"
#include "render/io/tiff_io.h"
#include "render/psf/psf_model.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;

namespace {
Psf rampPsf() {
  Psf p;
  p.resize(5, 4, 3, 0.1, 0.2, 0.5);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) p.at(i, j, k) = static_cast<float>(1 + i + 10 * j + 100 * k);
  return p;
}
}  // namespace

TEST_CASE("PSF lookup is trilinear inside the grid and zero outside", "[foundation]") {
  Psf p = rampPsf();  // centre (2, 1.5, 1)
  // Voxel centres: offset (i - cx)·dx.
  CHECK(p.sample(0, -0.5 * 0.2, 0) == Approx(1 + 2 + 10 * 1 + 100));
  // A linear function is reproduced exactly between voxels.
  double ox = 0.137, oy = 0.05, oz = -0.3;
  double u = ox / 0.1 + 2, v = oy / 0.2 + 1.5, w = oz / 0.5 + 1;
  CHECK(p.sample(ox, oy, oz) == Approx(1 + u + 10 * v + 100 * w).epsilon(1e-12));
  // The last voxel on each axis is inside; just beyond it is zero.
  CHECK(p.sample(2 * 0.1, 1.5 * 0.2, 0.5) == Approx(1 + 4 + 30 + 200));
  CHECK(p.sample(2 * 0.1 + 1e-9, 0, 0) == 0.0);
  CHECK(p.sample(0, 0, -0.5 - 1e-9) == 0.0);
  CHECK(p.sample(std::nan(""), 0, 0) == 0.0);
}

TEST_CASE("The Gaussian PSF's in-focus slice sums to 1 and its width follows NA", "[foundation]") {
  PsfSpec s;
  s.size = {65, 65, 11};
  Psf p = makeGaussianPsf(s);
  CHECK(p.sliceSum(5) == Approx(1.0).epsilon(1e-6));
  // Lateral second moment of the in-focus slice ≈ sigma² + dx²/12 (voxel averaging).
  double sigma = std::sqrt(2.0) / (2 * M_PI / 0.52 * 1.4), m2 = 0;
  for (int j = 0; j < 65; ++j)
    for (int i = 0; i < 65; ++i) m2 += p.at(i, j, 5) * std::pow((i - 32) * 0.065, 2);
  CHECK(m2 == Approx(sigma * sigma + 0.065 * 0.065 / 12).epsilon(0.01));
}

TEST_CASE("Reference: total intensity equals brightness times the interpolated slice sum", "[foundation]") {
  PsfSpec s;
  s.size = {31, 31, 9};
  s.voxelUm = {0.1, 0.1, 0.2};
  Psf psf = makeGaussianPsf(s);
  Fluorophores f;
  f.push(0.013f, -0.021f, 0.07f, 2.5f, 0);
  f.push(-0.3f, 0.44f, -0.5f, 1.0f, 0);
  RenderRequest rq;
  rq.fluorophores = &f;
  rq.psf = &psf;
  rq.geometry = ImageGeometry::centred(64, 64, 0.1);  // PSF grid fits well inside
  rq.focalZUm = {0.1};
  auto res = makeEngine("reference", "cpu")->render(rq);
  double total = 0;
  for (float v : res.stack.planes[0].pixels) total += v;
  double expect = 0;
  for (size_t n = 0; n < f.size(); ++n) {
    double w = (0.1 - f.z[n]) / 0.2 + psf.cz;
    int k0 = static_cast<int>(std::floor(w));
    double t = w - k0;
    expect += f.brightness[n] * ((1 - t) * psf.sliceSum(k0) + t * psf.sliceSum(k0 + 1));
  }
  CHECK(total == Approx(expect).epsilon(1e-6));
  CHECK(res.report.engine == "reference/cpu");
}

TEST_CASE("Reference: one emitter at a pixel centre reproduces the PSF slice", "[foundation]") {
  PsfSpec s;
  s.size = {9, 9, 3};
  s.voxelUm = {0.125, 0.125, 0.25};  // binary-exact spacings: offsets land exactly on voxels
  Psf psf = makeGaussianPsf(s);
  Fluorophores f;
  f.push(0.0625f, 0.0625f, 0.0f, 1.0f, 0);  // centre of pixel (10, 10) of a 20x20, 0.125 µm image
  RenderRequest rq{&f, &psf, ImageGeometry::centred(20, 20, 0.125), {0.25}, 1};
  auto img = makeEngine("reference", "cpu")->render(rq).stack.planes[0];
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      int pi = i - 10 + 4, pj = j - 10 + 4;
      double expect = (pi >= 0 && pi < 9 && pj >= 0 && pj < 9) ? psf.at(pi, pj, 2) : 0.0;
      CHECK(img.at(i, j) == Approx(expect).margin(1e-7));
    }
}

TEST_CASE("Reference rejects NaN coordinates and renders zero fluorophores as black", "[foundation]") {
  PsfSpec s;
  s.size = {9, 9, 3};
  Psf psf = makeGaussianPsf(s);
  Fluorophores none;
  RenderRequest rq{&none, &psf, ImageGeometry::centred(8, 8, 0.065), {0.0}, 0};
  auto img = makeEngine("reference", "cpu")->render(rq).stack.planes[0];
  for (float v : img.pixels) CHECK(v == 0.0f);
  Fluorophores bad;
  bad.push(0, std::nanf(""), 0, 1, 0);
  rq.fluorophores = &bad;
  CHECK_THROWS_WITH(makeEngine("reference", "cpu")->render(rq), Catch::Contains("fluorophore 0"));
  CHECK_THROWS_WITH(makeEngine("splat", "nonsense"), Catch::Contains("unknown backend"));
}

TEST_CASE("TIFF round trip keeps data, voxel size and the ImageJ metadata", "[foundation]") {
  test::TempDir dir;
  Psf p = rampPsf();
  writePsfTiff(dir.file("psf.tif"), p);
  Psf q = readPsfTiff(dir.file("psf.tif"));
  CHECK(q.nx == 5);
  CHECK(q.ny == 4);
  CHECK(q.nz == 3);
  CHECK(q.dxUm == Approx(0.1).epsilon(1e-6));
  CHECK(q.dyUm == Approx(0.2).epsilon(1e-6));
  CHECK(q.dzUm == Approx(0.5));
  CHECK(q.data == p.data);
  TiffVolume v = readTiff(dir.file("psf.tif"));
  CHECK_THAT(v.description, Catch::Contains("ImageJ=") && Catch::Contains("images=3") && Catch::Contains("slices=3") &&
                                Catch::Contains("spacing=0.5") && Catch::Contains("unit=micron"));
  // uint16 keeps values to 1/65535 of the maximum through the recorded scale.
  writeTiff(dir.file("p16.tif"), v, TiffFormat::UInt16);
  TiffVolume w = readTiff(dir.file("p16.tif"));
  for (size_t n = 0; n < v.data.size(); ++n) CHECK(w.data[n] == Approx(v.data[n]).margin(235.0 / 65535));
}

TEST_CASE("A failed write leaves the old file untouched and no temporary file", "[foundation]") {
  test::TempDir dir;
  std::string path = dir.file("out.txt");
  writeFileAtomically(path, "good");
  CHECK_THROWS(writeAtomically(path, [](const std::string& tmp) {
    test::writeText(tmp, "half");
    throw Error("disk full (simulated)");
  }));
  CHECK(test::readText(path) == "good");
  CHECK(std::system(("test $(ls -A '" + dir.path + "' | wc -l) -eq 1").c_str()) == 0);
  CHECK_THROWS_WITH(writeFileAtomically("/nonexistent-dir/x.tif", "x"), Catch::Contains("/nonexistent-dir/x.tif"));
  CHECK_THROWS_WITH(readTiff(dir.file("out.txt")), Catch::Contains("out.txt"));
  // An existing folder (or device) as the output is refused, never renamed over.
  CHECK_THROWS_WITH(writeFileAtomically(dir.path, "x"), Catch::Contains("exists and is not a regular file"));
  CHECK(std::system(("test -d '" + dir.path + "'").c_str()) == 0);
}
