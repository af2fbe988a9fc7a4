#include "app/gui/state/render_controls.h"

#include <cstdio>

namespace fluorosim::app {

PipelineJob makePipelineJob(const SceneDocument& doc, double focusZUm, const RenderControls& settings) {
  PipelineJob job;
  job.scene = doc.scene();
  job.revisions = doc.revisions();
  job.focusZUm = focusZUm;
  job.algorithm = settings.algorithm;
  job.backend = settings.backend;
  job.noise = settings.noise;
  job.noiseFrame = settings.noiseFrame;
  job.shownSpecimens = settings.shownSpecimens;
  return job;
}

bool JobSubmitter::submitIfChanged(RenderWorker& pipeline, const SceneDocument& doc, double focusZUm,
                                   const RenderControls& settings) {
  char key[256];
  std::string shown;
  for (int s : settings.shownSpecimens) shown += std::to_string(s) + ",";
  std::snprintf(key, sizeof key, "%llu|%.17g|%s|%s|%d|%u|%s", static_cast<unsigned long long>(doc.changeCount()),
                focusZUm, settings.algorithm.c_str(), settings.backend.c_str(), settings.noise ? 1 : 0,
                settings.noiseFrame, shown.c_str());
  if (key == key_) return false;
  key_ = key;
  submittedChange_ = doc.changeCount();
  pipeline.submit(makePipelineJob(doc, focusZUm, settings));
  return true;
}

}  // namespace fluorosim::app
