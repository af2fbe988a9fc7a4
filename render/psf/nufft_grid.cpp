#include "render/psf/nufft_grid.h"

#include <algorithm>
#include <cmath>

#include "render/base/error.h"
#include "render/psf/psf_scalar.h"

namespace fluorosim {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kSigmaMin = 2.0;
constexpr double kSpreadTolerance = 1e-6;
}  // namespace

int fastSize(int n) {
  for (int m = std::max(n, 1);; ++m) {
    int r = m;
    for (int q : {2, 3, 5, 7})
      while (r % q == 0) r /= q;
    if (r == 1) return m;
  }
}

SpreadKernel::SpreadKernel(double sigma, double hUm) {
  w = std::clamp(static_cast<int>(std::ceil(-std::log(kSpreadTolerance) / (kPi * std::sqrt(1 - 1 / sigma)))), 4, 16);
  beta = 0.97 * kPi * w * (1 - 1 / (2 * sigma));
  alphaUm = 0.5 * w * hUm;
  table.resize(kTable + 2);
  for (int i = 0; i <= kTable + 1; ++i) table[i] = static_cast<float>(exact(-1 + 2.0 * i / kTable));
  // Per tap, the polynomial through φ at kDegree + 1 Chebyshev points of s ∈ [0, 1], in the monomial basis of
  // u = s − 0.5 (Newton's divided differences, then expanded).
  const int n = kDegree + 1;
  poly.assign(static_cast<size_t>(w) * n, 0.0);
  polyByDegree.assign(static_cast<size_t>(n) * 16, 0.0);
  std::vector<double> u(n), c(n);
  for (int q = 1; q < w - 1; ++q) {
    for (int i = 0; i < n; ++i) {
      u[i] = 0.5 * std::cos(kPi * (i + 0.5) / n);
      c[i] = exact(2 * (u[i] + 0.5 + q) / w - 1);
    }
    for (int j = 1; j < n; ++j)
      for (int i = n - 1; i >= j; --i) c[i] = (c[i] - c[i - 1]) / (u[i] - u[i - j]);
    // Expand Σ c_i Π_{j<i} (u − u_j) into monomials, from the innermost term out.
    std::vector<double> m(n, 0.0);
    m[0] = c[n - 1];
    for (int i = n - 2; i >= 0; --i) {
      for (int d = n - 1; d >= 1; --d) m[d] = m[d - 1] - u[i] * m[d];
      m[0] = c[i] - u[i] * m[0];
    }
    for (int d = 0; d < n; ++d) poly[static_cast<size_t>(q) * n + d] = m[d];
    for (int d = 0; d < n; ++d) polyByDegree[static_cast<size_t>(d) * 16 + q] = m[d];
  }
  double worst = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double sv = i / 1000.0 * (1 - 1e-12);
    for (int q = 1; q < w - 1; ++q) worst = std::max(worst, std::fabs(polyTap(q, sv) - exact(2 * (sv + q) / w - 1)));
  }
  if (!(worst < 1e-8)) throw Error("NUFFT: the spreading kernel's polynomial is off by " + std::to_string(worst));
}

double SpreadKernel::polyTap(int q, double s) const {
  const int n = kDegree + 1;
  const double u = s - 0.5, *p = &poly[static_cast<size_t>(q) * n];
  double v = p[n - 1];
  for (int d = n - 2; d >= 0; --d) v = v * u + p[d];
  return v;
}

void SpreadKernel::taps(double s, float* out) const {
  // The outer taps reach the kernel's edges (t = ±1, where sqrt(1 − t²) branches and no polynomial converges
  // fast): the table there.
  out[0] = static_cast<float>((*this)(2 * s / w - 1));
  out[w - 1] = static_cast<float>((*this)(2 * (s + w - 1) / w - 1));
  // Every inner tap at once, degree by degree (the loop over taps vectorises).
  const int n = kDegree + 1;
  const double u = s - 0.5;
  double v[16];
  const double* top = &polyByDegree[static_cast<size_t>(n - 1) * 16];
  const int width = (w + 3) & ~3;  // whole SIMD lanes (the row holds zeros beyond w − 1)
  for (int q = 0; q < width; ++q) v[q] = top[q];
  for (int d = n - 2; d >= 0; --d) {
    const double* p = &polyByDegree[static_cast<size_t>(d) * 16];
    for (int q = 0; q < width; ++q) v[q] = v[q] * u + p[q];
  }
  for (int q = 1; q < w - 1; ++q) out[q] = static_cast<float>(v[q]);
}

double SpreadKernel::exact(double t) const {
  double q = 1 - t * t;
  return q > 0 ? std::exp(beta * (std::sqrt(q) - 1)) : 0.0;
}

double SpreadKernel::operator()(double t) const {
  double u = (t + 1) * (0.5 * kTable);
  if (!(u >= 0) || u >= kTable) return 0.0;
  int i = static_cast<int>(u);
  double f = u - i;
  return table[i] + f * (table[i + 1] - table[i]);
}

