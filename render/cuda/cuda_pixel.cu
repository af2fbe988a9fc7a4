// gather, splat and fourier on the GPU under the pixel-integrated model (docs/accuracy.md, docs/cuda.md),
// the same methods as the CPU's:
// - gather and splat evaluate the tabulated pixel-integrated PSF (render/psf/pixel_table.h: one quadrant at
//   pitch pixel/m, 6-point Lagrange in u, v and w, 216 taps) for every (pixel, emitter) pair within reach.
//   gather: a thread per pixel sums its emitters in input order in double (16 x 16 pixel blocks read the
//   emitters through shared memory and skip those out of the block's reach); splat: a block per emitter adds
//   it to every pixel of its reach (double atomics).
// - fourier: the type-1 non-uniform FFT of render/psf/nufft_grid.h. Per focal plane every emitter is spread
//   by the ES kernel onto the slabs of the six field nodes around its offset (its Lagrange weights), the
//   slabs are transformed (batched R2C), multiplied by Ĥ/φ̂ and summed, transformed back (one C2R) and read
//   at the pixel centres. Each node's multiplier is made on the device (the node's radial profile on the
//   grid, R2C, the real axis factors, the band cut) and kept for the next render.
// Axial weights are computed on the device in double, as PsfField::axialWeights does.
#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstring>

#include "render/base/error.h"
#include "render/cuda/cuda_engine_impl.cuh"
#include "render/cuda/cuda_pixel_kernels.cuh"
#include "render/psf/interp.h"
#include "render/psf/nufft_grid.h"
#include "render/psf/pixel_table.h"

