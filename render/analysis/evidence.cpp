#include "render/analysis/evidence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "render/base/error.h"
#include "render/base/parallel.h"

namespace fluorosim {

namespace {

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
double normalPdf(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI); }
double safeLog(double p) { return std::log(std::max(p, 1e-300)); }

// A pmf's values replaced by their logs (−inf for 0): each pass then needs one exp per bin and no log.
void toLog(PixelPmf& p) {
  for (double& v : p.p) v = v > 0 ? std::log(v) : -std::numeric_limits<double>::infinity();
}

double at(const PixelPmf& p, long long j) {
  long long k = j - p.first;
  return k >= 0 && k < static_cast<long long>(p.p.size()) ? p.p[k] : 0.0;
}

}  // namespace

double saddlepointLowerTail(double u, const Cgf& s) {
  if (!(s.d2 > 0) || std::abs(u) < 1e-6) return s.d2 > 0 ? normalCdf(-s.d1 / std::sqrt(s.d2)) : 0.5;
  double w = (u < 0 ? -1.0 : 1.0) * std::sqrt(std::max(0.0, -2 * s.k)), v = u * std::sqrt(s.d2);
  // Nearly no evidence: 1/w − 1/v cancels to rounding noise; the correction it carries is O(w) there.
  if (std::abs(w) < 1e-3) return normalCdf(w);
  double p = normalCdf(w) + normalPdf(w) * (1 / w - 1 / v);
  return std::min(1.0, std::max(0.0, p));
}

PairEvidence::PairEvidence(CameraLikelihood& camera, std::vector<Image> lambdaA, std::vector<Image> lambdaB,
                           int threads)
    : camera_(camera), a_(std::move(lambdaA)), b_(std::move(lambdaB)), threads_(resolveThreads(threads)) {
  if (a_.size() != b_.size() || a_.empty()) throw Error("evidence: A and B need the same number of planes (at least one)");
  double maxL = 0, boundTotal = 0;
  for (size_t p = 0; p < a_.size(); ++p) {
    if (a_[p].pixels.size() != b_[p].pixels.size()) throw Error("evidence: A and B images differ in size");
    for (size_t i = 0; i < a_[p].pixels.size(); ++i) {
      maxL = std::max({maxL, static_cast<double>(a_[p].pixels[i]), static_cast<double>(b_[p].pixels[i])});
      boundTotal += camera_.klBound(a_[p].pixels[i], b_[p].pixels[i]);
    }
  }
  camera_.prepare(maxL);
  for (size_t p = 0; p < a_.size(); ++p)
    for (size_t i = 0; i < a_[p].pixels.size(); ++i)
      if (camera_.klBound(a_[p].pixels[i], b_[p].pixels[i]) > 1e-12 * boundTotal && boundTotal > 0)
        active_.push_back({static_cast<int>(p), i});
  // The divergences of every active pixel (the others' are below 1e-12 of the total: 0 in the map).
  std::vector<double> kab(active_.size()), kba(active_.size());
  parallelFor(threads_, active_.size(), [&](size_t begin, size_t end) {
    PixelPmf pa, pb;
    for (size_t k = begin; k < end; ++k) {
      const Pixel& px = active_[k];
      double la = a_[px.plane].pixels[px.index], lb = b_[px.plane].pixels[px.index];
      if (camera_.poisson()) {
        double x = camera_.mu(la), y = camera_.mu(lb);
        kab[k] = x * std::log(x / y) - x + y;
        kba[k] = y * std::log(y / x) - y + x;
        continue;
      }
      if (camera_.continuousGaussian()) {
        double d = (camera_.gaussianMean(la) - camera_.gaussianMean(lb)) / camera_.sigma();
        kab[k] = kba[k] = 0.5 * d * d;
        continue;
      }
      camera_.pmf(la, pa);
      camera_.pmf(lb, pb);
      double s1 = 0, s2 = 0;
      long long j0 = std::min(pa.first, pb.first);
      long long j1 = std::max(pa.first + (long long)pa.p.size(), pb.first + (long long)pb.p.size());
      for (long long j = j0; j < j1; ++j) {
        double x = at(pa, j), y = at(pb, j);
        if (!(x > 0 && y > 0)) continue;  // mass under 1e-17 (the pmfs' cut)
        double l = std::log(x) - std::log(y);
        s1 += x * l;
        s2 -= y * l;
      }
      kab[k] = std::max(0.0, s1);
      kba[k] = std::max(0.0, s2);
    }
  });
  klAB_.assign(a_.size(), 0.0);
  klBA_.assign(a_.size(), 0.0);
  for (const Image& im : a_) mapAB_.emplace_back(im.geometry);
  for (size_t k = 0; k < active_.size(); ++k) {
    klAB_[active_[k].plane] += kab[k];
    klBA_[active_[k].plane] += kba[k];
    mapAB_[active_[k].plane].pixels[active_[k].index] = static_cast<float>(kab[k]);
  }
}

