// The lesson runner and checker: renders each step through the ordinary pipeline
// (parseScene -> sampleScene -> makePsf -> makeEngine -> applyCamera), measures
// the images and evaluates the expectations.
#include <algorithm>
#include <cmath>
#include <memory>

#include "render/engine.h"
#include "render/lesson.h"
#include "render/limits.h"
#include "render/pipeline.h"
#include "render/psf_model.h"
#include "render/sampling_noise.h"
#include "sampling/error.h"

namespace fluorosim {

bool LessonRun::passed() const {
  int run = 0;
  for (const auto& s : steps)
    for (const auto& c : s.checks) {
      if (!c.passed) return false;
      ++run;
    }
  return run > 0 && missingFeatures.empty();
}

bool LessonRun::incomplete() const {
  if (!missingFeatures.empty()) return true;
  for (const auto& s : steps)
    if (!s.skipped.empty()) return true;
  return false;
}

int LessonRun::checksRun() const {
  int n = 0;
  for (const auto& s : steps) n += static_cast<int>(s.checks.size());
  return n;
}

namespace {

struct Runner {
  const Lesson& lesson;
  LessonRunOptions options;
  std::map<std::string, Psf> psfs;
  std::map<std::string, Fluorophores> samples;
  std::map<std::string, std::unique_ptr<Engine>> engines;

  const Psf& psfFor(const LessonState& st) {
    std::string key = st.sceneJson.value("psf", Json::object()).dump();
    auto it = psfs.find(key);
    if (it == psfs.end()) {
      ScopedResourceLimits limits(st.scene.limits);  // a measured PSF's TIFF is checked against the scene's limits
      it = psfs.emplace(key, makePsf(st.scene.psf)).first;
    }
    return it->second;
  }

  // The fluorophores of the shown specimens; sampling covers every specimen so
  // hiding one never re-samples the others.
  Fluorophores fluorophoresFor(const LessonState& st, const Scene& scene) {
    std::string key = st.sceneJson.value("specimens", Json::array()).dump() + "|" + std::to_string(scene.seed) + "|" +
                      std::to_string(st.densityScale);
    auto it = samples.find(key);
    if (it == samples.end()) it = samples.emplace(key, sampleScene(scene)).first;
    if (st.shownSpecimens.empty()) return it->second;
    Fluorophores out;
    const Fluorophores& all = it->second;
    for (size_t n = 0; n < all.size(); ++n)
      if (std::find(st.shownSpecimens.begin(), st.shownSpecimens.end(), all.specimen[n]) != st.shownSpecimens.end())
        out.push(all.x[n], all.y[n], all.z[n], all.brightness[n], all.specimen[n]);
    return out;
  }

  // The engine for an algorithm; an algorithm this build lacks falls back to the
  // reference engine, and the note says so.
  Engine& engineFor(const std::string& algorithm, std::string& note) {
    std::string algo = options.algorithm.empty() ? algorithm : options.algorithm;
    auto it = engines.find(algo);
    if (it == engines.end()) {
      std::unique_ptr<Engine> e;
      try {
        e = makeEngine(algo, "cpu");
      } catch (const Error&) {
        if (!options.algorithm.empty()) throw;
        e = makeEngine("reference", "cpu");
      }
      it = engines.emplace(algo, std::move(e)).first;
    }
    note = it->second->name();
    if (note.rfind(algo + "/", 0) != 0 && algo != "auto") note += " (" + algo + " is not in this build)";
    return *it->second;
  }

