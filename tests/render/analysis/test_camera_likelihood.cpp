// The camera's exact pmf (render/analysis/camera_likelihood.h) against the camera itself: 200 000 pixels
// drawn by applyCamera (the sampler of docs/camera.md, independent code) are histogrammed into the
// likelihood's bins and compared with the pmf by a chi-square test (bins merged until each expects ≥ 20
// counts; failure at z = (χ² − dof)/√(2·dof) > 5, a false-failure rate under 1e-6 per case, so under
// 1e-4 over the cases here). Plus analytic values: Poisson closed forms, moments, Fisher information.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "render/analysis/camera_likelihood.h"
#include "render/base/error.h"
#include "render/camera/camera.h"

using namespace fluorosim;

namespace {

CameraSpec preset(CameraModel m) {
  CameraSpec c;
  applyCameraPreset(c, m);
  return c;
}

// χ² z-score of n draws of the camera at expected photons lambda against the likelihood's pmf.
double chiSquareZ(const CameraSpec& camera, double lambda, uint64_t seed, size_t n = 200000) {
  CameraLikelihood like(camera);
  like.prepare(lambda);
  ImageGeometry g;
  g.width = static_cast<int>(n / 400);
  g.height = 400;
  Image im(g);
  for (float& v : im.pixels) v = static_cast<float>(lambda);
  CameraSpec c = camera;
  c.photonsPerFluorophore = 1;
  c.backgroundPhotons = 0;
  applyCamera(im, c, seed, 2);
  std::map<long long, double> observed;
  for (float v : im.pixels) observed[like.bin(v)] += 1;
  PixelPmf pmf;
  like.pmf(lambda, pmf);
  double total = 0;
  for (double p : pmf.p) total += p;
  REQUIRE(total == Approx(1.0).margin(1e-9));
  // Merge consecutive bins until each expects at least 20 counts; the tails go into the first and last groups.
  std::vector<double> expect, seen;
  double e = 0, o = 0;
  for (auto& [j, count] : observed)
    if (j < pmf.first || j >= pmf.first + static_cast<long long>(pmf.p.size())) o += count;  // counted below
  double outside = o;
  o = 0;
  for (size_t k = 0; k < pmf.p.size(); ++k) {
    e += pmf.p[k] * static_cast<double>(n);
    auto it = observed.find(pmf.first + static_cast<long long>(k));
    if (it != observed.end()) o += it->second;
    if (e >= 20) {
      expect.push_back(e);
      seen.push_back(o);
      e = o = 0;
    }
  }
  if (!expect.empty()) {
    expect.back() += e;
    seen.back() += o;
  }
  REQUIRE(outside < 3);  // draws the pmf gives under 1e-17 each
  double chi2 = 0;
  for (size_t k = 0; k < expect.size(); ++k) chi2 += (seen[k] - expect[k]) * (seen[k] - expect[k]) / expect[k];
  double dof = static_cast<double>(expect.size()) - 1;
  REQUIRE(dof >= 1);
  return (chi2 - dof) / std::sqrt(2 * dof);
}

}  // namespace

TEST_CASE("The camera's pmf matches the camera's own draws (chi-square)", "[plan][camera]") {
  struct Case {
    std::string name;
    CameraSpec camera;
  };
  std::vector<Case> cases;
  cases.push_back({"ideal", preset(CameraModel::Ideal)});
  cases.push_back({"scmos", preset(CameraModel::Scmos)});
  cases.push_back({"emccd", preset(CameraModel::Emccd)});
  cases.push_back({"ccd", preset(CameraModel::Ccd)});
  CameraSpec se = preset(CameraModel::Scmos);
  se.units = CameraUnits::Electrons;
  cases.push_back({"scmos-electrons", se});
  CameraSpec ee = preset(CameraModel::Emccd);
  ee.units = CameraUnits::Electrons;
  cases.push_back({"emccd-electrons", ee});
  CameraSpec lowgain = preset(CameraModel::Emccd);
  lowgain.emGain = 3;
  lowgain.readNoiseE = 2;
  cases.push_back({"emccd-gain3", lowgain});
  CameraSpec gauss = preset(CameraModel::Gaussian);
  gauss.gaussianSigma = 2;
  cases.push_back({"gaussian", gauss});
  uint64_t seed = 11;
  for (const Case& c : cases)
    for (double lambda : {0.3, 4.0, 35.0}) {
      INFO(c.name << " at " << lambda << " photons");
      CHECK(chiSquareZ(c.camera, lambda, seed++) < 5);
    }
}

TEST_CASE("Above the exact range the moment-matched Gaussian still matches the camera", "[plan][camera]") {
  CameraSpec s = preset(CameraModel::Scmos);
  CameraLikelihood like(s);
  INFO("scmos at 5000 photons (4100 photoelectrons, past " << like.exactElectrons() << ")");
  CHECK(chiSquareZ(s, 5000, 91) < 5);
  CameraSpec e = preset(CameraModel::Emccd);
  INFO("emccd at 1000 photons");
  CHECK(chiSquareZ(e, 1000, 92) < 5);
}

TEST_CASE("Poisson cameras use the closed forms, and camera none is analysed as ideal", "[plan][camera]") {
  CameraSpec none;  // model none, units photons
  CameraLikelihood like(none);
  CHECK(like.poisson());
  CHECK(like.note().find("ideal Poisson") != std::string::npos);
  CHECK(like.logProbability(3.0, 2) == Approx(2 * std::log(3.0) - 3 - std::log(2.0)).epsilon(1e-12));
  CHECK(like.fisher(7.0) == Approx(1 / 7.0).epsilon(1e-12));
  CameraSpec ideal = preset(CameraModel::Ideal);
  ideal.qe = 0.5;
  CameraLikelihood half(ideal);
  CHECK(half.fisher(8.0) == Approx(0.5 / 8.0).epsilon(1e-12));  // qe / λ
}

TEST_CASE("Fisher information of each camera against its analytic limits", "[plan][camera]") {
  // sCMOS in electrons: at high counts the record is Gaussian of variance qe·λ + σ², so
  // F = qe² / (qe·λ + σ²) + qe² / (2 (qe·λ + σ²)²).
  CameraSpec s = preset(CameraModel::Scmos);
  s.units = CameraUnits::Electrons;
  CameraLikelihood like(s);
  like.prepare(3000);
  double lambda = 2000, v = s.qe * lambda + s.readNoiseE * s.readNoiseE;
  CHECK(like.fisher(lambda) == Approx(s.qe * s.qe / v + s.qe * s.qe / (2 * v * v)).epsilon(2e-3));
  // EMCCD at high gain and counts: the excess noise halves the information, F → qe / (2λ).
  CameraSpec e = preset(CameraModel::Emccd);
  CameraLikelihood em(e);
  em.prepare(300);
  CHECK(em.fisher(300) == Approx(e.qe / (2 * 300.0)).epsilon(0.03));
  // No camera beats counting its photoelectrons.
  for (double l : {0.2, 2.0, 20.0, 200.0}) {
    CHECK(em.fisher(l) <= e.qe / l * (1 + 1e-6));
    CHECK(like.fisher(l) <= s.qe / l * (1 + 1e-6));
  }
}

TEST_CASE("A camera that records no noise cannot be planned", "[plan][camera]") {
  CameraSpec g = preset(CameraModel::Gaussian);
  g.gaussianSigma = 0;
  CHECK_THROWS_WITH(CameraLikelihood(g), Catch::Contains("gaussian_sigma"));
}