double SpreadKernel::ft(double fPerUm, const std::vector<double>& gx, const std::vector<double>& gw) const {
  double s = 0;
  for (size_t q = 0; q < gx.size(); ++q) {  // the integrand is even: Gauss-Legendre on [0, 1]
    double t = 0.5 * (gx[q] + 1);
    s += gw[q] * 0.5 * exact(t) * std::cos(2 * kPi * fPerUm * alphaUm * t);
  }
  return 2 * alphaUm * s;
}

NufftGrid planNufftGrid(const RenderRequest& rq, const std::string& engine, const EmitterBox* given) {
  const Fluorophores& f = *rq.fluorophores;
  const PsfField& field = *rq.field;
  const ImageGeometry& g = rq.geometry;
  const double p = g.pixelUm, band = field.lateralBandPerUm();
  NufftGrid G;
  G.m = std::max(1, static_cast<int>(std::ceil(2 * band * p * kSigmaMin - 1e-9)));
  G.hUm = p / G.m;
  G.sigma = 1 / (2 * G.hUm * band);
  const SpreadKernel K(G.sigma, G.hUm);
  G.reachHUm = field.reachUm() + p * std::sqrt(0.5);
  const double reachH = G.reachHUm;
  // Output pixels: within reach of the emitters' box.
  EmitterBox box;
  if (given) {
    box = *given;
  } else {
    box.count = f.size();
    for (size_t n = 0; n < f.size(); ++n)
      box.x0 = std::min<double>(box.x0, f.x[n]), box.x1 = std::max<double>(box.x1, f.x[n]),
      box.y0 = std::min<double>(box.y0, f.y[n]), box.y1 = std::max<double>(box.y1, f.y[n]);
  }
  if (box.count == 0) return G;
  const double bx0 = box.x0, bx1 = box.x1, by0 = box.y0, by1 = box.y1;
  auto pix = [&](double v, double o) { return (v - o) / p - 0.5; };
  G.i0 = static_cast<int>(std::max(0.0, std::floor(pix(bx0 - reachH, g.originXUm))));
  G.i1 = static_cast<int>(std::min(g.width - 1.0, std::ceil(pix(bx1 + reachH, g.originXUm))));
  G.j0 = static_cast<int>(std::max(0.0, std::floor(pix(by0 - reachH, g.originYUm))));
  G.j1 = static_cast<int>(std::min(g.height - 1.0, std::ceil(pix(by1 + reachH, g.originYUm))));
  if (G.empty()) return G;
  // The grid is periodic. It must hold H itself (period >= 2 x (H's reach + a margin)); every output pixel must
  // lie farther than H's reach from every periodic copy of every spread emitter (period >= the largest distance
  // from an output pixel to an emitter + H's reach + the margin); and it must hold the outputs and the emitters'
  // spread taps (the margin: the kernel's half-width and two points). Only emitters within H's reach of the
  // output window are spread (their box is clipped to it).
  const double wx0 = g.pixelCentreX(G.i0), wx1 = g.pixelCentreX(G.i1), wy0 = g.pixelCentreY(G.j0), wy1 = g.pixelCentreY(G.j1);
  const double margin = K.alphaUm + 2 * G.hUm;
  struct Axis {
    double w0, w1, e0, e1;
  };
  const Axis ax{wx0, wx1, std::max(bx0, wx0 - reachH), std::min(bx1, wx1 + reachH)};
  const Axis ay{wy0, wy1, std::max(by0, wy0 - reachH), std::min(by1, wy1 + reachH)};
  auto low = [&](const Axis& a) { return std::min(a.w0, a.e0) - margin; };
  G.pad = static_cast<int>(std::ceil(std::max(wx0 - low(ax), wy0 - low(ay)) / G.hUm));
  auto side = [&](const Axis& a) {
    const double dist = std::max({a.w1 - a.e0, a.e1 - a.w0, 0.0});
    const double period = std::max(dist + reachH + margin, 2 * (reachH + margin));
    const double hold = G.pad * G.hUm + std::max(a.w1, a.e1) + margin - a.w0;  // from grid point 0
    return fastSize(static_cast<int>(std::ceil(std::max(period, hold) / G.hUm)) + 2);
  };
  G.Nx = side(ax);
  G.Ny = side(ay);
  if (static_cast<double>(G.Nx) * G.Ny > 4.0e8)
    throw Error(engine + ": the pixel-integrated grid would be " + std::to_string(G.Nx) + " x " + std::to_string(G.Ny) +
                " points (over 4e8)");
  G.x0Um = wx0 - G.pad * G.hUm;
  G.y0Um = wy0 - G.pad * G.hUm;
  G.windowUm = {wx0, wx1, wy0, wy1};
  return G;
}

std::vector<double> nufftAxisFactors(int n, int count, const NufftGrid& G, const SpreadKernel& K, double pixelUm) {
  std::vector<double> gx, gw;
  gaussLegendre(std::max(32, 3 * K.w), gx, gw);
  std::vector<double> out(count);
  const double h = G.hUm;
  for (int k = 0; k < count; ++k) {
    double f = (k <= n / 2 ? k : k - n) / (n * h), x = kPi * f * pixelUm;
    double box = pixelUm * (std::fabs(x) < 1e-12 ? 1.0 : std::sin(x) / x);
    out[k] = box / K.ft(f, gx, gw);
  }
  return out;
}

}  // namespace fluorosim
