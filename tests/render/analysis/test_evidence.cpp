// The evidence of render/analysis/evidence.h against independent computations: closed-form divergences,
// an exact enumeration of the likelihood-ratio test over every possible record of a few pixels, and
// Monte Carlo — images drawn by the camera itself (applyCamera), classified by the likelihood-ratio
// test, the empirical error rate against the predicted one.
//
// Each Monte Carlo check allows 3.9 binomial standard errors (two-sided 1e-4 per check); with the ten
// checks here a correct implementation fails for new seeds with probability under 1e-3.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <vector>

#include "render/analysis/evidence.h"
#include "render/camera/camera.h"

using namespace fluorosim;

namespace {

constexpr double kZ = 3.9;

ImageGeometry grid(int n, double pixelUm = 0.1) {
  ImageGeometry g;
  g.width = g.height = n;
  g.pixelUm = pixelUm;
  g.originXUm = g.originYUm = -0.5 * n * pixelUm;
  return g;
}

// Expected photons of Gaussian spots (sigma in µm) of the given photons at x positions (µm), on a background.
Image spots(const ImageGeometry& g, const std::vector<double>& xs, double photonsEach, double sigmaUm, double bg) {
  Image im(g);
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      double x = g.originXUm + (i + 0.5) * g.pixelUm, y = g.originYUm + (j + 0.5) * g.pixelUm, v = bg;
      for (double x0 : xs)
        v += photonsEach * g.pixelUm * g.pixelUm / (2 * M_PI * sigmaUm * sigmaUm) *
             std::exp(-((x - x0) * (x - x0) + y * y) / (2 * sigmaUm * sigmaUm));
      im.at(i, j) = static_cast<float>(v);
    }
  return im;
}

// A 2 × 2 image of the given expected photons.
Image fourPixels(std::vector<float> v) {
  Image im(grid(2));
  im.pixels = std::move(v);
  return im;
}

CameraSpec preset(CameraModel m) {
  CameraSpec c;
  applyCameraPreset(c, m);
  return c;
}

// The empirical error rate of the test over n records of each hypothesis drawn by the camera.
double monteCarloError(const PairEvidence& ev, const CameraSpec& camera, const Image& a, const Image& b, int n,
                       uint64_t seed) {
  CameraSpec c = camera;
  c.photonsPerFluorophore = 1;  // the images are expected photons already
  c.backgroundPhotons = 0;
  int wrong = 0;
  for (int r = 0; r < n; ++r)
    for (int h = 0; h < 2; ++h) {
      Image x = h == 0 ? a : b;
      c.frame = static_cast<uint32_t>(2 * r + h);
      applyCamera(x, c, seed, 1);
      double l = ev.logLikelihoodRatio({x}, {0});
      if ((h == 0 && l < 0) || (h == 1 && l > 0)) ++wrong;
    }
  return wrong / (2.0 * n);
}

}  // namespace

TEST_CASE("Poisson divergences are the closed forms, pixel by pixel", "[plan][evidence]") {
  Image a = fourPixels({3, 10, 0.5f, 7}), b = fourPixels({4, 10, 1.5f, 2});
  CameraLikelihood cam(CameraSpec{});
  PairEvidence ev(cam, {a}, {b});
  double kab = 0, kba = 0;
  for (int i = 0; i < 4; ++i) {
    double x = a.pixels[i], y = b.pixels[i];
    kab += x * std::log(x / y) - x + y;
    kba += y * std::log(y / x) - y + x;
  }
  CHECK(ev.klAB(0) == Approx(kab).epsilon(1e-9));
  CHECK(ev.klBA(0) == Approx(kba).epsilon(1e-9));
  CHECK(ev.activePixels() == 3);  // the equal pixel carries nothing
  CHECK(ev.klMapAB(0).pixels[1] == 0.0f);
}

