#include "render/psf/psf_scalar.h"

#include <cblas.h>  // OpenBLAS (its cblas.h declares openblas_set_num_threads)
#include <math.h>  // ::j0 (POSIX): accurate to a few ulp and much faster than std::cyl_bessel_j

#include <algorithm>
#include <array>
#include <cmath>

#include "render/engine/engine.h"

namespace fluorosim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kPanelOrder = 16;  // Gauss-Legendre nodes per pupil panel

// OpenBLAS runs each product on the calling thread (the callers parallelise over blocks).
void singleThreadedBlas() {
  static const bool once = (openblas_set_num_threads(1), true);
  (void)once;
}

// sqrt(n² - s²) on the decaying branch: i·sqrt(s² - n²) beyond the critical angle, so that
// exp(i·k·t·sqrt(n² - s²)) decays with the thickness t.
std::complex<double> cosineTerm(double n, double s) {
  double d = n * n - s * s;
  return d >= 0 ? std::complex<double>(std::sqrt(d), 0.0) : std::complex<double>(0.0, std::sqrt(-d));
}

// Pupil quadrature for ∫₀¹ f(ρ) ρ dρ: nodes ρ and weights (ρ and the Jacobian included).
struct PupilNodes {
  std::vector<double> rho, weight;
};

// Composite Gauss-Legendre over [0, 1], split at a square-root branch point, each side substituted
// ρ = a + (b - a)·t² (or mirrored) so the integrand is smooth in t; panel boundaries placed at equal steps of
// the integrand's total phase variation (worst offset, Bessel oscillation at rMaxUm and evanescent decay).
// pmLo and pmHi are the pupils of the rows at the lowest and highest offsets (the same model unless the rows vary
// in depth; the phase is linear in offset and depth, so the two ends bound it).
PupilNodes pupilNodes(const PupilModel& pmLo, const PupilModel& pmHi, double offMinUm, double offMaxUm, double rMaxUm,
                      double nodeScale) {
  const PupilModel& pm = pmLo.depthUm >= pmHi.depthUm ? pmLo : pmHi;  // the deeper: its branch point
  struct Piece {
    double a, b;
    int singular;  // 0 none, 1 at a, 2 at b
  };
  std::vector<Piece> pieces;
  double rc = pm.branchRho();
  if (rc > 0 && rc < 1)
    pieces = {{0, rc, 2}, {rc, 1, 1}};
  else if (rc >= 1)
    pieces = {{0, 1, 2}};
  else
    pieces = {{0, 1, 0}};
  auto map = [](const Piece& p, double t, double& rho, double& jac) {
    double h = p.b - p.a;
    if (p.singular == 1) {
      rho = p.a + h * t * t;
      jac = 2 * h * t;
    } else if (p.singular == 2) {
      rho = p.b - h * (1 - t) * (1 - t);
      jac = 2 * h * (1 - t);
    } else {
      rho = p.a + h * t;
      jac = h;
    }
  };
  std::vector<double> gx, gw;
  gaussLegendre(kPanelOrder, gx, gw);
  const double tau = 8.0 / nodeScale;  // radians of phase per 16-node panel (Gauss-Legendre 16 is exact to ~1e-16 there)
  const int fine = 4096;
  const double besselRate = pm.kPerUm * pm.na * rMaxUm;
  const double a0Lo = pmLo.alpha(0).real(), a0Hi = pmHi.alpha(0).real(), b0 = pm.beta(0);
  PupilNodes out;
  for (const Piece& p : pieces) {
    std::vector<double> cum(fine + 1, 0.0);
    double prev0 = 0, prev1 = 0, prevL0 = 0, prevL1 = 0, prevRho = 0;
    for (int j = 0; j <= fine; ++j) {
      double rho, jac;
      map(p, static_cast<double>(j) / fine, rho, jac);
      std::complex<double> alLo = pmLo.alpha(rho), alHi = pmHi.alpha(rho);
      double be = pm.beta(rho) - b0;
      double ph0 = pm.kPerUm * (alLo.real() - a0Lo + offMinUm * be), ph1 = pm.kPerUm * (alHi.real() - a0Hi + offMaxUm * be);
      double logAmp0 = -pm.kPerUm * alLo.imag(), logAmp1 = -pm.kPerUm * alHi.imag();
      if (j > 0)
        cum[j] = cum[j - 1] + std::max(std::abs(ph0 - prev0), std::abs(ph1 - prev1)) +
                 std::max(std::abs(logAmp0 - prevL0), std::abs(logAmp1 - prevL1)) + besselRate * std::abs(rho - prevRho);
      prev0 = ph0, prev1 = ph1, prevL0 = logAmp0, prevL1 = logAmp1, prevRho = rho;
    }
    int panels = std::max(2, static_cast<int>(std::ceil(cum[fine] / tau)));
    std::vector<double> edges(panels + 1);
    for (int q = 0; q <= panels; ++q) {
      double target = cum[fine] * q / panels;
      int j = static_cast<int>(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin());
      j = std::clamp(j, 1, fine);
      double span = cum[j] - cum[j - 1];
      double f = span > 0 ? (target - cum[j - 1]) / span : 0.0;
      edges[q] = (j - 1 + std::clamp(f, 0.0, 1.0)) / fine;
    }
    edges[0] = 0, edges[panels] = 1;
    for (int q = 0; q < panels; ++q) {
      double t0 = edges[q], t1 = edges[q + 1];
      if (!(t1 > t0)) continue;
      for (int g = 0; g < kPanelOrder; ++g) {
        double t = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * gx[g], rho, jac;
        map(p, t, rho, jac);
        out.rho.push_back(rho);
        out.weight.push_back(0.5 * (t1 - t0) * gw[g] * jac * rho);
      }
    }
  }
  return out;
}

