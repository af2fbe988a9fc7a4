#include "render/analysis/plan.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/analysis/evidence.h"
#include "render/base/error.h"

namespace fluorosim {

namespace {

using Planes = std::vector<Image>;

// λ = P·v + B per pixel (negative engine values as 0, as the camera does).
Planes photons(const Planes& unit, double perFluorophore, double background) {
  Planes out = unit;
  for (Image& im : out)
    for (float& v : im.pixels) v = static_cast<float>(perFluorophore * std::max(0.0f, v) + background);
  return out;
}

// One observation: the planes it records and how many frames of each.
struct Observation {
  std::string name;
  std::vector<int> planes;
  double frames = 1;
};

std::vector<double> logSpaced(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(n == 1 ? lo : lo * std::pow(hi / lo, i / (n - 1.0)));
  return v;
}

struct Target {
  double photons = std::numeric_limits<double>::quiet_NaN();
  bool reached = false;
};

// The photons per fluorophore at which the error probability falls to 1 − target: bracketed from the sweep (or
// beyond its ends, by factors of 10, up to 10^6 beyond), then bisected in log photons.
Target photonsForTarget(const std::function<double(double)>& errorAt, const std::vector<double>& sweep,
                        const std::vector<double>& errors, double target) {
  const double want = 1 - target;
  Target t;
  size_t k = 0;
  while (k < sweep.size() && errors[k] > want) ++k;
  double lo, hi, elo = std::numeric_limits<double>::quiet_NaN(), ehi = elo;  // errors known at lo, hi
  if (k == sweep.size()) {
    lo = sweep.back();
    hi = lo;
    ehi = errors.back();
    for (int i = 0; i < 6 && !t.reached; ++i) {
      lo = hi;
      elo = ehi;
      hi *= 10;
      ehi = errorAt(hi);
      t.reached = ehi <= want;
    }
    if (!t.reached) return t;
  } else if (k == 0) {
    hi = sweep.front();
    lo = hi;
    bool below = false;
    elo = errors.front();
    for (int i = 0; i < 6 && !below; ++i) {
      hi = lo;
      ehi = elo;
      lo /= 10;
      elo = errorAt(lo);
      below = elo > want;
    }
    if (!below) {
      t.photons = lo;  // reached at every budget tried
      t.reached = true;
      return t;
    }
  } else {
    lo = sweep[k - 1];
    hi = sweep[k];
    elo = errors[k - 1];
    ehi = errors[k];
  }
  t.reached = true;
  // Illinois (regula falsi) on log error against log photons: smooth there, so a few steps give 1e-3.
  auto g = [&](double e) { return std::log(std::max(e, 1e-300)) - std::log(want); };
  auto f = [&](double x) { return g(errorAt(std::exp(x))); };
  double x0 = std::log(lo), x1 = std::log(hi), f0 = g(elo), f1 = g(ehi);
  int side = 0;
  for (int i = 0; i < 30 && x1 - x0 > 1e-3; ++i) {
    double x = f0 == f1 ? 0.5 * (x0 + x1) : (x0 * f1 - x1 * f0) / (f1 - f0);
    if (!(x > x0 && x < x1)) x = 0.5 * (x0 + x1);
    double fx = f(x);
    if (fx > 0) {  // still above the wanted error: the answer is above x
      x0 = x;
      f0 = fx;
      if (side == -1) f1 *= 0.5;
      side = -1;
    } else {
      x1 = x;
      f1 = fx;
      if (side == 1) f0 *= 0.5;
      side = 1;
    }
    if (std::abs(fx) < 1e-4) {
      t.photons = std::exp(x);
      return t;
    }
  }
  t.photons = std::exp(x1);
  return t;
}

Json sweepJson(const std::vector<double>& sweep, const std::vector<double>& errors) {
  Json a = Json::array();
  for (size_t i = 0; i < sweep.size(); ++i)
    a.push_back({{"photons_per_fluorophore", sweep[i]}, {"error_probability", errors[i]}, {"correctness", 1 - errors[i]}});
  return a;
}

// A sweep point that is the scene's own budget to rounding (P0/100 · (10⁴)^(1/2) need not be P0 exactly).
bool sameBudget(double p, double q) { return std::abs(p - q) <= 1e-12 * std::abs(q); }

bool hasRandomLabeling(const Scene& s) {
  for (const SpecimenSpec& sp : s.specimens)
    if (!sp.labeling.expectation) return true;
  return false;
}

}  // namespace

std::string firstDifferingKey(const Scene& a, const Scene& b) {
  const ImageGeometry &g = a.image, &h = b.image;
  if (g.width != h.width) return "image.width";
  if (g.height != h.height) return "image.height";
  if (g.pixelUm != h.pixelUm) return "image.pixel_um";
  if (g.originXUm != h.originXUm || g.originYUm != h.originYUm) return "image.origin_um";
  if (a.imageModel != b.imageModel) return "image.model";
  const CameraSpec &c = a.camera, &d = b.camera;
  if (c.model != d.model) return "camera.model";
  if (c.photonsPerFluorophore != d.photonsPerFluorophore) return "camera.photons_per_fluorophore";
  if (c.backgroundPhotons != d.backgroundPhotons) return "camera.background_photons";
  if (c.gaussianSigma != d.gaussianSigma) return "camera.gaussian_sigma";
  if (c.gaussianMean != d.gaussianMean) return "camera.gaussian_mean";
  if (c.qe != d.qe) return "camera.qe";
  if (c.readNoiseE != d.readNoiseE) return "camera.read_noise_e";
  if (c.emGain != d.emGain) return "camera.em_gain";
  if (c.gainEPerAdu != d.gainEPerAdu) return "camera.gain_e_per_adu";
  if (c.offsetAdu != d.offsetAdu) return "camera.offset_adu";
  if (c.bits != d.bits) return "camera.bits";
  if (c.units != d.units) return "camera.units";
  return "";
}

Scene expectationScene(const Scene& scene) {
  Scene s = scene;
  for (SpecimenSpec& sp : s.specimens) sp.labeling.expectation = true;
  return s;
}

namespace {

// The engine's planes (expected photons per unit photons_per_fluorophore, no background).
Planes unitImages(Pipeline& pipeline, const Scene& scene, const PlanOptions& options) {
  return pipeline.expected(scene, options.render, options.focusZUm.empty() ? scene.focusZUm : options.focusZUm)
      .stack->planes;
}

// The labelling noise: the expectation images' test on records of random samplings (seeds scene seed + 1 … + R),
// its error averaged over the samplings, with the Monte Carlo's standard error.
void labelingReport(Json& lab, Pipeline& pipeline, const Scene& a, const Scene& b, const PlanOptions& options,
                    PairEvidence& ev, const Planes& ua, const Planes& ub, const std::vector<Observation>& obs,
                    const std::vector<double>& sweep, bool photonsReach) {
  const Observation& full = obs.back();
  std::vector<Planes> sa, sb;
  for (int s = 0; s < options.samplings; ++s) {
    Scene xa = a, xb = b;
    xa.seed = a.seed + 1 + static_cast<uint64_t>(s);
    xb.seed = b.seed + 1 + static_cast<uint64_t>(s);
    sa.push_back(unitImages(pipeline, xa, options));
    sb.push_back(unitImages(pipeline, xb, options));
  }
  // The error averaged over the samplings, and its standard error (the samplings are a Monte Carlo).
  auto labErrSe = [&](double P, const Observation& o, double* se) {
    const double R = static_cast<double>(sa.size()), B = a.camera.backgroundPhotons;
    ev.setPhotons(P, B);
    double sum = 0, sum2 = 0;
    for (size_t s = 0; s < sa.size(); ++s) {
      double w = 0.5 * (ev.wrongCall(sa[s], P, B, true, o.planes, o.frames) +
                        ev.wrongCall(sb[s], P, B, false, o.planes, o.frames));
      sum += w;
      sum2 += w * w;
    }
    if (se) *se = R > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / R) / (R - 1)) / R) : 0.0;
    return sum / R;
  };
  auto labErr = [&](double P, const Observation& o) { return labErrSe(P, o, nullptr); };
  Json lep, lse;
  for (const Observation& o : obs) {
    double se = 0;
    lep[o.name] = labErrSe(a.camera.photonsPerFluorophore, o, &se);
    lse[o.name] = se;
  }
  lab["error_probability"] = lep;
  lab["standard_error"] = lse;
  auto labAt = [&](double P) { return labErr(P, full); };
  std::vector<double> lerrs;  // (the scene's own budget, usually on the sweep, is known already)
  for (double P : sweep)
    lerrs.push_back(sameBudget(P, a.camera.photonsPerFluorophore) ? lep[full.name].get<double>() : labAt(P));
  Target lt = photonsForTarget(labAt, sweep, lerrs, options.target);
  lab["photons_per_fluorophore_for_target"] = lt.reached ? Json(lt.photons) : Json(nullptr);
  // The labelling limit: the correctness as photons grow without bound, the same test's on records of the
  // samplings at a million times the largest budget by an unclipped photon-counting camera of the scene's QE
  // (where photons abound, read noise, gain and EM excess no longer decide the call, and a real ADC would
  // clip the bright pixels: both pmfs one bin at full scale, no evidence there).
  CameraSpec counting;
  counting.model = CameraModel::Ideal;
  counting.qe = a.camera.qe;
  counting.units = CameraUnits::Electrons;
  counting.readNoiseE = 0;
  counting.emGain = 1;
  counting.gaussianSigma = 0;
  CameraLikelihood unclipped(counting);
  const double Pinf = sweep.back() * 1e6, B = a.camera.backgroundPhotons;
  PairEvidence evInf(unclipped, ua, ub, Pinf, B, options.threads);
  double wrongInf = 0;
  for (size_t s = 0; s < sa.size(); ++s)
    wrongInf += 0.5 * (evInf.wrongCall(sa[s], Pinf, B, true, full.planes, full.frames) +
                       evInf.wrongCall(sb[s], Pinf, B, false, full.planes, full.frames));
  lab["correctness_limit"] = 1 - wrongInf / static_cast<double>(sa.size());
  if (!lt.reached) lab["limited_by"] = photonsReach ? "labeling" : "photons";
  lab["photons_sweep"] = sweepJson(sweep, lerrs);
}

}  // namespace

