#include "render/psf/psf_field.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <cmath>

#include "render/base/error.h"

namespace fluorosim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTaperFraction = 0.15;  // the cos² taper spans the outer 15% of the reach
constexpr double kAxialOversampling = 5.5;
constexpr double kMaxProfileValues = 6e7;  // 480 MB of profiles

// The lateral and axial bands (cycles/µm), the in-focus reach and the defocus spread of one
// widefield (sub-)model.
struct Bands {
  double lateral = 0, axial = 0, focusReachUm = 0, spread = 0;
};

Bands widefieldBands(const PsfSpec& s) {
  Bands b;
  const double lambdaUm = s.wavelengthNm * 1e-3;
  if (s.model == PsfModel::Gaussian) {
    GaussianSigmas g = widefieldGaussianSigmas(s.na, s.wavelengthNm, s.ni);
    // exp(-2π²σ²f²) = 1e-5 at f = sqrt(ln(1e5) / 2) / (π σ).
    const double c = std::sqrt(std::log(1e5) / 2) / kPi;
    b.lateral = c / g.lateralUm;
    b.axial = c / g.axialUm;
    b.focusReachUm = 7 * g.lateralUm;
    b.spread = 0;  // the model's lateral profile does not widen with defocus
    return b;
  }
  b.lateral = 2 * s.na / lambdaUm;
  if (s.model == PsfModel::BornWolf) {
    b.axial = s.na * s.na / (2 * s.ni * lambdaUm);
    b.spread = s.na / s.ni;
  } else {
    b.axial = (s.ni - std::sqrt(s.ni * s.ni - s.na * s.na)) / lambdaUm;
    b.spread = s.na / std::sqrt(s.ni * s.ni - s.na * s.na);
    // Rows of one focal plane of a depth-variant render: the emitter moves through the sample, so the phase
    // varies with the offset as k·w·sqrt(ns² − s²) (propagating up to min(NA, ns); beyond it decays smoothly).
    if (rowsVaryInDepth(s))
      b.axial = std::max(b.axial, (s.ns - std::sqrt(std::max(0.0, s.ns * s.ns - s.na * s.na))) / lambdaUm);
  }
  b.focusReachUm = 14 * lambdaUm / s.na;
  return b;
}

constexpr double kReachEnergy = 0.99;  // the reach holds at least this share of every plane's light

// The smallest radius that holds kReachEnergy of the plane's light at the offsets wMin, wMax and 0 (when
// between them), searched out to 4 x guess (aberrated PSFs deep in a mismatched sample spread far beyond
// the diffraction rule); the probe's radius when even that is short.
double energyReach(const PsfSpec& spec, double wMinUm, double wMaxUm, double guessUm, double capUm,
                   const ScalarPsfOptions& opt) {
  std::vector<double> offs{wMinUm};
  if (wMaxUm > wMinUm) offs.push_back(wMaxUm);
  if (wMinUm < 0 && wMaxUm > 0) offs.push_back(0);
  double probe = 4 * guessUm;
  if (capUm > 0) probe = std::min(probe, capUm);
  RadialProfiles P = radialProfiles(spec, offs, probe, opt);
  double need = 0;
  for (size_t z = 0; z < offs.size(); ++z) {
    const double e = planeEnergy(rowSpec(spec, offs[z]));  // the row's own depth
    double acc = 0, r = probe;
    for (int m = 0; m < P.nr; ++m) {
      double rr = m * P.drUm;
      if (rr > probe) break;
      acc += 2 * kPi * rr * P.intensity[z * P.nr + m] * P.drUm;
      if (acc >= kReachEnergy * e) {
        r = rr;
        break;
      }
    }
    need = std::max(need, r);
  }
  return need / (1 - 0.5 * 0.15);  // the taper dims the outer 15%: give it room
}

}  // namespace

