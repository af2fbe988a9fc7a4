#pragma once
// Device code of the pixel-integrated CUDA engines shared by their kernels (docs/cuda.md): the field's axial
// grid and its 6-point Lagrange weights, and fourier's spreading of emitters onto the slabs (global atomics, or
// a block's shared copy for small grids). Included by cuda_pixel.cu only: defined here once per program.
#include <cuda_runtime.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "render/cuda/cuda_kernels.cuh"
#include "render/psf/interp.h"
#include "render/psf/psf_field.h"

namespace fluorosim {
namespace cuda {
namespace {

// The field's offset grid, as PsfField::axialWeights reads it.
struct AxialGrid {
  double w0, dz, minW, maxW;
  int offsets;
};

AxialGrid axialGrid(const PsfField& f) {
  return {f.w0Um(), f.dzUm(), f.minOffsetUm(), f.maxOffsetUm(), f.offsets()};
}

__device__ bool axialWeightsDev(const AxialGrid& A, double w, int& k0, double a[6]) {
  if (!(w >= A.minW && w <= A.maxW)) return false;
  double u = (w - A.w0) / A.dz, fl = floor(u);
  k0 = static_cast<int>(fl) - 2;
  lagrange6(u - fl, a);
  return k0 >= 0 && k0 + 5 < A.offsets;
}

struct SpreadArgs {
  FluoView f;
  long long n;
  AxialGrid axial;
  double zf;
  const float* nodeScale;  // separable fields: node k's scale; else null
  int shapeNode;
  int lo, hi;  // the nodes of this group of slabs: slab k - lo
  int Nx, Ny, w;
  double x0, y0, invH;
  float beta;
  double wx0, wx1, wy0, wy1, reachH;  // the output window and the reach of H
  float* slabs;                        // [slab][Ny][Nx]
};

// Emitter n's ES-kernel taps, added to slabs ([slab][Ny][Nx], global or a block's shared copy).
__device__ __forceinline__ void spreadOne(const SpreadArgs& a, long long n, float* slabs) {
  const double x = a.f.x[n], y = a.f.y[n];
  const double dx = fmax(0.0, fmax(a.wx0 - x, x - a.wx1)), dy = fmax(0.0, fmax(a.wy0 - y, y - a.wy1));
  if (dx * dx + dy * dy > a.reachH * a.reachH) return;
  double ad[6];
  int k0;
  if (!axialWeightsDev(a.axial, a.zf - static_cast<double>(a.f.z[n]), k0, ad)) return;
  float wz[6];
  int kz[6], nz = 0;
  if (a.nodeScale) {
    double s = 0;
    for (int j = 0; j < 6; ++j) s += ad[j] * a.nodeScale[k0 + j];
    if (a.shapeNode < a.lo || a.shapeNode > a.hi) return;
    wz[0] = static_cast<float>(s), kz[0] = a.shapeNode - a.lo, nz = 1;
  } else {
    for (int j = 0; j < 6; ++j)
      if (ad[j] != 0 && k0 + j >= a.lo && k0 + j <= a.hi) wz[nz] = static_cast<float>(ad[j]), kz[nz++] = k0 + j - a.lo;
    if (nz == 0) return;
  }
  const double X = (x - a.x0) * a.invH, Y = (y - a.y0) * a.invH, half = 0.5 * a.w;
  const int tx = static_cast<int>(ceil(X - half)), ty = static_cast<int>(ceil(Y - half));
  float wx[16], wy[16];
  for (int q = 0; q < a.w; ++q) {
    float t = static_cast<float>((tx + q - X) / half), s = 1 - t * t;
    wx[q] = s > 0 ? expf(a.beta * (sqrtf(s) - 1)) : 0.0f;
    t = static_cast<float>((ty + q - Y) / half), s = 1 - t * t;
    wy[q] = s > 0 ? expf(a.beta * (sqrtf(s) - 1)) : 0.0f;
  }
  const float b = a.f.b[n];
  const size_t cells = static_cast<size_t>(a.Nx) * a.Ny;
  for (int z = 0; z < nz; ++z) {
    float* slab = slabs + kz[z] * cells;
    const float bz = b * wz[z];
    for (int r = 0; r < a.w; ++r) {
      float* row = slab + static_cast<size_t>(ty + r) * a.Nx + tx;
      const float by = bz * wy[r];
      for (int c = 0; c < a.w; ++c) atomicAdd(row + c, by * wx[c]);
    }
  }
}

// One thread per emitter, atomics on the global slabs (any grid size).
__global__ void spreadKernel(SpreadArgs a) {
  long long n = blockIdx.x * static_cast<long long>(blockDim.x) + threadIdx.x;
  if (n < a.n) spreadOne(a, n, a.slabs);
}

// Small grids (the slabs fit in shared memory): each block spreads a share of the emitters onto its own copy of
// the slabs in shared memory, then adds the copy to the global slabs once. Many emitters on few cells otherwise
// queue on the same global addresses (the Table 1 sphere: 800k emitters x 36 taps on 120 x 120 cells).
__global__ void spreadSharedKernel(SpreadArgs a) {
  extern __shared__ float grid[];
  const size_t total = static_cast<size_t>(a.hi - a.lo + 1) * a.Nx * a.Ny;
  for (size_t i = threadIdx.x; i < total; i += blockDim.x) grid[i] = 0;
  __syncthreads();
  const long long stride = static_cast<long long>(gridDim.x) * blockDim.x;
  for (long long n = blockIdx.x * static_cast<long long>(blockDim.x) + threadIdx.x; n < a.n; n += stride)
    spreadOne(a, n, grid);
  __syncthreads();
  for (size_t i = threadIdx.x; i < total; i += blockDim.x)
    if (grid[i] != 0) atomicAdd(a.slabs + i, grid[i]);
}

// The shared memory spreadSharedKernel may use per block: the device's opt-in maximum, at most 96 KB (two blocks
// per SM on the cards we target); 0 when the device cannot say.
size_t sharedSpreadLimit() {
  static const size_t limit = [] {
    // FLUOROSIM_CUDA_SPREAD=global: always the global atomics (for benchmarks comparing the two).
    if (const char* e = std::getenv("FLUOROSIM_CUDA_SPREAD"); e && std::string(e) == "global") return size_t(0);
    int dev = 0, optin = 0;
    if (cudaGetDevice(&dev) != cudaSuccess ||
        cudaDeviceGetAttribute(&optin, cudaDevAttrMaxSharedMemoryPerBlockOptin, dev) != cudaSuccess)
      return size_t(0);
    const size_t l = std::min<size_t>(static_cast<size_t>(optin), 96 * 1024);
    if (cudaFuncSetAttribute(spreadSharedKernel, cudaFuncAttributeMaxDynamicSharedMemorySize, static_cast<int>(l)) !=
        cudaSuccess)
      return size_t(48 * 1024);
    return l;
  }();
  return limit;
}

}  // namespace
}  // namespace cuda
}  // namespace fluorosim
