#pragma once
// Fitting a scene to an experimental image or stack (docs/fitting.md): the free parameters are numeric scene
// key paths; the objective is the negative log-likelihood of the data under the scene's camera model, computed
// from the camera's exact pmf (render/analysis/camera_likelihood.h) on expectation images (every labelling in
// expectation mode) rendered by the pipeline; NLopt's BOBYQA minimises it within bounds. Uncertainty: the
// observed Fisher information (the Hessian of the negative log-likelihood at the optimum, by central
// differences) and profile-likelihood 95% intervals. Least squares and normalised cross-correlation are there
// for data whose camera is unknown, without error bars. The report keys are a contract (issue 22).
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "render/base/image.h"
#include "render/base/json_util.h"
#include "render/pipeline/pipeline.h"
#include "render/scene/scene.h"

namespace fluorosim {

enum class FitObjective { Likelihood, LeastSquares, Ncc };
FitObjective parseFitObjective(const std::string& name);  // likelihood | least-squares | ncc
const char* fitObjectiveName(FitObjective o);

struct FitOptions {
  std::vector<std::string> free;                                 // key paths, in report order
  std::map<std::string, std::pair<double, double>> bounds;      // per key (default: start ± max(1, |start|/2))
  std::vector<double> focusZUm;                                  // the data's planes (empty: the scene's)
  int roi[4] = {0, 0, 0, 0};                                     // x0, y0, x1, y1 (end exclusive); x1 = 0: all
  FitObjective objective = FitObjective::Likelihood;
  bool profile = true;  // profile-likelihood intervals (likelihood only)
  int starts = 1;       // more: also starts drawn uniformly within the bounds (fixed seed), the best kept
  int maxEvaluations = 3000;
  int bootstrap = 0;    // parametric bootstrap replicates (likelihood only; 0: none)
  RenderSettings render{Algorithm::Auto, Backend::Cpu};
  int threads = 0;
};

struct FitResult {
  Json report;
  Json fitted;                // the scene document with the estimates
  std::vector<Image> model;   // the fitted scene's mean record per plane (the camera's output units)
  std::vector<Image> residual;  // data − model
};

// data: the recorded planes in the camera's output units (as render writes them); build turns a scene document
// into a scene (the caller's flags applied). Throws Error naming the file and key or the data problem.
FitResult fitScene(Pipeline& pipeline, const Json& doc, const std::function<Scene(const Json&)>& build,
                   const std::vector<Image>& data, const std::string& dataFile, const FitOptions& options);

}  // namespace fluorosim
