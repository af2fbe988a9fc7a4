// Confocal PSF: excitation intensity × (emission intensity convolved with the pinhole's back-projected disc),
// both radially symmetric, so the lateral convolution is a one-dimensional integral per radius.
#include <algorithm>
#include <cmath>

#include "render/engine/engine.h"
#include "render/psf/psf_scalar.h"

namespace fluorosim {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Composite Gauss-Legendre of f over [a, b] with about one 16-node panel per 3 radians of the bandwidth.
template <class F>
double integrate(double a, double b, double bandwidth, const std::vector<double>& gx, const std::vector<double>& gw,
                 F f) {
  if (!(b > a)) return 0.0;
  int panels = 1 + static_cast<int>(std::ceil((b - a) * bandwidth / 3));
  double h = (b - a) / panels, sum = 0;
  for (int p = 0; p < panels; ++p) {
    double c = a + (p + 0.5) * h;
    for (size_t g = 0; g < gx.size(); ++g) sum += gw[g] * f(c + 0.5 * h * gx[g]);
  }
  return 0.5 * h * sum;
}

// Mean of the emission profile over a disc of radius R centred at distance r from the axis.
double pinholeMean(const RadialProfiles& E, size_t z, double r, double R, const std::vector<double>& gx,
                   const std::vector<double>& gw) {
  const double band = E.bandwidthPerUm;
  auto I = [&](double rp) { return E.at(z, rp); };
  double sum = 0;
  if (r < 1e-9 * R) {
    sum = integrate(0, R, band, gx, gw, [&](double rp) { return 2 * kPi * rp * I(rp); });
    return sum / (kPi * R * R);
  }
  if (r < R) sum += integrate(0, R - r, band, gx, gw, [&](double rp) { return 2 * kPi * rp * I(rp); });
  // The ring [|r - R|, r + R]: the arc of radius r' inside the disc subtends 2·acos(...), which has
  // square-root ends; r' = mid + half·sin(φ) makes the integrand smooth in φ.
  double lo = std::abs(r - R), hi = r + R, mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  sum += integrate(-kPi / 2, kPi / 2, band * half, gx, gw, [&](double phi) {
    double rp = mid + half * std::sin(phi);
    if (!(rp > 0)) return 0.0;
    double c = std::clamp((rp * rp + r * r - R * R) / (2 * r * rp), -1.0, 1.0);
    return 2 * std::acos(c) * rp * I(rp) * half * std::cos(phi);
  });
  return sum / (kPi * R * R);
}

}  // namespace

RadialProfiles confocalProfiles(const PsfSpec& spec, const std::vector<double>& offsets, double rMaxUm,
                                const ScalarPsfOptions& opt) {
  PsfSpec em = confocalEmissionSpec(spec), ex = confocalExcitationSpec(spec);
  const double R = 0.5 * spec.pinholeAu * 1.22 * em.wavelengthNm * 1e-3 / em.na;  // pinhole radius in the object
  RadialProfiles E = radialProfiles(em, offsets, rMaxUm + R + 0.05, opt);
  RadialProfiles X = radialProfiles(ex, offsets, rMaxUm + 0.05, opt);
  // The detection profile (emission averaged over the pinhole) has no more bandwidth than the emission, so
  // it is tabulated on the emission's radial grid.
  RadialProfiles D = E;
  const int threads = resolveThreads(opt.threads);
  std::vector<double> gx, gw;
  gaussLegendre(16, gx, gw);
  if (R > 0) {
    D.nr = static_cast<int>(std::ceil(rMaxUm / D.drUm)) + 6;
    D.intensity.assign(offsets.size() * D.nr, 0.0);
    parallelFor(threads, static_cast<size_t>(D.nr), [&](size_t m0, size_t m1) {
      for (size_t m = m0; m < m1; ++m)
        for (size_t z = 0; z < offsets.size(); ++z)
          D.intensity[z * D.nr + m] = pinholeMean(E, z, m * D.drUm, R, gx, gw);
    });
  }
  RadialProfiles C;
  C.bandwidthPerUm = E.bandwidthPerUm + X.bandwidthPerUm;
  C.drUm = 0.1 * opt.radialStepScale / C.bandwidthPerUm;
  C.nr = static_cast<int>(std::ceil(rMaxUm / C.drUm)) + 6;
  C.offsetsUm = offsets;
  const size_t nz = offsets.size(), nr = static_cast<size_t>(C.nr);
  C.intensity.assign(nz * nr, 0.0);
  parallelFor(threads, nr, [&](size_t m0, size_t m1) {
    for (size_t m = m0; m < m1; ++m)
      for (size_t z = 0; z < nz; ++z) C.intensity[z * nr + m] = X.at(z, m * C.drUm) * D.at(z, m * C.drUm);
  });
  return C;
}

}  // namespace fluorosim
