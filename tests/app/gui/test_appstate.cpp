// The app's window-less state: the scene document (edits, undo/redo, dirty flags,
// save/load, autosave), the render pipeline's stage caching, the schema controls that
// drive the editors, and the comparison tools (NCC, experimental plane).
#include <catch2/catch.hpp>

#include <cmath>

#include "app/gui/analysis.h"
#include "app/gui/colormap.h"
#include "app/gui/render_worker.h"
#include "app/gui/scene_document.h"
#include "app/gui/schema_controls.h"
#include "render/base/error.h"
#include "render/camera/camera.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"
#include "render/scene/scene_schema.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;
using namespace fluorosim::app;

namespace {
// A tetrahedron OBJ (µm) for mesh-path tests.
const char* kTetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

// A job rendering the document's scene with the reference algorithm on a backend.
PipelineJob referenceJob(const SceneDocument& doc, const std::string& backend) {
  PipelineJob j;
  j.scene = doc.scene();
  j.revisions = doc.revisions();
  j.algorithm = "reference";
  j.backend = backend;
  return j;
}

// The scene's plane at z = 0 straight through reference/cpu (no pipeline).
Image referencePlane(const Scene& scene) {
  Fluorophores f = sampleScene(scene);
  Psf psf = makePsf(scene.psf);
  RenderRequest rq;
  rq.fluorophores = &f;
  rq.psf = &psf;
  rq.geometry = scene.image;
  rq.focalZUm = {0.0};
  return makeEngine("reference", "cpu")->render(rq).stack.planes.at(0);
}

Json smallScene() {
  return Json::parse(R"({
    "seed": 5,
    "image": {"width": 24, "height": 20, "pixel_um": 0.1, "model": "point-lookup"},
    "focus": {"z_um": 0.0},
    "psf": {"model": "gaussian", "size": [15, 15, 11], "voxel_um": [0.1, 0.1, 0.2]},
    "specimens": [{"name": "a", "geometry": {"type": "sphere", "radius_um": 0.5, "resolution": 1},
                   "labeling": {"mode": "surface", "count": 50, "exact_count": true}}]
  })");
}

void addSphere(Json& j) {
  j["specimens"].push_back(Json{{"name", "b"}, {"geometry", {{"type", "sphere"}, {"radius_um", 0.3}}}});
}
}  // namespace

TEST_CASE("document: add, move, undo and redo edit the scene and its undo stack", "[appstate]") {
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  REQUIRE(doc.scene().specimens.size() == 1);
  CHECK_FALSE(doc.canUndo());
  CHECK(doc.edit("add sphere", addSphere) == "");
  CHECK(doc.scene().specimens.size() == 2);
  CHECK(doc.modified());
  CHECK(doc.edit("move", [](Json& j) { j["specimens"][1]["position_um"] = {1.0, 2.0, 3.0}; }) == "");
  CHECK(doc.scene().specimens[1].transform.translationUm == Vec3{1, 2, 3});
  CHECK(doc.undoLabel() == "move");
  doc.undo();
  CHECK(doc.scene().specimens[1].transform.translationUm == Vec3{0, 0, 0});
  doc.undo();
  CHECK(doc.scene().specimens.size() == 1);
  CHECK_FALSE(doc.canUndo());
  CHECK(doc.redoLabel() == "add sphere");
  doc.redo();
  doc.redo();
  CHECK(doc.scene().specimens.size() == 2);
  CHECK(doc.scene().specimens[1].transform.translationUm == Vec3{1, 2, 3});
  // A new edit after undo drops the redo branch.
  doc.undo();
  CHECK(doc.edit("rename", [](Json& j) { j["specimens"][0]["name"] = "renamed"; }) == "");
  CHECK_FALSE(doc.canRedo());
}

TEST_CASE("document: a drag is one undo step and bad edits are refused with the key path", "[appstate]") {
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  for (int k = 1; k <= 5; ++k)
    doc.edit("move", [k](Json& j) { j["specimens"][0]["position_um"] = {0.1 * k, 0.0, 0.0}; }, "drag");
  doc.endMerge();
  CHECK(doc.scene().specimens[0].transform.translationUm[0] == Approx(0.5));
  doc.undo();
  CHECK(doc.scene().specimens[0].transform.translationUm[0] == 0);
  CHECK_FALSE(doc.canUndo());

  Json before = doc.json();
  std::string err = doc.edit("bad", [](Json& j) { j["specimens"][0]["labeling"]["density_per_um2"] = "high"; });
  CHECK(err.find("specimens[0].labeling") != std::string::npos);
  CHECK(doc.json() == before);
  CHECK(doc.canRedo());  // a refused edit leaves the undo history alone
}