  ImageStack render(Engine& engine, const Fluorophores& f, const Psf& psf, const Scene& scene, std::string* report) {
    RenderRequest rq;
    rq.fluorophores = &f;
    rq.psf = &psf;
    rq.geometry = scene.image;
    rq.focalZUm = scene.focusZUm;
    rq.threads = options.threads;
    RenderResult r = engine.render(rq);
    if (report) *report = r.report.engine + (r.report.notes.empty() ? "" : " (" + r.report.notes + ")");
    return std::move(r.stack);
  }
};

size_t planeIndex(const ImageStack& s, const Json& params) {
  if (!params.contains("plane_z_um")) return 0;
  double z = params["plane_z_um"].get<double>();
  size_t best = 0;
  for (size_t p = 1; p < s.zUm.size(); ++p)
    if (std::fabs(s.zUm[p] - z) < std::fabs(s.zUm[best] - z)) best = p;
  return best;
}

bool inRegion(const Json& r, double x, double y) {
  return x >= r[0].get<double>() && x <= r[2].get<double>() && y >= r[1].get<double>() && y <= r[3].get<double>();
}

// Mean and sample standard deviation of the pixels whose centres lie in a region.
void regionStats(const Image& img, const Json& region, double& mean, double& sd, size_t& count) {
  double s = 0, s2 = 0;
  count = 0;
  const ImageGeometry& g = img.geometry;
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i)
      if (inRegion(region, g.pixelCentreX(i), g.pixelCentreY(j))) {
        double v = img.at(i, j);
        s += v;
        s2 += v * v;
        ++count;
      }
  mean = count ? s / count : NAN;
  sd = count > 1 ? std::sqrt(std::max(0.0, (s2 - s * s / count) / (count - 1))) : NAN;
}

double regionMax(const Image& img, const Json& params) {
  double m = -INFINITY;
  const ImageGeometry& g = img.geometry;
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i)
      if (!params.contains("region_um") || inRegion(params["region_um"], g.pixelCentreX(i), g.pixelCentreY(j)))
        m = std::max(m, static_cast<double>(img.at(i, j)));
  return m;
}

}  // namespace

