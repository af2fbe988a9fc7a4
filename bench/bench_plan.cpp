// The planner's validation study and timings (docs/planning.md, "Validation"): for three pairs of hypotheses
// under three cameras at three photon budgets, the predicted error probability of the likelihood-ratio test
// against the error rate of N records of each hypothesis drawn by the camera (and, for the tubes, by fresh random
// samplings too); the Cramér–Rao bound against the spread of maximum-likelihood estimates; and how long a plan
// takes for 256 × 256 scenes. Prints markdown tables.
//   bench_plan [--n 2000] [--skip-timing] [--skip-study] [--camera C] [--planes N] [--samplings R] [--backend B]
// (the last three pick timing rows; each row is timed cold, in a fresh pipeline, and warm, the same plan again)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "render/analysis/evidence.h"
#include "render/analysis/plan.h"
#include "render/base/parallel.h"
#include "render/camera/camera.h"

using namespace fluorosim;

namespace {

Json baseScene(int width, double pixelUm, const std::string& camera, double photons, double background) {
  Json s = Json::parse(R"({"seed": 3, "focus": {"z_um": 0.0},
    "psf": {"model": "gaussian", "na": 1.4, "wavelength_nm": 520, "ni": 1.515, "size": [25, 25, 11],
            "voxel_um": [0.065, 0.065, 0.1]}})");
  s["image"] = {{"width", width}, {"height", width}, {"pixel_um", pixelUm}};
  s["camera"] = {{"model", camera}, {"photons_per_fluorophore", photons}, {"background_photons", background}};
  return s;
}

Json tube(double r, double y, double length, double density) {
  return {{"geometry", {{"type", "tube"}, {"radius_um", r}, {"length_um", length}, {"capped", false}}},
          {"position_um", {0, y, 0}},
          {"labeling", {{"mode", "surface"}, {"density_per_um2", density}}}};
}

Json point(double x, double brightness) {
  return {{"geometry", {{"type", "sphere"}, {"radius_um", 0.005}}},
          {"position_um", {x, 0, 0}},
          {"brightness", brightness},
          {"labeling", {{"mode", "surface"}, {"count", 1}, {"exact_count", true}}}};
}

struct Pair {
  std::string name;
  Json a, b;
};

Pair tubes(const std::string& camera, double photons, int width = 25, double length = 1.2) {
  Json a = baseScene(width, 0.065, camera, photons, 4), b = a;
  a["specimens"] = Json::array({tube(0.1, -0.1, length, 2000), tube(0.1, 0.1, length, 2000)});
  b["specimens"] = Json::array({tube(0.2, 0, length, 2000)});
  return {"thin pair / thick tube", a, b};
}

Pair emitters(const std::string& camera, double photons) {
  Json a = baseScene(20, 0.065, camera, photons, 3), b = a;
  a["specimens"] = Json::array({point(0, 2)});
  b["specimens"] = Json::array({point(-0.05, 1), point(0.05, 1)});
  return {"one emitter / two 100 nm apart", a, b};
}

Pair beadDepths(const std::string& camera, double photons) {
  Json a = Json::parse(R"({"seed": 1, "image": {"width": 21, "height": 21, "pixel_um": 0.1}, "focus": {"z_um": 0.0},
    "psf": {"model": "gibson-lanni", "na": 1.3, "wavelength_nm": 600, "size": [31, 31, 21], "voxel_um": [0.1, 0.1, 0.1]}})");
  a["camera"] = {{"model", camera}, {"photons_per_fluorophore", photons}, {"background_photons", 2}};
  Json b = a;
  auto bead = [](double z) {
    return Json{{"geometry", {{"type", "sphere"}, {"radius_um", 0.1}}},
                {"position_um", {0, 0, z}},
                {"labeling", {{"mode", "surface"}, {"density_per_um2", 2000}}}};
  };
  a["specimens"] = Json::array({bead(0)});
  b["specimens"] = Json::array({bead(0.25)});
  return {"bead at z 0 / 0.25 um", a, b};
}

Image noisy(Image lambda, CameraSpec camera, uint64_t seed, uint32_t frame) {
  camera.photonsPerFluorophore = 1;
  camera.backgroundPhotons = 0;
  camera.frame = frame;
  applyCamera(lambda, camera, seed, 1);
  return lambda;
}

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

PlanOptions studyOptions(int samplings) {
  PlanOptions o;
  o.sweepPoints = 5;
  o.samplings = samplings;
  o.render = {Algorithm::Fourier, Backend::Cpu};
  return o;
}