TEST_CASE("document: stage revisions move only for the stages an edit touches", "[appstate]") {
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  StageRevisions r0 = doc.revisions();
  doc.edit("focus", [](Json& j) { j["focus"]["z_um"] = 0.4; });
  StageRevisions r1 = doc.revisions();
  CHECK(r1.sampling == r0.sampling);
  CHECK(r1.psf == r0.psf);
  CHECK(r1.camera == r0.camera);
  CHECK(r1.image == r0.image + 1);
  doc.edit("noise", [](Json& j) { j["camera"] = Json{{"model", "gaussian"}, {"gaussian_sigma", 1.0}}; });
  StageRevisions r2 = doc.revisions();
  CHECK(r2.sampling == r1.sampling);
  CHECK(r2.camera == r1.camera + 1);
  doc.edit("na", [](Json& j) { j["psf"]["na"] = 1.2; });
  StageRevisions r3 = doc.revisions();
  CHECK(r3.psf == r2.psf + 1);
  CHECK(r3.sampling == r2.sampling);
  doc.edit("move", [](Json& j) { j["specimens"][0]["position_um"] = {0.1, 0.0, 0.0}; });
  CHECK(doc.revisions().sampling == r3.sampling + 1);
  CHECK(doc.revisions().psf == r3.psf);
  doc.undo();  // undo moves the revision again (the stage must re-run)
  CHECK(doc.revisions().sampling == r3.sampling + 2);
}

TEST_CASE("document: save and load round-trip and relative mesh paths survive a move", "[appstate]") {
  test::TempDir dir;
  std::string sub = dir.file("a");
  REQUIRE(std::system(("mkdir -p '" + sub + "' '" + dir.file("b") + "'").c_str()) == 0);
  test::writeText(sub + "/tet.obj", kTetra);
  Json j = smallScene();
  j["name"] = "kept";
  j["specimens"].push_back(Json{{"geometry", {{"type", "mesh"}, {"file", "tet.obj"}}}, {"labeling", {{"count", 10}}}});
  test::writeText(sub + "/scene.json", j.dump());

  SceneDocument doc;
  doc.load(sub + "/scene.json");
  CHECK_FALSE(doc.modified());
  doc.edit("move", [](Json& s) { s["specimens"][0]["position_um"] = {0.25, 0.0, 0.0}; });
  CHECK(doc.modified());
  doc.save(sub + "/same.json");
  CHECK_FALSE(doc.modified());
  SceneDocument same;
  same.load(sub + "/same.json");
  CHECK(same.json() == doc.json());  // same folder: paths kept as written
  CHECK(same.json()["name"] == "kept");
  CHECK(same.json()["specimens"][1]["geometry"]["file"] == "tet.obj");

  doc.save(dir.file("b/moved.json"));
  SceneDocument moved;
  moved.load(dir.file("b/moved.json"));
  std::string f = moved.json()["specimens"][1]["geometry"]["file"];
  CHECK(f[0] == '/');
  CHECK(specimenMesh(moved.scene(), 1).triangles.size() == 4);  // the mesh still loads
  CHECK(moved.scene().specimens[0].transform.translationUm[0] == 0.25);
}

