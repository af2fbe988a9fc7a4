#pragma once
// Device kernels of gather and splat (docs/cuda.md): the sliced per-pixel gather, the tiled splat,
// and the in-order reduction of their Kahan partials. Included by cuda_gather_splat.cu only: the
// kernels are defined here, once per program.
#include "render/cuda/cuda_kernels.cuh"

namespace fluorosim {
namespace cuda {

// Resident gather blocks per SM the register budget is cut for (Turing holds at most 4 of 256 threads).
#if defined(__CUDA_ARCH__) && __CUDA_ARCH__ >= 800
#define FLUOROSIM_GATHER_MIN_BLOCKS 6
#else
#define FLUOROSIM_GATHER_MIN_BLOCKS 4
#endif

// gather: one thread per pixel of a 16 x 16 tile; fluorophores streamed through shared memory.
template <bool kTexture>
__global__ void __launch_bounds__(256, FLUOROSIM_GATHER_MIN_BLOCKS) gatherKernel(PairArgs a) {
  // One 16-byte and one 8-byte shared load per pair: (hx, hy, tz, b) and the two plane offsets.
  __shared__ float4 sF[kBatch];
  __shared__ int4 sK[kBatch];  // plane offsets k0, k1; tile columns / rows [lo, hi) packed lo | hi << 8
  __shared__ float sW[kBatch];
  const int tx0 = a.rectX0 + blockIdx.x * 16, ty0 = a.rectY0 + blockIdx.y * 16;
  const int i = tx0 + threadIdx.x, j = ty0 + threadIdx.y;
  const bool inside = i < a.rectX0 + a.rectW && j < a.rectY0 + a.rectH;
  const int t = threadIdx.y * 16 + threadIdx.x;
  long long fBegin, fEnd;
  if (!sliceRange(a, fBegin, fEnd)) return;  // uniform over the block
  const size_t part = blockIdx.z * static_cast<size_t>(a.rectW) * a.rectH +
                      static_cast<size_t>(j - a.rectY0) * a.rectW + (i - a.rectX0);
  float s = 0, c = 0;
  if (inside) {
    s = a.partSum[part];
    c = a.partComp[part];
  }
  const float fxo = threadIdx.x * a.rx, fyo = threadIdx.y * a.ry;
  const int lx = threadIdx.x, ly = threadIdx.y;
  const float umax = static_cast<float>(a.psf.nx - 1), vmax = static_cast<float>(a.psf.ny - 1);
  const double tileX = a.pc0x + tx0 * a.pixUm, tileY = a.pc0y + ty0 * a.pixUm;
  const int planeSize = a.psf.nx * a.psf.ny;
  for (long long base = fBegin; base < fEnd; base += kBatch) {
    long long n = base + t;
    float hx = 0, hy = 0, tz = 0, bw = 0, w = 0;
    int k0 = 0, k1 = 0, spanX = 0, spanY = 0;  // empty spans
    if (n < fEnd) {
      double wd = a.wFocal - a.f.z[n] * a.invDz;
      int x0, x1, y0, y1;
      exactSpan(a.originX, a.pixUm, a.f.x[n], a.dx, a.cx, a.psf.nx, x0, x1);
      exactSpan(a.originY, a.pixUm, a.f.y[n], a.dy, a.cy, a.psf.ny, y0, y1);
      x0 = max(x0 - tx0, 0);
      x1 = min(x1 - tx0, 15) + 1;
      y0 = max(y0 - ty0, 0);
      y1 = min(y1 - ty0, 15) + 1;
      if (wd >= 0.0 && wd <= a.psf.nz - 1 && x0 < x1 && y0 < y1) {
        spanX = x0 | (x1 << 8);
        spanY = y0 | (y1 << 8);
        hx = static_cast<float>((tileX - a.f.x[n]) * a.invDx + a.cx);
        hy = static_cast<float>((tileY - a.f.y[n]) * a.invDy + a.cy);
        int kk = static_cast<int>(wd);
        double f = wd - kk;
        if (kk >= a.psf.nz - 1) {
          kk = a.psf.nz - 1;
          f = 0;
        }
        k0 = kk * planeSize;
        k1 = min(kk + 1, a.psf.nz - 1) * planeSize;
        tz = static_cast<float>(f);
        w = static_cast<float>(wd);
        bw = a.f.b[n];
      }
    }
    sF[t] = make_float4(hx, hy, tz, bw);
    sK[t] = make_int4(k0, k1, spanX, spanY);
    sW[t] = w;
    __syncthreads();
    const int m = static_cast<int>(min(static_cast<long long>(kBatch), fEnd - base));
    float acc = 0;
    if (inside) {
      for (int q = 0; q < m; ++q) {
        const int4 kq = sK[q];
        // Inside the PSF grid as reference decides (exactSpan, in double); the float u, v only
        // interpolate, clamped so they never step outside the grid.
        if (lx >= (kq.z & 255) && lx < (kq.z >> 8) && ly >= (kq.w & 255) && ly < (kq.w >> 8)) {
          const float4 fq = sF[q];
          float u = fminf(fmaxf(fq.x + fxo, 0.0f), umax), v = fminf(fmaxf(fq.y + fyo, 0.0f), vmax);
          float val;
          if (kTexture)
            val = tex3D<float>(a.tex, u + 0.5f, v + 0.5f, sW[q] + 0.5f);
          else
            val = trilinearSoftware(a.psf, u, v, kq.x, kq.y, fq.z);
          acc += fq.w * val;
        }
      }
    }
    kahanAdd(s, c, acc);
    __syncthreads();
  }
  if (inside) {
    a.partSum[part] = s;
    a.partComp[part] = c;
  }
}

// splat: the Kahan partials of this thread's 4 pixels (column i, rows j0 + 8 r) of the slice's
// partial image (part0), zero outside the rectangle; and their store.
__device__ __forceinline__ void splatLoadPartials(const PairArgs& a, size_t part0, int i, int j0, int xEnd, int yEnd,
                                                  float (&s)[4], float (&c)[4]) {
  for (int r = 0; r < 4; ++r) {
    int j = j0 + 8 * r;
    bool in = i < xEnd && j < yEnd;
    size_t pix = part0 + static_cast<size_t>(j - a.rectY0) * a.rectW + (i - a.rectX0);
    s[r] = in ? a.partSum[pix] : 0.0f;
    c[r] = in ? a.partComp[pix] : 0.0f;
  }
}

__device__ __forceinline__ void splatStorePartials(const PairArgs& a, size_t part0, int i, int j0, int xEnd, int yEnd,
                                                   const float (&s)[4], const float (&c)[4]) {
  for (int r = 0; r < 4; ++r) {
    int j = j0 + 8 * r;
    if (i < xEnd && j < yEnd) {
      size_t pix = part0 + static_cast<size_t>(j - a.rectY0) * a.rectW + (i - a.rectX0);
      a.partSum[pix] = s[r];
      a.partComp[pix] = c[r];
    }
  }
}

// splat: one block owns a 32 x 32 tile in registers (4 pixels per thread); each fluorophore adds its
// interpolated PSF over its footprint clipped to the tile. With pixels on the PSF grid (kUnit) the
// fractional weights are per-fluorophore constants, precomputed once in shared memory with the
// brightness folded in. No atomics: a tile belongs to one block per launch.
template <bool kUnit>
__global__ void __launch_bounds__(256) splatKernel(PairArgs a) {
  __shared__ float sWx[kBatch], sWy[kBatch], sW0[kBatch], sW1[kBatch];
  __shared__ int sIx[kBatch], sIy[kBatch], sK0[kBatch], sK1[kBatch];
  __shared__ short sLoX[kBatch], sHiX[kBatch], sLoY[kBatch], sHiY[kBatch];
  const int tx0 = a.rectX0 + blockIdx.x * 32, ty0 = a.rectY0 + blockIdx.y * 32;
  const int lx = threadIdx.x & 31, ly = threadIdx.x >> 5;  // 32 x 8 threads, rows ly + 8 r
  const int t = threadIdx.x;
  const int planeSize = a.psf.nx * a.psf.ny;
  const int xEnd = a.rectX0 + a.rectW, yEnd = a.rectY0 + a.rectH;
  long long fBegin, fEnd;
  if (!sliceRange(a, fBegin, fEnd)) return;  // uniform over the block
  const size_t part0 = blockIdx.z * static_cast<size_t>(a.rectW) * a.rectH;
  float s[4], c[4];
  splatLoadPartials(a, part0, tx0 + lx, ty0 + ly, xEnd, yEnd, s, c);
  const double tileX = a.pc0x + tx0 * a.pixUm, tileY = a.pc0y + ty0 * a.pixUm;
  const float umax = static_cast<float>(a.psf.nx - 1), vmax = static_cast<float>(a.psf.ny - 1);
  for (long long base = fBegin; base < fEnd; base += kBatch) {
    long long n = base + t;
    short loX = 1, hiX = 0, loY = 1, hiY = 0;  // empty footprint
    if (n < fEnd) {
      double wd = a.wFocal - a.f.z[n] * a.invDz;
      if (wd >= 0.0 && wd <= a.psf.nz - 1) {
        double hx = (tileX - a.f.x[n]) * a.invDx + a.cx;  // u at the tile's first column
        double hy = (tileY - a.f.y[n]) * a.invDy + a.cy;
        int kk = static_cast<int>(wd);
        double tz = wd - kk;
        if (kk >= a.psf.nz - 1) {
          kk = a.psf.nz - 1;
          tz = 0;
        }
        double b = a.f.b[n];
        sK0[t] = kk * planeSize;
        sK1[t] = (tz > 0 ? kk + 1 : kk) * planeSize;
        sW0[t] = static_cast<float>(b * (1 - tz));
        sW1[t] = static_cast<float>(b * tz);
        // Footprint in tile columns: u = hx + l * rx inside [0, nx - 1].
        double l0 = ceil(-hx / a.rx), l1 = floor(((a.psf.nx - 1) - hx) / a.rx);
        double m0 = ceil(-hy / a.ry), m1 = floor(((a.psf.ny - 1) - hy) / a.ry);
        loX = static_cast<short>(fmax(l0, 0.0) > 31 ? 32 : fmax(l0, 0.0));
        hiX = static_cast<short>(fmin(l1, 31.0) < -1 ? -1 : fmin(l1, 31.0));
        loY = static_cast<short>(fmax(m0, 0.0) > 31 ? 32 : fmax(m0, 0.0));
        hiY = static_cast<short>(fmin(m1, 31.0) < -1 ? -1 : fmin(m1, 31.0));
        if (kUnit) {
          double fx = floor(hx), fy = floor(hy);
          sIx[t] = static_cast<int>(fx);
          sIy[t] = static_cast<int>(fy);
          sWx[t] = static_cast<float>(hx - fx);
          sWy[t] = static_cast<float>(hy - fy);
        } else {
          sWx[t] = static_cast<float>(hx);
          sWy[t] = static_cast<float>(hy);
          sIx[t] = kk;
          sIy[t] = 0;
        }
      }
    }
    sLoX[t] = loX;
    sHiX[t] = hiX;
    sLoY[t] = loY;
    sHiY[t] = hiY;
    __syncthreads();
    const int m = static_cast<int>(min(static_cast<long long>(kBatch), fEnd - base));
    float acc[4] = {0, 0, 0, 0};
    for (int q = 0; q < m; ++q) {
      int qloX = sLoX[q], qhiX = sHiX[q], qloY = sLoY[q], qhiY = sHiY[q];
      if (qloX > qhiX || qloY > qhiY) continue;  // uniform: the footprint misses this tile
      if (lx < qloX || lx > qhiX) continue;
      if (kUnit) {
        const float wx = sWx[q], wy = sWy[q];
        const int i0 = sIx[q] + lx;
        const int i1 = wx > 0.0f ? i0 + 1 : i0;
        const float* p0 = a.psf.data + sK0[q];
        const float* p1 = a.psf.data + sK1[q];
        const float w0 = sW0[q], w1 = sW1[q];
#pragma unroll
        for (int r = 0; r < 4; ++r) {
          int row = ly + 8 * r;
          if (row < qloY || row > qhiY) continue;
          int j0 = sIy[q] + row;
          int j1 = wy > 0.0f ? j0 + 1 : j0;
          int r0 = j0 * a.psf.nx, r1 = j1 * a.psf.nx;
          float a00 = __ldg(p0 + r0 + i0), a01 = __ldg(p0 + r0 + i1), a10 = __ldg(p0 + r1 + i0),
                a11 = __ldg(p0 + r1 + i1);
          float b00 = __ldg(p1 + r0 + i0), b01 = __ldg(p1 + r0 + i1), b10 = __ldg(p1 + r1 + i0),
                b11 = __ldg(p1 + r1 + i1);
          float ax = a00 + wx * (a01 - a00), ay = a10 + wx * (a11 - a10);
          float bx = b00 + wx * (b01 - b00), by = b10 + wx * (b11 - b10);
          acc[r] += w0 * (ax + wy * (ay - ax)) + w1 * (bx + wy * (by - bx));
        }
      } else {
        const float u = sWx[q] + lx * a.rx;
        const float tz = sW0[q] + sW1[q] != 0.0f ? sW1[q] / (sW0[q] + sW1[q]) : 0.0f;
        const float bsum = sW0[q] + sW1[q];
        if (!(u >= 0.0f && u <= umax)) continue;
#pragma unroll
        for (int r = 0; r < 4; ++r) {
          int row = ly + 8 * r;
          if (row < qloY || row > qhiY) continue;
          float v = sWy[q] + row * a.ry;
          if (!(v >= 0.0f && v <= vmax)) continue;
          acc[r] += bsum * trilinearSoftware(a.psf, u, v, sK0[q], sK1[q], tz);
        }
      }
    }
#pragma unroll
    for (int r = 0; r < 4; ++r) kahanAdd(s[r], c[r], acc[r]);
    __syncthreads();
  }
  splatStorePartials(a, part0, tx0 + lx, ty0 + ly, xEnd, yEnd, s, c);
}

// Adds the slices' partials of one rectangle, in slice order, into the image's Kahan accumulators.
__global__ void reduceSlices(const float* partSum, const float* partComp, int slices, int rectX0, int rectY0, int rectW,
                             int rectH, int width, float* sum, float* comp) {
  int li = blockIdx.x * blockDim.x + threadIdx.x, lj = blockIdx.y * blockDim.y + threadIdx.y;
  if (li >= rectW || lj >= rectH) return;
  size_t pix = static_cast<size_t>(lj + rectY0) * width + (li + rectX0);
  size_t local = static_cast<size_t>(lj) * rectW + li, stride = static_cast<size_t>(rectW) * rectH;
  float s = sum[pix], c = comp[pix];
  for (int z = 0; z < slices; ++z) kahanAdd(s, c, partSum[z * stride + local] - partComp[z * stride + local]);
  sum[pix] = s;
  comp[pix] = c;
}

// Kahan accumulators to the float image: the compensated sum s - c.
__global__ void finishKahan(const float* sum, const float* comp, float* out, size_t n) {
  size_t k = blockIdx.x * static_cast<size_t>(blockDim.x) + threadIdx.x;
  if (k < n) out[k] = sum[k] - comp[k];
}

}  // namespace cuda
}  // namespace fluorosim
