// The lesson measures (docs/lessons.md): each a function of the step's images.
#include "lessons/lesson_measures.h"

#include <algorithm>
#include <cmath>

#include "render/analysis/fit.h"
#include "render/analysis/plan.h"
#include "render/analysis/sampling_noise.h"
#include "render/base/error.h"
#include "render/camera/camera.h"

namespace fluorosim {

void MeasureContext::record(const std::string& name, double v) {
  step.values.emplace_back(name, v);
  values[name] = v;
}

ImageStack MeasureContext::noisy(const ImageStack& clean, uint32_t frameOffset) {
  if (!state.noise) return clean;
  Expected e = rendered;
  e.stack = std::make_shared<const ImageStack>(clean);
  return *pipeline.frame(e, state.scene.camera, state.scene.seed, frameOffset);
}

namespace {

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

// The image a measure reads ("shown" by default, or "expected"), its plane, its line and spacing.
struct Target {
  MeasureContext& c;
  const LessonMeasure& m;
  const Json& P() const { return m.params; }
  std::string where() const { return c.lesson.file + ": " + m.path; }
  const ImageStack& images() const {
    return P().value("image", std::string("shown")) == "expected" ? c.step.expected : c.step.shown;
  }
  size_t planeAt() const { return planeIndex(images(), P()); }
  const Image& plane() const { return images().planes[planeAt()]; }
  double spacing() const { return P().value("spacing_um", c.state.scene.image.pixelUm); }
  LineSpec line() const {
    if (P().contains("profile")) {
      JsonNode n(P()["profile"], c.lesson.file, m.path + ".profile");
      LineSpec l;
      auto a = n["from_um"].numbers(2), b = n["to_um"].numbers(2);
      l.fromUm = {a[0], a[1]};
      l.toUm = {b[0], b[1]};
      return l;
    }
    if (!c.state.profile) throw Error(where() + ": no line profile (give profile here or in the step's set)");
    return *c.state.profile;
  }
  double value(const char* key) const {
    auto it = c.values.find(P()[key].get<std::string>());
    return it == c.values.end() ? NAN : it->second;
  }
};

void measurePeaks(MeasureContext& c, const LessonMeasure& m) {
  Target t{c, m};
  Profile pr = lineProfile(t.plane(), t.line(), t.spacing());
  double mx = *std::max_element(pr.value.begin(), pr.value.end());
  auto peaks = findPeaks(pr.value, t.P().value("min_prominence", 0.05) * mx);
  c.record(m.name, static_cast<double>(peaks.size()));
  c.record(m.name + "_separation_um", peaks.size() == 2 ? pr.positionUm[peaks[1]] - pr.positionUm[peaks[0]] : 0.0);
}

void measureGaussSigma(MeasureContext& c, const LessonMeasure& m) {
  Target t{c, m};
  const ImageStack& images = t.images();
  const int frames = t.P().value("frames", 1);
  const size_t pi = t.planeAt();
  double s = 0, s2 = 0;
  for (int f = 0; f < frames; ++f) {
    // Frame f of the camera noise (frame 0 is the shown image).
    Image img = images.planes[pi];
    if (f > 0 && &images == &c.step.shown)
      img = c.noisy(ImageStack{{c.step.expected.planes[pi]}, {c.step.expected.zUm[pi]}},
                    static_cast<uint32_t>(f) * 1000003u)
                .planes[0];
    Profile pr = lineProfile(img, t.line(), t.spacing());
    GaussianFit g = fitGaussian(pr.positionUm, pr.value);
    double sigmaNm = g.converged ? g.sigma * 1000 : NAN;
    s += sigmaNm;
    s2 += sigmaNm * sigmaNm;
  }
  c.record(m.name, s / frames);
  c.record(m.name + "_std", frames > 1 ? std::sqrt(std::max(0.0, (s2 - s * s / frames) / (frames - 1))) : 0.0);
}

void measureProfileMax(MeasureContext& c, const LessonMeasure& m) {
  Target t{c, m};
  Profile pr = lineProfile(t.plane(), t.line(), t.spacing());
  c.record(m.name, *std::max_element(pr.value.begin(), pr.value.end()));
}

void measureValueAt(MeasureContext& c, const LessonMeasure& m) {
  Target t{c, m};
  c.record(m.name, imageValueAt(t.plane(), t.P()["point_um"][0].get<double>(), t.P()["point_um"][1].get<double>()));
}

void measureSum(MeasureContext& c, const LessonMeasure& m) {
  Target t{c, m};
  const Image& plane = t.plane();
  double sum = 0;
  const ImageGeometry& g = plane.geometry;
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i)
      if (!t.P().contains("region_um") || inRegion(t.P()["region_um"], g.pixelCentreX(i), g.pixelCentreY(j)))
        sum += plane.at(i, j);
  c.record(m.name, sum);
}

void measureMax(MeasureContext& c, const LessonMeasure& m) {
  Target t{c, m};
  c.record(m.name, regionMax(t.plane(), t.P()));
}

void measureSnr(MeasureContext& c, const LessonMeasure& m) {
  Target t{c, m};
  const Image& img = c.step.shown.planes[planeIndex(c.step.shown, t.P())];
  double ms, ss, mb, sb;
  size_t ns, nb;
  regionStats(img, t.P()["signal_region_um"], ms, ss, ns);
  regionStats(img, t.P()["background_region_um"], mb, sb, nb);
  if (ns == 0 || nb < 2) throw Error(t.where() + ": a region holds too few pixel centres");
  c.record(m.name, sb > 0 ? (ms - mb) / sb : INFINITY);
}

void measureSamplingDifference(MeasureContext& c, const LessonMeasure& m) {
  Scene other = c.state.scene;
  other.seed += static_cast<uint64_t>(m.params.value("seed_offset", 1));
  Expected b = c.pipeline.expected(other, c.settings, {}, c.state.shownSpecimens);
  c.record(m.name, relativeL2(*b.stack, c.step.expected));
}

// The step's image under the other image model (point-lookup for a pixel-integrated step), against this step's:
// ||other - this|| / ||this||.
void measureImageModelDifference(MeasureContext& c, const LessonMeasure& m) {
  Scene other = c.state.scene;
  other.imageModel =
      other.imageModel == ImageModel::PixelIntegrated ? ImageModel::PointLookup : ImageModel::PixelIntegrated;
  Expected b = c.pipeline.expected(other, c.settings, {}, c.state.shownSpecimens);
  c.record(m.name, relativeL2(*b.stack, c.step.expected));
}

void measureSamplingNoise(MeasureContext& c, const LessonMeasure& m) {
  const Scene& scene = c.state.scene;
  auto fl = c.pipeline.fluorophores(scene, c.state.shownSpecimens);
  // The halves through the pipeline: the scene's image model and PSF, the rendered engine's algorithm on the CPU.
  const std::string& engine = c.rendered.engine;
  RenderSettings rs = c.settings;
  rs.algorithm = parseAlgorithm(engine.substr(0, engine.find('/')));
  rs.backend = Backend::Cpu;
  rs.threads = c.options.threads;
  rs.imageModel = scene.imageModel;
  auto psf =
      rendersPsfGrid(scene.imageModel, scene.psf, rs.algorithm) ? c.pipeline.psf(scene) : std::shared_ptr<const Psf>();
  SamplingNoise sn = estimateSamplingNoise(*fl, [&](const Fluorophores& half) {
    auto h = std::make_shared<const Fluorophores>(half);
    return *c.pipeline.expected(h, psf, scene.image, scene.focusZUm, rs, &scene.psf).stack;
  });
  c.record(m.name, sn.imageRelativeNoise);
}

// The indices of the specimens a measure names under key (a list of specimen names of the step's scene).
std::vector<int> namedSpecimens(MeasureContext& c, const LessonMeasure& m, const char* key) {
  const Json& names = m.params.contains(key) ? m.params[key] : Json();
  if (!names.is_array() || names.empty())
    throw Error(c.lesson.file + ": " + m.path + "." + key + ": expected a list of specimen names");
  std::vector<int> out;
  for (const auto& name : names) {
    const auto& sp = c.state.scene.specimens;
    auto it = std::find_if(sp.begin(), sp.end(), [&](const SpecimenSpec& s) { return name == s.name; });
    if (it == sp.end()) throw Error(c.lesson.file + ": " + m.path + "." + key + ": no specimen named " + name.dump());
    out.push_back(static_cast<int>(it - sp.begin()));
  }
  return out;
}

// Hypothesis A (the step's scene with only the specimens named in "a") against B ("b"): the planner
// (docs/planning.md). Records the photons per fluorophore for the target (infinite when none reaches it), and
// NAME_error, NAME_kl, NAME_labeling (the photons with the labelling noise) and NAME_region_fraction (the share
// of the evidence KL(A||B) of the first plane inside region_um).
void measurePlan(MeasureContext& c, const LessonMeasure& m) {
  auto pick = [&](const char* key) {
    Scene s = c.state.scene;
    s.specimens.clear();
    for (int i : namedSpecimens(c, m, key)) s.specimens.push_back(c.state.scene.specimens[static_cast<size_t>(i)]);
    return s;
  };
  PlanOptions o;
  o.sweepPoints = 7;
  o.samplings = m.params.value("samplings", 8);
  o.target = m.params.value("target", 0.95);
  o.render = c.settings;
  o.threads = c.options.threads;
  PlanResult r = planHypotheses(c.pipeline, pick("a"), pick("b"), o);
  auto photons = [](const Json& j) { return j.is_null() ? INFINITY : j.get<double>(); };
  c.record(m.name, photons(r.report["photons_per_fluorophore_for_target"]));
  c.record(m.name + "_error", r.report["error_probability"]["image"].get<double>());
  c.record(m.name + "_kl", r.report["kl_a_b"].get<double>());
  c.record(m.name + "_labeling", photons(r.report["with_labeling_noise"]["photons_per_fluorophore_for_target"]));
  double inside = 0, total = 0;
  const Image& map = r.klMap[0];
  for (int j = 0; j < map.geometry.height; ++j)
    for (int i = 0; i < map.geometry.width; ++i) {
      total += map.at(i, j);
      if (m.params.contains("region_um") &&
          inRegion(m.params["region_um"], map.geometry.pixelCentreX(i), map.geometry.pixelCentreY(j)))
        inside += map.at(i, j);
    }
  c.record(m.name + "_region_fraction", total > 0 ? inside / total : 0.0);
}

// The step's scene fitted to the step's shown stack (a camera frame: noise must be on) by the camera's
// likelihood (docs/fitting.md), from the start values given (key path → value) within the bounds given (key
// path → [lo, hi]). Records the first free key's estimate as NAME, with NAME_se (Fisher), NAME_lo and NAME_hi
// (the profile 95% interval; Wald with "profile_intervals": false), and the second and third keys as NAME_1, NAME_1_se,
// NAME_2, NAME_2_se (NaN where absent), and NAME_deviance_per_dof (the goodness of fit: near 1 when the model
// explains the data to its noise).
void measureFit(MeasureContext& c, const LessonMeasure& m) {
  if (!c.state.noise)
    throw Error(c.lesson.file + ": " + m.path + ": a fit needs a recorded stack: set \"noise\": true in this step");
  Json doc = c.state.sceneJson;
  FitOptions o;
  if (!m.params.contains("free") || !m.params["free"].is_array())
    throw Error(c.lesson.file + ": " + m.path + ".free: expected a list of one to three scene key paths");
  for (const auto& k : m.params["free"]) {
    if (!k.is_string()) throw Error(c.lesson.file + ": " + m.path + ".free: expected key paths (strings)");
    o.free.push_back(k.get<std::string>());
  }
  if (o.free.empty() || o.free.size() > 3)
    throw Error(c.lesson.file + ": " + m.path + ".free: give one to three scene key paths");
  if (m.params.contains("start"))
    for (const auto& [key, v] : m.params["start"].items()) {
      if (!v.is_number()) throw Error(c.lesson.file + ": " + m.path + ".start." + key + ": expected a number");
      setJsonPathNumber(doc, key, v.get<double>(), c.lesson.file);
    }
  if (m.params.contains("bounds"))
    for (const auto& [key, v] : m.params["bounds"].items()) {
      if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
        throw Error(c.lesson.file + ": " + m.path + ".bounds." + key + ": expected [lo, hi]");
      o.bounds[key] = {v[0].get<double>(), v[1].get<double>()};
    }
  o.profile = m.params.value("profile_intervals", true);
  o.render = c.settings;
  o.threads = c.options.threads;
  const ImageModel model = c.state.scene.imageModel;
  auto build = [&](const Json& d) {
    Scene s = parseScene(d, c.lesson.file + " (" + m.path + ")", c.lesson.baseDir);
    scaleDensity(s, c.state.densityScale);
    s.imageModel = model;
    return s;
  };
  FitResult r = fitScene(c.pipeline, doc, build, c.step.shown.planes, c.lesson.file + " (the step's stack)", o);
  const Json& rep = r.report;
  auto num = [](const Json& j) { return j.is_number() ? j.get<double>() : NAN; };
  const std::string k0 = o.free[0];
  c.record(m.name, num(rep["estimates"][k0]));
  c.record(m.name + "_se", rep["standard_errors"].contains(k0) ? num(rep["standard_errors"][k0]) : NAN);
  const bool iv = rep["intervals_95"].contains(k0) && rep["intervals_95"][k0].is_array();
  c.record(m.name + "_lo", iv ? num(rep["intervals_95"][k0][0]) : NAN);
  c.record(m.name + "_hi", iv ? num(rep["intervals_95"][k0][1]) : NAN);
  for (size_t i = 1; i < 3; ++i) {
    const bool has = i < o.free.size();
    const std::string k = has ? o.free[i] : "";
    c.record(m.name + "_" + std::to_string(i), has ? num(rep["estimates"][k]) : NAN);
    c.record(m.name + "_" + std::to_string(i) + "_se",
             has && rep["standard_errors"].contains(k) ? num(rep["standard_errors"][k]) : NAN);
  }
  c.record(m.name + "_deviance_per_dof", num(rep["deviance"]) / num(rep["deviance_dof"]));
}

// The step's scene, noise-free, with only the specimens of "a", against only those of "b": NAME = ||A - B|| / ||B||
// over the plane, NAME_peak = max |A - B| / max B (the largest pixel difference as a share of B's brightest pixel).
void measureImageDifference(MeasureContext& c, const LessonMeasure& m) {
  Expected a = c.pipeline.expected(c.state.scene, c.settings, {}, namedSpecimens(c, m, "a"));
  Expected b = c.pipeline.expected(c.state.scene, c.settings, {}, namedSpecimens(c, m, "b"));
  const size_t pi = planeIndex(*b.stack, m.params);
  const Image &A = a.stack->planes[pi], &B = b.stack->planes[pi];
  double d2 = 0, b2 = 0, dMax = 0, bMax = 0;
  for (int j = 0; j < B.geometry.height; ++j)
    for (int i = 0; i < B.geometry.width; ++i) {
      double d = static_cast<double>(A.at(i, j)) - B.at(i, j);
      d2 += d * d, b2 += static_cast<double>(B.at(i, j)) * B.at(i, j);
      dMax = std::max(dMax, std::fabs(d)), bMax = std::max(bMax, static_cast<double>(B.at(i, j)));
    }
  c.record(m.name, std::sqrt(d2 / b2));
  c.record(m.name + "_peak", dMax / bMax);
}

// A scene key swept over values: each time the step's scene (shown specimens, noise-free) is rendered with the
// number at "key" set to the value, and the peak of the line profile relative to the image value at
// "reference_um" is measured. NAME: the key's value where that relative peak first crosses "level" (a number or
// an earlier value's name), by linear interpolation between the two values around it; NaN when it never does.
// NAME_first, NAME_last: the relative peak at the first and the last value.
void measureSweep(MeasureContext& c, const LessonMeasure& m) {
  Target t{c, m};
  auto fail = [&](const std::string& key, const std::string& what) {
    throw Error(t.where() + "." + key + ": " + what);
  };
  if (!m.params.contains("key") || !m.params["key"].is_string()) fail("key", "expected a scene key path");
  const Json& values = m.params.contains("values") ? m.params["values"] : Json();
  if (!values.is_array() || values.size() < 2) fail("values", "expected a list of at least two numbers");
  if (!m.params.contains("reference_um")) fail("reference_um", "expected [x, y]");
  const double rx = m.params["reference_um"][0].get<double>(), ry = m.params["reference_um"][1].get<double>();
  const Json& lv = m.params.contains("level") ? m.params["level"] : Json();
  double level = lv.is_number() ? lv.get<double>() : NAN;
  if (lv.is_string()) {
    auto it = c.values.find(lv.get<std::string>());
    if (it == c.values.end()) fail("level", "no value named " + lv.dump() + " measured before this");
    level = it->second;
  } else if (!lv.is_number()) {
    fail("level", "expected a number or the name of an earlier value");
  }
  const std::string key = m.params["key"].get<std::string>();
  std::vector<double> x, y;
  for (const auto& v : values) {
    if (!v.is_number()) fail("values", "expected numbers");
    Json doc = c.state.sceneJson;
    setJsonPathNumber(doc, key, v.get<double>(), c.lesson.file + " (" + m.path + ".key)");
    Scene s = parseScene(doc, c.lesson.file + " (" + m.path + ")", c.lesson.baseDir);
    scaleDensity(s, c.state.densityScale);
    s.imageModel = c.state.scene.imageModel;
    Expected e = c.pipeline.expected(s, c.settings, {}, c.state.shownSpecimens);
    const Image& img = e.stack->planes[planeIndex(*e.stack, m.params)];
    Profile pr = lineProfile(img, t.line(), t.spacing());
    x.push_back(v.get<double>());
    y.push_back(*std::max_element(pr.value.begin(), pr.value.end()) / imageValueAt(img, rx, ry));
  }
  double at = NAN;
  for (size_t i = 1; i < y.size() && std::isnan(at); ++i)
    if ((y[i - 1] - level) * (y[i] - level) <= 0 && y[i] != y[i - 1])
      at = x[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (x[i] - x[i - 1]);
  c.record(m.name, at);
  c.record(m.name + "_first", y.front());
  c.record(m.name + "_last", y.back());
}

void measureExpectationDifference(MeasureContext& c, const LessonMeasure& m) {
  // The mean image of infinitely many samplings: every specimen in expectation mode.
  Json json = c.state.sceneJson;
  for (auto& spec : json["specimens"]) {
    if (!spec.contains("labeling")) spec["labeling"] = Json{{"density_per_um2", 1000}};
    spec["labeling"]["expectation"] = true;
    if (m.params.contains("spacing_um")) spec["labeling"]["spacing_um"] = m.params["spacing_um"];
    spec["labeling"].erase("exact_count");
  }
  Scene other = parseScene(json, c.lesson.file + " (expectation scene)", c.lesson.baseDir);
  scaleDensity(other, c.state.densityScale);
  Expected b = c.pipeline.expected(other, c.settings, {}, c.state.shownSpecimens);
  c.record(m.name, relativeL2(c.step.expected, *b.stack));
}

void measureTopVisibleZ(MeasureContext& c, const LessonMeasure& m) {
  // Visible: in the brightest pixel, the camera model's signal (photons from the fluorophores)
  // exceeds k times its noise (shot noise of signal and background, read noise, EM excess),
  // i.e. a per-pixel SNR of k.
  const double k = m.params["snr_threshold"];
  const double ref = m.params.value("reference_z_um", 0.0);
  const ImageStack& e = c.step.expected;
  double top = NAN;
  int planes = 0;
  for (size_t p = 0; p < e.planes.size(); ++p) {
    if (e.zUm[p] < ref - 1e-9) continue;
    PixelSignalNoise sn = cameraSignalNoise(regionMax(e.planes[p], m.params), c.state.scene.camera);
    if (!(sn.signal >= k * std::sqrt(sn.variance))) break;
    top = e.zUm[p] - ref;
    ++planes;
  }
  c.record(m.name, top);
  c.record(m.name + "_planes", planes);
}

void measureAxialPeak(MeasureContext& c, const LessonMeasure& m) {
  const double x = m.params["point_um"][0], y = m.params["point_um"][1];
  // The planes in z_range_um [lo, hi] when given (one surface of a thick specimen), else all.
  double zLo = -INFINITY, zHi = INFINITY;
  if (m.params.contains("z_range_um")) zLo = m.params["z_range_um"][0], zHi = m.params["z_range_um"][1];
  std::vector<double> v, z;
  for (size_t p = 0; p < c.step.expected.planes.size(); ++p)
    if (c.step.expected.zUm[p] >= zLo - 1e-9 && c.step.expected.zUm[p] <= zHi + 1e-9) {
      v.push_back(imageValueAt(c.step.expected.planes[p], x, y));
      z.push_back(c.step.expected.zUm[p]);
    }
  if (v.size() < 3)
    throw Error(c.lesson.file + ": " + m.path + ": axial_peak needs a focus stack of at least 3 planes" +
                (m.params.contains("z_range_um") ? " in z_range_um" : ""));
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
  c.record(m.name, zPeak);
  c.record(m.name + "_fwhm_um", hi - lo);
  c.record(m.name + "_value", v[i]);
}

void measureRatio(MeasureContext& c, const LessonMeasure& m) {
  Target t{c, m};
  c.record(m.name, t.value("of") / t.value("to"));
}

void measureDifference(MeasureContext& c, const LessonMeasure& m) {
  Target t{c, m};
  c.record(m.name, t.value("of") - t.value("minus"));
}

}  // namespace

const std::vector<MeasureType>& measureTypes() {
  static const std::vector<MeasureType> types{
      {"peaks",
       {"name", "type", "plane_z_um", "image", "profile", "spacing_um", "min_prominence"},
       {"_separation_um"},
       measurePeaks},
      {"gauss_sigma_nm",
       {"name", "type", "plane_z_um", "image", "profile", "spacing_um", "frames"},
       {"_std"},
       measureGaussSigma},
      {"profile_max", {"name", "type", "plane_z_um", "image", "profile", "spacing_um"}, {}, measureProfileMax},
      {"value_at", {"name", "type", "plane_z_um", "image", "point_um"}, {}, measureValueAt},
      {"sum", {"name", "type", "plane_z_um", "image", "region_um"}, {}, measureSum},
      {"max", {"name", "type", "plane_z_um", "image", "region_um"}, {}, measureMax},
      {"snr", {"name", "type", "plane_z_um", "signal_region_um", "background_region_um"}, {}, measureSnr},
      {"sampling_difference", {"name", "type", "seed_offset"}, {}, measureSamplingDifference},
      {"sampling_noise", {"name", "type"}, {}, measureSamplingNoise},
      {"image_model_difference", {"name", "type"}, {}, measureImageModelDifference},
      {"expectation_difference", {"name", "type", "spacing_um"}, {}, measureExpectationDifference},
      {"top_visible_z",
       {"name", "type", "region_um", "reference_z_um", "snr_threshold"},
       {"_planes"},
       measureTopVisibleZ},
      {"axial_peak", {"name", "type", "point_um", "z_range_um"}, {"_fwhm_um", "_value"}, measureAxialPeak},
      {"ratio", {"name", "type", "of", "to"}, {}, measureRatio},
      {"difference", {"name", "type", "of", "minus"}, {}, measureDifference},
      {"image_difference", {"name", "type", "plane_z_um", "a", "b"}, {"_peak"}, measureImageDifference},
      {"sweep",
       {"name", "type", "plane_z_um", "profile", "spacing_um", "key", "values", "reference_um", "level"},
       {"_first", "_last"},
       measureSweep},
      {"plan",
       {"name", "type", "a", "b", "target", "samplings", "region_um"},
       {"_error", "_kl", "_labeling", "_region_fraction"},
       measurePlan},
      {"fit",
       {"name", "type", "free", "start", "bounds", "profile_intervals"},
       {"_se", "_lo", "_hi", "_1", "_1_se", "_2", "_2_se", "_deviance_per_dof"},
       measureFit},
  };
  return types;
}

const MeasureType* findMeasureType(const std::string& type) {
  for (const auto& t : measureTypes())
    if (type == t.type) return &t;
  return nullptr;
}

std::vector<std::string> measureOutputs(const LessonMeasure& m) {
  std::vector<std::string> out{m.name};
  if (const MeasureType* t = findMeasureType(m.type))
    for (const auto& suffix : t->outputs) out.push_back(m.name + suffix);
  return out;
}

}  // namespace fluorosim