std::shared_ptr<const PsfField> PsfField::make(const PsfSpec& spec, double wMinUm, double wMaxUm, double maxReachUm,
                                               int threads) {
  if (spec.model == PsfModel::Measured) throw Error("psf: a measured PSF has no continuous model here");
  if (!(wMaxUm >= wMinUm) || !std::isfinite(wMinUm) || !std::isfinite(wMaxUm))
    throw Error("psf: the axial offsets of the continuous PSF must be finite");
  auto f = std::shared_ptr<PsfField>(new PsfField);
  f->spec_ = spec;
  Bands b;
  if (spec.model == PsfModel::Confocal) {
    Bands em = widefieldBands(confocalEmissionSpec(spec)), ex = widefieldBands(confocalExcitationSpec(spec));
    b.lateral = em.lateral + ex.lateral;
    b.axial = em.axial + ex.axial;
    b.focusReachUm = em.focusReachUm;
    b.spread = std::max(em.spread, ex.spread);
  } else {
    b = widefieldBands(spec);
  }
  f->lateralBand_ = b.lateral;
  f->axialBand_ = b.axial;
  f->dzUm_ = 1 / (2 * b.axial) / kAxialOversampling;
  const double dz = f->dzUm_;
  // Offsets on whole multiples of dz (so 0 is a node when it is in range), 3 nodes of margin.
  const double lo = std::floor(wMinUm / dz) - 3, hi = std::ceil(wMaxUm / dz) + 3;
  if (hi - lo > 20000) throw Error("psf: the scene's depths span over 20000 axial steps of the continuous PSF");
  f->w0Um_ = lo * dz;
  std::vector<double> offs;
  for (double k = lo; k <= hi; ++k) offs.push_back(k * dz);
  double reach = b.focusReachUm + b.spread * std::max(std::fabs(wMinUm), std::fabs(wMaxUm));
  // The profiles' size before any work: offsets x radii (radial step 0.1 / the intensity's angular band).
  auto checkSize = [&](double r) {
    const double band = std::max(2 * kPi * b.lateral, 4 * kPi * spec.na / (spec.wavelengthNm * 1e-3));
    const double values = static_cast<double>(offs.size()) * (r * band / 0.1 + 6);
    if (values > kMaxProfileValues) {
      char m[320];
      std::snprintf(m, sizeof m,
                    "psf: the continuous PSF for this scene would hold %.3g values (axial offsets %.3g to %.3g um over a "
                    "reach of %.3g um; at most %.3g): narrow the focal range or the specimens' depths, or render with "
                    "--image-model point-lookup",
                    values, wMinUm, wMaxUm, r, kMaxProfileValues);
      throw Error(m);
    }
  };
  checkSize(maxReachUm > 0 ? std::min(reach, maxReachUm) : reach);
  ScalarPsfOptions opt;
  opt.threads = threads;
  if (spec.model != PsfModel::Confocal && spec.model != PsfModel::Gaussian)
    reach = std::max(reach, energyReach(spec, wMinUm, wMaxUm, reach, maxReachUm, opt));
  if (maxReachUm > 0) reach = std::min(reach, maxReachUm);
  checkSize(reach);
  f->reachUm_ = reach;
  f->profiles_ = spec.model == PsfModel::Confocal ? confocalProfiles(spec, offs, reach, opt)
                                                  : radialProfiles(spec, offs, reach, opt);
  RadialProfiles& P = f->profiles_;
  if (spec.model == PsfModel::Confocal) {
    // No Parseval for the product: the in-focus profile integrated over the reach (it falls as r^-6).
    RadialProfiles z = confocalProfiles(normalisationSpec(spec), {0.0}, reach, opt);
    double e = 0;
    for (int m = 0; m < z.nr; ++m) {
      double r = m * z.drUm;
      if (r > reach) break;
      double wt = (m == 0 || r + z.drUm > reach) ? 0.5 : 1.0;
      e += wt * 2 * kPi * r * z.intensity[m] * z.drUm;
    }
    f->energy_ = e;
  } else {
    f->energy_ = fluorosim::planeEnergy(normalisationSpec(spec));
  }
  if (!(f->energy_ > 0)) throw Error("psf: the model carries no light");
  const double taper0 = (1 - kTaperFraction) * reach;
  for (size_t z = 0; z < offs.size(); ++z)
    for (int m = 0; m < P.nr; ++m) {
      double r = m * P.drUm, t = 1;
      if (r >= reach) t = 0;
      else if (r > taper0) t = std::pow(std::cos(0.5 * kPi * (r - taper0) / (reach - taper0)), 2);
      P.intensity[z * P.nr + m] *= t / f->energy_;
    }
  // The Gaussian model's rows are one profile times exp(-w²/2σz²), normalised and tapered alike.
  f->separable_ = spec.model == PsfModel::Gaussian;
  f->nodeScale_.assign(offs.size(), 1.0);
  if (f->separable_) {
    for (size_t z = 0; z < offs.size(); ++z)
      if (P.intensity[z * P.nr] > P.intensity[f->shapeNode_ * P.nr]) f->shapeNode_ = static_cast<int>(z);
    for (size_t z = 0; z < offs.size(); ++z) f->nodeScale_[z] = P.intensity[z * P.nr] / P.intensity[f->shapeNode_ * P.nr];
  }
  // The content's fingerprint (FNV-1a over the grid's numbers and every profile value).
  uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&h](double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = (h ^ bits) * 0x100000001b3ull;
  };
  for (double v : {f->w0Um_, f->dzUm_, f->reachUm_, P.drUm, double(P.nr), double(offs.size()), f->lateralBand_})
    mix(v);
  for (double v : P.intensity) mix(v);
  f->id_ = h;
  return f;
}

bool PsfField::axialWeights(double wUm, int& k0, double w[6]) const {
  if (!(wUm >= minOffsetUm() && wUm <= maxOffsetUm())) return false;
  double u = (wUm - w0Um_) / dzUm_;
  double fl = std::floor(u);
  k0 = static_cast<int>(fl) - 2;
  lagrange6(u - fl, w);
  return k0 >= 0 && k0 + 5 < offsets();
}

