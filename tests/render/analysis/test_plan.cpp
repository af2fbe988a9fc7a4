// The planner (render/analysis/plan.h) against simulation: its predicted error probabilities (with and without
// the labelling noise), the photons it says reach the target and its Cramér–Rao bound are checked by drawing
// records with the camera itself (applyCamera) and, for the labelling noise, fresh random samplings rendered
// by the pipeline; classified by the likelihood-ratio test or estimated by maximum likelihood.
//
// Each Monte Carlo check allows 3.9 standard errors (two-sided 1e-4 per check); with the nine checks here a correct
// implementation fails for new seeds with probability under 1e-3.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "render/analysis/evidence.h"
#include "render/analysis/plan.h"
#include "render/base/error.h"
#include "render/camera/camera.h"

using namespace fluorosim;

namespace {

constexpr double kZ = 3.9;

Json tubeScene(bool pair, const std::string& camera, double photons, double density) {
  Json s = Json::parse(R"({"seed": 3, "image": {"width": 25, "height": 25, "pixel_um": 0.065}, "focus": {"z_um": 0.0},
    "psf": {"model": "gaussian", "na": 1.4, "wavelength_nm": 520, "ni": 1.515, "size": [25, 25, 11],
            "voxel_um": [0.065, 0.065, 0.1]}})");
  s["camera"] = {{"model", camera}, {"photons_per_fluorophore", photons}, {"background_photons", 4}};
  auto tube = [&](double r, double y) {
    return Json{{"geometry", {{"type", "tube"}, {"radius_um", r}, {"length_um", 1.2}, {"capped", false}}},
                {"position_um", {0, y, 0}},
                {"labeling", {{"mode", "surface"}, {"density_per_um2", density}}}};
  };
  s["specimens"] = pair ? Json::array({tube(0.1, -0.1), tube(0.1, 0.1)}) : Json::array({tube(0.2, 0)});
  return s;
}

Scene scene(const Json& j, const std::string& name) { return parseScene(j, name, "."); }

// The fraction of wrong calls of the test when each hypothesis's records come from draw(h, r).
double simulatedError(const PairEvidence& ev, int n, const std::function<Image(int, int)>& draw) {
  int wrong = 0;
  for (int r = 0; r < n; ++r)
    for (int h = 0; h < 2; ++h) {
      double l = ev.logLikelihoodRatio({draw(h, r)}, {0});
      if ((h == 0 && l < 0) || (h == 1 && l > 0)) ++wrong;
    }
  return wrong / (2.0 * n);
}

Image noisy(Image lambda, CameraSpec camera, uint64_t seed, uint32_t frame) {
  camera.photonsPerFluorophore = 1;  // lambda is in expected photons
  camera.backgroundPhotons = 0;
  camera.frame = frame;
  applyCamera(lambda, camera, seed, 1);
  return lambda;
}

PlanOptions quick() {
  PlanOptions o;
  o.sweepPoints = 5;
  o.samplings = 0;
  o.render = {Algorithm::Fourier, Backend::Cpu};
  return o;
}

// Plans A against B, then classifies 2000 records of each expectation image drawn by the camera: the simulated
// error rate must match the predicted one (which must be informative: between 0.05 and 0.4).
PlanResult checkAgainstSimulation(const Scene& a, const Scene& b, uint64_t seed, const std::string& what) {
  Pipeline pipeline;
  PlanResult r = planHypotheses(pipeline, a, b, quick());
  double pred = r.report["error_probability"]["image"].get<double>();
  CameraLikelihood cam(a.camera);
  PairEvidence ev(cam, r.expectedA, r.expectedB);
  const int n = 2000;
  double sim = simulatedError(ev, n, [&](int h, int k) {
    return noisy(h == 0 ? r.expectedA[0] : r.expectedB[0], a.camera, seed, static_cast<uint32_t>(2 * k + h));
  });
  INFO(what << ": predicted " << pred << ", simulated " << sim);
  CHECK(pred > 0.05);
  CHECK(pred < 0.4);
  CHECK(std::abs(sim - pred) < kZ * std::sqrt(pred * (1 - pred) / (2.0 * n)));
  return r;
}

}  // namespace