TEST_CASE("document: opening a bad file keeps the open scene, its edits and its undo stack", "[appstate]") {
  test::TempDir dir;
  SceneDocument doc;
  doc.loadJson(smallScene(), dir.file("open.json"), dir.path);
  doc.edit("move", [](Json& s) { s["specimens"][0]["position_um"] = {0.5, 0.0, 0.0}; });
  const Json before = doc.json();
  const uint64_t changes = doc.changeCount();
  test::writeText(dir.file("truncated.json"), "{\"image\": {\"width\": 64,");
  test::writeText(dir.file("unknown.json"), "{\"imgae\": {}}");
  Json missing = smallScene();
  missing["specimens"].push_back(Json{{"geometry", {{"type", "mesh"}, {"file", "nowhere.obj"}}}});
  test::writeText(dir.file("missing.json"), missing.dump());
  for (const char* bad : {"truncated.json", "unknown.json", "missing.json", "absent.json"}) {
    INFO(bad);
    std::string message;
    try {
      doc.load(dir.file(bad));
    } catch (const Error& e) {
      message = e.what();
    }
    CHECK(message.find(bad) != std::string::npos);  // the error names the file
    CHECK(doc.json() == before);
    CHECK(doc.path() == dir.file("open.json"));
    CHECK(doc.changeCount() == changes);
    CHECK(doc.modified());
  }
  doc.undo();  // the undo stack survived
  CHECK(doc.json()["specimens"][0].value("position_um", Json::array()) != before["specimens"][0]["position_um"]);
}

TEST_CASE("autosave: written after a change, restored as unsaved work, discarded on clean exit", "[appstate]") {
  test::TempDir dir;
  Autosave as(dir.file("state/fluorosim/autosave.json"));
  SceneDocument doc;
  doc.loadJson(smallScene(), dir.file("orig.json"), dir.path);
  CHECK_FALSE(as.update(doc, 100.0));  // nothing changed yet
  doc.edit("add", addSphere);
  CHECK(as.update(doc, 100.0, 10));
  CHECK(as.pending());
  CHECK_FALSE(as.update(doc, 101.0, 10));  // no new change
  doc.edit("move", [](Json& s) { s["specimens"][1]["position_um"] = {0.0, 1.0, 0.0}; });
  CHECK_FALSE(as.update(doc, 105.0, 10));  // too soon
  CHECK(as.update(doc, 111.0, 10));

  SceneDocument restored;
  as.restore(restored);
  CHECK(restored.json() == doc.json());
  CHECK(restored.modified());
  CHECK(restored.path() == dir.file("orig.json"));
  as.discard();
  CHECK_FALSE(as.pending());
}

TEST_CASE("pipeline: renders what the reference engine renders and focus and noise re-run only their stages", "[appstate]") {
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  RenderWorker pipe([](const std::string& a, const std::string& b) { return makeEngine(a, b); });
  auto job = [&](double z, bool noise) {
    PipelineJob j;
    j.scene = doc.scene();
    j.revisions = doc.revisions();
    j.focusZUm = z;
    j.algorithm = "reference";
    j.backend = "cpu";
    j.noise = noise;
    return j;
  };
  pipe.submit(job(0.0, true));
  pipe.waitIdle();
  auto r = pipe.latest();
  REQUIRE(r);
  REQUIRE(r->error == "");
  CHECK(r->engineName == "reference/cpu");
  // Independent: the same inputs straight through the engine.
  Image direct = referencePlane(doc.scene());
  REQUIRE(r->shown->pixels.size() == direct.pixels.size());
  for (size_t k = 0; k < direct.pixels.size(); ++k) CHECK(r->shown->pixels[k] == direct.pixels[k]);
  CHECK(r->fluorophores->size() == 50);
  // The stage times: each measured, together no more than the job's wall time.
  const PipelineResult::StageTimes& st = r->stages;
  CHECK(st.sampleMs > 0);
  CHECK(st.psfMs > 0);
  CHECK(st.renderMs > 0);
  CHECK(st.cameraMs >= 0);
  CHECK(st.sampleMs + st.psfMs + st.renderMs + st.cameraMs <= r->stageMs + 1e-6);

  pipe.submit(job(0.3, true));
  pipe.waitIdle();
  PipelineCounters c = pipe.counters();
  CHECK(c.sampled == 1);
  CHECK(c.psfMade == 1);
  CHECK(c.rendered == 2);
  CHECK(pipe.latest()->focusZUm == 0.3);

  doc.edit("noise", [](Json& j) { j["camera"] = Json{{"model", "gaussian"}, {"gaussian_sigma", 2.0}}; });
  pipe.submit(job(0.3, true));
  pipe.waitIdle();
  c = pipe.counters();
  CHECK(c.rendered == 2);  // the camera does not re-convolve
  CHECK(c.cameraApplied == 1);
  r = pipe.latest();
  CHECK(r->shown->pixels != r->expected->pixels);

  pipe.submit(job(0.3, false));  // noise off shows the expected image
  pipe.waitIdle();
  CHECK(pipe.latest()->shown->pixels == pipe.latest()->expected->pixels);
  CHECK(pipe.counters().rendered == 2);

  // An unavailable backend is an error on the result, and the last image stays.
  PipelineJob bad = job(0.3, false);
  bad.backend = "nonexistent";
  pipe.submit(bad);
  pipe.waitIdle();
  CHECK_FALSE(pipe.latest()->error.empty());
  CHECK(pipe.latest()->shown);
}

