#pragma once
// The type-1 non-uniform FFT of the fourier engines under the pixel-integrated model (docs/accuracy.md,
// "fourier, pixel-integrated"), the part every backend shares: the oversampled grid a render spreads its
// emitters onto, the "exponential of semicircle" spreading kernel and its transform, and the real factors
// that turn the DFT of the PSF sampled on the grid into the multiplier Ĥ/φ̂. The CPU engine
// (render/cpu/fourier_pixel.cpp) and the CUDA engine (render/cuda/cuda_pixel.cu) run the same plan.
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "render/engine/engine.h"
#include "render/psf/psf_field.h"

namespace fluorosim {

// Smallest 2^a 3^b 5^c 7^d >= n (the sizes FFTW and cuFFT transform fastest).
int fastSize(int n);

// φ(t) = exp(β(sqrt(1 − t²) − 1)) on [−1, 1], w taps wide, for a tolerance of 1e-6 at oversampling σ
// (FINUFFT's rule).
struct SpreadKernel {
  int w = 8;           // taps
  double beta = 0;     // ES shape
  double alphaUm = 0;  // half-width (µm) = w·h/2
  std::vector<float> table;  // φ at t = -1 + 2i/kTable (linear interpolation: relative error ~1e-8)
  static constexpr int kTable = 8192;

  SpreadKernel(double sigma, double hUm);
  double exact(double t) const;
  double operator()(double t) const;
  // The w tap weights of a point whose first tap lies s ∈ [0, 1) grid steps right of its kernel's left edge:
  // out[q] = φ(2(s + q)/w − 1): the inner taps by a degree-kDegree polynomial each (Chebyshev-fitted at
  // construction, Horner here: FINUFFT's evaluation; within 1e-8 of φ, checked when made), the two outer taps
  // (which reach the kernel's branch points at t = ±1) by the table.
  void taps(double s, float* out) const;
  double polyTap(int q, double s) const;  // inner tap q's polynomial, in double
  static constexpr int kDegree = 13;
  std::vector<double> poly;          // [q][d]: coefficients in (s − 0.5)
  std::vector<double> polyByDegree;  // [d][q], 16 taps a row (zeros beyond w − 1): taps' vectorised Horner
  // φ̂(f) = α ∫_{-1}^{1} φ(t) cos(2π f α t) dt, by Gauss-Legendre nodes gx, gw on [-1, 1].
  double ft(double fPerUm, const std::vector<double>& gx, const std::vector<double>& gw) const;
};

// The grid of one render: pitch h = pixel/m, m the smallest integer giving oversampling σ >= 2 of the
// PSF's band; it spans the output pixels that emitters reach (i0..i1, j0..j1) plus `pad` points each side
// (the reach of H and the kernel), so the periodic sum never wraps. Output pixel (i, j) is grid point
// (pad + m(i − i0), pad + m(j − j0)).
struct NufftGrid {
  int m = 1, Nx = 0, Ny = 0, pad = 0;
  int i0 = 0, i1 = -1, j0 = 0, j1 = -1;
  double hUm = 0, x0Um = 0, y0Um = 0;  // grid point (0, 0)
  double sigma = 0;                    // oversampling of the PSF's band
  double reachHUm = 0;                 // reach of H: the field's plus half a pixel diagonal
  std::array<double, 4> windowUm{};    // centres of the output pixels' corners: x0, x1, y0, y1
  bool empty() const { return i1 < i0 || j1 < j0; }
};

// The fluorophores' lateral bounding box (µm); count 0: none.
struct EmitterBox {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  size_t count = 0;
};

// The grid for a request's fluorophores and field; empty() when no fluorophore reaches the image. Throws
// Error (naming engine) when it would exceed 4e8 points. box: the fluorophores' box when the caller has it
// (a GPU engine keeps its specimens' bounds; scanning 800k fluorophores on the host costs about a millisecond
// inside its render); otherwise computed from rq.fluorophores.
NufftGrid planNufftGrid(const RenderRequest& rq, const std::string& engine, const EmitterBox* box = nullptr);

// The kernel of a grid (its taps follow the grid's σ).
inline SpreadKernel spreadKernelFor(const NufftGrid& G) { return SpreadKernel(G.sigma, G.hUm); }

// The real per-axis factors of the multiplier on an axis of n grid points, of which the first `count`
// frequencies are kept (count = n/2 + 1 on the R2C axis): box(f)/φ̂(f), box(f) = p·sinc(π f p).
std::vector<double> nufftAxisFactors(int n, int count, const NufftGrid& G, const SpreadKernel& K, double pixelUm);

// Frequencies above kNufftBandCut × the field's band are zero in the multiplier.
constexpr double kNufftBandCut = 1.25;

}  // namespace fluorosim