TEST_CASE("Plan: thin pair or thick tube, predicted against simulated records on three cameras", "[plan][slow]") {
  struct Case {
    const char* camera;
    double photons;
  };
  uint64_t seed = 21;
  for (Case c : {Case{"ideal", 0.04}, Case{"scmos", 0.05}, Case{"emccd", 0.08}}) {
    Scene a = scene(tubeScene(true, c.camera, c.photons, 2000), "a.json");
    Scene b = scene(tubeScene(false, c.camera, c.photons, 2000), "b.json");
    PlanResult r = checkAgainstSimulation(a, b, seed++, c.camera);
    // The report's contract keys.
    for (const char* k : {"kl_a_b", "kl_b_a", "error_probability", "photons_per_fluorophore_for_target", "target",
                          "photons_sweep", "with_labeling_noise"})
      CHECK(r.report.contains(k));
  }
}

TEST_CASE("Plan: at the photons it names for the target, simulation reaches the target", "[plan]") {
  Scene a = scene(tubeScene(true, "scmos", 0.05, 2000), "a.json"), b = scene(tubeScene(false, "scmos", 0.05, 2000), "b.json");
  Pipeline pipeline;
  PlanResult r = planHypotheses(pipeline, a, b, quick());
  double P = r.report["photons_per_fluorophore_for_target"].get<double>();
  REQUIRE(P > 0.05);
  a.camera.photonsPerFluorophore = b.camera.photonsPerFluorophore = P;
  PlanOptions o = quick();
  std::vector<Image> la = expectedPhotons(pipeline, expectationScene(a), o, P);
  std::vector<Image> lb = expectedPhotons(pipeline, expectationScene(b), o, P);
  CameraLikelihood cam(a.camera);
  PairEvidence ev(cam, la, lb);
  const int n = 3000;
  double sim = simulatedError(ev, n, [&](int h, int k) {
    return noisy(h == 0 ? la[0] : lb[0], a.camera, 808, static_cast<uint32_t>(2 * k + h));
  });
  INFO("photons " << P << ": simulated error " << sim);
  CHECK(std::abs(sim - 0.05) < kZ * std::sqrt(0.05 * 0.95 / (2.0 * n)));
}

TEST_CASE("Plan: the labelling noise, predicted against fresh samplings", "[plan][slow]") {
  // A sparse labelling (60 per µm²): which points were drawn matters as much as the photons.
  Scene a = scene(tubeScene(true, "ideal", 8.0, 60), "a.json"), b = scene(tubeScene(false, "ideal", 8.0, 60), "b.json");
  Pipeline pipeline;
  PlanOptions o = quick();
  o.samplings = 120;
  PlanResult r = planHypotheses(pipeline, a, b, o);
  const Json& lab = r.report["with_labeling_noise"];
  double pred = lab["error_probability"]["image"].get<double>(), predSe = lab["standard_error"]["image"].get<double>();
  double without = r.report["error_probability"]["image"].get<double>();
  CameraLikelihood cam(a.camera);
  PairEvidence ev(cam, r.expectedA, r.expectedB);
  const int n = 1500;
  double sim = simulatedError(ev, n, [&](int h, int k) {
    Scene s = h == 0 ? a : b;
    s.seed = 100000 + static_cast<uint64_t>(k);  // samplings the planner did not draw
    return noisy(expectedPhotons(pipeline, s, o, s.camera.photonsPerFluorophore)[0], a.camera, 99, static_cast<uint32_t>(2 * k + h));
  });
  INFO("without labelling noise " << without << "; with: predicted " << pred << " ± " << predSe << ", simulated " << sim);
  CHECK(pred > without + 0.02);  // the labelling adds errors here
  CHECK(std::abs(sim - pred) < kZ * std::sqrt(pred * (1 - pred) / (2.0 * n) + predSe * predSe));
}

