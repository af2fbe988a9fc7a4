// The CUDA engines: gather, splat, fourier, fourier-paper (docs/cuda.md). Host side: uploads, memory
// checks, chunking, cuFFT plans and the PSF spectrum cache.
#include "render/cuda/cuda_engines.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <tuple>

#include "render/cuda/cuda_camera.cuh"
#include "render/cuda/cuda_kernels.cuh"
#include "render/cuda/cuda_util.cuh"
#include "render/psf_crop.h"
#include "sampling/error.h"

namespace fluorosim {

bool cudaDeviceAvailable(std::string* why) {
  int count = 0;
  cudaError_t e = cudaGetDeviceCount(&count);
  if (e != cudaSuccess || count < 1) {
    if (why) *why = e != cudaSuccess ? cudaGetErrorString(e) : "no CUDA device";
    cudaGetLastError();
    return false;
  }
  return true;
}

std::string cudaDeviceName() {
  if (!cudaDeviceAvailable()) return "";
  cudaDeviceProp p{};
  if (cudaGetDeviceProperties(&p, 0) != cudaSuccess) return "";
  return p.name;
}

CudaDeviceInfo cudaDeviceInfo() {
  CudaDeviceInfo info;
  if (!cudaDeviceAvailable()) return info;
  cudaDeviceProp p{};
  if (cudaGetDeviceProperties(&p, 0) != cudaSuccess) return info;
  info.name = p.name;
  info.multiprocessors = p.multiProcessorCount;
  info.memoryBytes = p.totalGlobalMem;
  info.computeMajor = p.major;
  info.computeMinor = p.minor;
  int kHz = 0;
  if (cudaDeviceGetAttribute(&kHz, cudaDevAttrClockRate, 0) == cudaSuccess) info.clockGHz = kHz * 1e-6;
  return info;
}

namespace {

using cuda::check;
using cuda::checkFft;
using cuda::DeviceMemory;
using cuda::PinnedMemory;

// A run of fluorophores of one specimen, with its bounds (the per-specimen bounding rectangle).
struct Group {
  size_t begin = 0, end = 0;
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0, zmin = 0, zmax = 0;
};

// Runs of equal specimen id in index order; more than 256 runs (interleaved specimens) become one.
std::vector<Group> findGroups(const Fluorophores& f, double& maxAbsBrightness) {
  std::vector<Group> groups;
  maxAbsBrightness = 0;
  const size_t n = f.size();
  for (size_t k = 0; k < n; ++k) {
    if (groups.empty() || f.specimen[k] != f.specimen[k - 1]) {
      Group g;
      g.begin = k;
      g.xmin = g.xmax = f.x[k];
      g.ymin = g.ymax = f.y[k];
      g.zmin = g.zmax = f.z[k];
      groups.push_back(g);
    }
    Group& g = groups.back();
    g.end = k + 1;
    g.xmin = std::min<double>(g.xmin, f.x[k]);
    g.xmax = std::max<double>(g.xmax, f.x[k]);
    g.ymin = std::min<double>(g.ymin, f.y[k]);
    g.ymax = std::max<double>(g.ymax, f.y[k]);
    g.zmin = std::min<double>(g.zmin, f.z[k]);
    g.zmax = std::max<double>(g.zmax, f.z[k]);
    maxAbsBrightness = std::max<double>(maxAbsBrightness, std::fabs(f.brightness[k]));
  }
  if (groups.size() > 256) {
    Group all = groups[0];
    for (const Group& g : groups) {
      all.xmin = std::min(all.xmin, g.xmin); all.xmax = std::max(all.xmax, g.xmax);
      all.ymin = std::min(all.ymin, g.ymin); all.ymax = std::max(all.ymax, g.ymax);
      all.zmin = std::min(all.zmin, g.zmin); all.zmax = std::max(all.zmax, g.zmax);
    }
    all.begin = 0;
    all.end = n;
    groups.assign(1, all);
  }
  return groups;
}

// True when PSF plane k holds a non-zero voxel.
bool planeNonzero(const Psf& p, int k) {
  const float* d = p.data.data() + static_cast<size_t>(k) * p.nx * p.ny;
  return std::any_of(d, d + static_cast<size_t>(p.nx) * p.ny, [](float v) { return v != 0.0f; });
}

// Smallest 2^a 3^b 5^c 7^d >= n (sizes cuFFT handles fastest).
int fftSize(int n) {
  for (int m = std::max(n, 1);; ++m) {
    int r = m;
    for (int p : {2, 3, 5, 7})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

bool samePsfHeader(const Psf& a, const Psf& b) {
  return a.nx == b.nx && a.ny == b.ny && a.nz == b.nz && a.dxUm == b.dxUm && a.dyUm == b.dyUm && a.dzUm == b.dzUm &&
         a.cx == b.cx && a.cy == b.cy && a.cz == b.cz;
}

class CudaEngineImpl : public CudaEngine {
 public:
  CudaEngineImpl(const std::string& algorithm, const Options& options)
      : algorithm_(algorithm), options_(options), budget_(algorithm + "/cuda") {
    std::string why;
    if (!cudaDeviceAvailable(&why)) throw Error("backend 'cuda' is not available: " + why);
    check(cudaSetDevice(0), "cudaSetDevice");
    check(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking), "cudaStreamCreate");
    check(cudaEventCreate(&ev0_), "cudaEventCreate");
    check(cudaEventCreate(&ev1_), "cudaEventCreate");
  }
  ~CudaEngineImpl() override {
    cudaStreamSynchronize(stream_);
    for (auto& kv : plans_) cufftDestroy(kv.second);
    if (tex_) cudaDestroyTextureObject(tex_);
    if (texArray_) cudaFreeArray(texArray_);
    for (DeviceMemory* m : {&fluo_, &psfDev_, &fourierPsfDev_, &spectra_, &grid_, &real_, &slabSpec_, &acc_, &full_,
                            &image_, &sum_, &comp_, &partSum_, &partComp_, &corr_, &small_, &work_, &camera_})
      budget_.release(*m);
    for (PinnedMemory* m : {&pinUp_, &pinDown_, &pinSmall_, &pinCamera_}) cuda::MemoryBudget::releasePinned(*m);
    cudaEventDestroy(ev0_);
    cudaEventDestroy(ev1_);
    cudaStreamDestroy(stream_);
  }

  std::string name() const override { return algorithm_ + "/cuda"; }
  Options& options() override { return options_; }
  DeviceImage lastDeviceImage() const override { return last_; }

  // The camera on the device: upload through pinned staging, one kernel per chunk of pixels
  // (each far under the 50 ms launch bound even for EMCCD's gamma draws), download.
  void applyCamera(Image& image, const CameraKernelParams& params, int) override {
    const size_t pixels = image.pixels.size(), bytes = pixels * sizeof(float);
    last_ = DeviceImage{};
    if (pixels == 0) return;
    budget_.ensure(camera_, bytes, "the camera image (4 bytes per pixel)");
    cuda::MemoryBudget::ensurePinned(pinCamera_, bytes);
    check(cudaStreamSynchronize(stream_), "camera staging");
    std::memcpy(pinCamera_.ptr, image.pixels.data(), bytes);
    check(cudaMemcpyAsync(camera_.ptr, pinCamera_.ptr, bytes, cudaMemcpyHostToDevice, stream_), "camera upload");
    constexpr size_t kChunk = size_t(1) << 22;
    for (size_t first = 0; first < pixels; first += kChunk)
      cuda::launchCamera(camera_.as<float>(), first, std::min(kChunk, pixels - first), params, stream_);
    check(cudaMemcpyAsync(pinCamera_.ptr, camera_.ptr, bytes, cudaMemcpyDeviceToHost, stream_), "camera download");
    check(cudaStreamSynchronize(stream_), "camera");
    std::memcpy(image.pixels.data(), pinCamera_.ptr, bytes);
    last_ = {camera_.as<float>(), image.geometry.width, image.geometry.height, stream_};
  }

  RenderResult render(const RenderRequest& rq) override {
    auto t0 = std::chrono::steady_clock::now();
    last_ = DeviceImage{};
    budget_.setLimit(options_.deviceMemoryLimitBytes);
    // Everything but the fluorophores is checked here; they are checked when uploaded.
    static const Fluorophores kNone;
    RenderRequest shallow = rq;
    shallow.fluorophores = &kNone;
    validateRequest(shallow);
    if (!rq.fluorophores) throw Error("render: missing fluorophores or PSF");
    RenderResult out;
    out.report.engine = name();
    out.report.threads = 1;
    uploadFluorophores(*rq.fluorophores);
    uploadPsf(*rq.psf);
    const ImageGeometry& g = rq.geometry;
    notes_.str("");
    edgeNoted_ = false;
    check(cudaEventRecord(ev0_, stream_), "cudaEventRecord");
    const size_t pixels = g.pixelCount();
    cuda::MemoryBudget::ensurePinned(pinDown_, pixels * rq.focalZUm.size() * sizeof(float));
    if (nFluo_ == 0) {
      std::memset(pinDown_.ptr, 0, pixels * rq.focalZUm.size() * sizeof(float));
    } else if (algorithm_ == "gather" || algorithm_ == "splat") {
      renderPairs(rq, out.report);
    } else {
      renderFourier(rq, out.report);
    }
    check(cudaEventRecord(ev1_, stream_), "cudaEventRecord");
    check(cudaStreamSynchronize(stream_), "render");
    float gpuMs = 0;
    cudaEventElapsedTime(&gpuMs, ev0_, ev1_);
    for (size_t m = 0; m < rq.focalZUm.size(); ++m) {
      Image img(g);
      std::memcpy(img.pixels.data(), pinDown_.as<float>() + m * pixels, pixels * sizeof(float));
      out.stack.planes.push_back(std::move(img));
      out.stack.zUm.push_back(rq.focalZUm[m]);
    }
    // image_ holds the last plane on the device (both paths download it from there).
    last_ = nFluo_ == 0 ? DeviceImage{} : DeviceImage{image_.as<float>(), g.width, g.height, stream_};
    notes_ << (notes_.tellp() > 0 ? "; " : "") << "gpu " << gpuMs << " ms on " << deviceName();
    out.report.notes = notes_.str();
    out.report.psfCrop = psfCrop_;
    out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }

 private:
  const std::string& deviceName() {
    if (deviceName_.empty()) deviceName_ = cudaDeviceName();
    return deviceName_;
  }

  // Fluorophores as four float arrays [x | y | z | b] on the device, through pinned staging.
  void uploadFluorophores(const Fluorophores& f) {
    if (options_.assumeInputsUnchanged && residentFluo_ == &f && nFluo_ == f.size()) return;
    residentFluo_ = nullptr;
    validateFluorophores(f);
    nFluo_ = f.size();
    groups_ = findGroups(f, maxAbsBrightness_);
    if (nFluo_ == 0) return;
    const size_t bytes = nFluo_ * 4 * sizeof(float);
    budget_.ensure(fluo_, bytes, "the fluorophores (16 bytes each)");
    cuda::MemoryBudget::ensurePinned(pinUp_, bytes);
    check(cudaStreamSynchronize(stream_), "staging");  // the staging buffer may still be in flight
    float* p = pinUp_.as<float>();
    std::memcpy(p, f.x.data(), nFluo_ * sizeof(float));
    std::memcpy(p + nFluo_, f.y.data(), nFluo_ * sizeof(float));
    std::memcpy(p + 2 * nFluo_, f.z.data(), nFluo_ * sizeof(float));
    std::memcpy(p + 3 * nFluo_, f.brightness.data(), nFluo_ * sizeof(float));
    check(cudaMemcpyAsync(fluo_.ptr, p, bytes, cudaMemcpyHostToDevice, stream_), "fluorophore upload");
    residentFluo_ = &f;
  }

  cuda::FluoView fluoView() const {
    const float* p = fluo_.as<float>();
    return {p, p + nFluo_, p + 2 * nFluo_, p + 3 * nFluo_};
  }

  // The PSF on the device, cropped to its non-zero lateral window (plus a zero ring where the grid
  // has one): exact, since every lookup outside it is zero either way. A changed PSF drops the
  // texture and every cached spectrum.
  void uploadPsf(const Psf& psf) {
    if (options_.assumeInputsUnchanged && residentPsf_ == &psf && samePsfHeader(psf, psfHost_)) return;
    if (psfDev_.ptr && samePsfHeader(psf, psfHost_) &&
        std::memcmp(psf.data.data(), psfHost_.data.data(), psf.data.size() * sizeof(float)) == 0) {
      residentPsf_ = &psf;
      return;
    }
    psfHost_ = psf;
    PsfBox box = lateralCrop(psf, 0, psf.nz - 1, 1.0);
    if (box.empty()) box = PsfBox{0, 0, 0, 0, 0, psf.nz - 1};  // an all-zero PSF: one zero voxel per plane
    psfWork_ = cropPsf(psf, box, false);
    std::ostringstream crop;
    crop << "psf " << psf.nx << "x" << psf.ny << "x" << psf.nz << " -> " << psfWork_.nx << "x" << psfWork_.ny << "x"
         << psfWork_.nz << " (all-zero borders cropped, exact)";
    psfCrop_ = crop.str();
    // Padded with nx + 1 zeros: the trilinear lookup reads its +1 neighbours without a clamp.
    const size_t psfBytes = psfWork_.data.size() * sizeof(float), padBytes = (psfWork_.nx + 1) * sizeof(float);
    budget_.ensure(psfDev_, psfBytes + padBytes, "the PSF");
    check(cudaMemcpy(psfDev_.ptr, psfWork_.data.data(), psfBytes, cudaMemcpyHostToDevice), "PSF upload");
    check(cudaMemset(static_cast<char*>(psfDev_.ptr) + psfBytes, 0, padBytes), "PSF padding");
    if (tex_) cudaDestroyTextureObject(tex_);
    if (texArray_) cudaFreeArray(texArray_);
    tex_ = 0;
    texArray_ = nullptr;
    spectraKey_ = {};
    edgeKey_ = nullptr;
    fourierPsfPixelUm_ = -1;
    residentPsf_ = &psf;
  }

  void ensureTexture() {
    if (tex_) return;
    const Psf& p = psfWork_;
    cudaChannelFormatDesc cd = cudaCreateChannelDesc<float>();
    cudaExtent ext = make_cudaExtent(p.nx, p.ny, p.nz);
    if (p.data.size() * sizeof(float) > budget_.available())
      throw Error(name() + ": not enough GPU memory for the PSF texture: needs " +
                  std::to_string(p.data.size() * sizeof(float)) + " bytes");
    check(cudaMalloc3DArray(&texArray_, &cd, ext), "cudaMalloc3DArray (PSF texture)");
    cudaMemcpy3DParms cp{};
    cp.srcPtr = make_cudaPitchedPtr(const_cast<float*>(p.data.data()), p.nx * sizeof(float), p.nx, p.ny);
    cp.dstArray = texArray_;
    cp.extent = ext;
    cp.kind = cudaMemcpyHostToDevice;
    check(cudaMemcpy3D(&cp), "PSF texture upload");
    cudaResourceDesc rd{};
    rd.resType = cudaResourceTypeArray;
    rd.res.array.array = texArray_;
    cudaTextureDesc td{};
    td.addressMode[0] = td.addressMode[1] = td.addressMode[2] = cudaAddressModeClamp;
    td.filterMode = cudaFilterModeLinear;
    td.readMode = cudaReadModeElementType;
    td.normalizedCoords = 0;
    check(cudaCreateTextureObject(&tex_, &rd, &td, nullptr), "cudaCreateTextureObject");
  }

  // ---- gather and splat ----
  void renderPairs(const RenderRequest& rq, RenderReport& report) {
    const ImageGeometry& g = rq.geometry;
    const Psf& p = psfWork_;
    const size_t pixels = g.pixelCount();
    budget_.ensure(sum_, pixels * sizeof(float), "the Kahan sums");
    budget_.ensure(comp_, pixels * sizeof(float), "the Kahan compensations");
    budget_.ensure(image_, pixels * sizeof(float), "the image");
    const bool tex = algorithm_ == "gather" && options_.hardwareTexture;
    if (tex) ensureTexture();
    const bool splat = algorithm_ == "splat";
    const double rx = g.pixelUm / p.dxUm, ry = g.pixelUm / p.dyUm;
    const bool unit = std::fabs(rx - 1) < 1e-12 && std::fabs(ry - 1) < 1e-12;
    long long launches = 0, pairs = 0, skipped = 0;
    for (size_t m = 0; m < rq.focalZUm.size(); ++m) {
      const double zf = rq.focalZUm[m];
      check(cudaMemsetAsync(sum_.ptr, 0, pixels * sizeof(float), stream_), "memset");
      check(cudaMemsetAsync(comp_.ptr, 0, pixels * sizeof(float), stream_), "memset");
      cuda::PairArgs a{};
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
      for (const Group& gr : groups_) {
        // Axial: the group's w range must meet [0, nz - 1].
        double wlo = a.wFocal - gr.zmax * a.invDz, whi = a.wFocal - gr.zmin * a.invDz;
        if (whi < -1e-6 || wlo > p.nz - 1 + 1e-6) {
          ++skipped;
          continue;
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
          ++skipped;
          continue;
        }
        a.rectX0 = i0;
        a.rectY0 = j0;
        a.rectW = i1 - i0 + 1;
        a.rectH = j1 - j0 + 1;
        const long long rectPixels = static_cast<long long>(a.rectW) * a.rectH;
        // Slices so that tiles x slices fill the GPU (8 blocks per SM); they depend on the scene and
        // the card only, never on the launch cutting below.
        const int tile = splat ? 32 : 16;
        const long long tiles = static_cast<long long>((a.rectW + tile - 1) / tile) * ((a.rectH + tile - 1) / tile);
        const long long groupN = static_cast<long long>(gr.end - gr.begin);
        const long long wanted = std::max<long long>(1, (8LL * multiprocessors() + tiles - 1) / tiles);
        const long long sliceLen = ((groupN + wanted - 1) / wanted + cuda::kBatch - 1) / cuda::kBatch * cuda::kBatch;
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
        a.len = std::max<long long>(1, options_.maxPairsPerLaunch / (slices * rectPixels) / cuda::kBatch) * cuda::kBatch;
        for (a.offset = 0; a.offset < sliceLen; a.offset += a.len) {
          if (splat) {
            dim3 grid((a.rectW + 31) / 32, (a.rectH + 31) / 32, static_cast<unsigned>(slices));
            if (unit)
              cuda::splatKernel<true><<<grid, 256, 0, stream_>>>(a);
            else
              cuda::splatKernel<false><<<grid, 256, 0, stream_>>>(a);
          } else {
            dim3 grid((a.rectW + 15) / 16, (a.rectH + 15) / 16, static_cast<unsigned>(slices));
            if (tex)
              cuda::gatherKernel<true><<<grid, dim3(16, 16), 0, stream_>>>(a);
            else
              cuda::gatherKernel<false><<<grid, dim3(16, 16), 0, stream_>>>(a);
          }
          check(cudaGetLastError(), "gather/splat launch");
          ++launches;
        }
        pairs += rectPixels * groupN;
        dim3 rb(32, 8), rg((a.rectW + 31) / 32, (a.rectH + 7) / 8);
        cuda::reduceSlices<<<rg, rb, 0, stream_>>>(partSum_.as<float>(), partComp_.as<float>(),
                                                    static_cast<int>(slices), a.rectX0, a.rectY0, a.rectW, a.rectH,
                                                    g.width, sum_.as<float>(), comp_.as<float>());
        check(cudaGetLastError(), "slice reduction launch");
        notes_ << "rect " << a.rectW << "x" << a.rectH << " in " << slices << " slices of " << sliceLen << "; ";
      }
      cuda::finishKahan<<<static_cast<unsigned>((pixels + 255) / 256), 256, 0, stream_>>>(
          sum_.as<float>(), comp_.as<float>(), image_.as<float>(), pixels);
      check(cudaGetLastError(), "finish launch");
      check(cudaMemcpyAsync(pinDown_.as<float>() + m * pixels, image_.ptr, pixels * sizeof(float),
                            cudaMemcpyDeviceToHost, stream_),
            "image download");
    }
    notes_ << (tex ? "hardware texture trilinear (8-bit weights)" : "software trilinear (float)") << ", "
           << groups_.size() << " specimen rectangle(s), " << skipped << " skipped, " << launches << " launch(es), "
           << pairs << " pairs";
  }

  // ---- fourier and fourier-paper ----
  cufftHandle plan(cufftType type, int nx, int ny, int batch) {
    auto key = std::make_tuple(static_cast<int>(type), nx, ny, batch);
    auto it = plans_.find(key);
    if (it != plans_.end()) return it->second;
    cufftHandle h;
    checkFft(cufftCreate(&h), "cufftCreate");
    checkFft(cufftSetAutoAllocation(h, 0), "cufftSetAutoAllocation");
    int n[2] = {ny, nx};
    size_t ws = 0;
    cufftResult r = cufftMakePlanMany(h, 2, n, nullptr, 1, 0, nullptr, 1, 0, type, batch, &ws);
    if (r != CUFFT_SUCCESS) {
      cufftDestroy(h);
      checkFft(r, "cufftMakePlanMany");
    }
    checkFft(cufftSetStream(h, stream_), "cufftSetStream");
    if (ws > work_.bytes) {
      check(cudaStreamSynchronize(stream_), "work area");
      budget_.ensure(work_, ws, "the cuFFT work area");
    }
    plans_[key] = h;
    return h;
  }
  cufftHandle planReady(cufftType type, int nx, int ny, int batch) {
    cufftHandle h = plan(type, nx, ny, batch);
    checkFft(cufftSetWorkArea(h, work_.ptr), "cufftSetWorkArea");
    return h;
  }

  // The PSF the Fourier engines convolve with: the original when pixels lie on its lateral grid,
  // else resampled onto the pixel grid once (cached until the PSF or pixel size changes).
  const Psf& fourierPsf(double pixelUm, const float*& dev) {
    const Psf& p = psfWork_;
    if (std::fabs(pixelUm - p.dxUm) <= 1e-9 * p.dxUm && std::fabs(pixelUm - p.dyUm) <= 1e-9 * p.dyUm) {
      dev = psfDev_.as<float>();
      return p;
    }
    if (fourierPsfPixelUm_ != pixelUm) {
      fourierPsf_ = resamplePsfLaterally(psfHost_, pixelUm);
      PsfBox box = lateralCrop(fourierPsf_, 0, fourierPsf_.nz - 1, 1.0);
      if (!box.empty()) fourierPsf_ = cropPsf(fourierPsf_, box, false);
      budget_.ensure(fourierPsfDev_, fourierPsf_.data.size() * sizeof(float), "the resampled PSF");
      check(cudaMemcpy(fourierPsfDev_.ptr, fourierPsf_.data.data(), fourierPsf_.data.size() * sizeof(float),
                       cudaMemcpyHostToDevice),
            "resampled PSF upload");
      fourierPsfPixelUm_ = pixelUm;
      spectraKey_ = {};
    edgeKey_ = nullptr;
      edgeKey_ = nullptr;
    }
    notes_ << "PSF resampled laterally to the pixel grid (" << psfHost_.nx << "x" << psfHost_.ny << " -> "
           << fourierPsf_.nx << "x" << fourierPsf_.ny << "): exact against a gather on the resampled PSF; ";
    dev = fourierPsfDev_.as<float>();
    return fourierPsf_;
  }

  // One deposit shared by a set of focal planes: plane m reads slab sigma through PSF plane
  // sigma + shift[m] (fourier, step a multiple of dz) or planeOfSlab (fourier-paper).
  struct Job {
    std::vector<int> planeIndex;  // into the request's focal planes
    std::vector<int> shift;       // fourier: PSF plane = sigma + shift
    double zRef = 0;              // fourier: the focal z the slabs are indexed against
    bool exactAxial = false;
  };

  void renderFourier(const RenderRequest& rq, RenderReport& report) {
    const ImageGeometry& g = rq.geometry;
    const bool paper = algorithm_ == "fourier-paper";
    const float* psfDev = nullptr;
    const Psf& p = fourierPsf(g.pixelUm, psfDev);
    const int nx = fftSize(g.width + p.nx - 1), ny = fftSize(g.height + p.ny - 1);
    const size_t cells = static_cast<size_t>(nx) * ny, bins = static_cast<size_t>(nx / 2 + 1) * ny;
    const size_t pixels = g.pixelCount();
    const size_t planes = rq.focalZUm.size();

    // Jobs: fourier deposits once for planes a whole number of PSF steps apart; fourier-paper, as on
    // the CPU, once per plane.
    std::vector<Job> jobs;
    {
      for (size_t m = 0; m < planes; ++m) {
        bool placed = false;
        for (Job& j : jobs) {
          if (paper) break;
          double s = (rq.focalZUm[m] - j.zRef) / p.dzUm;
          if (std::fabs(s - std::round(s)) < 1e-6) {
            j.planeIndex.push_back(static_cast<int>(m));
            j.shift.push_back(static_cast<int>(std::lround(s)));
            placed = true;
            break;
          }
        }
        if (!placed) {
          Job j;
          j.zRef = rq.focalZUm[m];
          j.planeIndex.push_back(static_cast<int>(m));
          j.shift.push_back(0);
          jobs.push_back(j);
        }
      }
      // Shared deposits interpolate towards zero beyond the first and last PSF planes, where the
      // convention has a step: a job that could see a non-zero edge plane is split into single planes.
      double zmin = groups_[0].zmin, zmax = groups_[0].zmax;
      for (const Group& gr : groups_) zmin = std::min(zmin, gr.zmin), zmax = std::max(zmax, gr.zmax);
      std::vector<Job> split;
      for (Job& j : jobs) {
        int lo = *std::min_element(j.shift.begin(), j.shift.end()), hi = *std::max_element(j.shift.begin(), j.shift.end());
        double w0 = j.zRef / p.dzUm + p.cz, uLo = w0 - zmax / p.dzUm + lo, uHi = w0 - zmin / p.dzUm + hi;
        bool step = (uLo < 0 && uHi > -1 && planeNonzero(p, 0)) || (uHi > p.nz - 1 && uLo < p.nz && planeNonzero(p, p.nz - 1));
        if (j.planeIndex.size() > 1 && step) {
          for (size_t q = 0; q < j.planeIndex.size(); ++q) {
            Job one;
            one.zRef = rq.focalZUm[j.planeIndex[q]];
            one.planeIndex = {j.planeIndex[q]};
            one.shift = {0};
            split.push_back(one);
          }
        } else {
          split.push_back(j);
        }
      }
      jobs = split;
      for (Job& j : jobs) j.exactAxial = j.planeIndex.size() == 1;
    }

    // PSF spectra for this padded size (cached).
    budget_.ensure(image_, pixels * sizeof(float), "the image");
    const auto key = std::make_tuple(nx, ny, static_cast<const void*>(psfDev));
    const size_t spectraBytes = static_cast<size_t>(p.nz) * bins * sizeof(cufftComplex);
    bool spectraCached = spectraKey_ == key;
    if (!spectraCached) budget_.ensure(spectra_, spectraBytes, "the PSF spectra");

    long long convolved = 0, skipped = 0;
    int groupsRun = 0;
    for (const Job& job : jobs) {
      // The slabs this job needs: per specimen group, the slab index range; empty slabs skipped.
      int sigLo = INT32_MAX, sigHi = INT32_MIN;
      std::vector<std::pair<int, int>> ranges;
      int shiftMin = 0, shiftMax = 0;
      if (!paper) {
        shiftMin = *std::min_element(job.shift.begin(), job.shift.end());
        shiftMax = *std::max_element(job.shift.begin(), job.shift.end());
      }
      const double wRef = job.zRef / p.dzUm + p.cz;
      for (const Group& gr : groups_) {
        int a, b;
        double wlo = wRef - gr.zmax / p.dzUm, whi = wRef - gr.zmin / p.dzUm;
        if (paper) {
          wlo = std::max(wlo, 0.0);
          whi = std::min(whi, p.nz - 1.0);
          if (wlo > whi) continue;
          a = static_cast<int>(std::floor(4 * wlo));
          b = static_cast<int>(std::floor(4 * whi));
        } else {
          a = static_cast<int>(std::floor(wlo));
          b = static_cast<int>(std::floor(whi)) + 1;
          a = std::max(a, -shiftMax);
          b = std::min(b, p.nz - 1 - shiftMin);
        }
        if (a > b) continue;
        ranges.push_back({a, b});
        sigLo = std::min(sigLo, a);
        sigHi = std::max(sigHi, b);
      }
      // PSF taps of each slab for each focal plane of the job: fourier, plane sigma + shift; fourier-paper,
      // the PSF interpolated at the quarter slab's centre (sigma + 0.5) / 4, as fourier-paper/cpu.
      struct Taps {
        int k0 = -1, k1 = -1;
        float c0 = 0, c1 = 0;
      };
      auto tapsOf = [&](int sigma, size_t jm) {
        Taps t;
        if (paper) {
          double uc = (sigma + 0.5) / 4;
          int k = static_cast<int>(std::floor(uc));
          float w = static_cast<float>(uc - k);
          if (k >= 0 && k < p.nz) t.k0 = k, t.c0 = 1 - w;
          if (w > 0 && k + 1 >= 0 && k + 1 < p.nz) t.k1 = k + 1, t.c1 = w;
        } else {
          int k = sigma + job.shift[jm];
          if (k >= 0 && k < p.nz) t.k0 = k, t.c0 = 1;
        }
        return t;
      };
      auto planeOf = [&](int sigma, size_t jm) {
        Taps t = tapsOf(sigma, jm);
        return t.k0 >= 0 || t.k1 >= 0 ? 0 : -1;
      };
      std::vector<int> slabs;
      if (!ranges.empty()) {
        std::vector<char> used(static_cast<size_t>(sigHi - sigLo + 1), 0);
        for (auto& r : ranges)
          for (int s = r.first; s <= r.second; ++s) used[s - sigLo] = 1;
        for (int s = sigLo; s <= sigHi; ++s) {
          if (!used[s - sigLo]) continue;
          bool any = false;
          for (size_t jm = 0; jm < job.planeIndex.size(); ++jm) any = any || planeOf(s, jm) >= 0;
          if (any) slabs.push_back(s);
        }
      }
      if (!paper) skipped += static_cast<long long>(p.nz) * job.planeIndex.size();
      const int nSlabs = static_cast<int>(slabs.size());
      // Memory: per slab a fixed-point grid, a float grid and its spectrum; per plane an accumulator.
      const size_t perSlab = cells * (sizeof(long long) + sizeof(float)) + bins * sizeof(cufftComplex) +
                             cells * sizeof(double);  // + room for cuFFT's work area
      const size_t fixedBytes = job.planeIndex.size() * bins * sizeof(cufftComplex) + cells * sizeof(float);
      size_t have = budget_.available() + grid_.bytes + real_.bytes + slabSpec_.bytes + acc_.bytes + full_.bytes;
      size_t needOne = fixedBytes + perSlab;
      if (have < needOne)
        throw Error(name() + ": not enough GPU memory: one " + std::to_string(nx) + "x" + std::to_string(ny) +
                    " slab needs " + std::to_string(needOne) + " bytes beyond the PSF spectra (" +
                    std::to_string(spectraBytes) + " bytes), " + std::to_string(have) + " bytes available");
      // Slots: slabs transformed per batched R2C; fewer than needed splits the work into slab groups.
      const int want = std::max(1, spectraCached ? nSlabs : std::max(nSlabs, p.nz));
      const size_t launchCap = std::max<size_t>(1, (size_t(1) << 28) / cells);
      const int slots = static_cast<int>(std::min<size_t>({static_cast<size_t>(want), (have - fixedBytes) / perSlab, launchCap}));
      ensureSlabBuffers(slots, cells, bins, job.planeIndex.size());

      if (!spectraCached) {
        for (int k0 = 0; k0 < p.nz; k0 += slots) {
          int count = std::min(slots, p.nz - k0);
          size_t total = cells * count;
          cuda::padPsfPlanes<<<static_cast<unsigned>((total + 255) / 256), 256, 0, stream_>>>(
              psfDev, p.nx, p.ny, k0, count, nx, ny, real_.as<float>(), static_cast<float>(1.0 / cells));
          check(cudaGetLastError(), "PSF padding launch");
          checkFft(cufftExecR2C(planReady(CUFFT_R2C, nx, ny, count), real_.as<cufftReal>(),
                                spectra_.as<cufftComplex>() + static_cast<size_t>(k0) * bins),
                   "PSF spectra R2C");
        }
        spectraKey_ = key;
        spectraCached = true;
        notes_ << "PSF spectra computed for " << nx << "x" << ny << "; ";
      }

      // Slab maps and taps of every slab group, in one small upload: per group the map (padded to 4 ints),
      // then nPlanes x count taps (int4).
      const size_t nPlanes = job.planeIndex.size();
      std::vector<size_t> offset, tapOffset;
      size_t smallInts = 0;
      for (int first = 0; first < nSlabs; first += slots) {
        const int count = std::min(slots, nSlabs - first);
        offset.push_back(smallInts);
        smallInts += (slabs[first + count - 1] - slabs[first] + 1 + 3) / 4 * 4;
        tapOffset.push_back(smallInts);
        smallInts += 4 * count * nPlanes;
      }
      if (&job != &jobs.front()) check(cudaStreamSynchronize(stream_), "slab map staging");  // still in flight
      cuda::MemoryBudget::ensurePinned(pinSmall_, std::max<size_t>(smallInts, 1) * sizeof(int));
      budget_.ensure(small_, std::max<size_t>(smallInts * sizeof(int), 4096), "the slab map");
      for (int first = 0, gi = 0; first < nSlabs; first += slots, ++gi) {
        const int count = std::min(slots, nSlabs - first);
        const int mapLen = slabs[first + count - 1] - slabs[first] + 1;
        int* hmap = pinSmall_.as<int>() + offset[gi];
        std::fill(hmap, hmap + mapLen, -1);
        for (int s = 0; s < count; ++s) hmap[slabs[first + s] - slabs[first]] = s;
        int* htap = pinSmall_.as<int>() + tapOffset[gi];
        for (size_t jm = 0; jm < nPlanes; ++jm)
          for (int s = 0; s < count; ++s) {
            Taps t = tapsOf(slabs[first + s], jm);
            int* e = htap + 4 * (jm * count + s);
            e[0] = t.k0;
            e[1] = t.k1;
            std::memcpy(e + 2, &t.c0, sizeof(float));
            std::memcpy(e + 3, &t.c1, sizeof(float));
            if (t.k0 >= 0 || t.k1 >= 0) {
              ++convolved;
              if (!paper) --skipped;
            }
          }
      }
      if (smallInts)
        check(cudaMemcpyAsync(small_.ptr, pinSmall_.ptr, smallInts * sizeof(int), cudaMemcpyHostToDevice, stream_),
              "slab map upload");

      const double scale = fixedPointScale();
      for (int first = 0, gi = 0; first < nSlabs; first += slots, ++gi) {
        const int count = std::min(slots, nSlabs - first);
        const int mapLen = slabs[first + count - 1] - slabs[first] + 1;
        const int* dmap = small_.as<int>() + offset[gi];
        const int4* dtaps = reinterpret_cast<const int4*>(small_.as<int>() + tapOffset[gi]);
        ++groupsRun;
        if (!gridClean_) check(cudaMemsetAsync(grid_.ptr, 0, grid_.bytes, stream_), "memset");
        gridClean_ = false;
        cuda::DepositArgs d{};
        d.f = fluoView();
        d.pc0x = g.pixelCentreX(0);
        d.pc0y = g.pixelCentreY(0);
        d.invDx = 1 / p.dxUm;
        d.invDy = 1 / p.dyUm;
        d.cx = p.cx;
        d.cy = p.cy;
        d.wFocal = wRef;
        d.invDz = 1 / p.dzUm;
        d.nz = p.nz;
        d.exactAxial = job.exactAxial ? 1 : 0;
        d.paper = paper ? 1 : 0;
        d.pnx = p.nx;
        d.pny = p.ny;
        d.lx = g.width + p.nx - 1;
        d.ly = g.height + p.ny - 1;
        d.gridNx = nx;
        d.slabCells = cells;
        d.sigmaMin = slabs[first];
        d.mapLen = mapLen;
        d.map = dmap;
        d.grid = grid_.as<long long>();
        d.scale = scale;
        const long long chunk = std::max<long long>(1, options_.maxFluorophoresPerLaunch);
        for (long long b = 0; b < static_cast<long long>(nFluo_); b += chunk) {
          d.begin = b;
          d.end = std::min<long long>(nFluo_, b + chunk);
          cuda::depositKernel<<<static_cast<unsigned>((d.end - d.begin + 255) / 256), 256, 0, stream_>>>(d);
          check(cudaGetLastError(), "deposit launch");
        }
        const size_t total = cells * count;
        cuda::fixedToFloat<<<static_cast<unsigned>((total + 255) / 256), 256, 0, stream_>>>(
            grid_.as<long long>(), real_.as<float>(), total, 1 / scale);
        check(cudaGetLastError(), "fixed-point launch");
        gridClean_ = true;
        checkFft(cufftExecR2C(planReady(CUFFT_R2C, nx, ny, count), real_.as<cufftReal>(), slabSpec_.as<cufftComplex>()),
                 "slab R2C");
        for (size_t jm = 0; jm < job.planeIndex.size(); ++jm) {
          cuda::multiplyAccumulate<<<static_cast<unsigned>((bins + 255) / 256), 256, 0, stream_>>>(
              slabSpec_.as<cufftComplex>(), count, dtaps + jm * count,
              spectra_.as<cufftComplex>(), bins, acc_.as<cufftComplex>() + jm * bins, first > 0 ? 1 : 0);
          check(cudaGetLastError(), "multiply-accumulate launch");
        }
      }
      for (size_t jm = 0; jm < job.planeIndex.size(); ++jm) {
        const size_t m = job.planeIndex[jm];
        if (nSlabs == 0) {
          check(cudaMemsetAsync(image_.ptr, 0, pixels * sizeof(float), stream_), "memset");
        } else {
          checkFft(cufftExecC2R(planReady(CUFFT_C2R, nx, ny, 1), acc_.as<cufftComplex>() + jm * bins,
                                full_.as<cufftReal>()),
                   "C2R");
          dim3 blk(32, 8), grd((g.width + 31) / 32, (g.height + 7) / 8);
          cuda::cropImage<<<grd, blk, 0, stream_>>>(full_.as<float>(), nx, p.nx, p.ny, g.width, g.height,
                                                     image_.as<float>());
          check(cudaGetLastError(), "crop launch");
          if (!paper && edgeNonzero(p)) edgeCorrect(rq.focalZUm[m], p, psfDev, g);
        }
        check(cudaMemcpyAsync(pinDown_.as<float>() + m * pixels, image_.ptr, pixels * sizeof(float),
                              cudaMemcpyDeviceToHost, stream_),
              "image download");
      }
    }
    report.slabsConvolved = convolved;
    report.slabsSkipped = paper ? 0 : std::max(0LL, skipped);
    notes_ << "fft " << nx << "x" << ny << ", " << jobs.size() << " deposit(s), " << groupsRun
           << " slab group(s), fixed-point deposits";
    if (paper) notes_ << ", nearest pixel, slabs " << 0.25 * p.dzUm << " um";
  }

  // True when the outermost lateral ring of the Fourier PSF holds a non-zero voxel (cached per PSF).
  bool edgeNonzero(const Psf& p) {
    if (edgeKey_ == &p.data && edgeKeySize_ == p.data.size() && edgeKeyNx_ == p.nx) return edgeNonzero_;
    bool any = false;
    for (int k = 0; k < p.nz && !any; ++k)
      for (int j = 0; j < p.ny && !any; ++j)
        for (int i = 0; i < p.nx && !any; ++i)
          if ((i == 0 || j == 0 || i == p.nx - 1 || j == p.ny - 1) && p.at(i, j, k) != 0.0f) any = true;
    maxAbsPsf_ = 0;
    for (float v : p.data) maxAbsPsf_ = std::max<double>(maxAbsPsf_, std::fabs(v));
    edgeKey_ = &p.data;
    edgeKeySize_ = p.data.size();
    edgeKeyNx_ = p.nx;
    edgeNonzero_ = any;
    return any;
  }

  // Subtracts the edge strips' spurious values from image_ for focal plane zf (see edgeCorrection).
  void edgeCorrect(double zf, const Psf& p, const float* psfDev, const ImageGeometry& g) {
    const size_t pixels = g.pixelCount();
    if (corr_.bytes < pixels * sizeof(long long)) {
      budget_.ensure(corr_, pixels * sizeof(long long), "the edge correction");
      check(cudaMemsetAsync(corr_.ptr, 0, corr_.bytes, stream_), "memset");
    }
    cuda::EdgeArgs e{};
    e.f = fluoView();
    e.psf = psfDev;
    e.nx = p.nx;
    e.ny = p.ny;
    e.nz = p.nz;
    e.pc0x = g.pixelCentreX(0);
    e.pc0y = g.pixelCentreY(0);
    e.invDx = 1 / p.dxUm;
    e.invDy = 1 / p.dyUm;
    e.cx = p.cx;
    e.cy = p.cy;
    e.wFocal = zf / p.dzUm + p.cz;
    e.invDz = 1 / p.dzUm;
    e.width = g.width;
    e.height = g.height;
    e.corr = corr_.as<long long>();
    double bound = std::max(1.0, static_cast<double>(nFluo_)) * std::max(maxAbsBrightness_, 1e-30) *
                   std::max(maxAbsPsf_, 1e-30);
    e.scale = std::ldexp(1.0, 62 - static_cast<int>(std::ceil(std::log2(bound))) - 1);
    const long long chunk = std::max<long long>(1, options_.maxFluorophoresPerLaunch / 4);
    for (long long b = 0; b < static_cast<long long>(nFluo_); b += chunk) {
      e.begin = b;
      e.end = std::min<long long>(nFluo_, b + chunk);
      cuda::edgeCorrection<<<static_cast<unsigned>((e.end - e.begin + 127) / 128), 128, 0, stream_>>>(e);
      check(cudaGetLastError(), "edge correction launch");
    }
    cuda::addCorrection<<<static_cast<unsigned>((pixels + 255) / 256), 256, 0, stream_>>>(
        image_.as<float>(), corr_.as<long long>(), pixels, 1 / e.scale);
    check(cudaGetLastError(), "edge correction launch");
    if (!edgeNoted_) notes_ << "edge strips corrected (non-zero PSF border); ";
    edgeNoted_ = true;
  }

  void ensureSlabBuffers(int slots, size_t cells, size_t bins, size_t planes) {
    if (grid_.bytes < slots * cells * sizeof(long long)) {
      check(cudaStreamSynchronize(stream_), "grid");
      budget_.release(grid_);
      budget_.ensure(grid_, slots * cells * sizeof(long long), "the fixed-point slab grid");
      gridClean_ = false;
    }
    budget_.ensure(real_, slots * cells * sizeof(float), "the slab grid");
    budget_.ensure(slabSpec_, slots * bins * sizeof(cufftComplex), "the slab spectra");
    budget_.ensure(acc_, planes * bins * sizeof(cufftComplex), "the spectral accumulator");
    budget_.ensure(full_, cells * sizeof(float), "the convolution output");
  }

  // A power of two such that n * max|b| * scale < 2^62: no cell can overflow int64.
  double fixedPointScale() const {
    double bound = std::max(1.0, static_cast<double>(nFluo_)) * std::max(maxAbsBrightness_, 1e-30);
    return std::ldexp(1.0, 62 - static_cast<int>(std::ceil(std::log2(bound))) - 1);
  }

  std::string algorithm_;
  Options options_;
  cuda::MemoryBudget budget_;
  cudaStream_t stream_ = nullptr;
  cudaEvent_t ev0_ = nullptr, ev1_ = nullptr;
  std::string deviceName_;
  std::ostringstream notes_;
  // Fluorophores on the device.
  const Fluorophores* residentFluo_ = nullptr;
  size_t nFluo_ = 0;
  std::vector<Group> groups_;
  double maxAbsBrightness_ = 0;
  DeviceMemory fluo_;
  // PSF.
  const Psf* residentPsf_ = nullptr;
  Psf psfHost_;  // as given (compared on every render unless assumeInputsUnchanged)
  Psf psfWork_;  // the zero-border crop the engines use
  std::string psfCrop_;
  DeviceMemory psfDev_;
  cudaArray_t texArray_ = nullptr;
  cudaTextureObject_t tex_ = 0;
  Psf fourierPsf_;
  double fourierPsfPixelUm_ = -1;
  DeviceMemory fourierPsfDev_;
  // Fourier.
  std::tuple<int, int, const void*> spectraKey_{};
  DeviceMemory spectra_, grid_, real_, slabSpec_, acc_, full_, small_, work_;
  bool gridClean_ = false;
  std::map<std::tuple<int, int, int, int>, cufftHandle> plans_;
  // Gather and splat.
  DeviceMemory image_, sum_, comp_, partSum_, partComp_, corr_;
  const void* edgeKey_ = nullptr;
  size_t edgeKeySize_ = 0;
  int edgeKeyNx_ = 0;
  bool edgeNonzero_ = false, edgeNoted_ = false;
  double maxAbsPsf_ = 0;
  int multiprocessors_ = 0;
  int multiprocessors() {
    if (!multiprocessors_) check(cudaDeviceGetAttribute(&multiprocessors_, cudaDevAttrMultiProcessorCount, 0), "SMs");
    return multiprocessors_;
  }
  PinnedMemory pinUp_, pinDown_, pinSmall_, pinCamera_;
  DeviceMemory camera_;
  DeviceImage last_;
};

// auto: fourier when pixels lie on the PSF's lateral grid (exact and fastest), else gather.
class CudaAutoEngine : public CudaEngine {
 public:
  explicit CudaAutoEngine(const Options& o)
      : fourier_(std::make_unique<CudaEngineImpl>("fourier", o)), gather_(std::make_unique<CudaEngineImpl>("gather", o)) {}
  std::string name() const override { return "auto/cuda"; }
  Options& options() override { return fourier_->options(); }
  void applyCamera(Image& image, const CameraKernelParams& params, int threads) override {
    fourier_->applyCamera(image, params, threads);
    last_ = fourier_->lastDeviceImage();
  }
  DeviceImage lastDeviceImage() const override { return last_; }
  RenderResult render(const RenderRequest& rq) override {
    gather_->options() = fourier_->options();
    bool onGrid = rq.psf && std::fabs(rq.geometry.pixelUm - rq.psf->dxUm) <= 1e-9 * rq.psf->dxUm &&
                  std::fabs(rq.geometry.pixelUm - rq.psf->dyUm) <= 1e-9 * rq.psf->dyUm;
    // fourier keeps every slab's PSF spectrum on the device; when that does not fit, gather (which
    // needs only the image, the PSF and the fluorophores) renders the same image exactly.
    std::string tooBig;
    if (onGrid) {
      try {
        RenderResult r = fourier_->render(rq);
        last_ = fourier_->lastDeviceImage();
        r.report.notes = "auto chose fourier (pixels on the PSF grid: exact, fastest); " + r.report.notes;
        return r;
      } catch (const cuda::GpuMemoryError& e) {
        tooBig = e.what();
        // Free what fourier had already placed on the device (fluorophores, PSF) for gather.
        const Options keep = fourier_->options();
        fourier_.reset();
        fourier_ = std::make_unique<CudaEngineImpl>("fourier", keep);
      }
    }
    RenderResult r = gather_->render(rq);
    last_ = gather_->lastDeviceImage();
    r.report.notes = std::string("auto chose gather (") +
                     (onGrid ? "fourier did not fit: " + tooBig : std::string("pixels off the PSF grid")) + "); " +
                     r.report.notes;
    return r;
  }

 private:
  std::unique_ptr<CudaEngine> fourier_, gather_;
  DeviceImage last_;
};

}  // namespace

std::unique_ptr<CudaEngine> makeCudaEngineWithOptions(const std::string& algorithm, const CudaEngine::Options& options) {
  if (algorithm == "auto") return std::make_unique<CudaAutoEngine>(options);
  if (algorithm != "gather" && algorithm != "splat" && algorithm != "fourier" && algorithm != "fourier-paper")
    throw Error("algorithm '" + algorithm + "' is not available on backend 'cuda' (choose gather, splat, fourier, "
                "fourier-paper or auto)");
  return std::make_unique<CudaEngineImpl>(algorithm, options);
}

std::unique_ptr<Engine> makeCudaEngine(const std::string& algorithm) {
  return makeCudaEngineWithOptions(algorithm, CudaEngine::Options{});
}

}  // namespace fluorosim
