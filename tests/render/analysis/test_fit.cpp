// The fitter (render/analysis/fit.h) on simulated stacks of known truth: records drawn by the camera itself
// (applyCamera) from the pipeline's expectation image. Checks: the estimates scatter around the truth within
// their standard errors, the 95% intervals cover it, the standard error agrees with the planner's Cramér–Rao
// bound, and bad input is refused.
//
// False-failure rates (new seeds, a correct fitter): the coverage check (at least 7 of 12 intervals cover,
// where 95% coverage fails with 2.2e-5), the bias check (4 standard errors of the mean, 6e-5), the CRLB check
// (15%, with 12 stacks' spread far inside it), the one-fit sCMOS check (4.5 SE, 7e-6) and the bootstrap's
// spread against the standard error (5e-4): under 1e-3 together.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "render/analysis/fit.h"
#include "render/analysis/plan.h"
#include "render/base/error.h"
#include "render/camera/camera.h"

using namespace fluorosim;

namespace {

Json beadDoc(const std::string& camera, double x) {
  Json d = Json::parse(R"({"seed": 5, "image": {"width": 20, "height": 20, "pixel_um": 0.1},
    "focus": {"stack_um": [-0.5, 0.5, 0.5]},
    "psf": {"model": "gaussian", "na": 1.2, "wavelength_nm": 550, "ni": 1.33, "size": [21, 21, 15], "voxel_um": [0.1, 0.1, 0.1]},
    "specimens": [{"geometry": {"type": "sphere", "radius_um": 0.3}, "position_um": [0, 0.05, 0.1],
                   "labeling": {"mode": "surface", "density_per_um2": 300}}]})");
  d["camera"] = {{"model", camera}, {"photons_per_fluorophore", 2}, {"background_photons", 4}};
  d["specimens"][0]["position_um"][0] = x;
  return d;
}

Scene build(const Json& d) { return parseScene(d, "bead.json", "."); }

// A noisy stack of the scene (the camera's output units), frame offset by the stack's index.
std::vector<Image> record(Pipeline& p, const Json& truth, uint64_t seed, uint32_t frame) {
  Scene s = build(truth);
  PlanOptions po;
  po.render = {Algorithm::Fourier, Backend::Cpu};
  std::vector<Image> lam = expectedPhotons(p, expectationScene(s), po, s.camera.photonsPerFluorophore);
  CameraSpec c = s.camera;
  c.photonsPerFluorophore = 1;
  c.backgroundPhotons = 0;
  for (size_t k = 0; k < lam.size(); ++k) {
    c.frame = frame * 16 + static_cast<uint32_t>(k);
    applyCamera(lam[k], c, seed, 1);
  }
  return lam;
}

FitOptions xOnly() {
  FitOptions o;
  o.free = {"specimens[0].position_um[0]"};
  o.bounds["specimens[0].position_um[0]"] = {-0.5, 0.5};
  o.profile = false;
  o.render = {Algorithm::Fourier, Backend::Cpu};
  return o;
}

}  // namespace

TEST_CASE("Fit: a bead's x position over 12 Poisson stacks is unbiased, covered, at the Cramér-Rao bound", "[fit][slow]") {
  const double truth = 0.04;
  Pipeline p;
  PlanOptions po;
  po.render = {Algorithm::Fourier, Backend::Cpu};
  PlanResult crlb = planParameter(p, beadDoc("ideal", truth), "specimens[0].position_um[0]", build, po);
  const double bound = crlb.report["crlb_sd"].get<double>();
  REQUIRE(bound > 0.002);
  REQUIRE(bound < 0.05);
  const int n = 12;
  int covered = 0;
  double sum = 0, sum2 = 0, seSum = 0;
  for (int t = 0; t < n; ++t) {
    std::vector<Image> data = record(p, beadDoc("ideal", truth), 77, static_cast<uint32_t>(t));
    FitResult r = fitScene(p, beadDoc("ideal", 0.15), build, data, "data.tif", xOnly());  // started 110 nm off
    REQUIRE(r.report["converged"].get<bool>());
    double x = r.report["estimates"]["specimens[0].position_um[0]"].get<double>();
    double se = r.report["standard_errors"]["specimens[0].position_um[0]"].get<double>();
    auto iv = r.report["intervals_95"]["specimens[0].position_um[0]"];
    if (iv[0].get<double>() <= truth && truth <= iv[1].get<double>()) ++covered;
    sum += x;
    sum2 += x * x;
    seSum += se;
  }
  double mean = sum / n, sd = std::sqrt((sum2 - sum * sum / n) / (n - 1)), seMean = seSum / n;
  INFO("truth " << truth << ": mean " << mean << ", spread " << sd << ", mean SE " << seMean << ", CRLB " << bound
                << ", covered " << covered << "/" << n);
  CHECK(std::abs(mean - truth) < 4 * seMean / std::sqrt(n));
  CHECK(covered >= 7);
  CHECK(seMean == Approx(bound).epsilon(0.15));  // the observed information against the expected
}