TEST_CASE("Plan: the labelling limit is the sign of each sampling's expected log-likelihood ratio", "[plan]") {
  // As photons grow the call on a sampling's records is decided by the sign of Λ's mean there,
  // Σ λs·log(λa/λb) − (λa − λb) for a photon-counting record: computed here from the samplings' images (seeds
  // scene seed + 1 … + R, as the planner draws them) at the planner's 10⁶ × the top budget. The same on an sCMOS
  // camera, whose 16-bit ADC would clip every bright pixel at that budget.
  Json ja = tubeScene(true, "scmos", 8.0, 10), jb = tubeScene(false, "scmos", 8.0, 10);
  Scene a = scene(ja, "a.json"), b = scene(jb, "b.json");
  Pipeline pipeline;
  PlanOptions o = quick();
  o.samplings = 16;
  PlanResult r = planHypotheses(pipeline, a, b, o);
  const double limit = r.report["with_labeling_noise"]["correctness_limit"].get<double>();
  const double Pinf = r.report["photons_sweep"].back()["photons_per_fluorophore"].get<double>() * 1e6, B = 4;
  PlanOptions unit = o;
  auto lambda = [&](Scene s, uint64_t seed) {
    s.seed = seed;
    return expectedPhotons(pipeline, s, unit, Pinf)[0];
  };
  const Image la = lambda(expectationScene(a), a.seed), lb = lambda(expectationScene(b), b.seed);
  auto meanLambda = [&](const Image& ls) {
    double m = 0;
    for (size_t i = 0; i < ls.pixels.size(); ++i) {
      double x = std::max(1e-10, double(la.pixels[i])), y = std::max(1e-10, double(lb.pixels[i]));
      m += ls.pixels[i] * std::log(x / y) - (x - y);
    }
    return m;
  };
  double wrong = 0;
  for (int s = 0; s < o.samplings; ++s) {
    wrong += 0.5 * (meanLambda(lambda(a, a.seed + 1 + s)) < 0);
    wrong += 0.5 * (meanLambda(lambda(b, b.seed + 1 + s)) > 0);
  }
  const double expected = 1 - wrong / o.samplings;
  INFO("limit " << limit << ", from the signs " << expected);
  CHECK(expected < 1);  // sparse enough that some samplings are called wrong with any number of photons
  CHECK(std::abs(limit - expected) <= 0.5 / o.samplings + 1e-9);  // at most one sampling near its boundary
}

TEST_CASE("Plan: a bead at two depths under a Gibson-Lanni PSF", "[plan]") {
  auto bead = [](double z) {
    Json s = Json::parse(R"({"seed": 1, "image": {"width": 21, "height": 21, "pixel_um": 0.1}, "focus": {"z_um": 0.0},
      "psf": {"model": "gibson-lanni", "na": 1.3, "wavelength_nm": 600, "size": [31, 31, 21], "voxel_um": [0.1, 0.1, 0.1]},
      "camera": {"model": "emccd", "photons_per_fluorophore": 0.6, "background_photons": 2}})");
    s["specimens"] = Json::array({Json{{"geometry", {{"type", "sphere"}, {"radius_um", 0.1}}},
                                       {"position_um", {0, 0, z}},
                                       {"labeling", {{"mode", "surface"}, {"density_per_um2", 2000}}}}});
    return s;
  };
  checkAgainstSimulation(scene(bead(0.0), "a.json"), scene(bead(0.25), "b.json"), 4242, "bead at two depths");
}