std::vector<char> PairEvidence::planeMask(const std::vector<int>& planes) const {
  std::vector<char> on(a_.size(), 0);
  for (int p : planes) {
    if (p < 0 || p >= static_cast<int>(a_.size())) throw Error("evidence: plane " + std::to_string(p) + " out of range");
    on[p] = 1;
  }
  return on;
}

void PairEvidence::pixelTable(size_t k, PixelPmf& ratio, PixelPmf& pa) const {
  const Pixel& px = active_[k];
  PixelPmf pb;
  camera_.pmf(a_[px.plane].pixels[px.index], pa);
  camera_.pmf(b_[px.plane].pixels[px.index], pb);
  ratio.first = std::min(pa.first, pb.first);
  long long last = std::max(pa.first + (long long)pa.p.size(), pb.first + (long long)pb.p.size());
  ratio.p.resize(static_cast<size_t>(last - ratio.first));
  for (long long j = ratio.first; j < last; ++j) {
    double x = at(pa, j), y = at(pb, j);
    ratio.p[j - ratio.first] = x > 0 && y > 0 ? std::log(x) - std::log(y) : std::nan("");
  }
}

const PairEvidence::Table& PairEvidence::table() const {
  std::call_once(table_->once, [&] {
    if (camera_.poisson() || camera_.continuousGaussian()) return;
    // Estimate the size from a few pixels; cache when it fits.
    size_t n = active_.size(), probe = std::min<size_t>(n, 16), bins = 0;
    PixelPmf r, pa;
    for (size_t i = 0; i < probe; ++i) {
      pixelTable(i * n / probe, r, pa);
      bins += r.p.size() + pa.p.size();
    }
    constexpr double kTableEntries = 1.5e8;
    if (probe == 0 || static_cast<double>(bins) / probe * static_cast<double>(n) > kTableEntries) return;
    table_->ratio.resize(n);
    table_->pa.resize(n);
    parallelFor(threads_, n, [&](size_t begin, size_t end) {
      for (size_t k = begin; k < end; ++k) {
        pixelTable(k, table_->ratio[k], table_->pa[k]);
        toLog(table_->pa[k]);
      }
    });
    table_->cached = true;
  });
  return *table_;
}