std::vector<Image> expectedPhotons(Pipeline& pipeline, const Scene& scene, const PlanOptions& options,
                                   double photonsPerFluorophore) {
  return photons(unitImages(pipeline, scene, options), photonsPerFluorophore, scene.camera.backgroundPhotons);
}

PlanResult planHypotheses(Pipeline& pipeline, const Scene& a, const Scene& b, const PlanOptions& options) {
  std::string key = firstDifferingKey(a, b);
  if (key.empty() && options.focusZUm.empty() && a.focusZUm != b.focusZUm) key = "focus";
  if (!key.empty())
    throw Error("plan: " + a.file + " and " + b.file + " must share the image geometry, focal planes and camera; " +
                key + " differs");
  CameraLikelihood camera(a.camera);
  const double P0 = a.camera.photonsPerFluorophore, B = a.camera.backgroundPhotons;
  // Unit images (per fluorophore photon) of each hypothesis's expectation and of its random samplings.
  const Planes ua = unitImages(pipeline, expectationScene(a), options);
  const Planes ub = unitImages(pipeline, expectationScene(b), options);
  // One evidence, re-set for every photon budget (the pixels where A and B differ are found once).
  PairEvidence ev(camera, ua, ub, P0, B, options.threads);
  const int nPlanes = static_cast<int>(ev.planes());
  int best = 0;
  for (int p = 1; p < nPlanes; ++p)
    if (ev.klAB(p) + ev.klBA(p) > ev.klAB(best) + ev.klBA(best)) best = p;
  std::vector<Observation> obs{{"image", {best}, 1.0}};
  std::vector<int> all;
  for (int p = 0; p < nPlanes; ++p) all.push_back(p);
  if (nPlanes > 1) obs.push_back({"stack", all, 1.0});
  if (options.framesAsked) obs.push_back({"frames", obs.back().planes, static_cast<double>(options.frames)});
  const Observation& full = obs.back();

  Json r;
  r["a"] = a.file;
  r["b"] = b.file;
  r["camera"] = camera.note();
  r["camera_model"] = cameraModelName(a.camera.model);
  r["photons_per_fluorophore"] = P0;
  r["background_photons"] = B;
  const std::vector<double>& z = options.focusZUm.empty() ? a.focusZUm : options.focusZUm;
  r["planes_z_um"] = z;
  r["image_z_um"] = z[best];
  r["frames"] = options.frames;
  r["kl_a_b"] = ev.klAB(best);
  r["kl_b_a"] = ev.klBA(best);
  if (nPlanes > 1) {
    double s1 = 0, s2 = 0;
    for (int p = 0; p < nPlanes; ++p) s1 += ev.klAB(p), s2 += ev.klBA(p);
    r["kl_a_b_stack"] = s1;
    r["kl_b_a_stack"] = s2;
  }
  r["active_pixels"] = ev.activePixels();
  Json ep, eg, ch;
  for (const Observation& o : obs) {
    PairEvidence::Errors e = ev.errorProbability(o.planes, o.frames);
    ep[o.name] = e.total();
    ch[o.name] = e.chernoff;
    eg[o.name] = ev.gaussianErrorProbability(o.planes, o.frames);
  }
  r["error_probability"] = ep;
  r["error_probability_gaussian"] = eg;
  r["chernoff_information"] = ch;
  r["target"] = options.target;
  r["observation"] = full.name;

  double lo = options.sweepLo > 0 ? options.sweepLo : P0 / 100, hi = options.sweepHi > 0 ? options.sweepHi : P0 * 100;
  const std::vector<double> sweep = logSpaced(lo, hi, std::max(1, options.sweepPoints));
  PlanResult out;
  for (int p = 0; p < nPlanes; ++p) out.klMap.push_back(ev.klMapAB(p));  // at P0, before the sweep re-sets it
  auto errorAt = [&](double P) {
    ev.setPhotons(P, B);
    return ev.errorProbability(full.planes, full.frames).total();
  };
  std::vector<double> errs;
  for (double P : sweep) errs.push_back(sameBudget(P, P0) ? ep[full.name].get<double>() : errorAt(P));
  Target t = photonsForTarget(errorAt, sweep, errs, options.target);
  r["photons_per_fluorophore_for_target"] = t.reached ? Json(t.photons) : Json(nullptr);
  if (!t.reached) r["limited_by"] = "photons";
  r["photons_sweep"] = sweepJson(sweep, errs);

  // Labelling noise: the same test on records of random samplings (seeds scene seed + 1 … + R).
  Json lab;
  lab["target"] = options.target;
  lab["samplings"] = options.samplings;
  const bool random = hasRandomLabeling(a) || hasRandomLabeling(b);
  lab["labeling"] = random ? "random" : "expectation";
  if (random && options.samplings > 0) {
    labelingReport(lab, pipeline, a, b, options, ev, ua, ub, obs, sweep, t.reached);
  } else {
    for (const char* k : {"error_probability", "photons_per_fluorophore_for_target", "photons_sweep"}) lab[k] = r[k];
    if (r.contains("limited_by")) lab["limited_by"] = r["limited_by"];
  }
  r["with_labeling_noise"] = lab;

  out.report = r;
  out.expectedA = photons(ua, P0, B);
  out.expectedB = photons(ub, P0, B);
  return out;
}