// J0 on [0, xMax] from a table of J0 and its derivative -J1 at steps of 1/32 with cubic Hermite
// interpolation: error below 3e-9 (the fourth derivative of J0 is at most 1), and much faster than calling
// j0 for every (r, rho) pair.
// Order m (0, 1, 2) the same way, with J_m' = J_{m-1} − m·J_m/x (J0' = −J1; J1'(0) = 1/2, J2'(0) = 0).
class BesselTable {
 public:
  BesselTable(int order, double xMax) {
    size_t n = static_cast<size_t>(std::ceil(xMax / kStep)) + 2;
    f_.resize(n);
    d_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const double x = i * kStep;
      f_[i] = ::jn(order, x);
      double d;
      if (order == 0) d = -::j1(x);
      else if (i == 0) d = order == 1 ? 0.5 : 0.0;
      else d = ::jn(order - 1, x) - order * f_[i] / x;
      d_[i] = d * kStep;
    }
  }
  double operator()(double x) const {
    double u = x * (1 / kStep);
    size_t i = static_cast<size_t>(u);
    double t = u - i, t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * f_[i] + (t3 - 2 * t2 + t) * d_[i] + (3 * t2 - 2 * t3) * f_[i + 1] +
           (t3 - t2) * d_[i + 1];
  }

 private:
  static constexpr double kStep = 1.0 / 32;
  std::vector<double> f_, d_;
};

}  // namespace

void gaussLegendre(int n, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(n, 0.0);
  weights.assign(n, 0.0);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double pp = 1;
    for (int it = 0; it < 100; ++it) {
      double p1 = 1, p2 = 0;
      for (int j = 1; j <= n; ++j) {
        double p3 = p2;
        p2 = p1;
        p1 = ((2 * j - 1) * z * p2 - (j - 1) * p3) / j;
      }
      pp = n * (z * p1 - p2) / (z * z - 1);
      double dz = p1 / pp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    nodes[i] = -z;
    nodes[n - 1 - i] = z;
    weights[i] = weights[n - 1 - i] = 2 / ((1 - z * z) * pp * pp);
  }
}

double RadialProfiles::at(size_t z, double rUm) const {
  return radialLagrange4(&intensity[z * nr], nr, std::abs(rUm) / drUm);
}

std::complex<double> PupilModel::alpha(double rho) const {
  if (paraxial) return 0.0;
  double s = na * rho;
  std::complex<double> si = cosineTerm(ni, s), si0 = cosineTerm(ni0, s);
  std::complex<double> a = depthUm * (cosineTerm(ns, s) - si) + ti0Um * (si - si0);
  if (!(tgUm == tg0Um && ng == ng0)) a += tgUm * cosineTerm(ng, s) - tg0Um * cosineTerm(ng0, s);
  return a;
}

double PupilModel::beta(double rho) const {
  double s = na * rho;
  return paraxial ? s * s / (2 * ni) : -std::sqrt(ni * ni - s * s);
}

double PupilModel::branchRho() const {
  if (paraxial || ns > na || (!vectorial && !(depthUm > 0))) return -1;
  return ns / na;
}