TEST_CASE("pipeline: auto backend falls back in order cuda, gl, cpu and says why", "[appstate]") {
  std::vector<std::string> tried;
  RenderWorker pipe([&](const std::string& a, const std::string& b) -> std::unique_ptr<Engine> {
    tried.push_back(b);
    if (b != "cpu") throw Error(b + " absent");
    return makeEngine(a, b);
  });
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  PipelineJob j;
  j.scene = doc.scene();
  j.revisions = doc.revisions();
  j.backend = "auto";
  pipe.submit(j);
  pipe.waitIdle();
  CHECK(tried == std::vector<std::string>{"cuda", "gl", "cpu"});
  CHECK(pipe.latest()->engineName == "reference/cpu");
  CHECK(pipe.latest()->backendNotes.find("gl unavailable: gl absent") != std::string::npos);  // the factory's words
}

namespace {
// A GPU engine whose device fails: every render and camera call throws, as a lost device does.
class FailingGpuEngine : public Engine {
 public:
  std::string name() const override { return "reference/cuda"; }
  RenderResult render(const RenderRequest&) override { throw Error("CUDA: render: out of memory"); }
  void applyCamera(Image&, const CameraKernelParams&, int) override { throw Error("CUDA: camera: device lost"); }
};
}  // namespace

TEST_CASE("pipeline: a failing GPU engine falls back to the CPU, says so and keeps the scene", "[appstate]") {
  RenderWorker pipe([&](const std::string& a, const std::string& b) -> std::unique_ptr<Engine> {
    if (b == "cuda") return std::make_unique<FailingGpuEngine>();
    return makeEngine(a, b);
  });
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  doc.edit("camera", [](Json& j) { j["camera"] = Json{{"model", "scmos"}, {"photons_per_fluorophore", 200}}; });
  PipelineJob j = referenceJob(doc, "cuda");
  pipe.submit(j);
  pipe.waitIdle();
  auto r = pipe.latest();
  REQUIRE(r);
  CHECK(r->error == "");
  CHECK(r->engineName == "reference/cpu");
  CHECK(r->fallback.find("reference/cuda failed (CUDA: render: out of memory)") != std::string::npos);
  // The image is the CPU's: the reference render through the scene's camera.
  Image want = referencePlane(doc.scene());
  applyCamera(want, doc.scene().camera, doc.scene().seed);
  REQUIRE(r->shown);
  CHECK(r->shown->pixels == want.pixels);
  // The document is untouched, and later jobs stay on the CPU.
  CHECK(doc.scene().camera.model == CameraModel::Scmos);
  j.noiseFrame = 3;
  pipe.submit(j);
  pipe.waitIdle();
  CHECK(pipe.latest()->engineName == "reference/cpu");
  CHECK(pipe.latest()->error == "");
  CHECK(pipe.latest()->shown->pixels != want.pixels);  // frame 3 is a new noise draw
}

namespace {
// A GPU engine that renders (through the CPU reference) but whose camera fails, as a context
// without a needed feature would.
class CameraFailingEngine : public Engine {
 public:
  std::string name() const override { return "reference/gl"; }
  RenderResult render(const RenderRequest& rq) override { return inner_->render(rq); }
  void applyCamera(Image&, const CameraKernelParams&, int) override { throw Error("gl: camera: no doubles"); }

 private:
  std::unique_ptr<Engine> inner_ = makeEngine("reference", "cpu");
};
}  // namespace

