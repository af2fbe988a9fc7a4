#include "render/analysis/fit.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "render/analysis/camera_likelihood.h"
#include "render/analysis/plan.h"
#include "render/base/error.h"
#include "render/base/parallel.h"
#include "render/camera/camera.h"

namespace fluorosim {

FitObjective parseFitObjective(const std::string& name) {
  if (name == "likelihood") return FitObjective::Likelihood;
  if (name == "least-squares") return FitObjective::LeastSquares;
  if (name == "ncc") return FitObjective::Ncc;
  throw Error("objective '" + name + "': expected likelihood, least-squares or ncc");
}

const char* fitObjectiveName(FitObjective o) {
  return o == FitObjective::Likelihood ? "likelihood" : o == FitObjective::LeastSquares ? "least-squares" : "ncc";
}

namespace {

constexpr double kHuge = 1e300;
constexpr double kProfileRise = 1.920729410347062;  // χ²₁ 95% quantile / 2

// One fit: the parameters (in bound-scaled coordinates for the optimiser), the objective and its evaluations.
class Problem {
 public:
  Problem(Pipeline& p, const Json& doc, const std::function<Scene(const Json&)>& build, const std::vector<Image>& data,
          const FitOptions& o)
      : pipeline_(p), doc_(doc), build_(build), data_(data), o_(o) {}

  void setup(const Scene& base, const std::string& dataFile) {
    camera_ = base.camera;
    if (o_.objective == FitObjective::Likelihood) {
      if (camera_.units == CameraUnits::Photons && !cameraDrawsNoise(camera_))
        throw Error(base.file + ": camera '" + cameraModelName(camera_.model) +
                    "' in units photons records the noise-free expectation, which has no likelihood: set the camera "
                    "that took " + dataFile + " (or use --objective least-squares)");
      likelihood_ = std::make_unique<CameraLikelihood>(camera_);
    }
    const ImageGeometry& g = base.image;
    int x0 = o_.roi[0], y0 = o_.roi[1], x1 = o_.roi[2] ? o_.roi[2] : g.width, y1 = o_.roi[3] ? o_.roi[3] : g.height;
    if (x0 < 0 || y0 < 0 || x1 > g.width || y1 > g.height || x0 >= x1 || y0 >= y1)
      throw Error("--roi " + std::to_string(x0) + "," + std::to_string(y0) + "," + std::to_string(x1) + "," +
                  std::to_string(y1) + ": outside the " + std::to_string(g.width) + "x" + std::to_string(g.height) +
                  " image or empty");
    for (int j = y0; j < y1; ++j)
      for (int i = x0; i < x1; ++i) pixels_.push_back(static_cast<size_t>(j) * g.width + i);
    for (const std::string& k : o_.free) {
      double v = jsonPathNumber(doc_, k, base.file);
      auto b = o_.bounds.find(k);
      double w = std::max(1.0, 0.5 * std::abs(v));
      std::pair<double, double> lh = b != o_.bounds.end() ? b->second : std::make_pair(v - w, v + w);
      if (!(lh.first < lh.second) || v < lh.first || v > lh.second)
        throw Error("--bounds " + k + ": the scene's value " + std::to_string(v) + " must lie inside [lo, hi]");
      start_.push_back(v);
      lo_.push_back(lh.first);
      hi_.push_back(lh.second);
    }
  }

  size_t size() const { return start_.size(); }
  const std::vector<double>& start() const { return start_; }
  double lo(size_t k) const { return lo_[k]; }
  double hi(size_t k) const { return hi_[k]; }
  long long evaluations() const { return evaluations_; }
  size_t pixelCount() const { return pixels_.size() * data_.size(); }
  const std::string& lastError() const { return lastError_; }
  std::string cameraNote() const { return likelihood_ ? likelihood_->note() : "no camera model (" + std::string(fitObjectiveName(o_.objective)) + ")"; }

