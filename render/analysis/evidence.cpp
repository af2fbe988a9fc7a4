#include "render/analysis/evidence.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "render/base/error.h"
#include "render/base/parallel.h"

namespace fluorosim {

namespace {

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
double normalPdf(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI); }
double safeLog(double p) { return std::log(std::max(p, 1e-300)); }

double at(const PixelPmf& p, long long j) {
  long long k = j - p.first;
  return k >= 0 && k < static_cast<long long>(p.p.size()) ? p.p[k] : 0.0;
}

}  // namespace

double saddlepointLowerTail(double u, const Cgf& s) {
  if (!(s.d2 > 0) || std::abs(u) < 1e-6) return s.d2 > 0 ? normalCdf(-s.d1 / std::sqrt(s.d2)) : 0.5;
  double w = (u < 0 ? -1.0 : 1.0) * std::sqrt(std::max(0.0, -2 * s.k)), v = u * std::sqrt(s.d2);
  if (std::abs(w) < 1e-8) return 0.5;
  double p = normalCdf(w) + normalPdf(w) * (1 / w - 1 / v);
  return std::min(1.0, std::max(0.0, p));
}

PairEvidence::PairEvidence(CameraLikelihood& camera, std::vector<Image> lambdaA, std::vector<Image> lambdaB,
                           int threads)
    : camera_(camera), a_(std::move(lambdaA)), b_(std::move(lambdaB)), threads_(threads) {
  if (a_.size() != b_.size() || a_.empty()) throw Error("evidence: A and B need the same number of planes (at least one)");
  double maxL = 0, boundTotal = 0;
  for (size_t p = 0; p < a_.size(); ++p) {
    if (a_[p].pixels.size() != b_[p].pixels.size()) throw Error("evidence: A and B images differ in size");
    for (size_t i = 0; i < a_[p].pixels.size(); ++i) {
      maxL = std::max({maxL, static_cast<double>(a_[p].pixels[i]), static_cast<double>(b_[p].pixels[i])});
      boundTotal += camera_.klBound(a_[p].pixels[i], b_[p].pixels[i]);
    }
  }
  camera_.prepare(4 * maxL + 10);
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

Cgf PairEvidence::pixelCgf(const Pixel& px, double u, const std::vector<Image>* data, double sign) const {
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
  thread_local PixelPmf pa, pb, pq;
  thread_local std::vector<double> ell, lx;
  camera_.pmf(la, pa);
  camera_.pmf(lb, pb);
  const PixelPmf* q = &pa;
  if (lq != la) {
    camera_.pmf(lq, pq);
    q = &pq;
  }
  ell.resize(q->p.size());
  lx.resize(q->p.size());
  double mx = -1e300;
  for (size_t k = 0; k < q->p.size(); ++k) {
    // Only bins inside both supports: beyond one, its pmf was cut below 1e-17 and the ratio is not known.
    long long j = q->first + static_cast<long long>(k);
    double x = at(pa, j), y = at(pb, j);
    ell[k] = x > 0 && y > 0 ? std::log(x) - std::log(y) : 0.0;
    lx[k] = q->p[k] > 0 && x > 0 && y > 0 ? std::log(q->p[k]) + t * ell[k] : -1e300;
    mx = std::max(mx, lx[k]);
  }
  double s0 = 0, s1 = 0, s2 = 0;
  for (size_t k = 0; k < q->p.size(); ++k) {
    double w = std::exp(lx[k] - mx);
    s0 += w;
    s1 += w * ell[k];
    s2 += w * ell[k] * ell[k];
  }
  double m1 = s1 / s0;
  c.k = mx + std::log(s0);
  c.d1 = sign * m1;
  c.d2 = std::max(0.0, s2 / s0 - m1 * m1);
  return c;
}

Cgf PairEvidence::total(double u, const std::vector<Image>* data, double sign, const std::vector<char>& planeOn,
                        double frames) const {
  std::vector<Cgf> per(active_.size());
  parallelFor(threads_, active_.size(), [&](size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k)
      if (planeOn[active_[k].plane]) per[k] = pixelCgf(active_[k], u, data, sign);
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
  Cgf c0 = total(0, data, sign, planeOn, frames);
  at = c0;
  if (!(c0.d2 > 0) || c0.d1 == 0) return 0;
  double lo, hi;
  if (!data && sign > 0) {
    lo = -1;  // under A's own data K'(−1) = −KL(B‖A) < 0 < KL(A‖B) = K'(0)
    hi = 0;
  } else if (c0.d1 > 0) {
    hi = 0;
    lo = -1;
    for (int i = 0; i < 60 && total(lo, data, sign, planeOn, frames).d1 > 0; ++i) lo *= 2;
  } else {
    lo = 0;
    hi = 1;
    for (int i = 0; i < 60 && total(hi, data, sign, planeOn, frames).d1 < 0; ++i) hi *= 2;
  }
  double u = std::min(hi, std::max(lo, -c0.d1 / c0.d2));
  for (int it = 0; it < 80; ++it) {
    at = total(u, data, sign, planeOn, frames);
    if (at.d1 > 0) hi = u; else lo = u;
    double next = at.d2 > 0 ? u - at.d1 / at.d2 : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - u) < 1e-12 * (1 + std::abs(u)) || hi - lo < 1e-14) break;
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
  Cgf a = total(0, nullptr, 1.0, on, frames), b = total(-1, nullptr, 1.0, on, frames);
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
  if (!camera_.poisson() && !camera_.continuousGaussian())
    std::call_once(table_->once, [&] {
      table_->ratio.resize(active_.size());
      parallelFor(threads_, active_.size(), [&](size_t begin, size_t end) {
        PixelPmf pa, pb;
        for (size_t k = begin; k < end; ++k) {
          const Pixel& px = active_[k];
          camera_.pmf(a_[px.plane].pixels[px.index], pa);
          camera_.pmf(b_[px.plane].pixels[px.index], pb);
          PixelPmf& r = table_->ratio[k];
          r.first = std::min(pa.first, pb.first);
          long long last = std::max(pa.first + (long long)pa.p.size(), pb.first + (long long)pb.p.size());
          r.p.resize(static_cast<size_t>(last - r.first));
          for (long long j = r.first; j < last; ++j) r.p[j - r.first] = safeLog(at(pa, j)) - safeLog(at(pb, j));
        }
      });
    });
  double s = 0;
  for (size_t k = 0; k < active_.size(); ++k) {
    const Pixel& px = active_[k];
    if (!on[px.plane]) continue;
    double la = a_[px.plane].pixels[px.index], lb = b_[px.plane].pixels[px.index];
    long long j = camera_.bin(recorded[px.plane].pixels[px.index]);
    if (camera_.poisson()) {
      double x = camera_.mu(la), y = camera_.mu(lb);
      s += static_cast<double>(j) * std::log(x / y) - (x - y);
      continue;
    }
    if (camera_.continuousGaussian()) {
      double ma = camera_.gaussianMean(la), mb = camera_.gaussianMean(lb);
      s += (ma - mb) * (recorded[px.plane].pixels[px.index] - 0.5 * (ma + mb)) / (camera_.sigma() * camera_.sigma());
      continue;
    }
    const PixelPmf& r = table_->ratio[k];
    long long i = j - r.first;
    s += i >= 0 && i < static_cast<long long>(r.p.size()) ? r.p[i]
                                                          : camera_.logProbability(la, j) - camera_.logProbability(lb, j);
  }
  return s;
}

}  // namespace fluorosim