// One row: predicted against simulated, with the binomial 99% interval of the simulation.
void studyRow(const Pair& p, const std::string& camera, int n, bool labeling, uint64_t seed) {
  Scene a = parseScene(p.a, "a.json", "."), b = parseScene(p.b, "b.json", ".");
  Pipeline pipeline;
  PlanOptions o = studyOptions(labeling ? 64 : 0);
  PlanResult r = planHypotheses(pipeline, a, b, o);
  const Json& src = labeling ? r.report["with_labeling_noise"] : r.report;
  double pred = src["error_probability"]["image"].get<double>();
  double predSe = labeling ? src["standard_error"]["image"].get<double>() : 0.0;
  CameraLikelihood cam(a.camera);
  PairEvidence ev(cam, r.expectedA, r.expectedB);
  int wrong = 0;
  for (int k = 0; k < n; ++k)
    for (int h = 0; h < 2; ++h) {
      Image lambda;
      if (labeling) {
        Scene s = h == 0 ? a : b;
        s.seed = 1000000 + static_cast<uint64_t>(k);
        lambda = expectedPhotons(pipeline, s, o, s.camera.photonsPerFluorophore)[0];
      } else {
        lambda = h == 0 ? r.expectedA[0] : r.expectedB[0];
      }
      double l = ev.logLikelihoodRatio({noisy(lambda, a.camera, seed, static_cast<uint32_t>(2 * k + h))}, {0});
      if ((h == 0 && l < 0) || (h == 1 && l > 0)) ++wrong;
    }
  double emp = wrong / (2.0 * n), half = 2.576 * std::sqrt(pred * (1 - pred) / (2.0 * n) + predSe * predSe);
  // The normal approximation of the same test (without labelling noise: for those rows, the error it would have).
  char normal[64];
  std::snprintf(normal, sizeof normal, labeling ? "(%.4f without labelling noise)" : "%.4f",
                r.report[labeling ? "error_probability" : "error_probability_gaussian"]["image"].get<double>());
  std::printf("| %s%s | %s | %.4g | %.4f | %s | %.4f | [%.4f, %.4f] | %s |\n", p.name.c_str(),
              labeling ? " (labelling noise)" : "", camera.c_str(), a.camera.photonsPerFluorophore, pred, normal, emp,
              std::max(0.0, pred - half), pred + half, std::abs(emp - pred) <= half ? "yes" : "**no**");
  std::fflush(stdout);
}

void study(int n) {
  std::printf("| hypotheses | camera | photons / fluorophore | predicted | normal approx. | simulated (%d each) | 99%% interval | within |\n",
              n);
  std::printf("|---|---|---|---|---|---|---|---|\n");
  uint64_t seed = 1;
  struct Budget {
    const char* camera;
    double base;
  };
  for (Budget c : {Budget{"ideal", 0.04}, Budget{"scmos", 0.05}, Budget{"emccd", 0.08}})
    for (double f : {1.0, 2.0, 4.0}) studyRow(tubes(c.camera, c.base * f), c.camera, n, false, seed++);
  for (Budget c : {Budget{"ideal", 120}, Budget{"scmos", 140}, Budget{"emccd", 220}})
    for (double f : {1.0, 2.0, 4.0}) studyRow(emitters(c.camera, c.base * f), c.camera, n, false, seed++);
  for (Budget c : {Budget{"ideal", 0.4}, Budget{"scmos", 0.5}, Budget{"emccd", 0.6}})
    for (double f : {1.0, 2.0, 4.0}) studyRow(beadDepths(c.camera, c.base * f), c.camera, n, false, seed++);
  for (const char* c : {"ideal", "scmos", "emccd"}) {
    Pair p = tubes(c, 6.0);
    for (Json* j : {&p.a, &p.b})
      for (auto& s : (*j)["specimens"]) s["labeling"]["density_per_um2"] = 60;
    studyRow(p, c, n, true, seed++);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int n = 2000;
  bool timing = true, doStudy = true;
  std::string onlyCamera;
  int onlyPlanes = 0, onlySamplings = -1;
  Backend backend = Backend::Cpu;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--n") && i + 1 < argc) n = std::atoi(argv[++i]);
    if (!std::strcmp(argv[i], "--camera") && i + 1 < argc) onlyCamera = argv[++i];
    if (!std::strcmp(argv[i], "--planes") && i + 1 < argc) onlyPlanes = std::atoi(argv[++i]);
    if (!std::strcmp(argv[i], "--samplings") && i + 1 < argc) onlySamplings = std::atoi(argv[++i]);
    if (!std::strcmp(argv[i], "--backend") && i + 1 < argc) backend = parseBackend(argv[++i]);
    if (!std::strcmp(argv[i], "--skip-timing")) timing = false;
    if (!std::strcmp(argv[i], "--skip-study")) doStudy = false;
  }
  if (doStudy) study(n);
  if (timing) {
    std::printf("\n| plan (%d CPU threads, render on %s) | camera | samplings | planes | cold s | warm s |\n|---|---|---|---|---|---|\n",
                resolveThreads(0), backendName(backend));
    for (const char* c : {"ideal", "scmos", "emccd"})
      for (int samplings : {0, 16})
        for (int planes : {1, 41}) {
          if ((!onlyCamera.empty() && onlyCamera != c) || (onlyPlanes && onlyPlanes != planes) ||
              (onlySamplings >= 0 && onlySamplings != samplings))
            continue;
          Pair p = tubes(c, 0.05, 256, 14);
          Scene a = parseScene(p.a, "a.json", "."), b = parseScene(p.b, "b.json", ".");
          PlanOptions o;  // the CLI's defaults (13-point sweep)
          o.samplings = samplings;
          o.render = {Algorithm::Auto, backend};
          if (planes > 1) o.focusZUm = stackPlanes(-2, 2, 0.1);
          Pipeline pipeline;
          auto t0 = std::chrono::steady_clock::now();
          planHypotheses(pipeline, a, b, o);
          double cold = secondsSince(t0);
          t0 = std::chrono::steady_clock::now();
          planHypotheses(pipeline, a, b, o);
          std::printf("| 256 x 256, tubes 14 um | %s | %d | %d | %.2f | %.2f |\n", c, samplings, planes, cold,
                      secondsSince(t0));
          std::fflush(stdout);
        }
  }
  return 0;
}
