#pragma once
// The engine choice and noise settings of the app (view state, not part of the scene) and
// the job they make with the document and the focal plane. Window-less.
#include <cstdint>
#include <string>
#include <vector>

#include "app/gui/render_worker.h"
#include "app/gui/scene_document.h"

namespace fluorosim::app {

struct RenderControls {
  std::string algorithm = "auto", backend = "auto";
  bool noise = true;
  bool freezeNoise = false;  // off: a new noise draw for every frame shown (live mode)
  uint32_t noiseFrame = 0;   // added to the camera's frame
  double lastNoiseDrawS = 0;
  std::vector<int> shownSpecimens;  // empty: all (a lesson step may hide some)
};

// The worker job for the document's scene at focal plane focusZUm (PipelineJob::focusZUm).
PipelineJob makePipelineJob(const SceneDocument& doc, double focusZUm, const RenderControls& settings);

// Submits a job only when the document, the focal plane or the settings changed since the last.
class JobSubmitter {
 public:
  // Returns true when a job was submitted.
  bool submitIfChanged(RenderWorker& pipeline, const SceneDocument& doc, double focusZUm, const RenderControls& settings);
  // The document change count of the last job submitted.
  uint64_t submittedChange() const { return submittedChange_; }

 private:
  std::string key_;
  uint64_t submittedChange_ = 0;
};

}  // namespace fluorosim::app
