#pragma once
// Scalar diffraction PSFs (Born & Wolf, Gibson & Lanni) and the confocal combination, evaluated by direct
// Gauss-Legendre quadrature of the Kirchhoff integral over the pupil, on a fine radial profile per axial
// offset, then averaged over each voxel's lateral area (docs/psf.md states the accuracy).
#include <array>
#include <complex>
#include <vector>

#include "render/psf/interp.h"
#include "render/psf/psf.h"
#include "render/psf/psf_model.h"

namespace fluorosim {

// Accuracy knobs; the defaults meet docs/psf.md. Larger scales mean more work and smaller errors.
struct ScalarPsfOptions {
  double nodeScale = 1;        // multiplies the pupil quadrature node density
  double radialStepScale = 1;  // multiplies the radial-profile step (smaller: finer)
  int voxelNodes = 0;          // Gauss-Legendre nodes per axis over a voxel's area; 0: from voxel size
  int threads = 0;             // 0: all hardware threads
};

// Gauss-Legendre nodes and weights on [-1, 1].
void gaussLegendre(int n, std::vector<double>& nodes, std::vector<double>& weights);

// Point intensity I(r, offset) of a radially symmetric PSF on a uniform radial grid r = m·drUm, one row per
// axial offset; intensity[z * nr + m]. Unnormalised (an aberration-free pupil gives 1 on axis in focus).
struct RadialProfiles {
  double drUm = 0;
  int nr = 0;
  double bandwidthPerUm = 0;  // highest spatial angular frequency of the intensity (2·k·NA)
  std::vector<double> offsetsUm;
  std::vector<double> intensity;
  // 4-point Lagrange interpolation in r (the profile is even in r); 0 beyond the grid.
  double at(size_t z, double rUm) const;
};

// The pupil function P(ρ, offset) = exp(i·k·(α(ρ) + offset·β(ρ))) of born-wolf or gibson-lanni; α may be
// complex (an evanescent sample term decays). Offsets are the nominal focal depth minus the emitter depth.
struct PupilModel {
  double kPerUm = 0, na = 0;
  bool paraxial = false;   // born-wolf
  bool vectorial = false;  // vectorial: the Fresnel transmission factors below
  double ni = 0, ni0 = 0, ns = 0, ng = 0, ng0 = 0, tgUm = 0, tg0Um = 0, ti0Um = 0, depthUm = 0;
  std::complex<double> alpha(double rho) const;  // optical path (µm), independent of the offset
  double beta(double rho) const;                 // optical path per µm of offset
  // ρ in (0, 1] where the integrand has a square-root branch point (α, or the vectorial transmission), or -1
  double branchRho() const;
  // The vectorial model's pupil factors of the Bessel orders 0, 1, 2 (Richards-Wolf through sample, coverslip
  // and immersion; Aguet et al., Opt. Express 17(8), 6829, 2009, eq. 13-15), the aplanatic apodisation
  // 1/sqrt(cos θi) included: with ts, tp the s and p transmissions sample → coverslip → immersion and θs the angle
  // in the sample, (ts + tp cos θs, tp sin θs, ts − tp cos θs) / sqrt(cos θi).
  std::array<std::complex<double>, 3> vectorialFactors(double rho) const;
};
PupilModel pupilModel(const PsfSpec& spec);

// Radial profiles of a born-wolf, gibson-lanni, vectorial or gaussian spec at the given offsets for r in
// [0, rMaxUm]. Vectorial: |A0|² + 2|A1|² + |A2|² with A_m = ∫ J_m(k NA r ρ) P(ρ) f_m(ρ) ρ dρ (freely rotating
// dipoles); scalar: 4|A0|² with f_0 = 1.
RadialProfiles radialProfiles(const PsfSpec& spec, const std::vector<double>& offsetsUm, double rMaxUm,
                              const ScalarPsfOptions& options = {});

// Confocal profile: excitation × (emission convolved with the pinhole disc), per offset.
RadialProfiles confocalProfiles(const PsfSpec& spec, const std::vector<double>& offsetsUm, double rMaxUm,
                                const ScalarPsfOptions& options = {});

// The integral over the whole plane of radialProfiles' intensity (the same units), for a gaussian, born-wolf,
// gibson-lanni or vectorial spec: 2πσ² for the gaussian; by Parseval 8π/(k·NA)² ∫₀¹ |P(ρ)|² ρ dρ for the scalar
// pupil models (the same at every offset; an evanescent sample term makes |P| < 1); for the vectorial one
// 2π/(k·NA)² ∫₀¹ |P|² (|f0|² + 2|f1|² + |f2|²) ρ dρ (Hankel transforms of every order keep the L2 norm).
double planeEnergy(const PsfSpec& spec);

// Averages the profiles over each voxel's lateral area onto a grid (the profile's offsets are the grid's
// slices); not normalised.
Psf psfFromProfiles(const RadialProfiles& profiles, int nx, int ny, double dxUm, double dyUm, double dzUm,
                    const ScalarPsfOptions& options = {});

// A born-wolf, gibson-lanni or confocal PSF on the spec's grid, normalised as the spec says.
Psf makeScalarPsf(const PsfSpec& spec, const ScalarPsfOptions& options = {});

}  // namespace fluorosim