  Json docAt(const std::vector<double>& theta) const {
    Json d = doc_;
    for (size_t k = 0; k < theta.size(); ++k) setJsonPathNumber(d, o_.free[k], theta[k], "scene");
    return d;
  }
  // The mean record per plane at θ (the camera's output units), and the expected photons.
  std::vector<Image> lambdaAt(const std::vector<double>& theta) {
    Scene s = build_(docAt(theta));
    PlanOptions po;
    po.render = o_.render;
    for (double z : o_.focusZUm.empty() ? s.focusZUm : o_.focusZUm)
      po.focusZUm.push_back(o_.focusZUm.empty() ? z : z + s.focusOffsetUm);
    Scene e = expectationScene(s);
    camera_ = s.camera;  // a camera key may be free (background photons)
    return expectedPhotons(pipeline_, e, po, s.camera.photonsPerFluorophore);
  }

  double objective(const std::vector<double>& theta) {
    ++evaluations_;
    std::vector<Image> lam;
    try {
      lam = lambdaAt(theta);
    } catch (const std::exception& e) {
      lastError_ = e.what();
      return kHuge;
    }
    if (lam.size() != data_.size()) throw Error("fit: the scene renders " + std::to_string(lam.size()) + " planes");
    return value(lam, nullptr);
  }

  // The objective of expected photons lam; with deviance, the deviance (2 × the log-likelihood ratio against the
  // saturated model) goes to *deviance.
  double value(const std::vector<Image>& lam, double* deviance) {
    const size_t np = pixels_.size(), n = np * lam.size();
    std::vector<double> v(n, 0.0), dev(n, 0.0);
    if (likelihood_) {
      double mx = 0;
      for (const Image& im : lam)
        for (float x : im.pixels) mx = std::max(mx, static_cast<double>(x));
      if (deviance) {  // the saturated model's λ of the largest record too
        const double m0 = cameraMeanRecord(camera_, 0.0), g = cameraMeanRecord(camera_, 1.0) - m0;
        for (const Image& im : data_)
          for (float x : im.pixels) mx = std::max(mx, (x - m0) / g);
      }
      likelihood_->prepare(mx);
    }
    parallelFor(resolveThreads(o_.threads), n, [&](size_t b, size_t e) {
      for (size_t t = b; t < e; ++t) {
        size_t p = t / np, i = pixels_[t % np];
        double l = lam[p].pixels[i], x = data_[p].pixels[i];
        if (o_.objective != FitObjective::Likelihood) {
          v[t] = cameraMeanRecord(camera_, l);
          continue;
        }
        v[t] = pixelNll(l, x, deviance ? &dev[t] : nullptr);
      }
    });
    if (deviance) {
      *deviance = 0;
      for (double d : dev) *deviance += d;
    }
    if (o_.objective == FitObjective::Likelihood) {
      double s = 0;
      for (double x : v) s += x;
      return s;
    }
    double sx = 0, sm = 0, sxx = 0, smm = 0, sxm = 0, ss = 0;
    for (size_t t = 0; t < n; ++t) {
      double x = data_[t / np].pixels[pixels_[t % np]], m = v[t];
      ss += (x - m) * (x - m);
      sx += x, sm += m, sxx += x * x, smm += m * m, sxm += x * m;
    }
    if (o_.objective == FitObjective::LeastSquares) return ss;
    double N = static_cast<double>(n), cxx = sxx - sx * sx / N, cmm = smm - sm * sm / N, cxm = sxm - sx * sm / N;
    return cxx > 0 && cmm > 0 ? 1 - cxm / std::sqrt(cxx * cmm) : 1.0;
  }