Cgf PairEvidence::pixelCgf(size_t k, double u, const std::vector<Image>* data, const PixelPmf* qGiven,
                           double sign) const {
  const Pixel& px = active_[k];
  double la = a_[px.plane].pixels[px.index], lb = b_[px.plane].pixels[px.index];
  double lq = data ? (*data)[px.plane].pixels[px.index] : la;
  const double t = sign * u;
  Cgf c;
  if (camera_.poisson()) {
    double x = camera_.mu(la), y = camera_.mu(lb), q = camera_.mu(lq), r = std::log(x / y), e = std::exp(t * r);
    c.k = q * (e - 1) - t * (x - y);
    c.d1 = sign * (q * e * r - (x - y));
    c.d2 = q * e * r * r;
    return c;
  }
  if (camera_.continuousGaussian()) {
    // ℓ(y) = d·(y − centre) is linear in the Gaussian record y: Λ is Gaussian.
    double ma = camera_.gaussianMean(la), mb = camera_.gaussianMean(lb), s2 = camera_.sigma() * camera_.sigma();
    double d = (ma - mb) / s2, mean = d * (camera_.gaussianMean(lq) - 0.5 * (ma + mb)), var = d * d * s2;
    c.k = t * mean + 0.5 * t * t * var;
    c.d1 = sign * (mean + t * var);
    c.d2 = var;
    return c;
  }
  const Table& tab = table();
  thread_local PixelPmf ratioLocal, paLocal, qLocal;
  const PixelPmf *ratio = &ratioLocal, *logQ = qGiven;  // logQ: log pmf of the data
  if (tab.cached) {
    ratio = &tab.ratio[k];
    if (!logQ && !data) logQ = &tab.pa[k];
  } else {
    pixelTable(k, ratioLocal, paLocal);
    toLog(paLocal);
    if (!logQ && !data) logQ = &paLocal;
  }
  if (!logQ) {
    camera_.pmf(lq, qLocal);
    toLog(qLocal);
    logQ = &qLocal;
  }
  // Bins inside both supports only: beyond one, its pmf was cut below 1e-17 and the ratio is not known.
  thread_local std::vector<double> x, ell;
  const size_t n = logQ->p.size();
  x.resize(n);
  ell.resize(n);
  double mx = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    ell[i] = at(*ratio, logQ->first + static_cast<long long>(i));
    x[i] = std::isfinite(ell[i]) ? logQ->p[i] + t * ell[i] : -std::numeric_limits<double>::infinity();
    mx = std::max(mx, x[i]);
  }
  if (!std::isfinite(mx)) return c;
  double s0 = 0, s1 = 0, s2 = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!(x[i] > -1e300)) continue;
    double w = std::exp(x[i] - mx);
    s0 += w;
    s1 += w * ell[i];
    s2 += w * ell[i] * ell[i];
  }
  double m1 = s1 / s0;
  c.k = mx + std::log(s0);
  c.d1 = sign * m1;
  c.d2 = std::max(0.0, s2 / s0 - m1 * m1);
  return c;
}

Cgf PairEvidence::total(double u, const std::vector<Image>* data, const std::vector<PixelPmf>* dataPmf, double sign,
                        const std::vector<char>& planeOn, double frames) const {
  std::vector<Cgf> per(active_.size());
  parallelFor(threads_, active_.size(), [&](size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k)
      if (planeOn[active_[k].plane]) per[k] = pixelCgf(k, u, data, dataPmf ? &(*dataPmf)[k] : nullptr, sign);
  });
  Cgf s;
  for (const Cgf& c : per) {
    s.k += c.k;
    s.d1 += c.d1;
    s.d2 += c.d2;
  }
  s.k *= frames;
  s.d1 *= frames;
  s.d2 *= frames;
  return s;
}

double PairEvidence::saddle(const std::vector<Image>* data, double sign, const std::vector<char>& planeOn,
                            double frames, Cgf& at) const {
  // The data's pmfs, once for every pass (lattice cameras with a cached table).
  std::vector<PixelPmf> qs;
  const std::vector<PixelPmf>* dataPmf = nullptr;
  if (data) {
    double maxL = 0;
    for (const Image& im : *data)
      for (float v : im.pixels) maxL = std::max(maxL, static_cast<double>(v));
    camera_.prepare(maxL);  // before any pass: prepare is not thread-safe
  }
  if (data && table().cached) {
    qs.resize(active_.size());
    parallelFor(threads_, active_.size(), [&](size_t begin, size_t end) {
      for (size_t k = begin; k < end; ++k)
        if (planeOn[active_[k].plane]) {
          camera_.pmf((*data)[active_[k].plane].pixels[active_[k].index], qs[k]);
          toLog(qs[k]);
        }
    });
    dataPmf = &qs;
  }
  auto total = [&](double u) { return this->total(u, data, dataPmf, sign, planeOn, frames); };
  Cgf c0 = total(0);
  at = c0;
  if (!(c0.d2 > 0) || c0.d1 == 0) return 0;
  double lo, hi;
  if (!data && sign > 0) {
    lo = -1;  // under A's own data K'(−1) = −KL(B‖A) < 0 < KL(A‖B) = K'(0)
    hi = 0;
  } else if (c0.d1 > 0) {
    hi = 0;
    lo = -1;
    for (int i = 0; i < 60 && total(lo).d1 > 0; ++i) lo *= 2;
  } else {
    lo = 0;
    hi = 1;
    for (int i = 0; i < 60 && total(hi).d1 < 0; ++i) hi *= 2;
  }
  double u = std::min(hi, std::max(lo, -c0.d1 / c0.d2));
  for (int it = 0; it < 80; ++it) {
    at = total(u);
    if (at.d1 > 0) hi = u; else lo = u;
    double next = at.d2 > 0 ? u - at.d1 / at.d2 : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - u) < 1e-9 * (1 + std::abs(u)) || hi - lo < 1e-12) break;
    u = next;
  }
  return u;
}

