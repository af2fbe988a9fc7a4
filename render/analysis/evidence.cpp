#include "render/analysis/evidence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <cstring>
#include <mutex>

#include "render/base/error.h"
#include "render/base/fast_exp.h"
#include "render/base/parallel.h"

namespace fluorosim {

namespace {

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
double normalPdf(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI); }
constexpr double kInf = std::numeric_limits<double>::infinity();
// Pixels per partial sum of a pass (fixed, so that the sums do not depend on the threads): closed-form pixels
// are cheap and many chunks would cost more to hand out than to sum; a lattice pixel sums ~10²–10³ bins.
size_t chunkPixels(const CameraLikelihood& c) { return c.poisson() || c.continuousGaussian() ? 4096 : 128; }

double at(const PixelPmf& p, long long j) {
  long long k = j - p.first;
  return k >= 0 && k < static_cast<long long>(p.p.size()) ? p.p[k] : 0.0;
}

// The data's pmf q and the log-ratio ℓ on the same bins, sanitised so that a pass needs no test: where ℓ is not
// known (one hypothesis's pmf was cut there, the other's not) q = ℓ = 0; with ℓ's range over the rest.
void alignRatio(const PixelPmf& pmf, const PixelPmf& ratio, Tilt& out) {
  const size_t n = pmf.p.size();
  out.q.resize(n);
  out.ell.resize(n);
  out.lmin = kInf;
  out.lmax = -kInf;
  const long long off = pmf.first - ratio.first, nr = static_cast<long long>(ratio.p.size());
  for (size_t i = 0; i < n; ++i) {
    long long j = off + static_cast<long long>(i);
    double l = j >= 0 && j < nr ? ratio.p[j] : 0.0, q = pmf.p[i];
    bool ok = std::isfinite(l) && q > 0;  // outside both supports (both pmfs under 1e-17) ℓ is taken as 0
    out.ell[i] = ok ? l : 0.0;
    out.q[i] = ok ? q : 0.0;
    if (ok) out.lmin = std::min(out.lmin, l), out.lmax = std::max(out.lmax, l);
  }
}

// log Σ_i q_i e^(t ℓ_i) and its first two t-derivatives (sign applied to the first). Every term is scaled by
// e^−c, c = max tℓ: no overflow, and the largest terms keep full precision.
__attribute__((target_clones("arch=x86-64-v3", "default"))) Cgf tiltedCgf(const double* q, const double* ell,
                                                                          size_t n, double t, double c,
                                                                          double sign) {
  // Four lanes of partial sums (a fixed order, whichever clone runs); the tail padded with q = 0.
  V4 a0 = {0, 0, 0, 0}, a1 = a0, a2 = a0;
  for (size_t i = 0; i < n; i += 4) {
    V4 qv = {0, 0, 0, 0}, ev = {0, 0, 0, 0};
    if (i + 4 <= n) {
      std::memcpy(&qv, q + i, sizeof qv);
      std::memcpy(&ev, ell + i, sizeof ev);
    } else {
      for (size_t l = 0; i + l < n; ++l) qv[l] = q[i + l], ev[l] = ell[i + l];
    }
    V4 w;
    expNonPositive(ev * t - c, w);
    w *= qv;
    a0 += w;
    a1 += w * ev;
    a2 += w * ev * ev;
  }
  double s0 = (a0[0] + a0[1]) + (a0[2] + a0[3]), s1 = (a1[0] + a1[1]) + (a1[2] + a1[3]);
  double s2 = (a2[0] + a2[1]) + (a2[2] + a2[3]);
  Cgf out;
  if (!(s0 > 0)) return out;
  double m1 = s1 / s0;
  out.k = c + std::log(s0);
  out.d1 = sign * m1;
  out.d2 = std::max(0.0, s2 / s0 - m1 * m1);
  return out;
}

Cgf tiltedCgf(const Tilt& x, double t, double sign) {
  if (!(x.lmax >= x.lmin)) return Cgf{};
  return tiltedCgf(x.q.data(), x.ell.data(), x.q.size(), t, t >= 0 ? t * x.lmax : t * x.lmin, sign);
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
    : PairEvidence(camera, std::move(lambdaA), std::move(lambdaB), 1.0, 0.0, threads) {}

PairEvidence::PairEvidence(CameraLikelihood& camera, std::vector<Image> unitA, std::vector<Image> unitB,
                           double perFluorophore, double background, int threads)
    : camera_(camera), unitA_(std::move(unitA)), unitB_(std::move(unitB)), threads_(resolveThreads(threads)) {
  if (unitA_.size() != unitB_.size() || unitA_.empty())
    throw Error("evidence: A and B need the same number of planes (at least one)");
  for (size_t p = 0; p < unitA_.size(); ++p) {
    if (unitA_[p].pixels.size() != unitB_[p].pixels.size()) throw Error("evidence: A and B images differ in size");
    for (size_t i = 0; i < unitA_[p].pixels.size(); ++i)
      if (std::max(0.0f, unitA_[p].pixels[i]) != std::max(0.0f, unitB_[p].pixels[i]))
        candidates_.push_back({static_cast<int>(p), i});  // elsewhere Λ's term is 0 at every photon budget
  }
  setPhotons(perFluorophore, background);
}

double PairEvidence::Data::at(const Pixel& p) const {
  return scale * std::max(0.0, static_cast<double>((*images)[p.plane].pixels[p.index])) + offset;
}

void PairEvidence::setPhotons(double perFluorophore, double background) {
  if (photonsSet_ && perFluorophore == scale_ && background == offset_) return;  // already at this budget
  photonsSet_ = true;
  scale_ = perFluorophore;
  offset_ = background;
  const Data da{&unitA_, scale_, offset_}, db{&unitB_, scale_, offset_};
  std::vector<double> bound(candidates_.size());
  parallelFor(threads_, candidates_.size(), [&](size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) bound[k] = camera_.klBound(da.at(candidates_[k]), db.at(candidates_[k]));
  });
  double boundTotal = 0, maxL = 0;
  for (double b : bound) boundTotal += b;
  active_.clear();
  la_.clear();
  lb_.clear();
  for (size_t k = 0; k < candidates_.size(); ++k)
    if (bound[k] > 1e-12 * boundTotal && boundTotal > 0) {
      active_.push_back(candidates_[k]);
      la_.push_back(da.at(candidates_[k]));
      lb_.push_back(db.at(candidates_[k]));
      maxL = std::max({maxL, la_.back(), lb_.back()});
    }
  camera_.prepare(maxL);
  const size_t n = active_.size();
  mx_.resize(n);
  my_.resize(n);
  logRatio_.resize(n);
  for (size_t k = 0; k < n && camera_.poisson(); ++k) {
    mx_[k] = camera_.mu(la_[k]);
    my_[k] = camera_.mu(lb_[k]);
    logRatio_[k] = std::log(mx_[k] / my_[k]);
  }
  table_->built = false;  // re-made for this budget on first use, in the same buffers
  table_->cached = false;
  const Table* tab = camera_.poisson() || camera_.continuousGaussian() ? nullptr : &table();
  // The divergences of every active pixel (the others' are below 1e-12 of the total: 0 in the map).
  std::vector<double> kba(n);
  kab_.assign(n, 0.0);
  parallelFor(threads_, n, [&](size_t begin, size_t end) {
    PixelPmf ratio, pa;
    Tilt tilt;
    for (size_t k = begin; k < end; ++k) {
      if (camera_.poisson()) {
        double x = mx_[k], y = my_[k];
        kab_[k] = x * logRatio_[k] - x + y;
        kba[k] = -y * logRatio_[k] - y + x;
        continue;
      }
      if (camera_.continuousGaussian()) {
        double d = (camera_.gaussianMean(la_[k]) - camera_.gaussianMean(lb_[k])) / camera_.sigma();
        kab_[k] = kba[k] = 0.5 * d * d;
        continue;
      }
      // Σ pA·ℓ and −Σ pB·ℓ over the bins where both pmfs are known (pB = pA·e^−ℓ there).
      const Tilt* ta = &tilt;
      if (tab->cached) {
        ta = &tab->tiltA[k];
      } else {
        pixelTable(k, ratio, pa);
        alignRatio(pa, ratio, tilt);
      }
      double s1 = 0, s2 = 0;
      for (size_t i = 0; i < ta->q.size(); ++i) {
        s1 += ta->q[i] * ta->ell[i];
        s2 -= ta->q[i] * std::exp(-ta->ell[i]) * ta->ell[i];
      }
      kab_[k] = std::max(0.0, s1);
      kba[k] = std::max(0.0, s2);
    }
  });
  klAB_.assign(unitA_.size(), 0.0);
  klBA_.assign(unitA_.size(), 0.0);
  for (size_t k = 0; k < n; ++k) {
    klAB_[active_[k].plane] += kab_[k];
    klBA_[active_[k].plane] += kba[k];
  }
}

Image PairEvidence::klMapAB(size_t plane) const {
  Image map(unitA_.at(plane).geometry);
  for (size_t k = 0; k < active_.size(); ++k)
    if (active_[k].plane == static_cast<int>(plane)) map.pixels[active_[k].index] = static_cast<float>(kab_[k]);
  return map;
}

std::vector<char> PairEvidence::planeMask(const std::vector<int>& planes) const {
  std::vector<char> on(unitA_.size(), 0);
  for (int p : planes) {
    if (p < 0 || p >= static_cast<int>(unitA_.size()))
      throw Error("evidence: plane " + std::to_string(p) + " out of range");
    on[p] = 1;
  }
  return on;
}

void PairEvidence::pixelTable(size_t k, PixelPmf& ratio, PixelPmf& pa) const {
  PixelPmf pb;
  camera_.pmf(la_[k], pa);
  camera_.pmf(lb_[k], pb);
  ratio.first = std::min(pa.first, pb.first);
  long long last = std::max(pa.first + (long long)pa.p.size(), pb.first + (long long)pb.p.size());
  ratio.p.resize(static_cast<size_t>(last - ratio.first));
  for (long long j = ratio.first; j < last; ++j) {
    double x = at(pa, j), y = at(pb, j);
    ratio.p[j - ratio.first] = x > 0 && y > 0 ? std::log(x) - std::log(y) : std::nan("");
  }
}

const PairEvidence::Table& PairEvidence::table() const {
  if (table_->built.load(std::memory_order_acquire)) return *table_;
  std::lock_guard<std::mutex> lock(table_->m);
  if (table_->built.load(std::memory_order_relaxed)) return *table_;
  [&] {
    if (camera_.poisson() || camera_.continuousGaussian()) return;
    // Estimate the size from a few pixels; cache when it fits.
    size_t n = active_.size(), probe = std::min<size_t>(n, 16), bins = 0;
    PixelPmf r, pa;
    for (size_t i = 0; i < probe; ++i) {
      pixelTable(i * n / probe, r, pa);
      bins += r.p.size() + 2 * pa.p.size();
    }
    constexpr double kTableEntries = 1.5e8;
    if (probe == 0 || static_cast<double>(bins) / probe * static_cast<double>(n) > kTableEntries) return;
    table_->ratio.resize(n);
    table_->tiltA.resize(n);
    parallelFor(threads_, n, [&](size_t begin, size_t end) {
      PixelPmf pa;
      for (size_t k = begin; k < end; ++k) {
        pixelTable(k, table_->ratio[k], pa);
        alignRatio(pa, table_->ratio[k], table_->tiltA[k]);
      }
    });
    table_->cached = true;
  }();
  table_->built.store(true, std::memory_order_release);
  return *table_;
}

Cgf PairEvidence::pixelCgf(size_t k, double u, const Data* data, const Tilt* given, double sign) const {
  const double la = la_[k], lb = lb_[k], lq = data ? data->at(active_[k]) : la, t = sign * u;
  Cgf c;
  if (camera_.poisson()) {
    double x = mx_[k], y = my_[k], q = data ? camera_.mu(lq) : x, r = logRatio_[k], e = std::exp(t * r);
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
  if (!given && !data && tab.cached) given = &tab.tiltA[k];
  if (given) return tiltedCgf(*given, t, sign);
  // The slow path (no table): the pmfs made in every pass.
  thread_local PixelPmf ratio, pa, pq;
  thread_local Tilt local;
  const PixelPmf* r = &ratio;
  if (tab.cached) r = &tab.ratio[k];
  else pixelTable(k, ratio, pa);
  camera_.pmf(lq, pq);
  alignRatio(pq, *r, local);
  return tiltedCgf(local, t, sign);
}

Cgf PairEvidence::total(double u, const Data* data, const std::vector<Tilt>* dataPmf, double sign,
                        const std::vector<char>& planeOn, double frames) const {
  const size_t n = active_.size(), kChunk = chunkPixels(camera_), chunks = (n + kChunk - 1) / kChunk;
  std::vector<Cgf> part(chunks);
  parallelFor(threads_, chunks, [&](size_t begin, size_t end) {
    for (size_t c = begin; c < end; ++c) {
      Cgf s;
      for (size_t k = c * kChunk; k < std::min(n, (c + 1) * kChunk); ++k)
        if (planeOn[active_[k].plane]) {
          Cgf p = pixelCgf(k, u, data, dataPmf ? &(*dataPmf)[k] : nullptr, sign);
          s.k += p.k;
          s.d1 += p.d1;
          s.d2 += p.d2;
        }
      part[c] = s;
    }
  });
  Cgf s;
  for (const Cgf& c : part) {
    s.k += c.k;
    s.d1 += c.d1;
    s.d2 += c.d2;
  }
  s.k *= frames;
  s.d1 *= frames;
  s.d2 *= frames;
  return s;
}

double PairEvidence::saddle(const Data* data, double sign, const std::vector<char>& planeOn, double frames,
                            Cgf& at, double guess) const {
  // The data's log pmfs and the log-ratio on their bins, once for every pass (lattice cameras with a cached table).
  std::vector<Tilt>& pmfs = dataTilt_;  // kept between calls: its buffers are reused
  const std::vector<Tilt>* dataPmf = nullptr;
  if (data) {
    double maxL = 0;
    for (const Pixel& p : active_) maxL = std::max(maxL, data->at(p));
    camera_.prepare(maxL);  // before any pass: prepare is not thread-safe
  }
  if (data && !camera_.poisson() && !camera_.continuousGaussian() && table().cached) {
    pmfs.resize(active_.size());
    parallelFor(threads_, active_.size(), [&](size_t begin, size_t end) {
      thread_local PixelPmf q;
      for (size_t k = begin; k < end; ++k)
        if (planeOn[active_[k].plane]) {
          camera_.pmf(data->at(active_[k]), q);
          alignRatio(q, table_->ratio[k], pmfs[k]);
        }
    });
    dataPmf = &pmfs;
  }
  auto total = [&](double u) { return this->total(u, data, dataPmf, sign, planeOn, frames); };
  // K is convex: K' increases, and each evaluation narrows the bracket of its root.
  double lo = -kInf, hi = kInf;
  if (!data && sign > 0) {
    lo = -1;  // under A's own data K'(−1) = −KL(B‖A) < 0 < KL(A‖B) = K'(0)
    hi = 0;
  }
  double u = guess > lo && guess < hi ? guess : std::isfinite(lo) ? 0.5 * (lo + hi) : 0.0;
  for (int it = 0; it < 120; ++it) {
    at = total(u);
    if (!(at.d2 > 0)) {  // Λ is constant under the data: no tilt changes it
      at = total(0);
      return 0;
    }
    if (at.d1 > 0) hi = u;
    else lo = u;
    double next = u - at.d1 / at.d2;
    if (!(next > lo && next < hi)) {
      if (std::isfinite(lo) && std::isfinite(hi)) next = 0.5 * (lo + hi);
      else next = std::isfinite(hi) ? hi - std::max(1.0, std::abs(hi)) : lo + std::max(1.0, std::abs(lo));
    }
    if (std::abs(next - u) < 1e-9 * (1 + std::abs(u)) || hi - lo < 1e-12 || std::abs(next) > 1e12) break;
    u = next;
  }
  return u;
}

PairEvidence::Errors PairEvidence::errorProbability(const std::vector<int>& planes, double frames) const {
  Cgf at;
  double u = saddle(nullptr, 1.0, planeMask(planes), frames, at, ownSaddle_);
  if (u > -1 && u < 0) ownSaddle_ = u;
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

double PairEvidence::wrongCall(const Data& data, bool fromA, const std::vector<int>& planes, double frames) const {
  if (data.images->size() != unitA_.size()) throw Error("evidence: the data need as many planes as the hypotheses");
  for (size_t p = 0; p < unitA_.size(); ++p)
    if ((*data.images)[p].pixels.size() != unitA_[p].pixels.size())
      throw Error("evidence: the data's images differ in size from the hypotheses'");
  Cgf at;
  // Data near A's (or B's) expectation: A's own saddle point (−1 − it for B) is a close start.
  double u = saddle(&data, fromA ? 1.0 : -1.0, planeMask(planes), frames, at, fromA ? ownSaddle_ : -1 - ownSaddle_);
  return saddlepointLowerTail(u, at);
}

double PairEvidence::wrongCall(const std::vector<Image>& data, bool fromA, const std::vector<int>& planes,
                               double frames) const {
  return wrongCall(Data{&data, 1.0, 0.0}, fromA, planes, frames);
}

double PairEvidence::wrongCall(const std::vector<Image>& unitData, double perFluorophore, double background,
                               bool fromA, const std::vector<int>& planes, double frames) const {
  return wrongCall(Data{&unitData, perFluorophore, background}, fromA, planes, frames);
}

double PairEvidence::logLikelihoodRatio(const std::vector<Image>& recorded, const std::vector<int>& planes) const {
  std::vector<char> on = planeMask(planes);
  const Table& tab = table();
  double s = 0;
  PixelPmf ratio, pa;
  for (size_t k = 0; k < active_.size(); ++k) {
    const Pixel& px = active_[k];
    if (!on[px.plane]) continue;
    double la = la_[k], lb = lb_[k], rec = recorded.at(px.plane).pixels.at(px.index);
    if (camera_.continuousGaussian()) {
      double ma = camera_.gaussianMean(la), mb = camera_.gaussianMean(lb);
      s += (ma - mb) * (rec - 0.5 * (ma + mb)) / (camera_.sigma() * camera_.sigma());
      continue;
    }
    long long j = camera_.bin(rec);
    if (camera_.poisson()) {
      s += static_cast<double>(j) * logRatio_[k] - (mx_[k] - my_[k]);
      continue;
    }
    if (!tab.cached) pixelTable(k, ratio, pa);
    double l = at(tab.cached ? tab.ratio[k] : ratio, j);
    s += std::isfinite(l) && l != 0.0 ? l : camera_.logProbability(la, j) - camera_.logProbability(lb, j);
  }
  return s;
}

}  // namespace fluorosim