LessonRun runLesson(const Lesson& L, const LessonRunOptions& options) {
  LessonRun run;
  run.name = L.name;
  run.title = L.title;
  run.goal = L.goal;
  for (const auto& f : L.requiredFeatures)
    if (!lessonFeatureAvailable(f)) run.missingFeatures.push_back(f);
  Runner R{L, options, {}, {}, {}};
  std::vector<std::string> needed = L.requiredFeatures;
  bool anySkipped = false;
  for (size_t k = 0; k < L.steps.size(); ++k) {
    const LessonStep& step = L.steps[k];
    const std::string at = L.file + ": steps[" + std::to_string(k) + "]";
    StepRun sr;
    sr.title = step.title;
    sr.text = step.text;
    sr.question = step.question;
    sr.reveal = step.reveal;
    needed.insert(needed.end(), step.requiredFeatures.begin(), step.requiredFeatures.end());
    std::vector<std::string> missing;
    for (const auto& f : run.missingFeatures.empty() ? step.requiredFeatures : L.requiredFeatures)
      if (!lessonFeatureAvailable(f)) missing.push_back(f);
    std::optional<LessonState> state;
    if (missing.empty()) {
      try {
        state = lessonStateAt(L, k);
      } catch (const Error&) {
        for (const auto& f : needed)
          if (!lessonFeatureAvailable(f)) missing.push_back(f);
        if (missing.empty()) throw;
      }
    }
    if (!missing.empty()) {
      for (const auto& f : missing) sr.skipped += (sr.skipped.empty() ? "needs " : ", ") + f;
      sr.skipped += ", which this build lacks";
      anySkipped = true;
      run.steps.push_back(std::move(sr));
      continue;
    }
    const LessonState& st = *state;
    const Scene& scene = st.scene;
    checkSceneLimits(scene, scene.limits);  // every step: its image, stack and PSF sizes
    const Psf& psf = R.psfFor(st);
    Fluorophores fl = R.fluorophoresFor(st, scene);
    std::string note;
    Engine& engine = R.engineFor(st.algorithm, note);
    std::string report;
    sr.expected = R.render(engine, fl, psf, scene, &report);
    sr.engine = report + (note.find(" (") == std::string::npos ? "" : note.substr(note.find(" (")));
    auto noisy = [&](const ImageStack& clean, uint32_t frameOffset) {
      ImageStack s = clean;
      if (st.noise) applyCameraToPlanes(engine, s.planes, scene.camera, scene.seed, frameOffset);
      return s;
    };
    sr.shown = noisy(sr.expected, 0);
    const double pixelUm = scene.image.pixelUm;
    if (st.profile) sr.profile = lineProfile(sr.shown.planes[0], *st.profile, pixelUm);
    auto record = [&](const std::string& name, double v) {
      sr.values.emplace_back(name, v);
      run.values[name] = v;
    };

    for (const LessonMeasure& m : step.measures) {
      const Json& P = m.params;
      const std::string where = L.file + ": " + m.path;
      const ImageStack& images = P.value("image", std::string("shown")) == "expected" ? sr.expected : sr.shown;
      const Image& plane = images.planes[planeIndex(images, P)];
      auto line = [&]() -> LineSpec {
        if (P.contains("profile")) {
          JsonNode n(P["profile"], L.file, m.path + ".profile");
          LineSpec l;
          auto a = n["from_um"].numbers(2), b = n["to_um"].numbers(2);
          l.fromUm = {a[0], a[1]};
          l.toUm = {b[0], b[1]};
          return l;
        }
        if (!st.profile) throw Error(where + ": no line profile (give profile here or in the step's set)");
        return *st.profile;
      };
      const double spacing = P.value("spacing_um", pixelUm);
      auto value = [&](const char* key) {
        auto it = run.values.find(P[key].get<std::string>());
        return it == run.values.end() ? NAN : it->second;
      };
      if (m.type == "peaks") {
        Profile pr = lineProfile(plane, line(), spacing);
        double mx = *std::max_element(pr.value.begin(), pr.value.end());
        auto peaks = findPeaks(pr.value, P.value("min_prominence", 0.05) * mx);
        record(m.name, static_cast<double>(peaks.size()));
        record(m.name + "_separation_um", peaks.size() == 2 ? pr.positionUm[peaks[1]] - pr.positionUm[peaks[0]] : 0.0);
      } else if (m.type == "gauss_sigma_nm") {
        int frames = P.value("frames", 1);
        const size_t pi = planeIndex(images, P);
        double s = 0, s2 = 0;
        for (int f = 0; f < frames; ++f) {
          // Frame f of the camera noise (frame 0 is the shown image).
          Image img = plane;
          if (f > 0 && &images == &sr.shown)
            img =
                noisy(ImageStack{{sr.expected.planes[pi]}, {sr.expected.zUm[pi]}}, static_cast<uint32_t>(f) * 1000003u)
                    .planes[0];
          Profile pr = lineProfile(img, line(), spacing);
          GaussianFit g = fitGaussian(pr.positionUm, pr.value);
          double sigmaNm = g.converged ? g.sigma * 1000 : NAN;
          s += sigmaNm;
          s2 += sigmaNm * sigmaNm;
        }
        record(m.name, s / frames);
        record(m.name + "_std", frames > 1 ? std::sqrt(std::max(0.0, (s2 - s * s / frames) / (frames - 1))) : 0.0);
      } else if (m.type == "profile_max") {
        Profile pr = lineProfile(plane, line(), spacing);
        record(m.name, *std::max_element(pr.value.begin(), pr.value.end()));
      } else if (m.type == "value_at") {
        record(m.name, imageValueAt(plane, P["point_um"][0].get<double>(), P["point_um"][1].get<double>()));
      } else if (m.type == "sum") {
        double sum = 0;
        const ImageGeometry& g = plane.geometry;
        for (int j = 0; j < g.height; ++j)
          for (int i = 0; i < g.width; ++i)
            if (!P.contains("region_um") || inRegion(P["region_um"], g.pixelCentreX(i), g.pixelCentreY(j)))
              sum += plane.at(i, j);
        record(m.name, sum);
      } else if (m.type == "max") {
        record(m.name, regionMax(plane, P));
      } else if (m.type == "snr") {
        const Image& img = sr.shown.planes[planeIndex(sr.shown, P)];
        double ms, ss, mb, sb;
        size_t ns, nb;
        regionStats(img, P["signal_region_um"], ms, ss, ns);
        regionStats(img, P["background_region_um"], mb, sb, nb);
        if (ns == 0 || nb < 2) throw Error(where + ": a region holds too few pixel centres");
        record(m.name, sb > 0 ? (ms - mb) / sb : INFINITY);
      } else if (m.type == "sampling_difference") {
        Scene other = scene;
        other.seed += static_cast<uint64_t>(P.value("seed_offset", 1));
        LessonState st2 = st;
        st2.scene = other;
        Fluorophores f2 = R.fluorophoresFor(st2, other);
        ImageStack b = R.render(engine, f2, psf, other, nullptr);
        record(m.name, relativeL2(b, sr.expected));
      } else if (m.type == "sampling_noise") {
        SamplingNoise sn =
            estimateSamplingNoise(fl, psf, scene.image, scene.focusZUm,
                                  engine.name().substr(0, engine.name().find('/')), "cpu", options.threads);
        record(m.name, sn.imageRelativeNoise);
      } else if (m.type == "expectation_difference") {
        // The mean image of infinitely many samplings: every specimen in expectation mode.
        LessonState st2 = st;
        Json& sp = st2.sceneJson["specimens"];
        for (auto& spec : sp) {
          if (!spec.contains("labeling")) spec["labeling"] = Json{{"density_per_um2", 1000}};
          spec["labeling"]["expectation"] = true;
          if (P.contains("spacing_um")) spec["labeling"]["spacing_um"] = P["spacing_um"];
          spec["labeling"].erase("exact_count");
        }
        Scene other = parseScene(st2.sceneJson, L.file + " (expectation scene)", L.baseDir);
        for (auto& s2 : other.specimens) s2.labeling.value *= st.densityScale;
        st2.scene = other;
        Fluorophores f2 = R.fluorophoresFor(st2, other);
        ImageStack b = R.render(engine, f2, psf, other, nullptr);
        record(m.name, relativeL2(sr.expected, b));
      } else if (m.type == "top_visible_z") {
        // Visible: in the brightest pixel, the camera model's signal (photons from the
        // fluorophores) exceeds k times its noise (shot noise of signal and background,
        // read noise, EM excess), i.e. a per-pixel SNR of k.
        const double k = P["snr_threshold"];
        const double ref = P.value("reference_z_um", 0.0);
        double top = NAN;
        int planes = 0;
        for (size_t p = 0; p < sr.expected.planes.size(); ++p) {
          if (sr.expected.zUm[p] < ref - 1e-9) continue;
          PixelSignalNoise sn = cameraSignalNoise(regionMax(sr.expected.planes[p], P), scene.camera);
          if (!(sn.signal >= k * std::sqrt(sn.variance))) break;
          top = sr.expected.zUm[p] - ref;
          ++planes;
        }
        record(m.name, top);
        record(m.name + "_planes", planes);
      } else if (m.type == "axial_peak") {
        const double x = P["point_um"][0], y = P["point_um"][1];
        std::vector<double> v;
        for (const auto& img : sr.expected.planes) v.push_back(imageValueAt(img, x, y));
        const auto& z = sr.expected.zUm;
        if (v.size() < 3) throw Error(where + ": axial_peak needs a focus stack of at least 3 planes");
        size_t i = static_cast<size_t>(std::max_element(v.begin(), v.end()) - v.begin());
        double zPeak = z[i];
        if (i > 0 && i + 1 < v.size()) {
          double d = v[i - 1] - 2 * v[i] + v[i + 1];
          if (d < 0) zPeak += 0.5 * (v[i - 1] - v[i + 1]) / d * (z[i + 1] - z[i]);
        }
        const double half = 0.5 * v[i];
        double lo = NAN, hi = NAN;
        for (size_t a = i; a-- > 0;)
          if (v[a] < half) {
            lo = z[a] + (half - v[a]) / (v[a + 1] - v[a]) * (z[a + 1] - z[a]);
            break;
          }
        for (size_t a = i + 1; a < v.size(); ++a)
          if (v[a] < half) {
            hi = z[a - 1] + (v[a - 1] - half) / (v[a - 1] - v[a]) * (z[a] - z[a - 1]);
            break;
          }
        record(m.name, zPeak);
        record(m.name + "_fwhm_um", hi - lo);
      } else if (m.type == "ratio") {
        record(m.name, value("of") / value("to"));
      } else if (m.type == "difference") {
        record(m.name, value("of") - value("minus"));
      }
    }

    for (const LessonExpect& e : step.expects) {
      std::string absent;
      for (const auto& n : {e.value, e.lessThan, e.greaterThan})
        if (!n.empty() && !run.values.count(n)) absent = n;
      if (!absent.empty() && anySkipped) {
        sr.skipped += (sr.skipped.empty() ? "" : "; ") + std::string("check on ") + e.value + " not run: " + absent +
                      " comes from a step that needs a missing feature";
        continue;
      }
      CheckResult c;
      c.why = e.why;
      auto get = [&](const std::string& n) {
        auto it = run.values.find(n);
        return it == run.values.end() ? NAN : it->second;
      };
      double v = get(e.value);
      char buf[256];
      std::string cond;
      bool ok = std::isfinite(v) || (v == INFINITY && (e.min || !e.greaterThan.empty()));
      auto fmt = [&](double d) {
        std::snprintf(buf, sizeof buf, "%.4g", d);
        return std::string(buf);
      };
      if (e.min) {
        ok = ok && v >= *e.min;
        cond += " >= " + fmt(*e.min);
      }
      if (e.max) {
        ok = ok && v <= *e.max;
        cond += (cond.empty() ? "" : " and") + std::string(" <= ") + fmt(*e.max);
      }
      if (e.equals) {
        ok = ok && std::fabs(v - *e.equals) <= e.tolerance;
        cond += " = " + fmt(*e.equals) + (e.tolerance > 0 ? " ± " + fmt(e.tolerance) : "");
      }
      auto scaled = [&](const std::string& other) {
        return (e.factor != 1 ? fmt(e.factor) + " × " : "") + other + " (" + fmt(e.factor * get(other)) + ")";
      };
      if (!e.lessThan.empty()) {
        ok = ok && v < e.factor * get(e.lessThan);
        cond += " < " + scaled(e.lessThan);
      }
      if (!e.greaterThan.empty()) {
        ok = ok && v > e.factor * get(e.greaterThan);
        cond += " > " + scaled(e.greaterThan);
      }
      c.passed = ok;
      c.description = e.value + " = " + fmt(v) + " (expected" + cond + ")";
      sr.checks.push_back(c);
    }
    std::map<std::string, double> shownValues = run.values;
    if (anySkipped)  // values of skipped steps read "nan"
      for (const char* t : {step.text.c_str(), step.question.c_str(), step.reveal.c_str()})
        for (const auto& n : lessonTextPlaceholders(t)) shownValues.emplace(n, NAN);
    sr.text = fillLessonText(step.text, shownValues);
    sr.question = fillLessonText(step.question, shownValues);
    sr.reveal = fillLessonText(step.reveal, shownValues);
    if (!options.keepImages) {
      sr.expected = ImageStack{};
      sr.shown = ImageStack{};
    }
    run.steps.push_back(std::move(sr));
  }
  return run;
}

}  // namespace fluorosim