TEST_CASE("Equal-variance Gaussian records: the saddle point is exact", "[plan][evidence]") {
  // The paper's camera: Λ is Gaussian, and the error probability is Φ(−d/2), d² = Σ Δ² / σ².
  CameraSpec c = preset(CameraModel::Gaussian);
  c.gaussianSigma = 3;
  ImageGeometry g = grid(16);
  Image a = spots(g, {0.0}, 150, 0.12, 5), b = spots(g, {0.05}, 150, 0.12, 5);
  CameraLikelihood cam(c);
  PairEvidence ev(cam, {a}, {b});
  double d2 = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) d2 += std::pow((a.pixels[i] - b.pixels[i]) / 3.0, 2);
  double expected = 0.5 * std::erfc(std::sqrt(d2) / 2 / std::sqrt(2.0));
  CHECK(ev.errorProbability({0}, 1).total() == Approx(expected).epsilon(1e-6));
  CHECK(ev.klAB(0) == Approx(d2 / 2).epsilon(1e-6));
  // N frames multiply the divergence: d² → N d².
  double e4 = 0.5 * std::erfc(std::sqrt(4 * d2) / 2 / std::sqrt(2.0));
  CHECK(ev.errorProbability({0}, 4).total() == Approx(e4).epsilon(1e-6));
}

TEST_CASE("The error probability against an exact enumeration of every record", "[plan][evidence]") {
  // Four Poisson pixels with a few photons: every record (n1..n4 < 40) enumerated, its likelihood ratio
  // computed, the optimal test's errors summed exactly.
  Image a = fourPixels({2.0f, 5.0f, 1.0f, 3.0f}), b = fourPixels({3.5f, 3.0f, 2.0f, 3.2f});
  CameraLikelihood cam(CameraSpec{});
  PairEvidence ev(cam, {a}, {b});
  auto pois = [](double m, int n) { return std::exp(n * std::log(m) - m - std::lgamma(n + 1.0)); };
  double errA = 0, errB = 0;
  const int N = 40;
  for (int n0 = 0; n0 < N; ++n0)
    for (int n1 = 0; n1 < N; ++n1)
      for (int n2 = 0; n2 < N; ++n2)
        for (int n3 = 0; n3 < N; ++n3) {
          int n[4] = {n0, n1, n2, n3};
          double pa = 1, pb = 1;
          for (int i = 0; i < 4; ++i) {
            pa *= pois(a.pixels[i], n[i]);
            pb *= pois(b.pixels[i], n[i]);
          }
          if (pa < pb) errA += pa;
          else if (pa > pb) errB += pb;
          else errA += 0.5 * pa, errB += 0.5 * pb;
        }
  double exact = 0.5 * (errA + errB);
  PairEvidence::Errors e = ev.errorProbability({0}, 1);
  INFO("exact " << exact << ", saddle point " << e.total() << ", normal " << ev.gaussianErrorProbability({0}, 1));
  // Four pixels of a few counts are the saddle point's hardest case (a lattice statistic): 0.03% here.
  CHECK(e.total() == Approx(exact).epsilon(0.005));
  // Chernoff's bound holds: P_err ≤ ½ exp(−C).
  CHECK(exact <= 0.5 * std::exp(-e.chernoff) + 1e-12);
}

TEST_CASE("One emitter or two 100 nm apart: predicted and simulated error rates agree", "[plan][evidence]") {
  // Equal total light, so only the shape tells them apart; three cameras.
  ImageGeometry g = grid(20, 0.065);
  struct Case {
    CameraModel model;
    double photons, bg;
  };
  std::vector<Case> cases = {{CameraModel::Ideal, 300, 4}, {CameraModel::Scmos, 360, 3}, {CameraModel::Emccd, 500, 3}};
  uint64_t seed = 5;
  for (const Case& k : cases) {
    Image a = spots(g, {0.0}, k.photons, 0.09, k.bg), b = spots(g, {-0.05, 0.05}, 0.5 * k.photons, 0.09, k.bg);
    CameraSpec c = preset(k.model);
    CameraLikelihood cam(c);
    PairEvidence ev(cam, {a}, {b});
    double pred = ev.errorProbability({0}, 1).total();
    const int n = 2000;
    double emp = monteCarloError(ev, c, a, b, n, seed++);
    double se = std::sqrt(pred * (1 - pred) / (2.0 * n));
    INFO(cameraModelName(k.model) << ": predicted " << pred << ", simulated " << emp << ", normal approximation "
                                  << ev.gaussianErrorProbability({0}, 1));
    CHECK(pred > 0.03);
    CHECK(pred < 0.4);
    CHECK(std::abs(emp - pred) < kZ * se);
  }
}

