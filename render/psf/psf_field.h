#pragma once
// The continuous PSF of a generated model (docs/conventions.md, "The image model"): the intensity
// I(r, w) per µm² at lateral distance r from the emitter and axial offset w = focal-plane z minus
// emitter z, normalised so that every plane integrates to 1 over the whole plane (the model's own
// energy, not a grid's). It is the one evaluator of the pixel-integrated image model: `reference`
// integrates it over each pixel, the fast engines tabulate it; nothing in it depends on a pixel size.
//
// What it is made of, and what each part costs in accuracy (docs/accuracy.md measures them):
// - radial profiles of the model (psf_scalar.h) at axial offsets w0 + k·dz, dz = the intensity's
//   axial Nyquist step / 5.5, interpolated between offsets by 6-point Lagrange and in r by 4-point;
// - a reach R: the model beyond R is dropped, with a cos² taper over the last 15% of R (so the cut
//   adds no sharp edge). R = 14 λ/NA in focus (7σ for the Gaussian model) plus the geometric spread
//   of defocus |w|·NA/sqrt(ni² − NA²), capped by what the image can see.
#include <complex>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/psf/interp.h"
#include "render/psf/psf.h"
#include "render/psf/psf_model.h"
#include "render/psf/psf_scalar.h"

namespace fluorosim {

// A Gauss-Legendre rule over a square pixel: offsets from the pixel centre (µm) per axis and weights that
// include the Jacobian (so the rule integrates over the pixel's area).
struct PixelRule {
  double pixelUm = 0;
  std::vector<double> x, w;
};

class PsfField {
 public:
  // The field of a generated spec (not Measured) for axial offsets in [wMinUm, wMaxUm] (a margin of
  // interpolation nodes is added) and lateral reach at most maxReachUm (<= 0: no cap).
  static std::shared_ptr<const PsfField> make(const PsfSpec& spec, double wMinUm, double wMaxUm, double maxReachUm,
                                              int threads = 0);

  // The field of a measured stack (docs/psf.md, "Measured PSFs under the pixel-integrated model"): each slice is
  // reconstructed band-limited from its samples (its DFT, zero-padded to twice the stack; for area samples
  // divided by the voxel's box; cut to the disc of the sampling's Nyquist frequency), tabulated on a square grid
  // of pitch voxel/6 over the stack's window plus 4 voxels, zero beyond; slices at offsets (k − cz)·dz,
  // 6-point Lagrange between them. Square voxels only (Error otherwise), at least 6 slices.
  static std::shared_ptr<const PsfField> fromMeasured(const Psf& stack, PsfSpec::Samples samples, int threads = 0);
  // Why fromMeasured refuses a stack ("" when it does not).
  static std::string measuredProblem(const Psf& stack);

  // False for a measured field: its planes are tables (planeSize x planeSize at planePitchUm, centre in the
  // middle), not radial profiles; rows are then planes, and rowAt must not be used (rowAtXY serves both).
  bool radial() const { return radial_; }
  int planeSize() const { return tn_; }
  double planePitchUm() const { return tableH_; }
  // Measured fields: slice k's pixel-integrated PSF H(u, v) = ∫∫_pixel I, tabulated like the planes, from
  // the slice's spectrum times the pixel's box (pixelUm <= 0: the point PSF I itself).
  void pixelPlane(int k, double pixelUm, std::vector<float>& out) const;

  // Intensity per µm² (every plane integrates to 1); 0 beyond the reach or the offset range. Radial fields.
  double at(double rUm, double wUm) const;
  // The radial profile at one offset (the 6-point Lagrange in w done once): row[m] = I(m·drUm, w),
  // zero outside the offset range. rowAt interpolates it in r as at() does.
  void row(double wUm, std::vector<double>& out) const;
  double rowAt(const std::vector<double>& row, double rUm) const;
  // A row's value at lateral offset (x, y): rowAt(hypot) for radial fields; 6 x 6 Lagrange in a measured plane.
  double rowAtXY(const std::vector<double>& row, double xUm, double yUm) const;
  // The profile of offset node k (0 <= k < offsets()), for engines that tabulate per node.
  void nodeRow(int k, std::vector<double>& out) const;

