#pragma once
// The pixel-integrated PSF H(u, v, w) = ∫∫_pixel I(u + s, v + t, w) ds dt of a continuous PSF (psf_field.h),
// tabulated for the direct engines (gather, splat) of the pixel-integrated model (docs/accuracy.md).
//
// Laterally at pitch h = pixel / m, m the smallest integer with h <= (1 / (2 · band)) / 5.6 (the intensity's
// Nyquist step over 5.6: 16.6 nm for NA 1.4 at 520 nm), one quadrant (H is even in u and in v), values by
// the field's Gauss-Legendre pixel rule; axially at the field's own nodes. A lookup interpolates 6-point
// Lagrange in u and v (error below 1e-5 relative L2 at that pitch, measured in docs/accuracy.md) and
// 6-point Lagrange in w with the field's weights, which is the field's own axial interpolation: exact.
// Nodes are tabulated when first used (thread-safe).
//
// A measured field (PsfField::radial() false) has no symmetry: its table holds whole planes (side
// quadrantSize(), centre in the middle) at the field's own pitch (voxel / 6), each the field's plane integrated
// over the pixel by FFT (PsfField::pixelPlane); full() is then true.
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "render/psf/psf_field.h"

namespace fluorosim {

class PixelTable {
 public:
  PixelTable(std::shared_ptr<const PsfField> field, double pixelUm, int threads = 0);

  // Makes nodes k0 .. k0 + count - 1 ready (before lookups from several threads).
  void prepare(int k0, int count);
  // H at lateral offset (u, v) (µm) from the emitter, with the axial weights of PsfField::axialWeights;
  // nodes k0 .. k0 + 5 must be prepared. 0 beyond the reach.
  double value(double uUm, double vUm, int k0, const double a[6]) const;

  double reachUm() const { return reachUm_; }  // of H: the field's reach plus half a pixel's diagonal
  // Samples per quadrant axis, and node k's quadrant ([j * size + i] = H(i·h, j·h); prepared nodes only).
  int quadrantSize() const { return nq_; }
  const std::vector<float>& node(int k) const { return nodes_[k]; }
  int refinement() const { return m_; }
  bool full() const { return full_; }
  double pitchUm() const { return hUm_; }
  const PsfField& field() const { return *field_; }

 private:
  std::shared_ptr<const PsfField> field_;
  double pixelUm_, hUm_, reachUm_;
  int m_, nq_, threads_;
  bool full_ = false;
  std::vector<std::vector<float>> nodes_;  // per field node: nq x nq quadrant, [j * nq + i] = H(i·h, j·h)
  std::mutex mutex_;
};

// The table of a field and pixel size, shared by the direct engines of every backend: the last two (field
// content, pixel) pairs are kept, each table with its own copy of the field (the key is the field's content,
// so a later request may bring another, equal field object after the first one is gone).
std::shared_ptr<PixelTable> pixelTableFor(const PsfField& field, double pixelUm, int threads = 0);

}  // namespace fluorosim
