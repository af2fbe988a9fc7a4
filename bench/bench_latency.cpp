// The latency suite (docs/benchmarks.md, "Latency"): the app's pipeline (app/gui/render_worker.h, the worker the
// window submits to) driven headless as the app drives it, timing what a user waits for: from a change to the
// scene document (or the focal plane) to the finished result (image after the camera), per scene and backend.
// Scenes: the default scene and the first step of every lesson; actions: the first image (cold: an empty PSF
// disk cache; warm: the cache filled, a new worker), a focal-plane drag, a camera change, a density change
// (resampling), one specimen moved, a PSF parameter changed, and for lessons every step change. The display
// (colour map, texture upload) is the app's own and not part of it.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>

#include "app/gui/render_worker.h"
#include "app/gui/scene_document.h"
#include "bench_common.h"
#include "lessons/lesson.h"

namespace fluorosim::bench {

using app::NamedEngineFactory;
using app::PipelineJob;
using app::RenderWorker;
using app::SceneDocument;

namespace {

double nowMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct LatencyScene {
  std::string name;
  Json json;
  std::string baseDir;
  std::vector<Json> steps;  // lessons: the scene at every step (the first is json)
  double focusZUm = 0;
};

std::vector<LatencyScene> latencyScenes(bool smoke) {
  std::vector<LatencyScene> out;
  const std::string lessonsDir = findLessonsDir();
  const std::string defaultScene = lessonsDir.empty() ? "" : lessonsDir + "/../assets/default_scene.json";
  if (!defaultScene.empty() && std::filesystem::exists(defaultScene)) {
    SceneDocument d;
    d.load(defaultScene);
    out.push_back({"default_scene", d.json(), d.baseDir(), {}, d.scene().focusZUm.empty() ? 0 : d.scene().focusZUm[0]});
  }
  if (lessonsDir.empty()) return out;
  for (const std::string& name : listLessons(lessonsDir)) {
    Lesson lesson = loadLesson(name, lessonsDir);
    LatencyScene s;
    s.name = "lesson-" + name;
    s.baseDir = lesson.baseDir;
    for (size_t k = 0; k < lesson.steps.size(); ++k) s.steps.push_back(lessonStateAt(lesson, k).sceneJson);
    s.json = s.steps.front();
    LessonState st = lessonStateAt(lesson, 0);
    s.focusZUm = st.scene.focusZUm.empty() ? 0 : st.scene.focusZUm[0];
    out.push_back(std::move(s));
    if (smoke) break;
  }
  return out;
}

// Median and 95th percentile (nearest rank) of the samples.
void stats(std::vector<double> v, double& median, double& p95) {
  std::sort(v.begin(), v.end());
  median = v[v.size() / 2];
  p95 = v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(0.95 * v.size())) - 1)];
}

// The actions after the first image: each changes the document (or only the focal plane) a little, i-th time.
struct Action {
  const char* name;
  std::function<void(int)> change;
  bool moveFocus;
};

std::vector<Action> editActions(SceneDocument& doc) {
  return {
      {"focal-plane drag", [](int) {}, true},
      {"camera changed",
       [&doc](int i) { doc.edit("camera", [i](Json& j) { j["camera"]["photons_per_fluorophore"] = 20.0 + i + 1; }); },
       false},
      {"density changed",
       [&doc](int i) {
         doc.edit("density", [i](Json& j) {
           for (Json& sp : j["specimens"]) {
             Json& l = sp["labeling"];
             if (l.contains("density_per_um2")) l["density_per_um2"] = l["density_per_um2"].get<double>() * (1 + 0.02 * (i + 1));
             if (l.contains("count")) l["count"] = static_cast<long long>(l["count"].get<double>() * (1 + 0.02 * (i + 1)));
           }
         });
       },
       false},
      {"specimen moved",
       [&doc](int i) {
         doc.edit("move", [i](Json& j) {
           Json& p = j["specimens"][0]["position_um"];
           if (!p.is_array()) p = Json::array({0.0, 0.0, 0.0});
           p[0] = p[0].get<double>() + 0.01 * (i + 1);
         });
       },
       false},
      {"PSF changed", [&doc](int i) { doc.edit("na", [i](Json& j) { j["psf"]["na"] = 1.3 - 0.002 * (i + 1); }); },
       false},
  };
}

}  // namespace