std::array<std::complex<double>, 3> PupilModel::vectorialFactors(double rho) const {
  const double s = na * rho;
  const std::complex<double> ci = cosineTerm(ni, s), cg = cosineTerm(ng, s), cs = cosineTerm(ns, s);
  // Fresnel transmission sample → coverslip → immersion (products of the two interfaces' coefficients).
  const std::complex<double> ts = 4.0 * ci * cg / ((ci + cg) * (cg + cs));
  const std::complex<double> tp = 4.0 * ci * cg / ((ng / ni * ci + ni / ng * cg) * (ns / ng * cg + ng / ns * cs));
  const std::complex<double> cosS = cs / ns, apod = 1.0 / std::sqrt(ci / ni);
  return {(ts + tp * cosS) * apod, tp * (s / ns) * apod, (ts - tp * cosS) * apod};
}

PupilModel pupilModel(const PsfSpec& s) {
  PupilModel pm;
  pm.kPerUm = 2 * kPi / (s.wavelengthNm * 1e-3);
  pm.na = s.na;
  pm.paraxial = s.model == PsfModel::BornWolf;
  pm.vectorial = s.model == PsfModel::Vectorial;
  pm.ni = s.ni, pm.ni0 = s.ni0, pm.ns = s.ns, pm.ng = s.ng, pm.ng0 = s.ng0;
  pm.tgUm = s.tgUm, pm.tg0Um = s.tg0Um, pm.ti0Um = s.ti0Um, pm.depthUm = s.depthUm;
  return pm;
}