TEST_CASE("pipeline: a failing GPU camera falls back alone and the GPU engine keeps rendering", "[appstate]") {
  RenderWorker pipe([&](const std::string& a, const std::string& b) -> std::unique_ptr<Engine> {
    if (b == "gl") return std::make_unique<CameraFailingEngine>();
    if (b == "cuda") return std::make_unique<FailingGpuEngine>();
    return makeEngine(a, b);
  });
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  doc.edit("camera", [](Json& j) { j["camera"] = Json{{"model", "ccd"}, {"photons_per_fluorophore", 300}}; });
  PipelineJob j = referenceJob(doc, "gl");
  pipe.submit(j);
  pipe.waitIdle();
  auto r = pipe.latest();
  REQUIRE(r->error == "");
  CHECK(r->engineName == "reference/gl");  // it still renders
  CHECK(r->fallback.find("reference/gl camera failed (gl: camera: no doubles)") != std::string::npos);
  Image want = referencePlane(doc.scene());
  applyCamera(want, doc.scene().camera, doc.scene().seed);
  CHECK(r->shown->pixels == want.pixels);

}

namespace {
// A CPU engine that refuses its input, as every engine refuses a bad fluorophore.
class RefusingCpuEngine : public Engine {
 public:
  std::string name() const override { return "reference/cpu"; }
  RenderResult render(const RenderRequest&) override { throw Error("fluorophores: fluorophore 7: non-finite coordinate"); }
};
}  // namespace

TEST_CASE("pipeline: when the CPU refuses the job too, its error is the job's and the GPU engine stays", "[appstate]") {
  int cpuMade = 0, gpuMade = 0;
  RenderWorker pipe([&](const std::string&, const std::string& b) -> std::unique_ptr<Engine> {
    if (b == "cuda") return ++gpuMade, std::make_unique<FailingGpuEngine>();
    return ++cpuMade, std::make_unique<RefusingCpuEngine>();
  });
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  PipelineJob j = referenceJob(doc, "cuda");
  pipe.submit(j);
  pipe.waitIdle();
  CHECK(pipe.latest()->error == "fluorophores: fluorophore 7: non-finite coordinate");
  CHECK(pipe.latest()->fallback.empty());
  CHECK(cpuMade == 1);
  j.focusZUm = 0.1;  // the next job tries the GPU engine again (it was not replaced)
  pipe.submit(j);
  pipe.waitIdle();
  CHECK(gpuMade == 1);
  CHECK(cpuMade == 2);
}

TEST_CASE("pipeline: noise off shows the noise-free photons and a live frame is a new draw", "[appstate]") {
  RenderWorker pipe([](const std::string& a, const std::string& b) { return makeEngine(a, b); });
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  doc.edit("camera", [](Json& j) {
    j["camera"] = Json{{"model", "none"}, {"photons_per_fluorophore", 100}, {"background_photons", 2}};
  });
  PipelineJob j = referenceJob(doc, "cpu");
  j.noise = false;
  pipe.submit(j);
  pipe.waitIdle();
  auto r = pipe.latest();
  REQUIRE(r->error == "");
  // Model none still converts to photons: 100 x value + 2 (docs/camera.md).
  for (size_t k = 0; k < r->expected->pixels.size(); k += 37)
    CHECK(r->shown->pixels[k] == Approx(100.0 * r->expected->pixels[k] + 2).epsilon(1e-6));
  doc.edit("camera", [](Json& jj) { jj["camera"] = Json{{"model", "emccd"}, {"photons_per_fluorophore", 100}}; });
  j.scene = doc.scene();
  j.revisions = doc.revisions();
  j.noise = true;
  pipe.submit(j);
  pipe.waitIdle();
  std::vector<float> f0 = pipe.latest()->shown->pixels;
  pipe.submit(j);  // the same frame: nothing re-runs
  pipe.waitIdle();
  CHECK(pipe.latest()->shown->pixels == f0);
  const int applied = pipe.counters().cameraApplied;
  j.noiseFrame = 1;
  pipe.submit(j);
  pipe.waitIdle();
  CHECK(pipe.counters().cameraApplied == applied + 1);
  CHECK(pipe.counters().rendered == 1);  // a new draw does not re-render
  CHECK(pipe.latest()->shown->pixels != f0);
}