 private:
  // −log p(record x | λ), and its deviance term 2·(log p at the saturated λ − log p at λ).
  double pixelNll(double l, double x, double* dev) const {
    const CameraLikelihood& c = *likelihood_;
    if (c.continuousGaussian()) {
      double z = (x - c.gaussianMean(l)) / c.sigma();
      if (dev) *dev = z * z;
      return 0.5 * z * z + std::log(c.sigma() * std::sqrt(2 * M_PI));
    }
    long long b = c.bin(x);
    if (c.poisson()) {
      double m = c.mu(l), n = static_cast<double>(b);
      if (dev) *dev = 2 * ((n > 0 ? n * std::log(n / m) : 0.0) - (n - m));
      return m - n * std::log(m) + std::lgamma(n + 1);
    }
    double lp = c.logProbability(l, b);
    if (dev) {
      // The saturated model: the λ whose mean record is x (the best of it and λ itself).
      double g = cameraMeanRecord(camera_, 1.0) - cameraMeanRecord(camera_, 0.0), l0 = (x - cameraMeanRecord(camera_, 0.0)) / g;
      double sat = l0 > 0 ? std::max(lp, c.logProbability(l0, b)) : lp;
      *dev = 2 * (sat - lp);
    }
    return -lp;
  }

  Pipeline& pipeline_;
  const Json& doc_;
  const std::function<Scene(const Json&)>& build_;
  const std::vector<Image>& data_;
  const FitOptions& o_;
  CameraSpec camera_;
  std::unique_ptr<CameraLikelihood> likelihood_;
  std::vector<size_t> pixels_;
  std::vector<double> start_, lo_, hi_;
  long long evaluations_ = 0;
  std::string lastError_;
};

struct Minimum {
  std::vector<double> theta;
  double value = kHuge;
  nlopt_result result = NLOPT_FAILURE;
};

// Minimises over the parameters not fixed (fixed[k] true: held at theta[k]) from theta, in bound-scaled coordinates.
Minimum minimise(Problem& pr, std::vector<double> theta, const std::vector<char>& fixed, int maxEvaluations) {
  std::vector<size_t> freeIdx;
  for (size_t k = 0; k < pr.size(); ++k)
    if (!fixed[k]) freeIdx.push_back(k);
  Minimum m;
  m.theta = theta;
  if (freeIdx.empty()) {
    m.value = pr.objective(theta);
    m.result = NLOPT_SUCCESS;
    return m;
  }
  struct Ctx {
    Problem* pr;
    std::vector<double>* theta;
    const std::vector<size_t>* idx;
  } ctx{&pr, &theta, &freeIdx};
  auto f = [](unsigned n, const double* u, double*, void* data) {
    Ctx* c = static_cast<Ctx*>(data);
    for (unsigned i = 0; i < n; ++i) {
      size_t k = (*c->idx)[i];
      (*c->theta)[k] = c->pr->lo(k) + u[i] * (c->pr->hi(k) - c->pr->lo(k));
    }
    return c->pr->objective(*c->theta);
  };
  const unsigned n = static_cast<unsigned>(freeIdx.size());
  // BOBYQA (Powell): derivative-free, bounded, quadratic models; NLopt needs two dimensions for it.
  nlopt_opt opt = nlopt_create(n >= 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_SBPLX, n);
  std::vector<double> u(n), zero(n, 0.0), one(n, 1.0), step(n, 0.05);
  for (unsigned i = 0; i < n; ++i) {
    size_t k = freeIdx[i];
    u[i] = (theta[k] - pr.lo(k)) / (pr.hi(k) - pr.lo(k));
  }
  nlopt_set_lower_bounds(opt, zero.data());
  nlopt_set_upper_bounds(opt, one.data());
  nlopt_set_min_objective(opt, f, &ctx);
  nlopt_set_xtol_abs1(opt, 1e-7);
  nlopt_set_ftol_abs(opt, 1e-7);
  nlopt_set_maxeval(opt, maxEvaluations);
  nlopt_set_initial_step(opt, step.data());
  double fmin = kHuge;
  m.result = nlopt_optimize(opt, u.data(), &fmin);
  nlopt_destroy(opt);
  for (unsigned i = 0; i < n; ++i) {
    size_t k = freeIdx[i];
    theta[k] = pr.lo(k) + u[i] * (pr.hi(k) - pr.lo(k));
  }
  m.theta = theta;
  m.value = pr.objective(theta);
  return m;
}

// The Hessian of the objective at theta by central differences, the steps set from a first pass to a third
// of each parameter's standard error.
std::vector<std::vector<double>> hessian(Problem& pr, const std::vector<double>& theta, double f0) {
  const size_t n = pr.size();
  std::vector<double> h(n);
  for (size_t k = 0; k < n; ++k) h[k] = 1e-3 * (pr.hi(k) - pr.lo(k));
  auto at = [&](std::vector<std::pair<size_t, double>> moves) {
    std::vector<double> t = theta;
    for (auto [k, d] : moves) t[k] += d;
    return pr.objective(t);
  };
  for (int pass = 0; pass < 2; ++pass)
    for (size_t k = 0; k < n; ++k) {
      double d2 = (at({{k, h[k]}}) - 2 * f0 + at({{k, -h[k]}})) / (h[k] * h[k]);
      if (d2 > 0) h[k] = std::clamp(0.3 / std::sqrt(d2), 1e-7 * (pr.hi(k) - pr.lo(k)), 0.05 * (pr.hi(k) - pr.lo(k)));
    }
  std::vector<std::vector<double>> H(n, std::vector<double>(n));
  for (size_t i = 0; i < n; ++i) {
    H[i][i] = (at({{i, h[i]}}) - 2 * f0 + at({{i, -h[i]}})) / (h[i] * h[i]);
    for (size_t j = 0; j < i; ++j)
      H[i][j] = H[j][i] = (at({{i, h[i]}, {j, h[j]}}) - at({{i, h[i]}, {j, -h[j]}}) - at({{i, -h[i]}, {j, h[j]}}) +
                           at({{i, -h[i]}, {j, -h[j]}})) /
                          (4 * h[i] * h[j]);
  }
  return H;
}

// The inverse of a symmetric positive-definite matrix (Gauss–Jordan); empty when it is not invertible.
std::vector<std::vector<double>> inverse(std::vector<std::vector<double>> a) {
  const size_t n = a.size();
  std::vector<std::vector<double>> inv(n, std::vector<double>(n, 0.0));
  for (size_t i = 0; i < n; ++i) inv[i][i] = 1;
  for (size_t c = 0; c < n; ++c) {
    size_t p = c;
    for (size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
    if (!(std::abs(a[p][c]) > 0) || !std::isfinite(a[p][c])) return {};
    std::swap(a[p], a[c]);
    std::swap(inv[p], inv[c]);
    double d = a[c][c];
    for (size_t k = 0; k < n; ++k) a[c][k] /= d, inv[c][k] /= d;
    for (size_t r = 0; r < n; ++r)
      if (r != c) {
        double f = a[r][c];
        for (size_t k = 0; k < n; ++k) a[r][k] -= f * a[c][k], inv[r][k] -= f * inv[c][k];
      }
  }
  return inv;
}

// One end of parameter k's profile-likelihood interval: where the profile rises by χ²₁(95%)/2 above the minimum,
// i.e. where the signed root r(t) = ±√(2·(profile(t) − min)) reaches ±1.96. r is nearly linear in t, so a secant on
// it through the optimum needs a few profile points.
double profileEnd(Problem& pr, const Minimum& best, size_t k, double side, double se) {
  std::vector<char> fixed(pr.size(), 0);
  fixed[k] = 1;
  const double z = 1.959963984540054, c = best.theta[k], bound = side > 0 ? pr.hi(k) : pr.lo(k);
  std::vector<double> warm = best.theta;
  auto root = [&](double t) {
    std::vector<double> th = warm;
    th[k] = t;
    Minimum m = minimise(pr, th, fixed, 400);
    if (m.value < best.value + 50) warm = m.theta;
    return std::sqrt(std::max(0.0, 2 * (m.value - best.value)));
  };
  double t = c + side * (std::isfinite(se) && se > 0 ? z * se : 0.05 * (pr.hi(k) - pr.lo(k)));
  double tPrev = c, rPrev = 0;
  for (int i = 0; i < 8; ++i) {
    if ((t - bound) * side >= 0) t = bound;
    double r = root(t);
    if (t == bound && r < z) return bound;  // the interval reaches the bound
    if (std::abs(r - z) < 2e-3) return t;
    double next = std::abs(r - rPrev) > 1e-9 ? t + (z - r) * (t - tPrev) / (r - rPrev) : c + 2 * (t - c);
    if (!((next - c) * side > 0)) next = c + 0.5 * (t - c);
    tPrev = t;
    rPrev = r;
    t = next;
  }
  return t;
}

// The parametric bootstrap: o.bootstrap stacks drawn by the camera from the fitted expectation lam (seed: the
// scene's + 7919; replicate b, plane p: frame b·planes + p), each refitted from the estimate; the spread of the
// refits (sample standard deviation) and their 2.5% and 97.5% quantiles.
Json bootstrap(Pipeline& pipeline, const Json& doc, const std::function<Scene(const Json&)>& build,
               const Json& fitted, const FitOptions& o, const Scene& base, const std::string& dataFile,
               const std::vector<Image>& lam,
               const std::vector<double>& theta) {
  const size_t n = theta.size(), planes = lam.size();
  CameraSpec camera = build(fitted).camera;  // the fitted camera keys (a camera key may be free)
  camera.photonsPerFluorophore = 1;  // lam is already expected photons, background included
  camera.backgroundPhotons = 0;
  std::vector<std::vector<double>> est(n);
  int failed = 0;
  for (int b = 0; b < o.bootstrap; ++b) {
    std::vector<Image> data = lam;
    for (size_t p = 0; p < planes; ++p) {
      camera.frame = static_cast<uint32_t>(static_cast<size_t>(b) * planes + p);
      applyCamera(data[p], camera, base.seed + 7919, o.threads);
    }
    FitOptions ob = o;
    ob.profile = false;
    Problem pb(pipeline, doc, build, data, ob);
    pb.setup(base, dataFile + " (bootstrap replicate " + std::to_string(b + 1) + ")");
    Minimum m = minimise(pb, theta, std::vector<char>(n, 0), o.maxEvaluations);
    if (!(m.value < kHuge)) {
      ++failed;
      continue;
    }
    for (size_t k = 0; k < n; ++k) est[k].push_back(m.theta[k]);
  }
  Json se = Json::object(), iv = Json::object();
  for (size_t k = 0; k < n; ++k) {
    std::vector<double>& v = est[k];
    if (v.size() < 2) continue;
    double mean = 0, ss = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    for (double x : v) ss += (x - mean) * (x - mean);
    se[o.free[k]] = std::sqrt(ss / static_cast<double>(v.size() - 1));
    std::sort(v.begin(), v.end());
    auto quantile = [&](double q) {  // linear between order statistics
      double h = q * static_cast<double>(v.size() - 1);
      size_t i = static_cast<size_t>(std::floor(h));
      return i + 1 < v.size() ? v[i] + (h - static_cast<double>(i)) * (v[i + 1] - v[i]) : v.back();
    };
    iv[o.free[k]] = {quantile(0.025), quantile(0.975)};
  }
  return {{"replicates", o.bootstrap}, {"failed", failed}, {"seed", base.seed + 7919}, {"standard_errors", se},
          {"intervals_95", iv}};
}

}  // namespace

FitResult fitScene(Pipeline& pipeline, const Json& doc, const std::function<Scene(const Json&)>& build,
                   const std::vector<Image>& data, const std::string& dataFile, const FitOptions& o) {
  if (o.free.empty()) throw Error("fit: give at least one --free key");
  const Scene base = build(doc);
  Problem pr(pipeline, doc, build, data, o);
  pr.setup(base, dataFile);
  const size_t n = pr.size();
  Minimum best = minimise(pr, pr.start(), std::vector<char>(n, 0), o.maxEvaluations);
  for (int s = 1; s < o.starts; ++s) {
    std::vector<double> t(n);
    for (size_t k = 0; k < n; ++k) {
      double u = std::fmod(0.618033988749895 * (s * (k + 1) + 0.5 * s), 1.0);  // a fixed low-discrepancy start
      t[k] = pr.lo(k) + u * (pr.hi(k) - pr.lo(k));
    }
    Minimum m = minimise(pr, t, std::vector<char>(n, 0), o.maxEvaluations);
    if (m.value < best.value) best = m;
  }
  if (!(best.value < kHuge))
    throw Error("fit: no parameter values inside the bounds give a valid scene (" + pr.lastError() + ")");
  Json r;
  r["objective"] = fitObjectiveName(o.objective);
  r["camera"] = pr.cameraNote();
  r["free"] = o.free;
  Json est = Json::object(), se = Json::object(), iv = Json::object();
  for (size_t k = 0; k < n; ++k) est[o.free[k]] = best.theta[k];
  r["estimates"] = est;
  r["neg_log_likelihood"] = o.objective == FitObjective::Likelihood ? Json(best.value) : Json(nullptr);
  if (o.objective != FitObjective::Likelihood) r["objective_value"] = best.value;
  r["converged"] = best.result > 0 && best.result != NLOPT_MAXEVAL_REACHED && best.result != NLOPT_MAXTIME_REACHED;
  Json cov = nullptr;
  std::vector<double> sev(n, std::nan(""));
  if (o.objective == FitObjective::Likelihood) {
    auto inv = inverse(hessian(pr, best.theta, best.value));
    if (!inv.empty()) {
      cov = Json::array();
      for (size_t i = 0; i < n; ++i) {
        cov.push_back(inv[i]);
        if (inv[i][i] > 0) sev[i] = std::sqrt(inv[i][i]);
      }
    }
    for (size_t k = 0; k < n; ++k) {
      se[o.free[k]] = std::isfinite(sev[k]) ? Json(sev[k]) : Json(nullptr);
      if (o.profile)
        iv[o.free[k]] = {profileEnd(pr, best, k, -1, sev[k]), profileEnd(pr, best, k, 1, sev[k])};
      else if (std::isfinite(sev[k]))
        iv[o.free[k]] = {best.theta[k] - 1.959963984540054 * sev[k], best.theta[k] + 1.959963984540054 * sev[k]};
    }
  }
  r["standard_errors"] = se;
  r["intervals_95"] = iv;
  r["intervals_method"] = o.profile ? "profile likelihood" : "Wald (observed Fisher information)";
  r["covariance"] = cov;
  FitResult out;
  std::vector<Image> lam = pr.lambdaAt(best.theta);
  double deviance = 0;
  pr.value(lam, o.objective == FitObjective::Likelihood ? &deviance : nullptr);
  r["deviance"] = o.objective == FitObjective::Likelihood ? Json(deviance) : Json(nullptr);
  r["deviance_dof"] = static_cast<double>(pr.pixelCount()) - static_cast<double>(n);
  r["pixels"] = pr.pixelCount();
  r["evaluations"] = pr.evaluations();
  if (o.bootstrap > 0 && o.objective == FitObjective::Likelihood)
    r["bootstrap"] = bootstrap(pipeline, doc, build, pr.docAt(best.theta), o, base, dataFile, lam, best.theta);
  out.report = r;
  out.fitted = pr.docAt(best.theta);
  const CameraSpec camera = build(out.fitted).camera;
  for (size_t p = 0; p < lam.size(); ++p) {
    Image m = lam[p], res = lam[p];
    for (size_t i = 0; i < m.pixels.size(); ++i) {
      m.pixels[i] = static_cast<float>(cameraMeanRecord(camera, lam[p].pixels[i]));
      res.pixels[i] = data[p].pixels[i] - m.pixels[i];
    }
    out.model.push_back(m);
    out.residual.push_back(res);
  }
  return out;
}

}  // namespace fluorosim