PlanResult planParameter(Pipeline& pipeline, const Json& doc, const std::string& key,
                         const std::function<Scene(const Json&)>& build, const PlanOptions& options) {
  const Scene base = build(doc);
  const double theta = jsonPathNumber(doc, key, base.file);
  CameraLikelihood camera(base.camera);
  auto lambdaAt = [&](double value) {
    Json d = doc;
    setJsonPathNumber(d, key, value, base.file);
    Scene s = expectationScene(build(d));
    return expectedPhotons(pipeline, s, options, s.camera.photonsPerFluorophore);
  };
  const Planes l0 = lambdaAt(theta);
  double maxL = 0;
  for (const Image& im : l0)
    for (float v : im.pixels) maxL = std::max(maxL, static_cast<double>(v));
  camera.prepare(maxL);
  std::vector<double> fisherPixel;  // the camera's information about λ, per pixel of every plane
  for (const Image& im : l0)
    for (float v : im.pixels) fisherPixel.push_back(camera.fisher(v));
  auto information = [&](double h) {
    Planes up = lambdaAt(theta + h), down = lambdaAt(theta - h);
    double I = 0;
    size_t k = 0;
    for (size_t p = 0; p < l0.size(); ++p)
      for (size_t i = 0; i < l0[p].pixels.size(); ++i, ++k) {
        double d = (static_cast<double>(up[p].pixels[i]) - down[p].pixels[i]) / (2 * h);
        I += d * d * fisherPixel[k];
      }
    return I * options.frames;
  };
  double h = std::abs(theta) > 0 ? 0.02 * std::abs(theta) : 0.01;
  double I = information(h), prev = 0;
  bool converged = false;
  for (int i = 0; i < 8 && !converged; ++i) {
    prev = I;
    h *= 0.5;
    I = information(h);
    converged = std::abs(I - prev) <= 0.01 * std::abs(I);
  }
  Json r;
  r["scene"] = base.file;
  r["parameter"] = key;
  r["value"] = theta;
  r["camera"] = camera.note();
  r["camera_model"] = cameraModelName(base.camera.model);
  r["photons_per_fluorophore"] = base.camera.photonsPerFluorophore;
  r["background_photons"] = base.camera.backgroundPhotons;
  r["planes_z_um"] = options.focusZUm.empty() ? base.focusZUm : options.focusZUm;
  r["frames"] = options.frames;
  r["fisher_information"] = I;
  r["crlb_sd"] = I > 0 ? Json(1 / std::sqrt(I)) : Json(nullptr);
  r["step"] = h;
  r["step_converged"] = converged;
  PlanResult out;
  out.report = r;
  out.expectedA = l0;
  return out;
}

}  // namespace fluorosim
