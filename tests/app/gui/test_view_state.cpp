// The app's view state (app/gui/state/): the focal plane is view state, not a document edit:
// moving it re-runs only the render and camera stages and leaves the document (JSON, revisions,
// undo stack) alone, while saving still writes it. And the background analyses' functions.
#include <catch2/catch.hpp>

#include <chrono>
#include <thread>

#include "app/gui/analysis_jobs.h"
#include "app/gui/render_worker.h"
#include "app/gui/scene_document.h"
#include "app/gui/state/focal_plane.h"
#include "app/gui/state/render_controls.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;
using namespace fluorosim::app;

namespace {
// A small scene with a noisy camera, so the camera stage runs (and is counted) on every render.
Json noisyScene() {
  return Json::parse(R"({
    "seed": 5,
    "image": {"width": 24, "height": 20, "pixel_um": 0.1},
    "focus": {"z_um": 0.2},
    "psf": {"model": "gaussian", "size": [15, 15, 11], "voxel_um": [0.1, 0.1, 0.2]},
    "camera": {"model": "gaussian", "gaussian_sigma": 2.0},
    "specimens": [{"name": "a", "geometry": {"type": "sphere", "radius_um": 0.5, "resolution": 1},
                   "labeling": {"mode": "surface", "count": 50, "exact_count": true}}]
  })");
}

RenderControls cpuReference() {
  RenderControls rs;
  rs.algorithm = "reference";
  rs.backend = "cpu";
  return rs;
}
}  // namespace

TEST_CASE("view state: moving the focal plane is no document edit and re-runs only render and camera", "[appstate]") {
  SceneDocument doc;
  doc.loadJson(noisyScene(), "", ".");
  RenderWorker pipe([](const std::string& a, const std::string& b) { return makeEngine(a, b); });
  const RenderControls rs = cpuReference();
  FocalPlane focus;
  resetFocalPlane(focus, doc.scene());
  focus.stepUm = doc.scene().psf.voxelUm[2];
  CHECK(focus.zUm == 0.2);  // opens at the scene's focus

  JobSubmitter submitter;
  REQUIRE(submitter.submitIfChanged(pipe, doc, focus.zUm, rs));
  pipe.waitIdle();
  REQUIRE(pipe.latest()->error == "");
  const PipelineCounters c0 = pipe.counters();
  CHECK(c0.sampled == 1);
  CHECK(c0.rendered == 1);
  CHECK(c0.cameraApplied == 1);

  const Json json0 = doc.json();
  const StageRevisions rev0 = doc.revisions();
  const uint64_t change0 = doc.changeCount();

  // A slider drag: three planes, each shown (the z sweep and the -/+ keys move it the same way).
  for (double z : {0.25, 0.3, 0.2 + focus.stepUm * 2}) {
    focus.zUm = z;
    REQUIRE(submitter.submitIfChanged(pipe, doc, focus.zUm, rs));
    pipe.waitIdle();
    CHECK(pipe.latest()->focusZUm == z);
  }
  const PipelineCounters c1 = pipe.counters();
  CHECK(c1.sampled == c0.sampled);
  CHECK(c1.psfMade == c0.psfMade);
  CHECK(c1.rendered == c0.rendered + 3);
  CHECK(c1.cameraApplied == c0.cameraApplied + 3);
  // The document did not move: same JSON, same revisions, no change, no undo step, nothing unsaved.
  CHECK(doc.json() == json0);
  CHECK(doc.revisions() == rev0);
  CHECK(doc.changeCount() == change0);
  CHECK_FALSE(doc.canUndo());
  CHECK_FALSE(doc.modified());
  CHECK(doc.scene().focusZUm.front() == 0.2);
  // The same plane again submits nothing.
  CHECK_FALSE(submitter.submitIfChanged(pipe, doc, focus.zUm, rs));

  // Saving writes the plane on screen, so the file opens there; still no undo step.
  test::TempDir dir;
  doc.save(dir.file("s.json"), focus.zUm);
  CHECK_FALSE(doc.canUndo());
  CHECK_FALSE(doc.modified());
  SceneDocument reopened;
  reopened.load(dir.file("s.json"));
  CHECK(reopened.json()["focus"]["z_um"].get<double>() == focus.zUm);
  FocalPlane again;
  resetFocalPlane(again, reopened.scene());
  CHECK(again.zUm == focus.zUm);

  // A document edit is still an undo step that re-samples and is autosaved.
  doc.edit("brightness", [](Json& j) { j["specimens"][0]["brightness"] = 2.0; });
  CHECK(doc.canUndo());
  CHECK(doc.modified());
  Autosave autosave(dir.file("autosave.json"));
  CHECK(autosave.update(doc, 100.0));
  REQUIRE(submitter.submitIfChanged(pipe, doc, focus.zUm, rs));
  pipe.waitIdle();
  CHECK(pipe.counters().sampled == c1.sampled + 1);
}

TEST_CASE("view state: saving a z-stack scene keeps its stack", "[appstate]") {
  Json j = noisyScene();
  j["focus"] = Json{{"stack_um", {-0.2, 0.2, 0.1}}};
  SceneDocument doc;
  doc.loadJson(j, "", ".");
  FocalPlane focus;
  resetFocalPlane(focus, doc.scene());
  CHECK(focus.zUm == -0.2);  // the stack's first plane
  test::TempDir dir;
  doc.save(dir.file("stack.json"), 0.1);
  SceneDocument reopened;
  reopened.load(dir.file("stack.json"));
  CHECK(reopened.scene().isStack);
  CHECK(reopened.json()["focus"] == j["focus"]);
}

TEST_CASE("analysis jobs: the reference error and sampling noise of a result, off the UI thread", "[appstate]") {
  SceneDocument doc;
  doc.loadJson(noisyScene(), "", ".");
  RenderWorker pipe([](const std::string& a, const std::string& b) { return makeEngine(a, b); });
  pipe.submit(makePipelineJob(doc, 0.0, cpuReference()));
  pipe.waitIdle();
  auto r = pipe.latest();
  REQUIRE(r->error == "");
  AnalysisInputs in = analysisInputsOf(*r);
  REQUIRE(in.complete());
  CHECK(in.algorithm == "reference");
  // The reference against itself: no error.
  CHECK(pipe.post<std::string>([&](fluorosim::Pipeline& p) { return referenceErrorReport(in, p); })
            .get()
            .rfind("vs reference: rel L2 0.00e+00, max/peak 0.00e+00", 0) == 0);
  AnalysisJobs jobs(&pipe);
  jobs.samplingNoise.start([in](fluorosim::Pipeline& p) { return samplingNoiseReport(in, p); });
  CHECK(jobs.samplingNoise.running());
  while (!jobs.samplingNoise.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  CHECK_FALSE(jobs.samplingNoise.running());
  REQUIRE(jobs.samplingNoise.value());
  CHECK(jobs.samplingNoise.value()->rfind("sampling noise ", 0) == 0);
}
