#pragma once
// What the device kernels of the CUDA engines share (docs/cuda.md): the views and launch arguments the
// host fills in, the exact index rounding, Kahan updates and software trilinear. The kernels
// themselves: cuda_pair_kernels.cuh (gather, splat), cuda_fourier_kernels.cuh (fourier engines).
// Index conventions of docs/conventions.md: a pixel at PSF fractional index
// u = (pixel centre - x)/dx + cx, trilinear, zero outside [0, n-1].
#include <cuda_runtime.h>
#include <cufft.h>

#include <cstdint>

namespace fluorosim {
namespace cuda {

// Fluorophores per shared-memory batch. Gather and splat sum one batch in float, then add the batch
// into a Kahan-compensated accumulator kept in global memory between launches, so chunked launches
// (multiples of kBatch) give bit-identical results whatever the chunk size.
constexpr int kBatch = 256;

struct PsfView {
  const float* data;  // [(k * ny + j) * nx + i]
  int nx, ny, nz;
};

struct FluoView {
  const float *x, *y, *z, *b;  // µm, µm, µm, brightness
};

// One gather/splat launch over the pixel rectangle. A specimen's fluorophores [begin, end) are cut
// into slices of sliceLen (blockIdx.z), each with its own Kahan partial per pixel (partSum/partComp,
// [slice][rect pixel]), so small rectangles still fill the GPU. A launch covers, in every slice, the
// fluorophores [offset, offset + len) of that slice; the partials persist between launches, so the
// result does not depend on how the work is cut into launches.
struct PairArgs {
  FluoView f;
  long long begin, end, sliceLen, offset, len;
  PsfView psf;
  cudaTextureObject_t tex;  // hardware-trilinear variant only
  double pc0x, pc0y;        // centre of pixel (0, 0), µm
  double originX, originY;  // the image's corner, µm
  double pixUm, invDx, invDy, cx, cy;
  double dx, dy;         // PSF voxel (µm), for lookups rounded as reference's
  double wFocal, invDz;  // axial fractional index w = wFocal - z * invDz
  float rx, ry;          // pixel size in PSF voxels (x, y)
  int rectX0, rectY0, rectW, rectH;
  int width;                  // image row stride
  float *partSum, *partComp;  // Kahan partials, [slice][rectH * rectW]
};

// The fluorophores of this block's slice in this launch; false when there are none.
__device__ __forceinline__ bool sliceRange(const PairArgs& a, long long& b, long long& e) {
  long long s0 = a.begin + blockIdx.z * a.sliceLen;
  b = s0 + a.offset;
  e = min(min(s0 + a.sliceLen, s0 + a.offset + a.len), a.end);
  return b < e;
}

// The PSF index u = (pixel centre i - pos) / d + c of pixel i, rounded exactly as reference/cpu
// computes it (double, no fused multiply-add), so inside/outside decisions at the grid's border agree.
__host__ __device__ __forceinline__ double lookupIndex(double origin, double pix, int i, double pos, double d,
                                                       double c) {
#ifdef __CUDA_ARCH__
  return __dadd_rn(__ddiv_rn(__dsub_rn(__dadd_rn(origin, __dmul_rn(i + 0.5, pix)), pos), d), c);
#else
  double pc = origin + (i + 0.5) * pix;
  return (pc - pos) / d + c;
#endif
}

// Pixels first..last (absolute indices) whose lookupIndex lies in [0, n - 1]; first > last if none.
__host__ __device__ inline void exactSpan(double origin, double pix, double pos, double d, double c, int n, int& first,
                                          int& last) {
  auto clampIndex = [](double v) { return static_cast<int>(fmin(fmax(v, -1e9), 1e9)); };
  int a = clampIndex(ceil((pos - c * d - origin) / pix - 0.5));
  int b = clampIndex(floor((pos + (n - 1 - c) * d - origin) / pix - 0.5));
  for (int it = 0; it < 8 && lookupIndex(origin, pix, a, pos, d, c) < 0.0; ++it) ++a;
  for (int it = 0; it < 8 && lookupIndex(origin, pix, a - 1, pos, d, c) >= 0.0; ++it) --a;
  for (int it = 0; it < 8 && lookupIndex(origin, pix, b, pos, d, c) > n - 1; ++it) --b;
  for (int it = 0; it < 8 && lookupIndex(origin, pix, b + 1, pos, d, c) <= n - 1; ++it) ++b;
  first = a;
  last = b;
}

__device__ __forceinline__ void kahanAdd(float& s, float& c, float v) {
  float y = v - c;
  float t = s + y;
  c = (t - s) - y;
  s = t;
}

// Trilinear value at (u, v) inside [0, n-1] between planes k0 and k1 (offsets in floats) blended
// with tz. The device PSF is padded with nx + 1 zeros, so the +1 neighbours may be read at the
// last row or column (their weight is then exactly 0) without a clamp.
__device__ __forceinline__ float trilinearSoftware(const PsfView& p, float u, float v, int k0off, int k1off, float tz) {
  int i0 = static_cast<int>(u), j0 = static_cast<int>(v);
  float wx = u - i0, wy = v - j0;
  const float* a = p.data + (k0off + j0 * p.nx + i0);
  const float* b = a + (k1off - k0off);
  const float* a1 = a + p.nx;
  const float* b1 = b + p.nx;
  float a00 = __ldg(a), a01 = __ldg(a + 1), a10 = __ldg(a1), a11 = __ldg(a1 + 1);
  float b00 = __ldg(b), b01 = __ldg(b + 1), b10 = __ldg(b1), b11 = __ldg(b1 + 1);
  float a0 = a00 + wx * (a01 - a00), a1v = a10 + wx * (a11 - a10);
  float b0 = b00 + wx * (b01 - b00), b1v = b10 + wx * (b11 - b10);
  float la = a0 + wy * (a1v - a0), lb = b0 + wy * (b1v - b0);
  return la + tz * (lb - la);
}

}  // namespace cuda
}  // namespace fluorosim