double PsfField::at(double rUm, double wUm) const {
  int k0;
  double w[6];
  if (!(std::fabs(rUm) < reachUm_) || !axialWeights(wUm, k0, w)) return 0.0;
  double s = 0;
  for (int j = 0; j < 6; ++j) s += w[j] * profiles_.at(k0 + j, rUm);
  return s;
}

namespace {
// 6 x 6 Lagrange in a square table of side n, centre c, pitch h, at offset (x, y); 0 where the taps leave it.
template <class T>
double planeLagrange6(const T* t, int n, int c, double h, double x, double y) {
  const double fx = x / h + c, fy = y / h + c;
  if (!(fx >= 2 && fx < n - 3 && fy >= 2 && fy < n - 3)) return 0.0;
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  double wx[6], wy[6];
  lagrange6(fx - ix, wx);
  lagrange6(fy - iy, wy);
  double s = 0;
  for (int b = 0; b < 6; ++b) {
    const T* r = t + static_cast<size_t>(iy - 2 + b) * n + (ix - 2);
    double a = 0;
    for (int q = 0; q < 6; ++q) a += wx[q] * r[q];
    s += wy[b] * a;
  }
  return s;
}
}  // namespace

double planeLookup(const float* plane, int n, double pitchUm, double xUm, double yUm) {
  return planeLagrange6(plane, n, n / 2, pitchUm, xUm, yUm);
}

double PsfField::rowAtXY(const std::vector<double>& row, double xUm, double yUm) const {
  if (radial_) return rowAt(row, std::sqrt(xUm * xUm + yUm * yUm));
  return planeLagrange6(row.data(), tn_, tc_, tableH_, xUm, yUm);
}

void PsfField::row(double wUm, std::vector<double>& out) const {
  if (!radial_) {
    const size_t n = static_cast<size_t>(tn_) * tn_;
    out.assign(n, 0.0);
    int k0;
    double w[6];
    if (!axialWeights(wUm, k0, w)) return;
    for (int j = 0; j < 6; ++j) {
      const float* p = &planes_[(k0 + j) * n];
      for (size_t m = 0; m < n; ++m) out[m] += w[j] * p[m];
    }
    return;
  }
  const int nr = profiles_.nr;
  out.assign(nr, 0.0);
  int k0;
  double w[6];
  if (!axialWeights(wUm, k0, w)) return;
  for (int j = 0; j < 6; ++j) {
    const double* p = &profiles_.intensity[static_cast<size_t>(k0 + j) * nr];
    for (int m = 0; m < nr; ++m) out[m] += w[j] * p[m];
  }
}

void PsfField::nodeRow(int k, std::vector<double>& out) const {
  if (!radial_) {
    const size_t n = static_cast<size_t>(tn_) * tn_;
    out.assign(planes_.begin() + k * n, planes_.begin() + (k + 1) * n);
    return;
  }
  const double* p = &profiles_.intensity[static_cast<size_t>(k) * profiles_.nr];
  out.assign(p, p + profiles_.nr);
}

double PsfField::rowAt(const std::vector<double>& row, double rUm) const {
  return radialLagrange4(row.data(), profiles_.nr, std::fabs(rUm) / profiles_.drUm);
}

int PsfField::pixelNodes(double pixelUm) const {
  return std::clamp(static_cast<int>(std::ceil(4 + 0.8 * 2 * kPi * lateralBand_ * pixelUm)), 4, 40);
}

PixelRule PsfField::pixelRule(double pixelUm) const {
  PixelRule r;
  r.pixelUm = pixelUm;
  gaussLegendre(pixelNodes(pixelUm), r.x, r.w);
  for (double& x : r.x) x *= 0.5 * pixelUm;
  for (double& w : r.w) w *= 0.5 * pixelUm;
  return r;
}

double PsfField::pixelIntegral(const std::vector<double>& row, double uUm, double vUm, const PixelRule& rule) const {
  if (!radial_) {
    double sum = 0;
    for (size_t b = 0; b < rule.x.size(); ++b) {
      double rowSum = 0;
      for (size_t a = 0; a < rule.x.size(); ++a)
        rowSum += rule.w[a] * planeLagrange6(row.data(), tn_, tc_, tableH_, uUm + rule.x[a], vUm + rule.x[b]);
      sum += rule.w[b] * rowSum;
    }
    return sum;
  }
  const double inv = 1 / profiles_.drUm;
  const int nr = profiles_.nr;
  double sum = 0;
  for (size_t b = 0; b < rule.x.size(); ++b) {
    const double y = vUm + rule.x[b], y2 = y * y;
    double rowSum = 0;
    for (size_t a = 0; a < rule.x.size(); ++a) {
      const double x = uUm + rule.x[a];
      rowSum += rule.w[a] * radialLagrange4(row.data(), nr, std::sqrt(x * x + y2) * inv);
    }
    sum += rule.w[b] * rowSum;
  }
  return sum;
}

}  // namespace fluorosim