TEST_CASE("pipeline: z-stack export writes every plane and can be cancelled", "[appstate]") {
  test::TempDir dir;
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  RenderWorker pipe([](const std::string& a, const std::string& b) { return makeEngine(a, b); });
  StackExport e;
  e.job.scene = doc.scene();
  e.job.backend = "cpu";
  e.planesUm = {-0.2, 0.0, 0.2};
  e.path = dir.file("stack.tif");
  pipe.exportStack(e);
  pipe.waitIdle();
  while (pipe.exporting()) {}
  CHECK(pipe.exportMessage() == "");
  TiffVolume v = readTiff(e.path);
  CHECK(v.depth == 3);
  CHECK(v.spacingZUm == Approx(0.2));
}

TEST_CASE("schema controls: key lists, choices, tooltips and slider bounds come from the scene schema", "[appstate]") {
  auto has = [](const SchemaObject& o, const char* k) { return o.find(k) != nullptr; };
  SchemaObject sphere = schemaView("geometry", Json{{"type", "sphere"}, {"radius_um", 1.0}});
  CHECK(sphere.keyNames() == std::vector<std::string>{"type", "radius_um", "resolution"});
  auto types = sceneSchemaObject("geometry").key("type").choices;
  CHECK(std::find(types.begin(), types.end(), "mesh") != types.end());
  CHECK(has(schemaView("psf", Json{{"model", "gaussian"}}), "na"));
  CHECK(!has(schemaView("psf", Json{{"model", "gaussian"}}), "ti0_um"));  // the objective's custom branch asks this
  CHECK(has(schemaView("psf", Json{{"model", "gibson-lanni"}}), "ti0_um"));
  CHECK(sceneSchemaObject("labeling").key("mode").choices == std::vector<std::string>{"surface", "volume"});
  CHECK(has(schemaView("camera", Json::object()), "frame"));
  // Tooltips: description, unit, default and range.
  const SchemaKey& pixel = sceneSchemaObject("image").key("pixel_um");
  CHECK(schemaTooltip(pixel) == pixel.description + "\nunit: um\ndefault: 0.065\nrange: > 0");
  CHECK(schemaTooltip(schemaView("camera", Json{{"model", "emccd"}}).key("em_gain")).find("default: 300.0") !=
        std::string::npos);
  // Bounds: qe slides over [0, 1]; a positive key's drag stops just above 0; an unbounded key is not clamped.
  ControlRange qe = controlRange(sceneSchemaObject("camera").key("qe"));
  CHECK((qe.clamped && qe.slider && qe.lo == 0 && qe.hi == 1));
  ControlRange px = controlRange(pixel);
  CHECK((px.clamped && !px.slider && px.lo > 0 && px.lo < 1e-6 && px.hi > 1e100));
  ControlRange level = controlRange(sphere.key("resolution"));
  CHECK((level.slider && level.lo == 0 && level.hi == 8));
  CHECK(!controlRange(sceneSchemaObject("camera").key("offset_adu")).clamped);
}

TEST_CASE("analysis: NCC, rescaling, the experimental plane and the profile CSV", "[appstate]") {
  std::vector<float> a{1, 4, 2, 8, 5}, b, c;
  for (float x : a) b.push_back(2 * x + 3), c.push_back(-x);
  CHECK(normalizedCrossCorrelation(a, b) == Approx(1));
  CHECK(normalizedCrossCorrelation(a, c) == Approx(-1));
  rescaleToRange(a, b);
  CHECK(a == b);

  // A 3-plane stack, 4x2 px of 0.2 µm, plane k filled with 100k + pixel index.
  TiffVolume st;
  st.width = 4, st.height = 2, st.depth = 3;
  for (int k = 0; k < 3; ++k)
    for (int q = 0; q < 8; ++q) st.data.push_back(static_cast<float>(100 * k + q));
  ImageGeometry target = ImageGeometry::centred(8, 4, 0.1);  // same field, half the pixel
  int plane = -1;
  Image e = experimentPlane(st, 0.2, 0.5, -0.5, 0.4, target, &plane);
  CHECK(plane == 2);  // (0.4 + 0.5) / 0.5 = 1.8 -> 2
  CHECK(e.at(0, 0) == 200);
  CHECK(e.at(1, 1) == 200);
  CHECK(e.at(2, 0) == 201);
  CHECK(e.at(7, 3) == 207);
  Image wide = experimentPlane(st, 0.2, 0.5, -0.5, 0.0, ImageGeometry::centred(12, 4, 0.1));
  CHECK(std::isnan(wide.at(0, 0)));  // outside the stack
  CHECK(wide.at(2, 0) == 100);

  CHECK(profileCsv({0, 0.5}, {"sim"}, {{1, 2}}) == "position_um,sim\n0,1\n0.5,2\n");
}

