// Image analysis of the lesson checker and the app's profile tool: line profiles,
// peak prominence, Gaussian fits, relative differences.
#include <algorithm>
#include <cmath>

#include "render/analysis/analysis.h"

#include "render/analysis/accuracy_metric.h"
#include "render/base/error.h"

namespace fluorosim {

double imageValueAt(const Image& img, double xUm, double yUm) {
  const ImageGeometry& g = img.geometry;
  double u = (xUm - g.originXUm) / g.pixelUm - 0.5, v = (yUm - g.originYUm) / g.pixelUm - 0.5;
  u = std::clamp(u, 0.0, static_cast<double>(g.width - 1));
  v = std::clamp(v, 0.0, static_cast<double>(g.height - 1));
  int i0 = std::min(static_cast<int>(u), std::max(g.width - 2, 0)),
      j0 = std::min(static_cast<int>(v), std::max(g.height - 2, 0));
  int i1 = std::min(i0 + 1, g.width - 1), j1 = std::min(j0 + 1, g.height - 1);
  double fu = u - i0, fv = v - j0;
  return (1 - fv) * ((1 - fu) * img.at(i0, j0) + fu * img.at(i1, j0)) +
         fv * ((1 - fu) * img.at(i0, j1) + fu * img.at(i1, j1));
}

Profile lineProfile(const Image& img, const LineSpec& line, double spacingUm) {
  double dx = line.toUm[0] - line.fromUm[0], dy = line.toUm[1] - line.fromUm[1];
  double len = std::hypot(dx, dy);
  if (!(spacingUm > 0) || !(len > 0)) throw Error("line profile: needs a positive length and spacing");
  size_t n = static_cast<size_t>(std::floor(len / spacingUm + 1e-9)) + 1;
  Profile p;
  for (size_t s = 0; s < n; ++s) {
    double t = s * spacingUm / len;
    p.positionUm.push_back(s * spacingUm);
    p.value.push_back(imageValueAt(img, line.fromUm[0] + t * dx, line.fromUm[1] + t * dy));
  }
  return p;
}

std::vector<size_t> findPeaks(const std::vector<double>& v, double minProminence) {
  std::vector<size_t> peaks;
  const size_t n = v.size();
  for (size_t i = 0; i < n; ++i) {
    // A local maximum (a plateau counts once, at its first sample).
    if (i > 0 && !(v[i] > v[i - 1])) continue;
    size_t j = i;
    while (j + 1 < n && v[j + 1] == v[i]) ++j;
    if (j + 1 < n && v[j + 1] > v[i]) continue;
    // Prominence: height above the higher of the lowest points reached on each
    // side before a higher sample (or the end); a peak at an end has none.
    double leftMin = v[i], rightMin = v[i];
    for (size_t k = i; k-- > 0 && v[k] <= v[i];) leftMin = std::min(leftMin, v[k]);
    for (size_t k = j + 1; k < n && v[k] <= v[i]; ++k) rightMin = std::min(rightMin, v[k]);
    double base = std::max(leftMin, rightMin);  // as scipy.signal.peak_prominences
    if (v[i] - base >= minProminence) peaks.push_back((i + j) / 2);
    i = j;
  }
  return peaks;
}

namespace {
// Solves the 4x4 system A·x = b by Gaussian elimination with partial pivoting.
bool solve4(double A[4][4], double b[4], double x[4]) {
  for (int c = 0; c < 4; ++c) {
    int p = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::fabs(A[r][c]) > std::fabs(A[p][c])) p = r;
    if (!(std::fabs(A[p][c]) > 1e-300)) return false;
    std::swap(A[p], A[c]);
    std::swap(b[p], b[c]);
    for (int r = c + 1; r < 4; ++r) {
      double f = A[r][c] / A[c][c];
      for (int k = c; k < 4; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = 3; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < 4; ++k) s -= A[r][k] * x[k];
    x[r] = s / A[r][r];
  }
  return true;
}

double cost(const std::vector<double>& x, const std::vector<double>& y, const double p[4]) {
  double c = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    double d = x[i] - p[1];
    double r = y[i] - (p[0] * std::exp(-d * d / (2 * p[2] * p[2])) + p[3]);
    c += r * r;
  }
  return c;
}
}  // namespace

GaussianFit fitGaussian(const std::vector<double>& x, const std::vector<double>& y) {
  GaussianFit fit;
  if (x.size() != y.size() || x.size() < 5) throw Error("Gaussian fit: needs at least 5 samples");
  // Start from the moments of the profile above its minimum.
  double lo = *std::min_element(y.begin(), y.end()), hi = *std::max_element(y.begin(), y.end());
  double w = 0, m1 = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    w += y[i] - lo;
    m1 += (y[i] - lo) * x[i];
  }
  if (!(hi > lo) || !(w > 0)) return fit;
  double mu = m1 / w, m2 = 0;
  for (size_t i = 0; i < x.size(); ++i) m2 += (y[i] - lo) * (x[i] - mu) * (x[i] - mu);
  double p[4] = {hi - lo, mu, std::max(std::sqrt(m2 / w) * 0.5, 1e-6), lo};
  double lambda = 1e-3, c = cost(x, y, p);
  for (int it = 0; it < 500; ++it) {
    double JtJ[4][4] = {}, Jtr[4] = {};
    for (size_t i = 0; i < x.size(); ++i) {
      double d = x[i] - p[1], e = std::exp(-d * d / (2 * p[2] * p[2]));
      double J[4] = {e, p[0] * e * d / (p[2] * p[2]), p[0] * e * d * d / (p[2] * p[2] * p[2]), 1.0};
      double r = y[i] - (p[0] * e + p[3]);
      for (int a = 0; a < 4; ++a) {
        Jtr[a] += J[a] * r;
        for (int b = 0; b < 4; ++b) JtJ[a][b] += J[a] * J[b];
      }
    }
    bool improved = false;
    while (lambda < 1e12) {
      double A[4][4], b[4], delta[4];
      for (int a = 0; a < 4; ++a) {
        for (int bb = 0; bb < 4; ++bb) A[a][bb] = JtJ[a][bb];
        A[a][a] += lambda * (JtJ[a][a] > 0 ? JtJ[a][a] : 1.0);
        b[a] = Jtr[a];
      }
      if (!solve4(A, b, delta)) {
        lambda *= 10;
        continue;
      }
      double q[4] = {p[0] + delta[0], p[1] + delta[1], std::fabs(p[2] + delta[2]), p[3] + delta[3]};
      double cq = cost(x, y, q);
      if (cq <= c) {
        bool tiny = c - cq <= 1e-15 * (c + 1e-300);
        std::copy(q, q + 4, p);
        c = cq;
        lambda = std::max(lambda / 3, 1e-12);
        improved = !tiny;
        break;
      }
      lambda *= 4;
    }
    if (!improved) {
      fit.converged = true;
      break;
    }
  }
  fit.amplitude = p[0];
  fit.centre = p[1];
  fit.sigma = std::fabs(p[2]);
  fit.offset = p[3];
  fit.rmsResidual = std::sqrt(c / x.size());
  return fit;
}

double relativeL2(const ImageStack& a, const ImageStack& b) { return stackError(a, b).relL2; }

}  // namespace fluorosim