namespace fluorosim {
namespace cuda {

namespace {

// The node range [lo, hi] that fluorophores with z in [zmin, zmax] use at focal plane zf (empty: lo > hi).
void nodeRange(const PsfField& f, double zf, double zmin, double zmax, int& lo, int& hi) {
  double wlo = std::max(zf - zmax, f.minOffsetUm()), whi = std::min(zf - zmin, f.maxOffsetUm());
  lo = 0, hi = -1;
  if (!(wlo <= whi)) return;
  lo = std::max(0, static_cast<int>(std::floor((wlo - f.w0Um()) / f.dzUm())) - 2);
  hi = std::min(f.offsets() - 1, static_cast<int>(std::floor((whi - f.w0Um()) / f.dzUm())) + 3);
}

// ---- gather and splat -------------------------------------------------------------------------------------

// The uploaded table: node k's quadrant at nodes + slot[k] * nq * nq, times scale[k] (separable fields: one
// slot, the node's scale; otherwise slot k - lo, scale 1).
struct TableView {
  const float* nodes;
  const int* slot;
  const float* scale;
  int nq;
  float invH;  // 1 / pitch (µm⁻¹)
  bool separable;
};

// One emitter of a plane: position, brightness, first node, axial weights (k0 < 0: not seen).
struct PixelEmitterDev {
  float x, y, b;
  int k0;
  float a[6];
};

struct PlaneArgs {
  FluoView f;
  long long n;
  AxialGrid axial;
  double zf;
  PixelEmitterDev* out;
};

__global__ void pixelEmittersKernel(PlaneArgs p) {
  long long n = blockIdx.x * static_cast<long long>(blockDim.x) + threadIdx.x;
  if (n >= p.n) return;
  PixelEmitterDev e;
  e.x = p.f.x[n];
  e.y = p.f.y[n];
  e.b = p.f.b[n];
  double a[6];
  int k0;
  if (axialWeightsDev(p.axial, p.zf - static_cast<double>(p.f.z[n]), k0, a)) {
    e.k0 = k0;
    for (int j = 0; j < 6; ++j) e.a[j] = static_cast<float>(a[j]);
  } else {
    e.k0 = -1;
    for (int j = 0; j < 6; ++j) e.a[j] = 0;
  }
  p.out[n] = e;
}

__device__ __forceinline__ float quadrant(const float* q, int nq, int i, int j) {
  i = abs(i);
  j = abs(j);
  return (i < nq && j < nq) ? __ldg(q + j * nq + i) : 0.0f;
}

// H at offset (u, v) µm from emitter e (the device form of PixelTable::value).
__device__ float pixelValue(const TableView& t, float u, float v, const PixelEmitterDev& e) {
  float fu = fabsf(u) * t.invH, fv = fabsf(v) * t.invH;
  if (!(fu < t.nq - 3 && fv < t.nq - 3)) return 0.0f;
  int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
  double wud[6], wvd[6];
  lagrange6(fu - iu, wud);
  lagrange6(fv - iv, wvd);
  float wu[6], wv[6];
  for (int c = 0; c < 6; ++c) wu[c] = static_cast<float>(wud[c]), wv[c] = static_cast<float>(wvd[c]);
  auto lateral = [&](int slot) {
    const float* q = t.nodes + static_cast<size_t>(slot) * t.nq * t.nq;
    float s = 0;
    for (int b = 0; b < 6; ++b) {
      float r = 0;
      for (int c = 0; c < 6; ++c) r += wu[c] * quadrant(q, t.nq, iu - 2 + c, iv - 2 + b);
      s += wv[b] * r;
    }
    return s;
  };
  if (t.separable) {
    float scale = 0;
    for (int z = 0; z < 6; ++z) scale += e.a[z] * __ldg(t.scale + e.k0 + z);
    return scale * lateral(__ldg(t.slot + e.k0));
  }
  float sum = 0;
  for (int z = 0; z < 6; ++z)
    if (e.a[z] != 0) sum += e.a[z] * __ldg(t.scale + e.k0 + z) * lateral(__ldg(t.slot + e.k0 + z));
  return sum;
}

struct DirectArgs {
  const PixelEmitterDev* e;
  long long n;
  TableView table;
  double pc0x, pc0y, pixUm;  // centre of pixel (0, 0)
  float reachUm;
  int width, height;
  double* acc;  // splat
  float* image;
};

constexpr int kTile = 16;

__global__ void gatherPixelKernel(DirectArgs a) {
  __shared__ PixelEmitterDev batch[kTile * kTile];
  const int i = blockIdx.x * kTile + threadIdx.x, j = blockIdx.y * kTile + threadIdx.y;
  const int tid = threadIdx.y * kTile + threadIdx.x;
  const double cx = a.pc0x + i * a.pixUm, cy = a.pc0y + j * a.pixUm;
  // The block's pixel-centre box, grown by the reach: emitters outside it reach none of its pixels.
  const double bx0 = a.pc0x + blockIdx.x * kTile * a.pixUm - a.reachUm, bx1 = bx0 + (kTile - 1) * a.pixUm + 2 * a.reachUm;
  const double by0 = a.pc0y + blockIdx.y * kTile * a.pixUm - a.reachUm, by1 = by0 + (kTile - 1) * a.pixUm + 2 * a.reachUm;
  double sum = 0;
  for (long long s = 0; s < a.n; s += kTile * kTile) {
    __syncthreads();
    long long n = s + tid;
    PixelEmitterDev e;
    e.k0 = -1;
    if (n < a.n) {
      e = a.e[n];
      if (!(e.x >= bx0 && e.x <= bx1 && e.y >= by0 && e.y <= by1)) e.k0 = -1;
    }
    batch[tid] = e;
    // Skip the batch when no emitter of it is live for this block.
    if (__syncthreads_or(e.k0 >= 0) == 0) continue;
    const long long rem = a.n - s;
    const int count = rem < kTile * kTile ? static_cast<int>(rem) : kTile * kTile;
    if (i < a.width && j < a.height)
      for (int q = 0; q < count; ++q) {
        const PixelEmitterDev& b = batch[q];
        if (b.k0 < 0) continue;
        const float u = static_cast<float>(cx - b.x), v = static_cast<float>(cy - b.y);
        if (u * u + v * v >= a.reachUm * a.reachUm) continue;
        sum += static_cast<double>(b.b) * pixelValue(a.table, u, v, b);
      }
  }
  if (i < a.width && j < a.height) a.image[static_cast<size_t>(j) * a.width + i] = static_cast<float>(sum);
}

// Emitters [first, first + gridDim.x): block n adds emitter n to every pixel of its reach.
__global__ void splatPixelKernel(DirectArgs a, long long first) {
  const long long n = first + blockIdx.x;
  if (n >= a.n) return;
  const PixelEmitterDev e = a.e[n];
  if (e.k0 < 0) return;
  const int i0 = max(0, static_cast<int>(floor((e.x - a.reachUm - a.pc0x) / a.pixUm)));
  const int i1 = min(a.width - 1, static_cast<int>(ceil((e.x + a.reachUm - a.pc0x) / a.pixUm)));
  const int j0 = max(0, static_cast<int>(floor((e.y - a.reachUm - a.pc0y) / a.pixUm)));
  const int j1 = min(a.height - 1, static_cast<int>(ceil((e.y + a.reachUm - a.pc0y) / a.pixUm)));
  if (i0 > i1 || j0 > j1) return;
  const int w = i1 - i0 + 1;
  const long long count = static_cast<long long>(w) * (j1 - j0 + 1);
  for (long long q = threadIdx.x; q < count; q += blockDim.x) {
    const int i = i0 + static_cast<int>(q % w), j = j0 + static_cast<int>(q / w);
    const float u = static_cast<float>(a.pc0x + i * a.pixUm - e.x), v = static_cast<float>(a.pc0y + j * a.pixUm - e.y);
    if (u * u + v * v >= a.reachUm * a.reachUm) continue;
    const float h = pixelValue(a.table, u, v, e);
    if (h != 0) atomicAdd(a.acc + static_cast<size_t>(j) * a.width + i, static_cast<double>(e.b) * h);
  }
}

__global__ void doubleToFloat(const double* in, float* out, size_t n) {
  size_t i = blockIdx.x * static_cast<size_t>(blockDim.x) + threadIdx.x;
  if (i < n) out[i] = static_cast<float>(in[i]);
}

// ---- fourier ----------------------------------------------------------------------------------------------

// The node's profile on the grid (periodic: index a > N/2 is a − N), zero at r >= R.
__global__ void profileGridKernel(const double* row, int nr, double invDr, double R, int Nx, int Ny, double h,
                                  float* out) {
  int a = blockIdx.x * blockDim.x + threadIdx.x, b = blockIdx.y * blockDim.y + threadIdx.y;
  if (a >= Nx || b >= Ny) return;
  const double x = (a <= Nx / 2 ? a : a - Nx) * h, y = (b <= Ny / 2 ? b : b - Ny) * h, r = sqrt(x * x + y * y);
  out[static_cast<size_t>(b) * Nx + a] = r < R ? static_cast<float>(radialLagrange4(row, nr, r * invDr)) : 0.0f;
}

// mult = Re(spec) · scale · ax[a] · ay[b] within the band cut, else 0.
__global__ void multiplierKernel(const cufftComplex* spec, const double* ax, const double* ay, int nxc, int Nx,
                                 int Ny, double h, double cut, double scale, float* mult) {
  int a = blockIdx.x * blockDim.x + threadIdx.x, b = blockIdx.y * blockDim.y + threadIdx.y;
  if (a >= nxc || b >= Ny) return;
  const double fx = a / (Nx * h), fy = (b <= Ny / 2 ? b : b - Ny) / (Ny * h);
  const size_t i = static_cast<size_t>(b) * nxc + a;
  mult[i] = fx * fx + fy * fy > cut * cut ? 0.0f : static_cast<float>(spec[i].x * scale * ax[a] * ay[b]);
}

// sum[i] += Σ_s spec[s][i] · mult[slot[s]][i], slabs in order.
__global__ void macKernel(const cufftComplex* spec, const float* mult, const int* slot, int slabs, size_t bins,
                          cufftComplex* sum) {
  size_t i = blockIdx.x * static_cast<size_t>(blockDim.x) + threadIdx.x;
  if (i >= bins) return;
  float re = sum[i].x, im = sum[i].y;
  for (int s = 0; s < slabs; ++s) {
    const float m = __ldg(mult + static_cast<size_t>(slot[s]) * bins + i);
    const cufftComplex c = spec[s * bins + i];
    re += c.x * m, im += c.y * m;
  }
  sum[i].x = re, sum[i].y = im;
}

// Output pixel (i, j) of the window = grid point (pad + m(i − i0), pad + m(j − j0)); others stay 0.
__global__ void sampleKernel(const float* grid, int Nx, int pad, int m, int i0, int j0, int wi, int wj, int width,
                             float* image) {
  int di = blockIdx.x * blockDim.x + threadIdx.x, dj = blockIdx.y * blockDim.y + threadIdx.y;
  if (di >= wi || dj >= wj) return;
  image[static_cast<size_t>(j0 + dj) * width + i0 + di] =
      grid[static_cast<size_t>(pad + m * dj) * Nx + pad + m * di];
}

unsigned blocksFor(long long n, int threads) { return static_cast<unsigned>((n + threads - 1) / threads); }

// The fluorophores' z range.
void zRange(const std::vector<Group>& groups, double& zmin, double& zmax) {
  zmin = INFINITY, zmax = -INFINITY;
  for (const Group& g : groups) zmin = std::min(zmin, g.zmin), zmax = std::max(zmax, g.zmax);
}

}  // namespace

// ---- the engines ------------------------------------------------------------------------------------------

void CudaPairsEngine::renderPixelPlanes(const RenderRequest& rq, RenderReport&) {
  const ImageGeometry& g = rq.geometry;
  const PsfField& field = *rq.field;
  const size_t pixels = g.pixelCount();
  std::shared_ptr<PixelTable> table = pixelTableFor(field, g.pixelUm, rq.threads);
  const int nq = table->quadrantSize();
  const size_t quad = static_cast<size_t>(nq) * nq;
  budget_.ensure(image_, pixels * sizeof(float), "the image");
  budget_.ensure(pixEmit_, nFluo_ * sizeof(PixelEmitterDev), "the plane's emitters");
  budget_.ensure(nodeSlot_, static_cast<size_t>(field.offsets()) * (sizeof(int) + sizeof(float)), "the node map");
  const bool splat = algorithm_ == Algorithm::Splat;
  if (splat) budget_.ensure(acc64_, pixels * sizeof(double), "the splat accumulator");
  double zmin, zmax;
  zRange(groups_, zmin, zmax);
  long long pairsBlocks = 0;
  for (size_t m = 0; m < rq.focalZUm.size(); ++m) {
    const double zf = rq.focalZUm[m];
    int lo, hi;
    nodeRange(field, zf, zmin, zmax, lo, hi);
    check(cudaMemsetAsync(image_.ptr, 0, pixels * sizeof(float), stream_), "memset");
    if (lo <= hi) {
      // Upload the nodes lo..hi (or the one shape node) with their slots and scales.
      table->prepare(lo, hi - lo + 1);
      const bool sep = field.separable();
      const int slots = sep ? 1 : hi - lo + 1;
      if (table != tableUploaded_ || lo != tableLo_ || hi != tableHi_) {
        budget_.ensure(tableDev_, slots * quad * sizeof(float), "the pixel-integrated table");
        std::vector<int> slot(field.offsets(), 0);
        std::vector<float> scale(field.offsets(), 1.0f);
        for (int k = 0; k < field.offsets(); ++k) {
          slot[k] = sep ? 0 : std::clamp(k - lo, 0, slots - 1);
          if (sep) scale[k] = static_cast<float>(field.nodeScale(k));
        }
        check(cudaStreamSynchronize(stream_), "table upload");
        for (int s = 0; s < slots; ++s)
          check(cudaMemcpy(tableDev_.as<float>() + s * quad, table->node(sep ? field.shapeNode() : lo + s).data(),
                           quad * sizeof(float), cudaMemcpyHostToDevice),
                "table upload");
        check(cudaMemcpy(nodeSlot_.as<int>(), slot.data(), slot.size() * sizeof(int), cudaMemcpyHostToDevice),
              "node map upload");
        check(cudaMemcpy(nodeSlot_.as<int>() + field.offsets(), scale.data(), scale.size() * sizeof(float),
                         cudaMemcpyHostToDevice),
              "node map upload");
        tableUploaded_ = table, tableLo_ = lo, tableHi_ = hi;
      }
      PlaneArgs pa{fluoView(), static_cast<long long>(nFluo_), axialGrid(field), zf, pixEmit_.as<PixelEmitterDev>()};
      pixelEmittersKernel<<<blocksFor(pa.n, 256), 256, 0, stream_>>>(pa);
      check(cudaGetLastError(), "emitter launch");
      DirectArgs a{};
      a.e = pixEmit_.as<PixelEmitterDev>();
      a.n = static_cast<long long>(nFluo_);
      a.table = {tableDev_.as<float>(), nodeSlot_.as<int>(),
                 reinterpret_cast<const float*>(nodeSlot_.as<int>() + field.offsets()), nq,
                 static_cast<float>(1 / table->pitchUm()), sep};
      a.pc0x = g.pixelCentreX(0);
      a.pc0y = g.pixelCentreY(0);
      a.pixUm = g.pixelUm;
      a.reachUm = static_cast<float>(table->reachUm());
      a.width = g.width;
      a.height = g.height;
      a.image = image_.as<float>();
      if (splat) {
        a.acc = acc64_.as<double>();
        check(cudaMemsetAsync(acc64_.ptr, 0, pixels * sizeof(double), stream_), "memset");
        const long long chunk = 1 << 16;
        for (long long e0 = 0; e0 < a.n; e0 += chunk, ++pairsBlocks) {
          splatPixelKernel<<<static_cast<unsigned>(std::min(chunk, a.n - e0)), 256, 0, stream_>>>(a, e0);
          check(cudaGetLastError(), "splat launch");
        }
        doubleToFloat<<<blocksFor(static_cast<long long>(pixels), 256), 256, 0, stream_>>>(acc64_.as<double>(),
                                                                                         image_.as<float>(), pixels);
      } else {
        dim3 grid((g.width + kTile - 1) / kTile, (g.height + kTile - 1) / kTile);
        gatherPixelKernel<<<grid, dim3(kTile, kTile), 0, stream_>>>(a);
        ++pairsBlocks;
      }
      check(cudaGetLastError(), "pixel-integrated launch");
    }
    check(cudaMemcpyAsync(pinDown_.as<float>() + m * pixels, image_.ptr, pixels * sizeof(float), cudaMemcpyDeviceToHost,
                          stream_),
          "image download");
  }
  notes_ << "pixel-integrated: table at pixel/" << table->refinement() << ", 6x6x6 Lagrange taps, reach "
         << std::round(table->reachUm() * 100) / 100 << " um, " << pairsBlocks << " launch(es)";
}

// The multipliers of the nodes the planes use, for this (field, grid): made when first used, kept on the device.
void CudaFourierEngine::pixelMultipliers(const PsfField& field, const NufftGrid& G, const SpreadKernel& K,
                                         double pixelUm, const std::vector<double>& planes, double zmin, double zmax) {
  const int Nx = G.Nx, Ny = G.Ny, nxc = Nx / 2 + 1;
  const size_t cells = static_cast<size_t>(Nx) * Ny, bins = static_cast<size_t>(nxc) * Ny;
  // The multipliers of this (field, grid): made per node when first used, kept on the device.
  const auto key = std::make_tuple(field.id(), Nx, Ny, G.hUm, pixelUm, K.w);
  if (key != multKey_) {
    multKey_ = key;
    multSlot_.assign(field.offsets(), -1);
    multCount_ = 0;
    const std::vector<double> ax = nufftAxisFactors(Nx, nxc, G, K, pixelUm), ay = nufftAxisFactors(Ny, Ny, G, K, pixelUm);
    budget_.ensure(axes_, (ax.size() + ay.size()) * sizeof(double), "the multiplier factors");
    check(cudaMemcpy(axes_.ptr, ax.data(), ax.size() * sizeof(double), cudaMemcpyHostToDevice), "factor upload");
    check(cudaMemcpy(axes_.as<double>() + ax.size(), ay.data(), ay.size() * sizeof(double), cudaMemcpyHostToDevice),
          "factor upload");
    std::vector<float> scale(field.offsets());
    for (int k = 0; k < field.offsets(); ++k) scale[k] = field.separable() ? static_cast<float>(field.nodeScale(k)) : 1;
    budget_.ensure(nodeScale_, scale.size() * sizeof(float), "the node scales");
    check(cudaMemcpy(nodeScale_.ptr, scale.data(), scale.size() * sizeof(float), cudaMemcpyHostToDevice),
          "scale upload");
  }
  // Every node any plane uses gets its multiplier first (the buffer grows once).
  std::vector<int> need;
  for (double zf : planes) {
    int lo, hi;
    nodeRange(field, zf, zmin, zmax, lo, hi);
    if (field.separable() && lo <= hi) lo = hi = field.shapeNode();
    for (int k = lo; k <= hi; ++k)
      if (multSlot_[k] < 0 && std::find(need.begin(), need.end(), k) == need.end()) need.push_back(k);
  }
  if (!need.empty()) {
    const int total = multCount_ + static_cast<int>(need.size());
    if (static_cast<size_t>(total) * bins * sizeof(float) > mult_.bytes) {
      // Grow, keeping the multipliers made so far.
      DeviceMemory old = mult_;
      mult_ = DeviceMemory{};
      budget_.ensure(mult_, static_cast<size_t>(total) * bins * sizeof(float), "the slab multipliers");
      if (old.ptr) check(cudaMemcpyAsync(mult_.ptr, old.ptr, multCount_ * bins * sizeof(float), cudaMemcpyDeviceToDevice, stream_), "copy");
      check(cudaStreamSynchronize(stream_), "copy");
      budget_.release(old);
    }
    budget_.ensure(piReal_, cells * sizeof(float), "the real grid");
    budget_.ensure(piSpec_, bins * sizeof(cufftComplex), "a slab spectrum");
    budget_.ensure(rowDev_, static_cast<size_t>(field.radii()) * sizeof(double), "a radial profile");
    cufftHandle r2c = planReady(CUFFT_R2C, Nx, Ny, 1);
    const double cut = kNufftBandCut * field.lateralBandPerUm(), scale = G.hUm * G.hUm / static_cast<double>(cells);
    std::vector<double> row;
    for (int k : need) {
      field.nodeRow(k, row);
      check(cudaMemcpyAsync(rowDev_.ptr, row.data(), row.size() * sizeof(double), cudaMemcpyHostToDevice, stream_),
            "profile upload");
      dim3 b(32, 8), gr((Nx + 31) / 32, (Ny + 7) / 8), gm((nxc + 31) / 32, (Ny + 7) / 8);
      profileGridKernel<<<gr, b, 0, stream_>>>(rowDev_.as<double>(), field.radii(), 1 / field.drUm(), field.reachUm(), Nx,
                                               Ny, G.hUm, piReal_.as<float>());
      checkFft(cufftExecR2C(r2c, piReal_.as<cufftReal>(), piSpec_.as<cufftComplex>()), "multiplier R2C");
      multiplierKernel<<<gm, b, 0, stream_>>>(piSpec_.as<cufftComplex>(), axes_.as<double>(),
                                              axes_.as<double>() + nxc, nxc, Nx, Ny, G.hUm, cut, scale,
                                              mult_.as<float>() + multCount_ * bins);
      check(cudaGetLastError(), "multiplier launch");
      check(cudaStreamSynchronize(stream_), "profile upload");  // row is reused
      multSlot_[k] = multCount_++;
    }
  }
}

void CudaFourierEngine::renderPixelPlanes(const RenderRequest& rq, RenderReport& report) {
  const ImageGeometry& g = rq.geometry;
  const PsfField& field = *rq.field;
  const size_t pixels = g.pixelCount();
  budget_.ensure(image_, pixels * sizeof(float), "the image");
  // The specimens' bounds found at upload give the box (no host scan of the fluorophores inside the render).
  EmitterBox box;
  box.count = nFluo_;
  for (const Group& gr : groups_)
    box.x0 = std::min(box.x0, gr.xmin), box.x1 = std::max(box.x1, gr.xmax), box.y0 = std::min(box.y0, gr.ymin),
    box.y1 = std::max(box.y1, gr.ymax);
  // FLUOROSIM_CUDA_BOX=scan: the host scan instead (for benchmarks comparing the two).
  static const bool scan = [] {
    const char* e = std::getenv("FLUOROSIM_CUDA_BOX");
    return e && std::string(e) == "scan";
  }();
  const NufftGrid G = planNufftGrid(rq, owner_, scan ? nullptr : &box);
  if (G.empty()) {
    check(cudaMemsetAsync(image_.ptr, 0, pixels * sizeof(float), stream_), "memset");
    for (size_t m = 0; m < rq.focalZUm.size(); ++m)
      check(cudaMemcpyAsync(pinDown_.as<float>() + m * pixels, image_.ptr, pixels * sizeof(float),
                            cudaMemcpyDeviceToHost, stream_),
            "image download");
    notes_ << "no fluorophore reaches the image";
    return;
  }
  const SpreadKernel K = spreadKernelFor(G);
  const int Nx = G.Nx, Ny = G.Ny, nxc = Nx / 2 + 1;
  const size_t cells = static_cast<size_t>(Nx) * Ny, bins = static_cast<size_t>(nxc) * Ny;
  double zmin, zmax;
  zRange(groups_, zmin, zmax);
  pixelMultipliers(field, G, K, g.pixelUm, rq.focalZUm, zmin, zmax);
  // Slab groups: as many slabs at once as memory allows (at most the planes' widest node range).
  int widest = 1;
  for (double zf : rq.focalZUm) {
    int lo, hi;
    nodeRange(field, zf, zmin, zmax, lo, hi);
    widest = std::max(widest, field.separable() ? 1 : hi - lo + 1);
  }
  budget_.ensure(sumSpec_, bins * sizeof(cufftComplex), "the spectrum sum");
  budget_.ensure(piReal_, cells * sizeof(float), "the real grid");
  budget_.ensure(slotDev_, static_cast<size_t>(widest) * sizeof(int), "the slab slots");
  // A slab's grid and spectrum, and as much again for cuFFT's work area of the batched transform.
  const size_t perSlab = cells * sizeof(float) + 2 * bins * sizeof(cufftComplex);
  int slots = std::min<int>(widest, 64);
  if (slabReal_.bytes < slots * cells * sizeof(float) || piSpec_.bytes < slots * bins * sizeof(cufftComplex)) {
    budget_.release(slabReal_);
    budget_.release(piSpec_);
    slots = static_cast<int>(std::max<size_t>(1, std::min<size_t>(slots, budget_.available() / perSlab)));
  } else {
    slots = std::min<int>(slots, static_cast<int>(std::min(slabReal_.bytes / (cells * sizeof(float)),
                                                          piSpec_.bytes / (bins * sizeof(cufftComplex)))));
  }
  budget_.ensure(slabReal_, slots * cells * sizeof(float), "the slabs");
  budget_.ensure(piSpec_, slots * bins * sizeof(cufftComplex), "the slab spectra");
  long long convolved = 0;
  for (size_t m = 0; m < rq.focalZUm.size(); ++m) {
    const double zf = rq.focalZUm[m];
    int lo, hi;
    nodeRange(field, zf, zmin, zmax, lo, hi);
    if (field.separable() && lo <= hi) lo = hi = field.shapeNode();
    check(cudaMemsetAsync(sumSpec_.ptr, 0, bins * sizeof(cufftComplex), stream_), "memset");
    for (int a = lo; a <= hi; a += slots) {
      const int b = std::min(hi, a + slots - 1), count = b - a + 1;
      check(cudaMemsetAsync(slabReal_.ptr, 0, count * cells * sizeof(float), stream_), "memset");
      SpreadArgs s{};
      s.f = fluoView();
      s.n = static_cast<long long>(nFluo_);
      s.axial = axialGrid(field);
      s.zf = zf;
      s.nodeScale = field.separable() ? nodeScale_.as<float>() : nullptr;
      s.shapeNode = field.shapeNode();
      s.lo = a, s.hi = b;
      s.Nx = Nx, s.Ny = Ny, s.w = K.w;
      s.x0 = G.x0Um, s.y0 = G.y0Um, s.invH = 1 / G.hUm;
      s.beta = static_cast<float>(K.beta);
      s.wx0 = G.windowUm[0], s.wx1 = G.windowUm[1], s.wy0 = G.windowUm[2], s.wy1 = G.windowUm[3];
      s.reachH = G.reachHUm;
      s.slabs = slabReal_.as<float>();
      const size_t sharedBytes = static_cast<size_t>(count) * cells * sizeof(float);
      if (sharedBytes <= sharedSpreadLimit()) {
        const long long blocks = std::min<long long>(blocksFor(s.n, 512), 2LL * multiprocessors());
        spreadSharedKernel<<<static_cast<unsigned>(std::max<long long>(1, blocks)), 512, sharedBytes, stream_>>>(s);
      } else {
        spreadKernel<<<blocksFor(s.n, 128), 128, 0, stream_>>>(s);
      }
      check(cudaGetLastError(), "spread launch");
      checkFft(cufftExecR2C(planReady(CUFFT_R2C, Nx, Ny, count), slabReal_.as<cufftReal>(), piSpec_.as<cufftComplex>()),
               "slab R2C");
      std::vector<int> slot(count);
      for (int q = 0; q < count; ++q) slot[q] = multSlot_[a + q];
      MemoryBudget::ensurePinned(pinSmall_, slot.size() * sizeof(int));
      check(cudaStreamSynchronize(stream_), "slot staging");
      std::memcpy(pinSmall_.ptr, slot.data(), slot.size() * sizeof(int));
      check(cudaMemcpyAsync(slotDev_.ptr, pinSmall_.ptr, slot.size() * sizeof(int), cudaMemcpyHostToDevice, stream_),
            "slot upload");
      macKernel<<<blocksFor(static_cast<long long>(bins), 256), 256, 0, stream_>>>(
          piSpec_.as<cufftComplex>(), mult_.as<float>(), slotDev_.as<int>(), count, bins, sumSpec_.as<cufftComplex>());
      check(cudaGetLastError(), "multiply-accumulate launch");
      convolved += count;
    }
    checkFft(cufftExecC2R(planReady(CUFFT_C2R, Nx, Ny, 1), sumSpec_.as<cufftComplex>(), piReal_.as<cufftReal>()), "C2R");
    check(cudaMemsetAsync(image_.ptr, 0, pixels * sizeof(float), stream_), "memset");
    const int wi = G.i1 - G.i0 + 1, wj = G.j1 - G.j0 + 1;
    dim3 b(32, 8), gs((wi + 31) / 32, (wj + 7) / 8);
    sampleKernel<<<gs, b, 0, stream_>>>(piReal_.as<float>(), Nx, G.pad, G.m, G.i0, G.j0, wi, wj, g.width,
                                        image_.as<float>());
    check(cudaGetLastError(), "sample launch");
    check(cudaMemcpyAsync(pinDown_.as<float>() + m * pixels, image_.ptr, pixels * sizeof(float), cudaMemcpyDeviceToHost,
                          stream_),
          "image download");
  }
  report.slabsConvolved = convolved;
  notes_ << "pixel-integrated: grid " << Nx << "x" << Ny << " at pixel/" << G.m << " (oversampling "
         << std::round(G.sigma * 100) / 100 << "), " << K.w << "-tap spreading kernel, " << slots
         << " slab(s) per transform, reach " << std::round(field.reachUm() * 100) / 100 << " um";
}

}  // namespace cuda
}  // namespace fluorosim