TEST_CASE("Fit: three parameters with profile intervals on an sCMOS stack", "[fit][slow]") {
  Pipeline p;
  Json truth = beadDoc("scmos", 0.04);
  std::vector<Image> data = record(p, truth, 12, 0);
  Json start = beadDoc("scmos", -0.08);
  start["specimens"][0]["position_um"][2] = 0.25;
  start["specimens"][0]["geometry"]["radius_um"] = 0.35;
  FitOptions o;
  o.free = {"specimens[0].position_um[0]", "specimens[0].position_um[2]", "specimens[0].geometry.radius_um"};
  o.bounds["specimens[0].geometry.radius_um"] = {0.1, 0.6};
  o.render = {Algorithm::Fourier, Backend::Cpu};
  FitResult r = fitScene(p, start, build, data, "data.tif", o);
  REQUIRE(r.report["converged"].get<bool>());
  const double truths[3] = {0.04, 0.1, 0.3};
  for (int k = 0; k < 3; ++k) {
    const std::string key = o.free[k];
    double x = r.report["estimates"][key].get<double>(), se = r.report["standard_errors"][key].get<double>();
    auto iv = r.report["intervals_95"][key];
    INFO(key << ": " << x << " ± " << se << " [" << iv[0] << ", " << iv[1] << "], truth " << truths[k]);
    CHECK(std::abs(x - truths[k]) < 4.5 * se);
    // The profile interval is about ±1.96 SE wide at these counts, and holds the estimate.
    CHECK(iv[0].get<double>() < x);
    CHECK(iv[1].get<double>() > x);
    CHECK((iv[1].get<double>() - iv[0].get<double>()) / (2 * 1.96 * se) == Approx(1).epsilon(0.25));
  }
  CHECK(r.report["covariance"].size() == 3);
  CHECK(r.report["deviance_dof"].get<double>() == 20 * 20 * 3 - 3);
  CHECK(r.residual.size() == 3);
  CHECK(r.fitted["specimens"][0]["geometry"]["radius_um"].get<double>() ==
        r.report["estimates"]["specimens[0].geometry.radius_um"].get<double>());
}

TEST_CASE("Fit: the parametric bootstrap's spread agrees with the Fisher standard error", "[fit][slow]") {
  // 40 replicates: the sample SD's relative standard error is 1/sqrt(78) = 11%; a 40% band is 3.5 of them
  // (false failure under 5e-4). The two are independent computations: the curvature of the likelihood at the
  // optimum against the scatter of refits to stacks drawn by the camera.
  Pipeline p;
  std::vector<Image> data = record(p, beadDoc("scmos", 0.04), 91, 0);
  FitOptions o = xOnly();
  o.bootstrap = 40;
  FitResult r = fitScene(p, beadDoc("scmos", 0.1), build, data, "data.tif", o);
  const std::string k = "specimens[0].position_um[0]";
  const Json& b = r.report["bootstrap"];
  REQUIRE(b["replicates"].get<int>() == 40);
  CHECK(b["failed"].get<int>() == 0);
  double se = r.report["standard_errors"][k].get<double>(), bse = b["standard_errors"][k].get<double>();
  INFO("Fisher SE " << se << ", bootstrap SD " << bse);
  CHECK(bse == Approx(se).epsilon(0.4));
  // The percentile interval brackets the estimate and spans about ±1.96 SE.
  double x = r.report["estimates"][k].get<double>(), lo = b["intervals_95"][k][0].get<double>(),
         hi = b["intervals_95"][k][1].get<double>();
  CHECK(lo < x);
  CHECK(x < hi);
  CHECK((hi - lo) == Approx(2 * 1.96 * se).epsilon(0.5));
}

TEST_CASE("Fit refuses a camera without a likelihood and keys that are not there", "[fit]") {
  Pipeline p;
  Json none = beadDoc("ideal", 0.0);
  none["camera"] = {{"model", "none"}};
  std::vector<Image> data = record(p, beadDoc("ideal", 0.0), 1, 0);
  CHECK_THROWS_WITH(fitScene(p, none, build, data, "data.tif", xOnly()), Catch::Contains("has no likelihood"));
  FitOptions o = xOnly();
  o.free = {"specimens[0].brightness"};
  CHECK_THROWS_WITH(fitScene(p, beadDoc("ideal", 0.0), build, data, "data.tif", o),
                    Catch::Contains("bead.json: specimens[0].brightness: not in the scene"));
  o = xOnly();
  o.bounds["specimens[0].position_um[0]"] = {0.2, 0.5};
  CHECK_THROWS_WITH(fitScene(p, beadDoc("ideal", 0.0), build, data, "data.tif", o), Catch::Contains("inside [lo, hi]"));
}
