#pragma once
// Planning an experiment (docs/planning.md): can this microscope, camera and photon budget tell
// hypothesis A from hypothesis B, and how many photons does it take? And how well does it determine one
// continuous parameter (the Cramér–Rao bound)? Runs on the pipeline: each hypothesis's expectation image
// (every labelling switched to expectation mode) and its random samplings (the labelling noise) are
// rendered by the render stage, and the evidence between them is computed from the camera's exact pmf
// (render/analysis/evidence.h). The report keys are a contract (issue 21; docs/planning.md).
#include <functional>
#include <string>
#include <vector>

#include "render/base/json_util.h"
#include "render/pipeline/pipeline.h"
#include "render/scene/scene.h"

namespace fluorosim {

struct PlanOptions {
  std::vector<double> focusZUm;  // planes (empty: the scenes'); several: a stack
  int frames = 1;                // N frames of the observation (reported when framesAsked)
  bool framesAsked = false;
  double sweepLo = 0, sweepHi = 0;  // photons per fluorophore (0: the scene's ÷ 100 and × 100)
  int sweepPoints = 13;
  double target = 0.95;  // correctness to reach
  int samplings = 16;    // random samplings per hypothesis for the labelling noise (0: not computed)
  RenderSettings render{Algorithm::Auto, Backend::Auto};
  int threads = 0;
};

struct PlanResult {
  Json report;
  std::vector<Image> klMap;  // KL(A‖B) per pixel, one image per plane (nats)
  std::vector<Image> expectedA, expectedB;  // expected photons per plane at the scenes' photon budget
};

// The first image-geometry or camera key whose values differ between the scenes ("" when none).
std::string firstDifferingKey(const Scene& a, const Scene& b);

// The scene with every specimen's labelling in expectation mode (its mean image, no sampling noise).
Scene expectationScene(const Scene& scene);

// Expected photons per plane (the camera's photons_per_fluorophore × image + background) of a scene's render.
std::vector<Image> expectedPhotons(Pipeline& pipeline, const Scene& scene, const PlanOptions& options,
                                   double photonsPerFluorophore);

// A against B. Throws Error naming the first key that differs when the geometry or camera differ.
PlanResult planHypotheses(Pipeline& pipeline, const Scene& a, const Scene& b, const PlanOptions& options);

// The Fisher information and Cramér–Rao bound on the number at `key` of a scene, by central differences of
// the expected image (the step halved until the information changes by under 1%). build turns a scene
// document into a scene (the caller's flags applied).
PlanResult planParameter(Pipeline& pipeline, const Json& doc, const std::string& key,
                         const std::function<Scene(const Json&)>& build, const PlanOptions& options);

}  // namespace fluorosim