void runLatency(Bench& b) {
  const Options& o = b.o;
  const int reps = o.smoke ? 2 : std::max(5, o.reps * 2);
  const std::string cache = "/tmp/fluorosim-latency-cache-" + std::to_string(::getpid());
  for (const LatencyScene& ls : latencyScenes(o.smoke))
    for (const std::string& backend : o.backends) {
      SceneDocument doc;
      doc.loadJson(ls.json, "", ls.baseDir);
      Row row;
      // The algorithm the app runs there: auto (GL has none: gather, its exact engine of either model).
      const std::string algorithm = backend == "gl" ? "gather" : "auto";
      row.suite = "latency", row.engine = algorithm + "/" + backend, row.backend = backend, row.scene = ls.name;
      row.width = doc.scene().image.width, row.height = doc.scene().image.height;
      auto jobOf = [&](double z) {
        PipelineJob j;
        j.scene = doc.scene();
        j.revisions = doc.revisions();
        j.focusZUm = z;
        j.algorithm = algorithm;
        j.backend = backend;
        j.noise = true;
        return j;
      };
      app::PipelineResult::StageTimes lastStages;
      auto emit = [&](const std::string& action, const std::vector<double>& ms, const std::string& error) {
        Row r = row;
        r.param = action;
        r.runs = static_cast<int>(ms.size());
        if (!error.empty()) {
          r.status = "failed";
          r.notes = error;
        } else {
          double med, p95;
          stats(ms, med, p95);
          r.wallMs = med;
          char note[160];
          const auto& st = lastStages;
          std::snprintf(note, sizeof note, "p95 %.1f ms; last: sample %.1f, PSF %.1f, render %.1f, camera %.1f", p95,
                        st.sampleMs, st.psfMs, st.renderMs, st.cameraMs);
          r.notes = note;
        }
        b.emit(r);
      };
      // One user action: change the document (or not), submit, wait for the result; its ms.
      auto timed = [&](RenderWorker& w, const std::function<void()>& change, double z, std::string& error) {
        const double t0 = nowMs();
        change();
        w.submit(jobOf(z));
        w.waitIdle();
        const double ms = nowMs() - t0;
        auto r = w.latest();
        if (r && !r->error.empty() && error.empty()) error = r->error;
        if (r) row.n = r->rendered ? r->rendered->size() : 0, lastStages = r->stages;
        return ms;
      };
      const NamedEngineFactory factory = [](const std::string& a, const std::string& be) { return makeEngine(a, be); };
      std::string error;
      // First image: a fresh PSF disk cache (cold), then a new worker on the filled cache (warm).
      std::filesystem::remove_all(cache);
      setenv("FLUOROSIM_CACHE_DIR", cache.c_str(), 1);
      std::vector<double> cold, warm;
      {
        RenderWorker w(factory);
        cold.push_back(timed(w, [] {}, ls.focusZUm, error));
      }
      RenderWorker w(factory);
      warm.push_back(timed(w, [] {}, ls.focusZUm, error));
      emit("first image, cold", cold, error);
      emit("first image, warm", warm, error);
      const Json json0 = doc.json();
      const std::vector<Action> actions = editActions(doc);
      for (const Action& a : actions) {
        std::vector<double> ms;
        std::string err;
        for (int i = 0; i < reps; ++i)
          ms.push_back(timed(w, [&] { a.change(i); }, a.moveFocus ? ls.focusZUm + 0.05 * (i + 1) : ls.focusZUm, err));
        emit(a.name, ms, err);
        doc.loadJson(json0, "", ls.baseDir);  // back to the scene as loaded
        w.submit(jobOf(ls.focusZUm));
        w.waitIdle();
      }
      if (ls.steps.size() > 1) {
        std::vector<double> ms;
        std::string err;
        for (size_t k = 1; k < ls.steps.size(); ++k)
          ms.push_back(timed(w, [&] { doc.loadJson(ls.steps[k], "", ls.baseDir); }, ls.focusZUm, err));
        emit("lesson step changed", ms, err);
      }
    }
  std::filesystem::remove_all(cache);
  unsetenv("FLUOROSIM_CACHE_DIR");
}

}  // namespace fluorosim::bench
