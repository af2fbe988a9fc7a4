// The pixel-integrated image model (docs/conventions.md): `reference` against images computed here
// independently (the analytic pixel integral of the Gaussian model, and the analytic Airy pattern
// integrated over each pixel by a 16 x 16 Gauss-Legendre rule of this file), at random sub-pixel
// positions and depths, for 30-200 nm pixels; then every CPU engine against `reference`.
#include <math.h>  // ::j1

#include <catch2/catch.hpp>
#include <array>
#include <cmath>
#include <random>

#include "render/engine/factory.h"
#include "render/psf/psf_field.h"
#include "render/psf/psf_scalar.h"
#include "tests/render/engine/engine_cases.h"
#include "tests/render/pixel_cases.h"

using namespace fluorosim;

namespace {
constexpr double kPi = 3.14159265358979323846;

PsfSpec modelSpec(PsfModel m) {
  PsfSpec s = defaultPsfSpec();
  s.model = m;
  return s;
}

using pixel_test::randomEmitters;

RenderResult renderWith(const std::string& algorithm, const Fluorophores& f, const PsfField& field,
                        const ImageGeometry& g, std::vector<double> planes) {
  return makeEngine(algorithm, "cpu")->render(pixel_test::pixelRequest(f, field, g, std::move(planes)));
}

double relL2(const Image& a, const std::vector<double>& b) {
  double num = 0, den = 0;
  for (size_t i = 0; i < b.size(); ++i) num += (a.pixels[i] - b[i]) * (a.pixels[i] - b[i]), den += b[i] * b[i];
  return std::sqrt(num / den);
}
}  // namespace

TEST_CASE("pixel-integrated reference: the Gaussian model's analytic pixel integrals", "[pixel-integrated]") {
  PsfSpec s = modelSpec(PsfModel::Gaussian);
  GaussianSigmas gs = widefieldGaussianSigmas(s.na, s.wavelengthNm, s.ni);
  for (double p : {0.03, 0.065, 0.1, 0.16, 0.2}) {
    ImageGeometry g = ImageGeometry::centred(24, 24, p);
    Fluorophores f = randomEmitters(40, 0.35 * 24 * p, 0.4, 7);
    auto field = PsfField::make(s, -0.6, 0.6, 0, 2);
    RenderResult r = renderWith("reference", f, *field, g, {0.1});
    std::vector<double> expect(g.pixelCount(), 0.0);
    const double q = gs.lateralUm * std::sqrt(2.0);
    for (size_t n = 0; n < f.size(); ++n) {
      double w = 0.1 - f.z[n], az = std::exp(-w * w / (2 * gs.axialUm * gs.axialUm));
      for (int j = 0; j < g.height; ++j)
        for (int i = 0; i < g.width; ++i) {
          double u = g.pixelCentreX(i) - f.x[n], v = g.pixelCentreY(j) - f.y[n];
          double bx = 0.5 * (std::erf((u + p / 2) / q) - std::erf((u - p / 2) / q));
          double by = 0.5 * (std::erf((v + p / 2) / q) - std::erf((v - p / 2) / q));
          expect[static_cast<size_t>(j) * g.width + i] += f.brightness[n] * az * bx * by;
        }
    }
    INFO("pixel " << p);
    CHECK(relL2(r.stack.planes[0], expect) < 2e-6);
  }
}

TEST_CASE("pixel-integrated reference: Born-Wolf in focus is the Airy pattern integrated over each pixel",
          "[pixel-integrated]") {
  PsfSpec s = modelSpec(PsfModel::BornWolf);
  const double kna = 2 * kPi / (s.wavelengthNm * 1e-3) * s.na, norm = kna * kna / (4 * kPi);
  std::vector<double> gx(16), gw(16);
  gaussLegendre(16, gx, gw);
  for (double p : {0.065, 0.16}) {
    ImageGeometry g = ImageGeometry::centred(20, 20, p);
    Fluorophores f = randomEmitters(12, 0.3 * 20 * p, 0, 11);
    for (size_t n = 0; n < f.size(); ++n) f.z[n] = 0;
    auto field = PsfField::make(s, 0, 0, 0, 2);
    RenderResult r = renderWith("reference", f, *field, g, {0.0});
    std::vector<double> expect(g.pixelCount(), 0.0);
    for (size_t n = 0; n < f.size(); ++n)
      for (int j = 0; j < g.height; ++j)
        for (int i = 0; i < g.width; ++i) {
          double sum = 0;
          for (int b = 0; b < 16; ++b)
            for (int a = 0; a < 16; ++a) {
              double x = g.pixelCentreX(i) + 0.5 * p * gx[a] - f.x[n], y = g.pixelCentreY(j) + 0.5 * p * gx[b] - f.y[n];
              double v = kna * std::hypot(x, y), airy = v < 1e-12 ? 1.0 : std::pow(2 * ::j1(v) / v, 2);
              sum += gw[a] * gw[b] * airy;
            }
          expect[static_cast<size_t>(j) * g.width + i] += f.brightness[n] * norm * sum * p * p / 4;
        }
    INFO("pixel " << p);
    CHECK(relL2(r.stack.planes[0], expect) < 1e-5);
  }
}