  // The integral of a row's intensity over the square pixel centred at (u, v) from the emitter, by the
  // tensor Gauss-Legendre rule of pixelRule (the reference's rule).
  double pixelIntegral(const std::vector<double>& row, double uUm, double vUm, const PixelRule& rule) const;
  // The rule for a pixel: n x n nodes, n = ceil(4 + 0.8 · 2π · lateralBand · pixel), 4 to 40.
  PixelRule pixelRule(double pixelUm) const;
  int pixelNodes(double pixelUm) const;

  double reachUm() const { return reachUm_; }
  double drUm() const { return profiles_.drUm; }
  int radii() const { return profiles_.nr; }
  // The offset grid: offsets w0 + k·dz for k in [0, count).
  double w0Um() const { return w0Um_; }
  double dzUm() const { return dzUm_; }
  int offsets() const { return static_cast<int>(profiles_.offsetsUm.size()); }
  // Offsets in [minOffsetUm, maxOffsetUm] are interpolated with all 6 nodes; beyond, the field is 0.
  double minOffsetUm() const { return w0Um_ + 2 * dzUm_; }
  double maxOffsetUm() const { return w0Um_ + (offsets() - 4) * dzUm_; }
  // Highest lateral frequency (cycles/µm) of the intensity: 2·NA/λ (the Gaussian model: where its
  // spectrum falls below 1e-5 of its peak).
  double lateralBandPerUm() const { return lateralBand_; }
  // Highest axial frequency (cycles/µm): (ni − sqrt(ni² − NA²))/λ (paraxial born-wolf NA²/(2·ni·λ)).
  double axialBandPerUm() const { return axialBand_; }
  // The unnormalised in-focus plane energy the profiles were divided by.
  double planeEnergy() const { return energy_; }
  const PsfSpec& spec() const { return spec_; }
  // A fingerprint of the field's content (engines key their caches by it, never by address).
  uint64_t id() const { return id_; }

  // True when every node's profile is one profile times a factor (the Gaussian model: exp(-r²/2σ²)·exp(-w²/2σz²)):
  // engines then need one lateral kernel, that of shapeNode(), scaled by nodeScale(k) = row k / row shapeNode.
  bool separable() const { return separable_; }
  int shapeNode() const { return shapeNode_; }
  double nodeScale(int k) const { return nodeScale_[k]; }

  // 6-point Lagrange nodes k0 .. k0 + 5 and weights for offset w; false outside [min, max]OffsetUm.
  bool axialWeights(double wUm, int& k0, double w[6]) const;

 private:
  PsfSpec spec_;
  RadialProfiles profiles_;  // normalised and tapered
  double w0Um_ = 0, dzUm_ = 0, reachUm_ = 0, lateralBand_ = 0, axialBand_ = 0,
         energy_ = 1;
  uint64_t id_ = 0;
  bool separable_ = false;
  int shapeNode_ = 0;
  std::vector<double> nodeScale_;
  // Measured fields.
  bool radial_ = true;
  int tn_ = 0, tc_ = 0;  // plane side and centre index
  double tableH_ = 0;
  std::vector<float> planes_;  // [k][ty][tx]: the point PSF I of slice k at ((tx − tc)·h, (ty − tc)·h)
  struct Spectrum {
    int mx = 0, my = 0;
    double dx = 0, dy = 0;
    int q = 6;                                   // table pitch = voxel / q
    std::vector<std::complex<double>> values;    // [k][b][a], density per µm², centred, band-limited
  };
  Spectrum spectrum_;
};


// 6 x 6 Lagrange in a square table of odd side n (centre n / 2) at pitch pitchUm, at offset (x, y) from its
// centre; 0 where the taps leave the table (measured planes, PsfField::pixelPlane's tables).
double planeLookup(const float* plane, int n, double pitchUm, double xUm, double yUm);

}  // namespace fluorosim