PairEvidence::Errors PairEvidence::errorProbability(const std::vector<int>& planes, double frames) const {
  Cgf at;
  double u = saddle(nullptr, 1.0, planeMask(planes), frames, at);
  Errors e;
  e.chernoff = -at.k;
  e.a = saddlepointLowerTail(u, at);
  // Under B, −Λ has the CGF K_A(−u − 1): the same saddle value and curvature at −1 − û.
  Cgf atB = at;
  atB.d1 = 0;
  e.b = saddlepointLowerTail(-1 - u, atB);
  if (u == 0) e.a = e.b = 0.5;
  return e;
}

double PairEvidence::gaussianErrorProbability(const std::vector<int>& planes, double frames) const {
  std::vector<char> on = planeMask(planes);
  Cgf a = total(0, nullptr, nullptr, 1.0, on, frames), b = total(-1, nullptr, nullptr, 1.0, on, frames);
  if (!(a.d2 > 0) || !(b.d2 > 0)) return 0.5;
  return 0.5 * (normalCdf(-a.d1 / std::sqrt(a.d2)) + normalCdf(b.d1 / std::sqrt(b.d2)));
}

double PairEvidence::wrongCall(const std::vector<Image>& data, bool fromA, const std::vector<int>& planes,
                               double frames) const {
  if (data.size() != a_.size()) throw Error("evidence: the data need as many planes as the hypotheses");
  Cgf at;
  double u = saddle(&data, fromA ? 1.0 : -1.0, planeMask(planes), frames, at);
  return saddlepointLowerTail(u, at);
}

double PairEvidence::logLikelihoodRatio(const std::vector<Image>& recorded, const std::vector<int>& planes) const {
  std::vector<char> on = planeMask(planes);
  const Table& tab = table();
  double s = 0;
  PixelPmf ratio, pa;
  for (size_t k = 0; k < active_.size(); ++k) {
    const Pixel& px = active_[k];
    if (!on[px.plane]) continue;
    double la = a_[px.plane].pixels[px.index], lb = b_[px.plane].pixels[px.index];
    double rec = recorded[px.plane].pixels[px.index];
    if (camera_.continuousGaussian()) {
      double ma = camera_.gaussianMean(la), mb = camera_.gaussianMean(lb);
      s += (ma - mb) * (rec - 0.5 * (ma + mb)) / (camera_.sigma() * camera_.sigma());
      continue;
    }
    long long j = camera_.bin(rec);
    if (camera_.poisson()) {
      double x = camera_.mu(la), y = camera_.mu(lb);
      s += static_cast<double>(j) * std::log(x / y) - (x - y);
      continue;
    }
    if (!tab.cached) pixelTable(k, ratio, pa);
    double l = at(tab.cached ? tab.ratio[k] : ratio, j);
    s += std::isfinite(l) && l != 0.0 ? l : camera_.logProbability(la, j) - camera_.logProbability(lb, j);
  }
  return s;
}

}  // namespace fluorosim
