#include "render/analysis/camera_likelihood.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/base/error.h"

namespace fluorosim {

namespace {

constexpr double kTiny = 1e-17;  // pmf entries below this are dropped at the ends

// P(z1 < Z < z2) for a standard normal Z, without cancellation in either tail.
double normalMass(double z1, double z2) {
  const double r = 1.0 / std::sqrt(2.0);
  if (z2 <= 0) return 0.5 * (std::erfc(-z2 * r) - std::erfc(-z1 * r));
  if (z1 >= 0) return 0.5 * (std::erfc(z1 * r) - std::erfc(z2 * r));
  return 1.0 - 0.5 * std::erfc(-z1 * r) - 0.5 * std::erfc(z2 * r);
}

long long floorDiv(long long a, long long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

void trim(long long& first, std::vector<double>& p) {
  size_t b = 0, e = p.size();
  while (b < e && p[b] < kTiny) ++b;
  while (e > b && p[e - 1] < kTiny) --e;
  first += static_cast<long long>(b);
  p.erase(p.begin() + static_cast<std::ptrdiff_t>(e), p.end());  // in place: the buffer is kept for the next pmf
  p.erase(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(b));
}

// Poisson(n; m) for n = n0 … n1 into w (by the recurrence w(n+1) = w(n)·m/(n+1) both ways from the mode, whose
// value is computed directly: a few ulp, where one exp and lgamma per n cost more than the mixture itself).
void poissonWeights(double m, long long n0, long long n1, std::vector<double>& w) {
  w.resize(static_cast<size_t>(n1 - n0 + 1));
  long long mode = std::min(std::max(static_cast<long long>(std::floor(m)), n0), n1);
  double wm = std::exp(static_cast<double>(mode) * std::log(m) - m - std::lgamma(mode + 1.0));
  w[mode - n0] = wm;
  for (long long n = mode; n < n1; ++n) w[n + 1 - n0] = w[n - n0] * m / static_cast<double>(n + 1);
  for (long long n = mode; n > n0; --n) w[n - 1 - n0] = w[n - n0] * static_cast<double>(n) / m;
}

}  // namespace

CameraLikelihood::CameraLikelihood(const CameraSpec& camera) : spec_(camera) {
  const CameraSpec& s = spec_;
  const bool adu = s.units == CameraUnits::Adu;
  if (s.model == CameraModel::Gaussian) {
    if (!(s.gaussianSigma > 0))
      throw Error("camera gaussian with gaussian_sigma 0 records the expectation without noise: nothing to plan "
                  "(give camera.gaussian_sigma > 0 or a physical camera)");
    gaussianModel_ = true;
    sigma_ = s.gaussianSigma;
    adc_ = adu && s.bits > 0;
    note_ = "the paper's Gaussian camera: the expectation plus Gaussian noise of sigma " + std::to_string(sigma_);
  } else {
    if (s.model == CameraModel::None) {
      spec_.units = CameraUnits::Electrons;
      note_ = "ideal Poisson camera (the scene's camera is none)";
    } else if (s.units == CameraUnits::Photons) {
      spec_.units = CameraUnits::Electrons;
      note_ = "analysed in electrons (the camera's units are photons, which record the noise-free expectation)";
    }
    em_ = s.model != CameraModel::None && s.emGain > 1;
    const double rn = s.model == CameraModel::None ? 0.0 : s.readNoiseE;
    a_ = adu ? 1.0 / s.gainEPerAdu : 1.0;
    c_ = (adu ? s.offsetAdu : 0.0) + s.gaussianMean;
    sigma_ = std::sqrt((adu ? std::pow(rn / s.gainEPerAdu, 2) : rn * rn) + s.gaussianSigma * s.gaussianSigma);
    adc_ = adu && s.bits > 0;
    poisson_ = !em_ && sigma_ == 0 && !adc_;
    if (note_.empty()) note_ = poisson_ ? "Poisson photoelectron counts" : "exact camera pmf";
  }
  if (adc_) {
    group_ = em_ ? std::max(1, static_cast<int>(std::floor(sigma_ / 2))) : 1;
    width_ = group_;
    base_ = -0.5;
    jmin_ = 0;
    jmax_ = ((1ll << std::min(spec_.bits, 62)) - 1) / group_;
    if (group_ > 1) note_ += "; ADU grouped by " + std::to_string(group_) + " (half the read noise)";
  } else {
    width_ = poisson_ ? a_ : sigma_ > 0 ? sigma_ / (em_ ? 2.0 : 4.0) : a_ * spec_.emGain / 16.0;
    base_ = c_ - 0.5 * width_;
    jmin_ = std::numeric_limits<long long>::min() / 4;
    jmax_ = std::numeric_limits<long long>::max() / 4;
  }
  exactElectrons_ = em_ ? 400.0 : 3000.0;
}

double CameraLikelihood::mu(double lambda) const {
  double l = std::isfinite(lambda) ? std::max(lambda, 0.0) : 0.0;
  return std::max(spec_.qe * l, 1e-10);
}

double CameraLikelihood::lo(long long j) const {
  return adc_ && j <= jmin_ ? -std::numeric_limits<double>::infinity() : base_ + static_cast<double>(j) * width_;
}
double CameraLikelihood::hi(long long j) const {
  return adc_ && j >= jmax_ ? std::numeric_limits<double>::infinity() : base_ + static_cast<double>(j + 1) * width_;
}
long long CameraLikelihood::clampBin(long long j) const { return std::min(std::max(j, jmin_), jmax_); }

long long CameraLikelihood::bin(double recorded) const {
  if (!std::isfinite(recorded)) recorded = 0;
  if (poisson_) return std::llround(std::max(0.0, (recorded - c_) / a_));
  double t = std::floor((recorded - base_) / width_);
  t = std::min(std::max(t, -1e15), 1e15);
  return clampBin(static_cast<long long>(t));
}

void CameraLikelihood::binnedGaussian(double mean, double sd, PixelPmf& out) const {
  out.p.clear();
  if (!(sd > 0)) {
    out.first = bin(mean);
    out.p.push_back(1.0);
    return;
  }
  long long j0 = bin(mean - 10 * sd), j1 = bin(mean + 10 * sd);
  out.first = j0;
  out.p.resize(static_cast<size_t>(j1 - j0 + 1));
  // normalMass bin by bin, each edge's tail mass computed once and shared by the two bins it bounds.
  const double r = 1.0 / std::sqrt(2.0);
  auto tail = [&](double z) { return z <= 0 ? 0.5 * std::erfc(-z * r) : 0.5 * std::erfc(z * r); };
  double z1 = (lo(j0) - mean) / sd, t1 = tail(z1);
  for (long long j = j0; j <= j1; ++j) {
    double z2 = (hi(j) - mean) / sd, t2 = tail(z2);
    out.p[j - j0] = z2 <= 0 ? t2 - t1 : z1 >= 0 ? t1 - t2 : 1.0 - t1 - t2;
    z1 = z2;
    t1 = t2;
  }
  trim(out.first, out.p);
}

void CameraLikelihood::buildRow(long long n, Row& row) const {
  PixelPmf g;
  if (!em_ || n == 0) {
    binnedGaussian(a_ * static_cast<double>(n) + c_, sigma_, g);
    row.first = g.first;
    row.p = std::move(g.p);
    return;
  }
  // EM register: x = a·Gamma(n, gain) on a fine grid aligned with the bins (q points per bin), then the
  // Gaussian read noise bin by bin through a kernel of (point's place in its bin, bin offset).
  const double theta = a_ * spec_.emGain, nd = static_cast<double>(n);
  const double mean = nd * theta, sd = std::sqrt(nd) * theta;
  const int q = std::max(4, static_cast<int>(std::ceil(8 * width_ / theta)));
  const double delta = width_ / q, xlo = std::max(0.0, mean - 12 * sd), xhi = mean + 12 * sd + 40 * theta;
  // Fine point t sits at y = base + (t + 1/2)·delta, i.e. x = y − c.
  long long t0 = static_cast<long long>(std::floor((xlo + c_ - base_) / delta));
  long long t1 = static_cast<long long>(std::ceil((xhi + c_ - base_) / delta));
  std::vector<double> mass(static_cast<size_t>(t1 - t0 + 1), 0.0);
  const double lg = std::lgamma(nd), lt = std::log(theta);
  auto density = [&](double x) { return x <= 0 ? (n == 1 ? 1.0 / theta : 0.0) : std::exp((nd - 1) * std::log(x) - x / theta - lg - nd * lt); };
  double total = 0;
  for (long long t = t0; t <= t1; ++t) {
    double xc = base_ + (static_cast<double>(t) + 0.5) * delta - c_;
    double xa = std::max(0.0, xc - 0.5 * delta), xb = xc + 0.5 * delta;
    if (xb <= 0) continue;
    double m = n == 1 ? std::exp(-xa / theta) - std::exp(-xb / theta)
                      : (density(xa) + 4 * density(0.5 * (xa + xb)) + density(xb)) * (xb - xa) / 6;
    mass[t - t0] = m;
    total += m;
  }
  long long s0 = floorDiv(t0, q), s1 = floorDiv(t1, q);
  const long long D = sigma_ > 0 ? static_cast<long long>(std::ceil(9 * sigma_ / width_)) + 1 : 0;
  long long j0 = clampBin(s0 - D), j1 = clampBin(s1 + D);
  row.first = j0;
  row.p.assign(static_cast<size_t>(j1 - j0 + 1), 0.0);
  std::vector<double> kernel(static_cast<size_t>(q) * (2 * D + 1));
  for (int r = 0; r < q; ++r)
    for (long long d = -D; d <= D; ++d)
      kernel[r * (2 * D + 1) + (d + D)] =
          sigma_ > 0 ? normalMass((d * q - r - 0.5) * delta / sigma_, ((d + 1) * q - r - 0.5) * delta / sigma_)
                     : (d == 0 ? 1.0 : 0.0);
  for (long long t = t0; t <= t1; ++t) {
    double m = mass[t - t0] / total;
    if (m == 0) continue;
    long long s = floorDiv(t, q);
    int r = static_cast<int>(t - s * q);
    const double* k = &kernel[r * (2 * D + 1)];
    for (long long d = -D; d <= D; ++d) row.p[clampBin(s + d) - j0] += m * k[d + D];
  }
  trim(row.first, row.p);
}

void CameraLikelihood::prepare(double maxLambda) {
  if (poisson_ || gaussianModel_) return;
  double m = std::min(mu(maxLambda), exactElectrons_);
  auto nmax = static_cast<size_t>(std::ceil(m + 10 * std::sqrt(m) + 20));
  while (rows_.size() <= nmax) {
    rows_.emplace_back();
    buildRow(static_cast<long long>(rows_.size() - 1), rows_.back());
  }
}

void CameraLikelihood::pmf(double lambda, PixelPmf& out) const {
  const double m = mu(lambda);
  if (poisson_) {
    long long n0 = std::max(0ll, static_cast<long long>(std::floor(m - 12 * std::sqrt(m) - 5)));
    long long n1 = static_cast<long long>(std::ceil(m + 12 * std::sqrt(m) + 12));
    out.first = n0;
    poissonWeights(m, n0, n1, out.p);
    trim(out.first, out.p);
    return;
  }
  if (gaussianModel_) {
    binnedGaussian(gaussianMean(lambda), sigma_, out);
    return;
  }
  if (m > exactElectrons_) {
    const double g = em_ ? spec_.emGain : 1.0, f2 = em_ ? 2.0 : 1.0;
    binnedGaussian(a_ * g * m + c_, std::sqrt(a_ * a_ * f2 * g * g * m + sigma_ * sigma_), out);
    return;
  }
  long long n0 = std::max(0ll, static_cast<long long>(std::floor(m - 10 * std::sqrt(m) - 5)));
  long long n1 = static_cast<long long>(std::ceil(m + 10 * std::sqrt(m) + 10));
  if (n1 >= static_cast<long long>(rows_.size()))
    throw Error("internal error: CameraLikelihood::prepare was not called for " + std::to_string(lambda) + " photons");
  long long first = std::numeric_limits<long long>::max(), last = std::numeric_limits<long long>::min();
  for (long long n = n0; n <= n1; ++n) {
    const Row& r = rows_[n];
    if (r.p.empty()) continue;
    first = std::min(first, r.first);
    last = std::max(last, r.first + static_cast<long long>(r.p.size()) - 1);
  }
  out.first = first;
  out.p.assign(static_cast<size_t>(last - first + 1), 0.0);
  thread_local std::vector<double> weights;
  poissonWeights(m, n0, n1, weights);
  for (long long n = n0; n <= n1; ++n) {
    double w = weights[n - n0];
    if (w < 1e-19) continue;
    const Row& r = rows_[n];
    double* dst = &out.p[r.first - first];
    for (size_t k = 0; k < r.p.size(); ++k) dst[k] += w * r.p[k];
  }
  trim(out.first, out.p);
}

double cameraMeanRecord(const CameraSpec& s, double lambda) {
  double l = std::max(std::isfinite(lambda) ? lambda : 0.0, 0.0), mean = l;
  if (s.units != CameraUnits::Photons) mean = s.qe * l * s.emGain;
  if (s.units == CameraUnits::Adu) mean = mean / s.gainEPerAdu + s.offsetAdu;
  return mean + s.gaussianMean;
}

double CameraLikelihood::gaussianMean(double lambda) const { return cameraMeanRecord(spec_, lambda); }

double CameraLikelihood::klBound(double lambdaA, double lambdaB) const {
  if (gaussianModel_) {
    double d = (gaussianMean(lambdaA) - gaussianMean(lambdaB)) / sigma_;
    return d * d;
  }
  double a = mu(lambdaA), b = mu(lambdaB);
  return (a - b) * std::log(a / b);
}

double CameraLikelihood::logProbability(double lambda, long long b) const {
  const double m = mu(lambda);
  if (poisson_) return static_cast<double>(b) * std::log(m) - m - std::lgamma(b + 1.0);
  // One bin of pmf(): the same sums, without the rest of the distribution (a fit needs one bin per pixel).
  auto gaussianBin = [&](double mean, double sd) {
    if (!(sd > 0)) return bin(mean) == b ? 1.0 : 0.0;
    if (b < bin(mean - 10 * sd) || b > bin(mean + 10 * sd)) return 0.0;
    return normalMass((lo(b) - mean) / sd, (hi(b) - mean) / sd);
  };
  double v = 0;
  if (gaussianModel_) {
    v = gaussianBin(gaussianMean(lambda), sigma_);
  } else if (m > exactElectrons_) {
    const double g = em_ ? spec_.emGain : 1.0, f2 = em_ ? 2.0 : 1.0;
    v = gaussianBin(a_ * g * m + c_, std::sqrt(a_ * a_ * f2 * g * g * m + sigma_ * sigma_));
  } else {
    long long n0 = std::max(0ll, static_cast<long long>(std::floor(m - 10 * std::sqrt(m) - 5)));
    long long n1 = static_cast<long long>(std::ceil(m + 10 * std::sqrt(m) + 10));
    if (n1 >= static_cast<long long>(rows_.size()))
      throw Error("internal error: CameraLikelihood::prepare was not called for " + std::to_string(lambda) + " photons");
    thread_local std::vector<double> weights;
    poissonWeights(m, n0, n1, weights);
    for (long long n = n0; n <= n1; ++n) {
      double w = weights[n - n0];
      const Row& r = rows_[n];
      long long k = b - r.first;
      if (w < 1e-19 || k < 0 || k >= static_cast<long long>(r.p.size())) continue;
      v += w * r.p[k];
    }
  }
  return std::log(std::max(v, 1e-300));
}

double CameraLikelihood::fisher(double lambda) const {
  if (poisson_) return spec_.qe * spec_.qe / mu(lambda);
  if (continuousGaussian()) {
    double slope = gaussianMean(lambda + 1) - gaussianMean(lambda);
    return slope * slope / (sigma_ * sigma_);
  }
  double l = std::max(lambda, 0.0), eps = 1e-4 * l + 1e-8;
  double lm = std::max(0.0, l - eps), lp = l + eps;
  PixelPmf p0, pm, pp;
  pmf(l, p0);
  pmf(lm, pm);
  pmf(lp, pp);
  auto at = [](const PixelPmf& p, long long j) {
    long long k = j - p.first;
    return k >= 0 && k < static_cast<long long>(p.p.size()) ? p.p[k] : 0.0;
  };
  long long j0 = std::min({p0.first, pm.first, pp.first});
  long long j1 = std::max({p0.first + (long long)p0.p.size(), pm.first + (long long)pm.p.size(),
                           pp.first + (long long)pp.p.size()});
  double f = 0;
  for (long long j = j0; j < j1; ++j) {
    double p = at(p0, j);
    if (p < 1e-300) continue;
    double d = (at(pp, j) - at(pm, j)) / (lp - lm);
    f += d * d / p;
  }
  return f;
}

}  // namespace fluorosim
