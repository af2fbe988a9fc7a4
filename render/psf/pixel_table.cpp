#include "render/psf/pixel_table.h"

#include <algorithm>
#include <cmath>
#include <list>
#include <tuple>

#include "render/base/error.h"
#include "render/base/parallel.h"

namespace fluorosim {

namespace {
constexpr double kPitchFraction = 1 / 5.6;  // of the intensity's lateral Nyquist step
constexpr int kMargin = 4;                  // quadrant samples beyond the reach (Lagrange nodes)
}  // namespace

PixelTable::PixelTable(std::shared_ptr<const PsfField> field, double pixelUm, int threads)
    : field_(std::move(field)), pixelUm_(pixelUm), threads_(threads) {
  if (!field_->radial()) {
    // A measured field: full planes at the field's own pitch, each integrated over the pixel by FFT.
    full_ = true;
    hUm_ = field_->planePitchUm();
    m_ = std::max(1, static_cast<int>(std::lround(pixelUm / hUm_)));
    reachUm_ = field_->reachUm() + pixelUm * std::sqrt(0.5);
    nq_ = field_->planeSize() + 2 * (static_cast<int>(std::ceil(pixelUm / (2 * hUm_))) + 1);
    nodes_.resize(field_->offsets());
    return;
  }
  const double hMax = kPitchFraction / (2 * field_->lateralBandPerUm());
  m_ = std::max(1, static_cast<int>(std::ceil(pixelUm / hMax - 1e-9)));
  hUm_ = pixelUm / m_;
  reachUm_ = field_->reachUm() + pixelUm * std::sqrt(0.5);
  const double n = std::ceil(reachUm_ / hUm_) + kMargin;
  if (n * n * field_->offsets() > 2.0e9)
    throw Error("render: the pixel-integrated table would hold " + std::to_string(n * n * field_->offsets()) +
                " values (over 2e9); use fourier");
  nq_ = static_cast<int>(n);
  nodes_.resize(field_->offsets());
}

void PixelTable::prepare(int k0, int count) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (full_) {
    std::vector<int> missing;
    for (int k = std::max(0, k0); k < std::min(k0 + count, field_->offsets()); ++k)
      if (nodes_[k].empty()) missing.push_back(k);
    parallelFor(resolveThreads(threads_), missing.size(), [&](size_t a, size_t b) {
      for (size_t q = a; q < b; ++q) field_->pixelPlane(missing[q], pixelUm_, nodes_[missing[q]]);
    });
    return;
  }
  const PixelRule rule = field_->pixelRule(pixelUm_);
  for (int k = std::max(0, k0); k < std::min(k0 + count, field_->offsets()); ++k) {
    if (field_->separable()) k = field_->shapeNode();  // one lateral kernel serves every node
    if (!nodes_[k].empty()) {
      if (field_->separable()) break;
      continue;
    }
    std::vector<double> row;
    field_->nodeRow(k, row);
    std::vector<float> q(static_cast<size_t>(nq_) * nq_, 0.0f);
    const double reach = reachUm_;
    // H is symmetric under u <-> v: compute j <= i and mirror.
    parallelFor(resolveThreads(threads_), static_cast<size_t>(nq_), [&](size_t j0, size_t j1) {
      for (size_t j = j0; j < j1; ++j)
        for (size_t i = j; i < static_cast<size_t>(nq_); ++i) {
          const double u = i * hUm_, v = j * hUm_;
          if (u * u + v * v > reach * reach) break;
          const float h = static_cast<float>(field_->pixelIntegral(row, u, v, rule));
          q[j * nq_ + i] = h;
          q[i * nq_ + j] = h;
        }
    });
    nodes_[k] = std::move(q);
    if (field_->separable()) break;
  }
}

double PixelTable::value(double uUm, double vUm, int k0, const double a[6]) const {
  if (full_) {
    double sum = 0;
    for (int z = 0; z < 6; ++z)
      if (a[z] != 0) sum += a[z] * planeLookup(nodes_[k0 + z].data(), nq_, hUm_, uUm, vUm);
    return sum;
  }
  const double fu = std::fabs(uUm) / hUm_, fv = std::fabs(vUm) / hUm_;
  if (!(fu < nq_ - 3 && fv < nq_ - 3)) return 0.0;
  const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
  double wu[6], wv[6];
  lagrange6(fu - iu, wu);
  lagrange6(fv - iv, wv);
  // Node offsets -2 .. 3 around (iu, iv); negative indices mirror (H is even).
  int cu[6], cv[6];
  for (int t = 0; t < 6; ++t) cu[t] = std::abs(iu - 2 + t), cv[t] = std::abs(iv - 2 + t);
  auto lateral = [&](const float* q) {
    double s = 0;
    for (int b = 0; b < 6; ++b) {
      const float* r = q + static_cast<size_t>(cv[b]) * nq_;
      double t = 0;
      for (int c = 0; c < 6; ++c) t += wu[c] * r[cu[c]];
      s += wv[b] * t;
    }
    return s;
  };
  if (field_->separable()) {
    double scale = 0;
    for (int z = 0; z < 6; ++z) scale += a[z] * field_->nodeScale(k0 + z);
    return scale * lateral(nodes_[field_->shapeNode()].data());
  }
  double sum = 0;
  for (int z = 0; z < 6; ++z) {
    if (a[z] == 0) continue;
    sum += a[z] * lateral(nodes_[k0 + z].data());
  }
  return sum;
}

std::shared_ptr<PixelTable> pixelTableFor(const PsfField& field, double pixelUm, int threads) {
  static std::mutex m;
  static std::list<std::tuple<uint64_t, double, std::shared_ptr<PixelTable>>> recent;
  std::lock_guard<std::mutex> lock(m);
  for (auto it = recent.begin(); it != recent.end(); ++it)
    if (std::get<0>(*it) == field.id() && std::get<1>(*it) == pixelUm) {
      recent.splice(recent.begin(), recent, it);
      return std::get<2>(recent.front());
    }
  recent.emplace_front(field.id(), pixelUm,
                       std::make_shared<PixelTable>(std::make_shared<const PsfField>(field), pixelUm, threads));
  if (recent.size() > 2) recent.pop_back();
  return std::get<2>(recent.front());
}

}  // namespace fluorosim