TEST_CASE("colormaps and auto-contrast", "[appstate]") {
  auto px = mapToRgba({0, 5, 10, std::nanf("")}, 0, 10, 0);
  CHECK(px[0] == 0);
  CHECK(px[4] == 128);
  CHECK(px[8] == 255);
  CHECK(px[15] == 255);
  std::vector<float> v;
  for (int k = 0; k <= 100; ++k) v.push_back(static_cast<float>(k));
  float lo, hi;
  autoContrast(v, 0, 100, lo, hi);
  CHECK(lo == 0);
  CHECK(hi == 100);
  autoContrast(v, 5, 95, lo, hi);
  CHECK(lo == 5);
  CHECK(hi == 95);
}

namespace {
// A GPU engine that computes the point-lookup model only (as the CUDA engines do for now).
class PointLookupOnlyEngine : public Engine {
 public:
  std::string name() const override { return "reference/cuda"; }
  bool computes(ImageModel m) const override { return m == ImageModel::PointLookup; }
  RenderResult render(const RenderRequest& rq) override {
    REQUIRE(rq.imageModel == ImageModel::PointLookup);
    return makeEngine("reference", "cpu")->render(rq);
  }
};
}  // namespace

TEST_CASE("pipeline: backend auto renders a model its chosen engine does not compute on the next backend", "[appstate]") {
  std::vector<std::string> made;
  fluorosim::Pipeline pipeline([&](Algorithm a, Backend b) -> std::unique_ptr<Engine> {
    made.push_back(backendName(b));
    if (b == Backend::Cuda) return std::make_unique<PointLookupOnlyEngine>();
    if (b == Backend::Gl) throw Error("gl absent");
    return makeEngine(a, b);
  });
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  Scene s = doc.scene();
  RenderSettings rs;
  rs.backend = Backend::Auto;
  s.imageModel = ImageModel::PointLookup;
  Expected pl = pipeline.expected(s, rs);
  CHECK(pl.engine == "reference/cuda");
  s.imageModel = ImageModel::PixelIntegrated;
  Expected pi = pipeline.expected(s, rs);
  CHECK(pi.engine == "reference/cpu");
  CHECK(pi.fallback.empty());  // not a failure: a choice
  CHECK_THAT(pi.report.notes, Catch::Contains("backend auto chose cpu for the pixel-integrated model (cuda does not "
                                              "compute it yet; gl unavailable: gl absent)"));
  CHECK(made == std::vector<std::string>{"cuda", "gl", "cpu"});
  // The same image as the CPU's reference renders for the model.
  fluorosim::Pipeline cpu;
  RenderSettings ref;
  CHECK(cpu.expected(s, ref).stack->planes[0].pixels == pi.stack->planes[0].pixels);
  // Back to point-lookup: the chosen engine again.
  s.imageModel = ImageModel::PointLookup;
  CHECK(pipeline.expected(s, rs, {0.1}).engine == "reference/cuda");
}

TEST_CASE("pipeline: an engine asked for a model it does not compute hands that request to the CPU and stays", "[appstate]") {
  fluorosim::Pipeline pipeline([&](Algorithm a, Backend b) -> std::unique_ptr<Engine> {
    if (b == Backend::Cuda) return std::make_unique<PointLookupOnlyEngine>();
    return makeEngine(a, b);
  });
  SceneDocument doc;
  doc.loadJson(smallScene(), "", ".");
  Scene s = doc.scene();
  s.imageModel = ImageModel::PixelIntegrated;
  RenderSettings rs;
  rs.backend = Backend::Cuda;
  Expected pi = pipeline.expected(s, rs);
  CHECK(pi.engine == "reference/cpu");
  CHECK(pi.fallback.empty());
  CHECK_THAT(pi.report.notes, Catch::Contains("reference/cuda does not compute the pixel-integrated model yet; "
                                              "reference/cpu rendered it"));
  s.imageModel = ImageModel::PointLookup;
  CHECK(pipeline.expected(s, rs).engine == "reference/cuda");  // the GPU engine was kept
}
