#include "app/gui/state/hypothesis_state.h"

#include "render/base/error.h"
#include "render/scene/scene.h"

namespace fluorosim::app {

Json variantSceneJson(const Json& sceneA, const HypothesisVariant& v) {
  if (v.mode == HypothesisVariant::File) {
    if (v.file.empty()) throw Error("hypothesis B: choose a scene file");
    return readJsonFile(v.file);
  }
  Json b = sceneA;
  if (!b.contains("specimens") || !b["specimens"].is_array() || v.specimen < 0 ||
      v.specimen >= static_cast<int>(b["specimens"].size()))
    throw Error("hypothesis B: the scene has no specimens[" + std::to_string(v.specimen) + "]");
  if (v.mode == HypothesisVariant::Hide) {
    b["specimens"].erase(static_cast<size_t>(v.specimen));
    return b;
  }
  Json& s = b["specimens"][static_cast<size_t>(v.specimen)];
  Json p = s.contains("position_um") ? s["position_um"] : Json::array({0.0, 0.0, 0.0});
  for (size_t k = 0; k < 3; ++k) p[k] = p[k].get<double>() + v.shiftUm[k];
  s["position_um"] = p;
  return b;
}

std::string hypothesisKey(const Json& sceneA, const HypothesisVariant& v, double focusZUm) {
  return sceneA.dump() + "|" + std::to_string(v.mode) + "," + std::to_string(v.specimen) + "," +
         std::to_string(v.shiftUm[0]) + "," + std::to_string(v.shiftUm[1]) + "," + std::to_string(v.shiftUm[2]) + "," +
         v.file + "|" + std::to_string(focusZUm);
}

HypothesisSummary compareHypotheses(Pipeline& pipeline, const Json& sceneA, const std::string& file,
                                    const std::string& baseDir, const HypothesisVariant& variant, double focusZUm,
                                    const RenderSettings& render) {
  HypothesisSummary out;
  try {
    Scene a = parseScene(sceneA, file.empty() ? "open scene" : file, baseDir);
    std::string bFile = variant.mode == HypothesisVariant::File ? variant.file : "hypothesis B";
    std::string bDir = variant.mode == HypothesisVariant::File && variant.file.find('/') != std::string::npos
                           ? variant.file.substr(0, variant.file.find_last_of('/'))
                           : baseDir;
    Scene b = parseScene(variantSceneJson(sceneA, variant), bFile, bDir);
    PlanOptions o;
    o.focusZUm = {focusZUm};
    o.sweepPoints = 7;
    o.samplings = 4;
    o.render = render;
    PlanResult r = planHypotheses(pipeline, a, b, o);
    out.report = r.report;
    out.expectedA = r.expectedA.at(0);
    out.expectedB = r.expectedB.at(0);
    out.klMap = r.klMap.at(0);
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

}  // namespace fluorosim::app
