// gather and splat on the GPU (docs/cuda.md): per focal plane, per specimen rectangle, sliced
// launches of (pixel, fluorophore) pairs into Kahan partials, reduced in slice order.
#include <algorithm>
#include <cmath>

#include "render/cuda/cuda_engine_impl.cuh"
#include "render/cuda/cuda_pair_kernels.cuh"

namespace fluorosim {
namespace cuda {

CudaPairsEngine::~CudaPairsEngine() {
  cudaStreamSynchronize(stream_);
  for (DeviceMemory* m : {&sum_, &comp_, &partSum_, &partComp_}) budget_.release(*m);
}

void CudaPairsEngine::renderPlanes(const RenderRequest& rq, RenderReport&) {
  const ImageGeometry& g = rq.geometry;
  const Psf& p = psfWork_;
  const size_t pixels = g.pixelCount();
  budget_.ensure(sum_, pixels * sizeof(float), "the Kahan sums");
  budget_.ensure(comp_, pixels * sizeof(float), "the Kahan compensations");
  budget_.ensure(image_, pixels * sizeof(float), "the image");
  Mode mode;
  mode.tex = algorithm_ == Algorithm::Gather && options_.hardwareTexture;
  if (mode.tex) ensureTexture();
  mode.splat = algorithm_ == Algorithm::Splat;
  const double rx = g.pixelUm / p.dxUm, ry = g.pixelUm / p.dyUm;
  mode.unit = std::fabs(rx - 1) < 1e-12 && std::fabs(ry - 1) < 1e-12;
  Counts counts;
  for (size_t m = 0; m < rq.focalZUm.size(); ++m) {
    const double zf = rq.focalZUm[m];
    check(cudaMemsetAsync(sum_.ptr, 0, pixels * sizeof(float), stream_), "memset");
    check(cudaMemsetAsync(comp_.ptr, 0, pixels * sizeof(float), stream_), "memset");
    PairArgs a = planeArgs(g, zf, rx, ry);
    for (const Group& gr : groups_) renderGroup(a, gr, g, mode, counts);
    finishKahan<<<static_cast<unsigned>((pixels + 255) / 256), 256, 0, stream_>>>(sum_.as<float>(), comp_.as<float>(),
                                                                                  image_.as<float>(), pixels);
    check(cudaGetLastError(), "finish launch");
    check(cudaMemcpyAsync(pinDown_.as<float>() + m * pixels, image_.ptr, pixels * sizeof(float), cudaMemcpyDeviceToHost,
                          stream_),
          "image download");
  }
  notes_ << (mode.tex ? "hardware texture trilinear (8-bit weights)" : "software trilinear (float)") << ", "
         << groups_.size() << " specimen rectangle(s), " << counts.skipped << " skipped, " << counts.launches
         << " launch(es), " << counts.pairs << " pairs";
}

// The launch arguments every specimen rectangle of focal plane zf shares.
PairArgs CudaPairsEngine::planeArgs(const ImageGeometry& g, double zf, double rx, double ry) const {
  const Psf& p = psfWork_;
  PairArgs a{};
  a.f = fluoView();
  a.psf = {psfDev_.as<float>(), p.nx, p.ny, p.nz};
  a.tex = tex_;
  a.pc0x = g.pixelCentreX(0);
  a.pc0y = g.pixelCentreY(0);
  a.originX = g.originXUm;
  a.originY = g.originYUm;
  a.pixUm = g.pixelUm;
  a.invDx = 1 / p.dxUm;
  a.invDy = 1 / p.dyUm;
  a.dx = p.dxUm;
  a.dy = p.dyUm;
  a.cx = p.cx;
  a.cy = p.cy;
  a.invDz = 1 / p.dzUm;
  a.wFocal = zf / p.dzUm + p.cz;
  a.rx = static_cast<float>(rx);
  a.ry = static_cast<float>(ry);
  a.width = g.width;
  return a;
}

// One specimen group of one plane: skipped when out of axial or lateral reach; otherwise its
// pixel rectangle, its slices, its launches and the reduction of its partials into sum_/comp_.
void CudaPairsEngine::renderGroup(PairArgs& a, const Group& gr, const ImageGeometry& g, const Mode& mode,
                                  Counts& counts) {
  const Psf& p = psfWork_;
  // Axial: the group's w range must meet [0, nz - 1].
  double wlo = a.wFocal - gr.zmax * a.invDz, whi = a.wFocal - gr.zmin * a.invDz;
  if (whi < -1e-6 || wlo > p.nz - 1 + 1e-6) {
    ++counts.skipped;
    return;
  }
  // Lateral: pixel centres within the PSF's reach of the group's bounding box.
  double lo = gr.xmin - p.cx * p.dxUm, hi = gr.xmax + (p.nx - 1 - p.cx) * p.dxUm;
  int i0 = std::max(0, static_cast<int>(std::floor((lo - a.pc0x) / g.pixelUm)) - 1);
  int i1 = std::min(g.width - 1, static_cast<int>(std::ceil((hi - a.pc0x) / g.pixelUm)) + 1);
  lo = gr.ymin - p.cy * p.dyUm;
  hi = gr.ymax + (p.ny - 1 - p.cy) * p.dyUm;
  int j0 = std::max(0, static_cast<int>(std::floor((lo - a.pc0y) / g.pixelUm)) - 1);
  int j1 = std::min(g.height - 1, static_cast<int>(std::ceil((hi - a.pc0y) / g.pixelUm)) + 1);
  if (i0 > i1 || j0 > j1) {
    ++counts.skipped;
    return;
  }
  a.rectX0 = i0;
  a.rectY0 = j0;
  a.rectW = i1 - i0 + 1;
  a.rectH = j1 - j0 + 1;
  const long long rectPixels = static_cast<long long>(a.rectW) * a.rectH;
  // Slices so that tiles x slices fill the GPU (8 blocks per SM); they depend on the scene and
  // the card only, never on the launch cutting below.
  const int tile = mode.splat ? 32 : 16;
  const long long tiles = static_cast<long long>((a.rectW + tile - 1) / tile) * ((a.rectH + tile - 1) / tile);
  const long long groupN = static_cast<long long>(gr.end - gr.begin);
  const long long wanted = std::max<long long>(1, (8LL * multiprocessors() + tiles - 1) / tiles);
  const long long sliceLen = ((groupN + wanted - 1) / wanted + kBatch - 1) / kBatch * kBatch;
  const long long slices = (groupN + sliceLen - 1) / sliceLen;
  const size_t partBytes = static_cast<size_t>(slices * rectPixels) * sizeof(float);
  budget_.ensure(partSum_, partBytes, "the per-slice Kahan sums");
  budget_.ensure(partComp_, partBytes, "the per-slice Kahan compensations");
  check(cudaMemsetAsync(partSum_.ptr, 0, partBytes, stream_), "memset");
  check(cudaMemsetAsync(partComp_.ptr, 0, partBytes, stream_), "memset");
  a.partSum = partSum_.as<float>();
  a.partComp = partComp_.as<float>();
  a.begin = static_cast<long long>(gr.begin);
  a.end = static_cast<long long>(gr.end);
  a.sliceLen = sliceLen;
  // Each launch: the same sub-range of every slice, at most maxPairsPerLaunch pairs.
  a.len = std::max<long long>(1, options_.maxPairsPerLaunch / (slices * rectPixels) / kBatch) * kBatch;
  for (a.offset = 0; a.offset < sliceLen; a.offset += a.len) {
    launch(a, slices, mode);
    ++counts.launches;
  }
  counts.pairs += rectPixels * groupN;
  dim3 rb(32, 8), rg((a.rectW + 31) / 32, (a.rectH + 7) / 8);
  reduceSlices<<<rg, rb, 0, stream_>>>(partSum_.as<float>(), partComp_.as<float>(), static_cast<int>(slices), a.rectX0,
                                       a.rectY0, a.rectW, a.rectH, g.width, sum_.as<float>(), comp_.as<float>());
  check(cudaGetLastError(), "slice reduction launch");
  notes_ << "rect " << a.rectW << "x" << a.rectH << " in " << slices << " slices of " << sliceLen << "; ";
}

// One gather or splat launch over every slice of a's rectangle.
void CudaPairsEngine::launch(const PairArgs& a, long long slices, const Mode& mode) {
  if (mode.splat) {
    dim3 grid((a.rectW + 31) / 32, (a.rectH + 31) / 32, static_cast<unsigned>(slices));
    if (mode.unit)
      splatKernel<true><<<grid, 256, 0, stream_>>>(a);
    else
      splatKernel<false><<<grid, 256, 0, stream_>>>(a);
  } else {
    dim3 grid((a.rectW + 15) / 16, (a.rectH + 15) / 16, static_cast<unsigned>(slices));
    if (mode.tex)
      gatherKernel<true><<<grid, dim3(16, 16), 0, stream_>>>(a);
    else
      gatherKernel<false><<<grid, dim3(16, 16), 0, stream_>>>(a);
  }
  check(cudaGetLastError(), "gather/splat launch");
}

}  // namespace cuda
}  // namespace fluorosim