RadialProfiles radialProfiles(const PsfSpec& spec, const std::vector<double>& offsets, double rMaxUm,
                              const ScalarPsfOptions& opt) {
  const double k = 2 * kPi / (spec.wavelengthNm * 1e-3);
  RadialProfiles P;
  P.bandwidthPerUm = 2 * k * spec.na;
  P.drUm = 0.1 * opt.radialStepScale / P.bandwidthPerUm;
  P.nr = static_cast<int>(std::ceil(rMaxUm / P.drUm)) + 6;
  P.offsetsUm = offsets;
  const size_t nz = offsets.size(), nr = static_cast<size_t>(P.nr);
  P.intensity.assign(nz * nr, 0.0);
  const int threads = resolveThreads(opt.threads);
  if (spec.model == PsfModel::Gaussian) {
    GaussianSigmas g = widefieldGaussianSigmas(spec.na, spec.wavelengthNm, spec.ni);
    for (size_t z = 0; z < nz; ++z)
      for (size_t m = 0; m < nr; ++m) {
        double r = m * P.drUm;
        P.intensity[z * nr + m] =
            std::exp(-r * r / (2 * g.lateralUm * g.lateralUm) - offsets[z] * offsets[z] / (2 * g.axialUm * g.axialUm));
      }
    return P;
  }
  const PupilModel pm = pupilModel(spec);
  double offMin = 0, offMax = 0;
  for (double o : offsets) offMin = std::min(offMin, o), offMax = std::max(offMax, o);
  // Each row's pupil: the spec's depth, or (a depth-variant spec made for one focal plane) the depth of the
  // emitter that row's offset stands for (psf_model.h, depthAtOffset).
  auto rowPupil = [&](double off) {
    PupilModel r = pm;
    r.depthUm = depthAtOffset(spec, off);
    return r;
  };
  const PupilNodes nodes =
      pupilNodes(rowPupil(offMin), rowPupil(offMax), offMin, offMax, (nr - 1) * P.drUm, opt.nodeScale);
  const size_t nn = nodes.rho.size();
  // Pupil values per offset, piston removed: P[z][n] = w_n·exp(i·k·(α - α(0) + offset·(β - β(0)))).
  std::vector<double> pre(nz * nn), pim(nz * nn);
  const double b0 = pm.beta(0);
  const bool varies = rowsVaryInDepth(spec);
  std::vector<std::complex<double>> al(nn);
  std::vector<double> be(nn);
  for (size_t n = 0; n < nn; ++n) be[n] = pm.beta(nodes.rho[n]) - b0;
  auto fillAlpha = [&](const PupilModel& rp) {
    const double a0 = rp.alpha(0).real();
    for (size_t n = 0; n < nn; ++n) al[n] = rp.alpha(nodes.rho[n]) - a0;
  };
  if (!varies) fillAlpha(pm);
  for (size_t z = 0; z < nz; ++z) {
    if (varies) fillAlpha(rowPupil(offsets[z]));
    for (size_t n = 0; n < nn; ++n) {
      std::complex<double> v = nodes.weight[n] * std::exp(std::complex<double>(0, pm.kPerUm) * (al[n] + offsets[z] * be[n]));
      pre[z * nn + n] = v.real();
      pim[z * nn + n] = v.imag();
    }
  }
  // Amplitude A(r, offset) = ∫₀¹ J0(k·NA·r·ρ) P(ρ, offset) ρ dρ; an ideal focus has A(0) = 1/2, so I = 4|A|².
  // The vectorial model has one amplitude per Bessel order m = 0, 1, 2 with the pupil times f_m (psf_scalar.h),
  // and I = |A0|² + 2|A1|² + |A2|².
  // As a matrix product per block of radii: [J_m(x_m ρ_n)] (radii x nodes) times [Re P | Im P] (nodes x 2·offsets),
  // by the BLAS (OpenBLAS's dgemm is ~10x a plain loop here), one single-threaded product per block on
  // parallelFor's threads (OpenBLAS's own threads would spin against them).
  const int orders = pm.vectorial ? 3 : 1;
  const double orderWeight[3] = {pm.vectorial ? 1.0 : 4.0, 2.0, 1.0};
  std::vector<BesselTable> tables;
  for (int m = 0; m < orders; ++m) tables.emplace_back(m, k * spec.na * nr * P.drUm + 1);
  std::vector<std::vector<double>> pupils(orders, std::vector<double>(nn * 2 * nz));
  for (int m = 0; m < orders; ++m)
    for (size_t n = 0; n < nn; ++n) {
      const std::complex<double> f = pm.vectorial ? pm.vectorialFactors(nodes.rho[n])[m] : 1.0;
      for (size_t z = 0; z < nz; ++z) {
        std::complex<double> v(pre[z * nn + n], pim[z * nn + n]);
        if (pm.vectorial) v *= f;
        pupils[m][n * 2 * nz + 2 * z] = v.real(), pupils[m][n * 2 * nz + 2 * z + 1] = v.imag();
      }
    }
  constexpr size_t kBlock = 128;
  singleThreadedBlas();
  parallelFor(threads, (nr + kBlock - 1) / kBlock, [&](size_t b0, size_t b1) {
    std::vector<double> bessel(kBlock * nn), amp(kBlock * 2 * nz);
    for (size_t blk = b0; blk < b1; ++blk) {
      const size_t m0 = blk * kBlock, mb = std::min(kBlock, nr - m0);
      for (size_t q = 0; q < mb; ++q)
        for (size_t z = 0; z < nz; ++z) P.intensity[z * nr + m0 + q] = 0;
      for (int m = 0; m < orders; ++m) {
        for (size_t q = 0; q < mb; ++q) {
          const double x = k * spec.na * (m0 + q) * P.drUm;
          for (size_t n = 0; n < nn; ++n) bessel[q * nn + n] = tables[m](x * nodes.rho[n]);
        }
        cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, static_cast<int>(mb), static_cast<int>(2 * nz),
                    static_cast<int>(nn), 1.0, bessel.data(), static_cast<int>(nn), pupils[m].data(),
                    static_cast<int>(2 * nz), 0.0, amp.data(), static_cast<int>(2 * nz));
        for (size_t q = 0; q < mb; ++q)
          for (size_t z = 0; z < nz; ++z) {
            const double sr = amp[q * 2 * nz + 2 * z], si = amp[q * 2 * nz + 2 * z + 1];
            P.intensity[z * nr + m0 + q] += orderWeight[m] * (sr * sr + si * si);
          }
      }
    }
  });
  return P;
}

double planeEnergy(const PsfSpec& spec) {
  if (spec.model == PsfModel::Gaussian) {
    GaussianSigmas g = widefieldGaussianSigmas(spec.na, spec.wavelengthNm, spec.ni);
    return 2 * kPi * g.lateralUm * g.lateralUm;
  }
  const PupilModel pm = pupilModel(spec);  // spec.depthUm's: normalisationSpec gives the coverslip's for depth variance
  const PupilNodes nodes = pupilNodes(pm, pm, 0, 0, 0, 4);
  double sum = 0;
  for (size_t n = 0; n < nodes.rho.size(); ++n) {
    double a = std::exp(-pm.kPerUm * pm.alpha(nodes.rho[n]).imag());
    double f = 1;
    if (pm.vectorial) {
      const auto v = pm.vectorialFactors(nodes.rho[n]);
      f = std::norm(v[0]) + 2 * std::norm(v[1]) + std::norm(v[2]);
    }
    sum += nodes.weight[n] * a * a * f;
  }
  const double kna = pm.kPerUm * pm.na;
  return (pm.vectorial ? 2 : 8) * kPi / (kna * kna) * sum;
}