TEST_CASE("pixel-integrated gather, splat and fourier match reference at random sub-pixel positions and depths", "[pixel-integrated]") {
  for (PsfModel m : {PsfModel::GibsonLanni, PsfModel::Gaussian}) {
    PsfSpec s = modelSpec(m);
    for (double p : {0.03, 0.065, 0.1, 0.16, 0.2}) {
      const int n = static_cast<int>(std::lround(2.4 / p));
      ImageGeometry g = ImageGeometry::centred(n, n, p);
      Fluorophores f = randomEmitters(60, 0.35 * n * p, 0.5, 3);
      // The field spans exactly the offsets in use, so emitters reach its first and last nodes.
      auto field = PsfField::make(s, 0.0 - 0.5, 0.237 + 0.5, 0, 2);
      RenderResult ref = renderWith("reference", f, *field, g, {0.0, 0.237});
      for (const char* alg : {"fourier", "gather", "splat"}) {
        RenderResult fast = renderWith(alg, f, *field, g, {0.0, 0.237});
        for (size_t q = 0; q < 2; ++q) {
          std::vector<double> r(ref.stack.planes[q].pixels.begin(), ref.stack.planes[q].pixels.end());
          double e = relL2(fast.stack.planes[q], r);
          INFO(alg << " " << psfModelName(m) << " pixel " << p << " plane " << q << ": " << e << " " << fast.report.notes);
          CHECK(e < 1e-5);
        }
      }
    }
  }
}

TEST_CASE("pixel-integrated engines give the same image for 1 and 3 threads", "[pixel-integrated]") {
  PsfSpec s = modelSpec(PsfModel::GibsonLanni);
  ImageGeometry g = ImageGeometry::centred(40, 36, 0.065);
  Fluorophores f = randomEmitters(300, 1.0, 0.4, 5);
  auto field = PsfField::make(s, -0.5, 0.5, 0, 2);
  for (const char* alg : {"reference", "gather", "splat", "fourier"}) {
    RenderRequest rq;
    rq.fluorophores = &f;
    rq.imageModel = ImageModel::PixelIntegrated;
    rq.field = field.get();
    rq.geometry = g;
    rq.focalZUm = {0.05};
    rq.threads = 1;
    RenderResult one = makeEngine(alg, "cpu")->render(rq);
    rq.threads = 3;
    RenderResult three = makeEngine(alg, "cpu")->render(rq);
    INFO(alg);
    CHECK(one.stack.planes[0].pixels == three.stack.planes[0].pixels);
  }
}

TEST_CASE("pixel-integrated engines keep nothing of a field that is gone", "[pixel-integrated]") {
  // The engines' caches are keyed by the field's content: an equal field made after the first is freed
  // (the pipeline's memo cleared between renders) hits them, and must find nothing that pointed into it.
  PsfSpec s = modelSpec(PsfModel::GibsonLanni);
  ImageGeometry g = ImageGeometry::centred(24, 24, 0.1);
  Fluorophores f = randomEmitters(40, 0.8, 0.3, 9);
  for (const char* alg : {"gather", "splat", "fourier"}) {
    auto engine = makeEngine(alg, "cpu");
    std::vector<float> first;
    for (int round = 0; round < 2; ++round) {
      auto field = PsfField::make(s, -0.4, 0.4, 0, 2);
      RenderRequest rq;
      rq.fluorophores = &f;
      rq.imageModel = ImageModel::PixelIntegrated;
      rq.field = field.get();
      rq.geometry = g;
      rq.focalZUm = {0.0};
      std::vector<float> img = engine->render(rq).stack.planes[0].pixels;
      if (round == 0) first = img;
      else CHECK(img == first);
    }
  }
}

TEST_CASE("pixel-integrated fourier: no wrap-around for a compact cluster, emitters outside the image or far away",
          "[pixel-integrated]") {
  // The NUFFT grid is periodic and sized from the emitters and the output window together: a small cluster in
  // the middle (the grid is then smallest), emitters just outside the image whose light reaches in, and one far
  // outside (never spread), each against reference.
  PsfSpec s = defaultPsfSpec();
  auto field = PsfField::make(s, -0.3, 0.3, 0, 2);
  ImageGeometry g = ImageGeometry::centred(160, 96, 0.065);  // 10.4 x 6.2 um, smaller than twice the reach
  const double reach = field->reachUm();
  struct Layout {
    const char* what;
    std::vector<std::array<double, 2>> at;
  };
  std::vector<Layout> layouts = {
      {"cluster", {{0.0, 0.0}, {0.2, 0.1}, {-0.15, 0.05}}},
      {"left edge", {{-5.5, 0.0}, {-5.2 - 0.3 * reach, 0.4}, {3.0, -1.0}}},
      {"corner and far away", {{5.0, 2.9}, {5.2 + 0.5 * reach, 3.1 + 0.5 * reach}, {60.0, -40.0}, {-1.0, 0.5}}},
  };
  for (const Layout& l : layouts) {
    Fluorophores f;
    for (size_t n = 0; n < l.at.size(); ++n)
      f.push(static_cast<float>(l.at[n][0]), static_cast<float>(l.at[n][1]), static_cast<float>(0.1 * n - 0.1), 1.0f, 0);
    RenderResult ref = renderWith("reference", f, *field, g, {0.0});
    RenderResult fast = renderWith("fourier", f, *field, g, {0.0});
    std::vector<double> r(ref.stack.planes[0].pixels.begin(), ref.stack.planes[0].pixels.end());
    double e = relL2(fast.stack.planes[0], r);
    INFO(l.what << ": " << e << " " << fast.report.notes);
    CHECK(e < 1e-5);
  }
}