TEST_CASE("Data from other expected images: the error of the same test", "[plan][evidence]") {
  // The test of A's and B's expectations applied to records of a third image C (a random sampling in the
  // planner): P(Λ < 0) predicted against simulation.
  ImageGeometry g = grid(16, 0.065);
  Image a = spots(g, {0.0}, 300, 0.09, 2), b = spots(g, {0.04}, 300, 0.09, 2), c = spots(g, {0.015}, 280, 0.09, 2);
  CameraSpec cs = preset(CameraModel::Scmos);
  CameraLikelihood cam(cs);
  PairEvidence ev(cam, {a}, {b});
  double pred = ev.wrongCall({c}, true, {0}, 1);
  CameraSpec k = cs;
  k.photonsPerFluorophore = 1;
  int wrong = 0;
  const int n = 3000;
  for (int r = 0; r < n; ++r) {
    Image x = c;
    k.frame = static_cast<uint32_t>(r);
    applyCamera(x, k, 77, 1);
    if (ev.logLikelihoodRatio({x}, {0}) < 0) ++wrong;
  }
  double emp = wrong / static_cast<double>(n), se = std::sqrt(pred * (1 - pred) / n);
  INFO("predicted " << pred << ", simulated " << emp);
  CHECK(pred > 0.1);
  CHECK(std::abs(emp - pred) < kZ * se);
  // With C = A it is the A half of the optimal test's error.
  CHECK(ev.wrongCall({a}, true, {0}, 1) == Approx(ev.errorProbability({0}, 1).a).epsilon(1e-6));
  CHECK(ev.wrongCall({b}, false, {0}, 1) == Approx(ev.errorProbability({0}, 1).b).epsilon(1e-6));
}

TEST_CASE("Images that barely differ: the error is one half, on every camera", "[plan][evidence]") {
  // KL about 1e-12: the saddle-point formula's two terms cancel to rounding; the result must still be ½.
  ImageGeometry g = grid(12, 0.065);
  Image a = spots(g, {0.0}, 300, 0.09, 3), b = a;
  for (float& v : b.pixels) v *= 1.0f + 2e-7f;
  for (CameraModel m : {CameraModel::Ideal, CameraModel::Scmos, CameraModel::Emccd}) {
    CameraLikelihood cam(preset(m));
    PairEvidence ev(cam, {a}, {b});
    INFO(cameraModelName(m) << ": KL " << ev.klAB(0));
    CHECK(ev.klAB(0) < 1e-9);
    CHECK(ev.errorProbability({0}, 1).total() == Approx(0.5).margin(1e-3));
    CHECK(ev.errorProbability({0}, 1000).total() == Approx(0.5).margin(1e-2));
  }
}

TEST_CASE("A photon budget re-set gives what expected-photon images made at that budget give", "[plan][evidence]") {
  // The planner makes one evidence from the engine's unit images and re-sets it for every budget of its sweep:
  // the numbers must be those of images λ = P·v + B made here, on every camera, for the data's test too.
  ImageGeometry g = grid(14, 0.065);
  Image ua = spots(g, {0.0}, 1, 0.09, 0), ub = spots(g, {0.05}, 1, 0.09, 0), uc = spots(g, {0.02}, 0.95, 0.09, 0);
  auto at = [](const Image& unit, double P, double B) {
    Image im = unit;
    for (float& v : im.pixels) v = static_cast<float>(P * v + B);
    return im;
  };
  for (CameraModel m : {CameraModel::Ideal, CameraModel::Scmos, CameraModel::Emccd}) {
    CameraLikelihood cam(preset(m));
    PairEvidence reset(cam, {ua}, {ub}, 40.0, 1.0);
    for (double P : {150.0, 600.0}) {
      reset.setPhotons(P, 2.5);
      PairEvidence fresh(cam, {at(ua, P, 2.5)}, {at(ub, P, 2.5)});
      INFO(cameraModelName(m) << " at " << P << " photons");
      CHECK(reset.klAB(0) == Approx(fresh.klAB(0)).epsilon(1e-5));
      CHECK(reset.klBA(0) == Approx(fresh.klBA(0)).epsilon(1e-5));
      CHECK(reset.errorProbability({0}, 3).total() == Approx(fresh.errorProbability({0}, 3).total()).epsilon(1e-4));
      CHECK(reset.wrongCall({uc}, P, 2.5, true, {0}, 1) == Approx(fresh.wrongCall({at(uc, P, 2.5)}, true, {0}, 1)).epsilon(1e-4));
      CHECK(reset.wrongCall({uc}, P, 2.5, false, {0}, 1) ==
            Approx(fresh.wrongCall({at(uc, P, 2.5)}, false, {0}, 1)).epsilon(1e-4));
    }
  }
}
