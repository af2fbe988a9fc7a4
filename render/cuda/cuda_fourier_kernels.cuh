#pragma once
// Device kernels of fourier and fourier-paper (docs/cuda.md): fixed-point deposits, the edge-strip
// correction, PSF padding, the spectral multiply-accumulate and the crop. Included by
// cuda_fourier.cu only: the kernels are defined here, once per program.
#include <cufft.h>

#include "render/cuda/cuda_kernels.cuh"

namespace fluorosim {
namespace cuda {

// One deposit launch of the Fourier engines: fluorophores [begin, end) into fixed-point slabs.
struct DepositArgs {
  FluoView f;
  long long begin, end;
  double pc0x, pc0y, invDx, invDy, cx, cy;  // PSF (possibly resampled) lateral grid
  double wFocal, invDz;                     // fourier: w = wFocal - z * invDz
  int nz;
  int exactAxial;  // single focal plane: fluorophores with w outside [0, nz - 1] contribute nothing
  int paper;       // nearest pixel, quarter-step slabs floor(4 w)
  int pnx, pny;    // PSF lateral size: deposit index = pixel index + (pnx - 1)
  int lx, ly;      // valid deposit extent (width + pnx - 1, height + pny - 1)
  int gridNx;      // row stride of a slab (the FFT width)
  size_t slabCells;
  int sigmaMin, mapLen;
  const int* map;  // slab index sigma - sigmaMin -> batch slot in this group, -1: not in it
  long long* grid;
  double scale;  // fixed point: value * scale
};

__device__ __forceinline__ void depositCell(const DepositArgs& a, int slot, int qx, int qy, double v) {
  if (qx < 0 || qy < 0 || qx >= a.lx || qy >= a.ly || v == 0.0) return;
  long long fixed = __double2ll_rn(v * a.scale);
  atomicAdd(
      reinterpret_cast<unsigned long long*>(a.grid + slot * a.slabCells + static_cast<size_t>(qy) * a.gridNx + qx),
      static_cast<unsigned long long>(fixed));
}

// Integer (fixed-point) atomics are associative: the deposit is the same whatever the launch order
// or chunking, so the Fourier engines are deterministic.
__global__ void depositKernel(DepositArgs a) {
  long long n = a.begin + blockIdx.x * static_cast<long long>(blockDim.x) + threadIdx.x;
  if (n >= a.end) return;
  double x = a.f.x[n], y = a.f.y[n], z = a.f.z[n], b = a.f.b[n];
  double ax = (x - a.pc0x) * a.invDx - a.cx, ay = (y - a.pc0y) * a.invDy - a.cy;
  double w = a.wFocal - z * a.invDz;
  if (a.paper) {  // as fourier-paper/cpu: quarter-step slab floor(4 w) of the valid axial range
    if (!(w >= 0.0 && w <= a.nz - 1)) return;
    int sigma = static_cast<int>(floor(4 * w)) - a.sigmaMin;
    if (sigma < 0 || sigma >= a.mapLen) return;
    int slot = a.map[sigma];
    if (slot < 0) return;
    depositCell(a, slot, static_cast<int>(floor(ax + 0.5)) + a.pnx - 1, static_cast<int>(floor(ay + 0.5)) + a.pny - 1,
                b);
    return;
  }
  if (a.exactAxial && !(w >= 0.0 && w <= a.nz - 1)) return;
  double kf = floor(w), tz = w - kf;
  int k0 = static_cast<int>(kf);
  double mx = floor(ax), my = floor(ay), txw = ax - mx, tyw = ay - my;
  int qx = static_cast<int>(mx) + a.pnx - 1, qy = static_cast<int>(my) + a.pny - 1;
  for (int dk = 0; dk < 2; ++dk) {
    double wz = dk ? tz : 1.0 - tz;
    if (wz == 0.0) continue;
    int sigma = k0 + dk - a.sigmaMin;
    if (sigma < 0 || sigma >= a.mapLen) continue;
    int slot = a.map[sigma];
    if (slot < 0) continue;
    double bw = b * wz;
    depositCell(a, slot, qx, qy, bw * (1 - txw) * (1 - tyw));
    depositCell(a, slot, qx + 1, qy, bw * txw * (1 - tyw));
    depositCell(a, slot, qx, qy + 1, bw * (1 - txw) * tyw);
    depositCell(a, slot, qx + 1, qy + 1, bw * txw * tyw);
  }
}

// Bilinear value of plane data (nx x ny) extended by zeros, at (u, v).
__device__ __forceinline__ double bilinearZeroExtended(const float* plane, int nx, int ny, double u, double v) {
  double fu = floor(u), fv = floor(v);
  int i0 = static_cast<int>(fu), j0 = static_cast<int>(fv);
  double wx = u - fu, wy = v - fv, sum = 0;
  for (int dj = 0; dj < 2; ++dj)
    for (int di = 0; di < 2; ++di) {
      int i = i0 + di, j = j0 + dj;
      if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
      sum += (di ? wx : 1 - wx) * (dj ? wy : 1 - wy) * plane[static_cast<size_t>(j) * nx + i];
    }
  return sum;
}

// Edge strips of the Fourier engines for a PSF whose outer lateral ring is non-zero: the zero-padded
// convolution interpolates towards zero over one voxel beyond the grid where the convention has a
// step to zero. Per fluorophore, subtract that spurious value from the one-pixel ring around its
// footprint (fixed point, so the result stays deterministic). Axial weights as the reference's.
struct EdgeArgs {
  FluoView f;
  long long begin, end;
  const float* psf;
  int nx, ny, nz;
  double pc0x, pc0y, invDx, invDy, cx, cy, wFocal, invDz;
  int width, height;
  long long* corr;  // width * height
  double scale;
};

__device__ __forceinline__ void edgeCell(const EdgeArgs& a, int i, int j, double ax, double ay, int k0, int k1,
                                         double bz0, double bz1) {
  if (i < 0 || j < 0 || i >= a.width || j >= a.height) return;
  double u = i - ax, v = j - ay;
  size_t plane = static_cast<size_t>(a.nx) * a.ny;
  double val = bz0 * bilinearZeroExtended(a.psf + k0 * plane, a.nx, a.ny, u, v);
  if (bz1 != 0.0) val += bz1 * bilinearZeroExtended(a.psf + k1 * plane, a.nx, a.ny, u, v);
  if (val == 0.0) return;
  atomicAdd(reinterpret_cast<unsigned long long*>(a.corr + static_cast<size_t>(j) * a.width + i),
            static_cast<unsigned long long>(-__double2ll_rn(val * a.scale)));
}

__global__ void edgeCorrection(EdgeArgs a) {
  long long n = a.begin + blockIdx.x * static_cast<long long>(blockDim.x) + threadIdx.x;
  if (n >= a.end) return;
  double w = a.wFocal - a.f.z[n] * a.invDz;
  if (!(w >= 0.0 && w <= a.nz - 1)) return;
  int k0 = static_cast<int>(floor(w));
  double tz = w - k0;
  if (k0 >= a.nz - 1) {
    k0 = a.nz - 1;
    tz = 0;
  }
  int k1 = min(k0 + 1, a.nz - 1);
  double b = a.f.b[n], bz0 = b * (1 - tz), bz1 = b * tz;
  // Pixel i looks up u = i - ax; the ring is u in (-1, 0) and (nx - 1, nx), likewise v.
  double ax = (a.f.x[n] - a.pc0x) * a.invDx - a.cx, ay = (a.f.y[n] - a.pc0y) * a.invDy - a.cy;
  int iL = static_cast<int>(ceil(ax)) - 1, iR = static_cast<int>(floor(ax)) + a.nx;
  int jB = static_cast<int>(ceil(ay)) - 1, jT = static_cast<int>(floor(ay)) + a.ny;
  if (iR < 0 || iL >= a.width || jT < 0 || jB >= a.height) return;
  for (int j = max(jB, 0); j <= min(jT, a.height - 1); ++j) {
    edgeCell(a, iL, j, ax, ay, k0, k1, bz0, bz1);
    edgeCell(a, iR, j, ax, ay, k0, k1, bz0, bz1);
  }
  for (int i = max(iL + 1, 0); i <= min(iR - 1, a.width - 1); ++i) {
    edgeCell(a, i, jB, ax, ay, k0, k1, bz0, bz1);
    edgeCell(a, i, jT, ax, ay, k0, k1, bz0, bz1);
  }
}

// image += correction (fixed point); clears the correction.
__global__ void addCorrection(float* image, long long* corr, size_t n, double invScale) {
  size_t k = blockIdx.x * static_cast<size_t>(blockDim.x) + threadIdx.x;
  if (k >= n) return;
  long long v = corr[k];
  if (v) {
    image[k] = static_cast<float>(image[k] + static_cast<double>(v) * invScale);
    corr[k] = 0;
  }
}

// Fixed point back to float for the R2C input; clears the grid for the next deposit.
__global__ void fixedToFloat(long long* grid, float* real, size_t n, double invScale) {
  size_t k = blockIdx.x * static_cast<size_t>(blockDim.x) + threadIdx.x;
  if (k >= n) return;
  long long v = grid[k];
  real[k] = static_cast<float>(static_cast<double>(v) * invScale);
  if (v) grid[k] = 0;
}

// Zero-padded PSF planes [k0, k0 + count) into the R2C input, scaled by 1 / (Nx * Ny) so the C2R
// needs no normalisation.
__global__ void padPsfPlanes(const float* psf, int pnx, int pny, int k0, int count, int gnx, int gny, float* real,
                             float scale) {
  size_t cells = static_cast<size_t>(gnx) * gny;
  size_t k = blockIdx.x * static_cast<size_t>(blockDim.x) + threadIdx.x;
  if (k >= cells * count) return;
  int slot = static_cast<int>(k / cells);
  size_t r = k % cells;
  int j = static_cast<int>(r / gnx), i = static_cast<int>(r % gnx);
  float v = 0;
  if (i < pnx && j < pny) v = psf[(static_cast<size_t>(k0 + slot) * pny + j) * pnx + i] * scale;
  real[k] = v;
}

// The fused multiply-accumulate over slabs in frequency space: acc (+)= sum_b D_b * (c0 S_k0 + c1 S_k1),
// taps[b] = (k0, k1, bits of c0, bits of c1), k < 0: no tap (fourier uses one tap, fourier-paper two).
__global__ void multiplyAccumulate(const cufftComplex* d, int slots, const int4* taps, const cufftComplex* spectra,
                                   size_t bins, cufftComplex* acc, int accumulate) {
  size_t k = blockIdx.x * static_cast<size_t>(blockDim.x) + threadIdx.x;
  if (k >= bins) return;
  float re = 0, im = 0;
  if (accumulate) {
    re = acc[k].x;
    im = acc[k].y;
  }
  for (int b = 0; b < slots; ++b) {
    int4 t = taps[b];
    if (t.x < 0 && t.y < 0) continue;
    float sr = 0, si = 0;
    if (t.x >= 0) {
      cufftComplex s = spectra[static_cast<size_t>(t.x) * bins + k];
      float c = __int_as_float(t.z);
      sr = c * s.x;
      si = c * s.y;
    }
    if (t.y >= 0) {
      cufftComplex s = spectra[static_cast<size_t>(t.y) * bins + k];
      float c = __int_as_float(t.w);
      sr += c * s.x;
      si += c * s.y;
    }
    cufftComplex x = d[b * bins + k];
    re += x.x * sr - x.y * si;
    im += x.x * si + x.y * sr;
  }
  acc[k].x = re;
  acc[k].y = im;
}

// The visible window of the linear convolution: image (i, j) = full (i + pnx - 1, j + pny - 1).
__global__ void cropImage(const float* full, int gnx, int pnx, int pny, int width, int height, float* out) {
  int i = blockIdx.x * blockDim.x + threadIdx.x, j = blockIdx.y * blockDim.y + threadIdx.y;
  if (i >= width || j >= height) return;
  out[static_cast<size_t>(j) * width + i] = full[static_cast<size_t>(j + pny - 1) * gnx + i + pnx - 1];
}

}  // namespace cuda
}  // namespace fluorosim
