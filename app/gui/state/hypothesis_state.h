#pragma once
// "Compare hypotheses" (docs/planning.md, docs/app.md): the open scene is hypothesis A; B is the open scene with
// one specimen moved or hidden, or another scene file. The planner runs on the render worker at the focal
// plane shown, and the panel shows both expected images, the evidence map and the numbers (window-less: tested).
#include <array>
#include <string>

#include "render/analysis/plan.h"
#include "render/base/image.h"
#include "render/base/json_util.h"

namespace fluorosim::app {

struct HypothesisVariant {
  enum Mode { Move = 0, Hide = 1, File = 2 };
  int mode = Move;
  int specimen = 0;                         // Move, Hide: the specimen changed in B
  std::array<float, 3> shiftUm{0.1f, 0, 0};  // Move: added to its position_um
  std::string file;                         // File: B's scene file
};

// B's scene document: the open scene's with the variant applied (a File variant reads the file). Throws Error
// naming the specimen index or the file.
Json variantSceneJson(const Json& sceneA, const HypothesisVariant& variant);

struct HypothesisSummary {
  std::string error;  // empty when the plan ran
  Json report;        // planHypotheses' report
  Image expectedA, expectedB, klMap;  // at the focal plane
};

// The panel's state: the variant, whether it re-plans when the scene, the plane or the variant change, and the
// key (scene, variant, plane) of the plan shown or running.
struct HypothesisPanelState {
  HypothesisVariant variant;
  bool live = true;
  std::string planned;
  bool open = false;
};
// The key of a plan: the scene document, the variant and the focal plane.
std::string hypothesisKey(const Json& sceneA, const HypothesisVariant& variant, double focusZUm);

// Plans A (sceneA) against B (the variant) at one focal plane, with a short sweep and a few samplings; errors
// come back as text.
HypothesisSummary compareHypotheses(Pipeline& pipeline, const Json& sceneA, const std::string& file,
                                    const std::string& baseDir, const HypothesisVariant& variant, double focusZUm,
                                    const RenderSettings& render);

}  // namespace fluorosim::app