Psf psfFromProfiles(const RadialProfiles& P, int nx, int ny, double dxUm, double dyUm, double dzUm,
                    const ScalarPsfOptions& opt) {
  Psf psf;
  const int nz = static_cast<int>(P.offsetsUm.size());
  psf.resize(nx, ny, nz, dxUm, dyUm, dzUm);
  // The grid is centred ((n - 1) / 2), so voxel values depend on |i - cx| and |j - cy| only.
  auto unique = [](int n, double c, double d, std::vector<double>& offs, std::vector<int>& index) {
    int first = static_cast<int>(std::ceil(c));
    for (int i = first; i < n; ++i) offs.push_back((i - c) * d);
    index.resize(n);
    for (int i = 0; i < n; ++i) index[i] = (i >= first ? i : n - 1 - i) - first;
  };
  std::vector<double> ux, uy;
  std::vector<int> ix, iy;
  unique(nx, psf.cx, dxUm, ux, ix);
  unique(ny, psf.cy, dyUm, uy, iy);
  int m = opt.voxelNodes;
  if (m <= 0) m = std::clamp(static_cast<int>(std::ceil(3 + 0.6 * P.bandwidthPerUm * std::max(dxUm, dyUm))), 3, 32);
  std::vector<double> gx, gw;
  gaussLegendre(m, gx, gw);
  const bool swapSymmetric = nx == ny && dxUm == dyUm;
  const size_t nux = ux.size(), nuy = uy.size();
  parallelFor(resolveThreads(opt.threads), static_cast<size_t>(nz), [&](size_t z0, size_t z1) {
    std::vector<double> v(nux * nuy);
    for (size_t z = z0; z < z1; ++z) {
      for (size_t b = 0; b < nuy; ++b)
        for (size_t a = 0; a < nux; ++a) {
          if (swapSymmetric && a < b) continue;
          double sum = 0;
          for (int q = 0; q < m; ++q) {
            double y = uy[b] + 0.5 * dyUm * gx[q];
            double rowSum = 0;
            for (int p = 0; p < m; ++p) {
              double x = ux[a] + 0.5 * dxUm * gx[p];
              rowSum += gw[p] * P.at(z, std::sqrt(x * x + y * y));
            }
            sum += gw[q] * rowSum;
          }
          v[b * nux + a] = 0.25 * sum;
          if (swapSymmetric) v[a * nux + b] = 0.25 * sum;
        }
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          psf.at(i, j, static_cast<int>(z)) = static_cast<float>(v[static_cast<size_t>(iy[j]) * nux + ix[i]]);
    }
  });
  return psf;
}

Psf makeScalarPsf(const PsfSpec& spec, const ScalarPsfOptions& opt) {
  Psf grid;
  grid.resize(spec.size[0], spec.size[1], spec.size[2], spec.voxelUm[0], spec.voxelUm[1], spec.voxelUm[2]);
  std::vector<double> offsets(grid.nz);
  for (int k = 0; k < grid.nz; ++k) offsets[k] = (k - grid.cz) * grid.dzUm;
  double rMax = std::hypot(grid.reachXUm() + grid.dxUm / 2, grid.reachYUm() + grid.dyUm / 2);
  RadialProfiles P = spec.model == PsfModel::Confocal ? confocalProfiles(spec, offsets, rMax, opt)
                                                      : radialProfiles(spec, offsets, rMax, opt);
  Psf psf = psfFromProfiles(P, grid.nx, grid.ny, grid.dxUm, grid.dyUm, grid.dzUm, opt);
  if (!rowsVaryInDepth(spec)) {
    normalizePsf(psf, spec.normalize);
    return psf;
  }
  // Depth variance: scaled as the in-focus plane of an emitter at the coverslip would be normalised, so a
  // deeper emitter keeps the light its depth lets through.
  const PsfSpec ref = normalisationSpec(spec);
  RadialProfiles R = spec.model == PsfModel::Confocal ? confocalProfiles(ref, {0.0}, rMax, opt)
                                                      : radialProfiles(ref, {0.0}, rMax, opt);
  Psf focus = psfFromProfiles(R, grid.nx, grid.ny, grid.dxUm, grid.dyUm, grid.dzUm, opt);
  const double scale = normalizationScale(focus, spec.normalize);
  for (float& v : psf.data) v = static_cast<float>(v * scale);
  return psf;
}

}  // namespace fluorosim