TEST_CASE("Plan: the Cramér-Rao bound against the spread of maximum-likelihood estimates", "[plan]") {
  // A bead's x position at high photon counts; the estimate is the best of a fine grid of rendered positions,
  // refined by a parabola through the best three.
  Json doc = Json::parse(R"({"seed": 2, "image": {"width": 15, "height": 15, "pixel_um": 0.1}, "focus": {"z_um": 0.0},
    "psf": {"model": "gaussian", "na": 1.2, "wavelength_nm": 550, "ni": 1.33, "size": [21, 21, 5], "voxel_um": [0.1, 0.1, 0.2]},
    "camera": {"model": "ideal", "photons_per_fluorophore": 20, "background_photons": 3},
    "specimens": [{"geometry": {"type": "sphere", "radius_um": 0.02}, "position_um": [0.013, 0, 0],
                   "labeling": {"mode": "surface", "density_per_um2": 2000}}]})");
  auto build = [](const Json& d) { return parseScene(d, "bead.json", "."); };
  Pipeline pipeline;
  PlanOptions o = quick();
  PlanResult r = planParameter(pipeline, doc, "specimens[0].position_um[0]", build, o);
  REQUIRE(r.report["step_converged"].get<bool>());
  double crlb = r.report["crlb_sd"].get<double>();
  REQUIRE(crlb > 0.001);
  REQUIRE(crlb < 0.02);
  const double x0 = 0.013;
  std::vector<double> grid;
  std::vector<std::vector<Image>> lam;
  for (int k = -30; k <= 30; ++k) {
    grid.push_back(x0 + k * crlb / 7.5);
    Json d = doc;
    d["specimens"][0]["position_um"][0] = grid.back();
    Scene s = expectationScene(build(d));
    lam.push_back(expectedPhotons(pipeline, s, o, s.camera.photonsPerFluorophore));
  }
  const Image& truth = lam[30][0];
  CameraSpec cam = build(doc).camera;
  const int n = 1500;
  double sum = 0, sum2 = 0;
  for (int t = 0; t < n; ++t) {
    Image x = noisy(truth, cam, 31337, static_cast<uint32_t>(t));
    std::vector<double> ll;
    for (const auto& l : lam) {
      double s = 0;
      for (size_t i = 0; i < x.pixels.size(); ++i) s += x.pixels[i] * std::log(l[0].pixels[i]) - l[0].pixels[i];
      ll.push_back(s);
    }
    size_t best = std::max_element(ll.begin(), ll.end()) - ll.begin();
    best = std::min(std::max<size_t>(best, 1), ll.size() - 2);
    double den = ll[best - 1] - 2 * ll[best] + ll[best + 1];
    double shift = den < 0 ? 0.5 * (ll[best - 1] - ll[best + 1]) / den : 0.0;
    double est = grid[best] + std::max(-1.0, std::min(1.0, shift)) * (grid[1] - grid[0]);
    sum += est;
    sum2 += est * est;
  }
  double sd = std::sqrt((sum2 - sum * sum / n) / (n - 1));
  INFO("Cramér-Rao " << crlb << " µm, ML spread " << sd << " µm");
  CHECK(std::abs(sd / crlb - 1) < 0.10);
}

TEST_CASE("Plan: the hypotheses must share geometry and camera, and key paths are checked", "[plan]") {
  Json ja = tubeScene(true, "scmos", 0.05, 2000), jb = tubeScene(false, "scmos", 0.05, 2000);
  jb["camera"]["background_photons"] = 5;
  Pipeline pipeline;
  CHECK_THROWS_WITH(planHypotheses(pipeline, scene(ja, "a.json"), scene(jb, "b.json"), quick()),
                    Catch::Contains("camera.background_photons differs"));
  jb = tubeScene(false, "scmos", 0.05, 2000);
  jb["image"]["width"] = 27;
  CHECK_THROWS_WITH(planHypotheses(pipeline, scene(ja, "a.json"), scene(jb, "b.json"), quick()),
                    Catch::Contains("image.width differs"));
  auto build = [](const Json& d) { return parseScene(d, "a.json", "."); };
  CHECK_THROWS_WITH(planParameter(pipeline, ja, "specimens[0].brightness", build, quick()),
                    Catch::Contains("a.json: specimens[0].brightness: not in the scene"));
  CHECK_THROWS_WITH(planParameter(pipeline, ja, "specimens[5].position_um[0]", build, quick()),
                    Catch::Contains("no element [5]"));
  CHECK_THROWS_WITH(planParameter(pipeline, ja, "specimens[0].labeling.mode", build, quick()),
                    Catch::Contains("expected a number"));
}
