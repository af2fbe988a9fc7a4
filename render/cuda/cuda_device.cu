// The device context of the CUDA engines (render/cuda/cuda_device.cuh) and the device queries of
// render/cuda/cuda_engines.h.
#include "render/cuda/cuda_device.cuh"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/base/error.h"
#include "render/cuda/cuda_camera.cuh"
#include "render/psf/nufft_grid.h"
#include "render/psf/psf_crop.h"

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

namespace cuda {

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
      all.xmin = std::min(all.xmin, g.xmin);
      all.xmax = std::max(all.xmax, g.xmax);
      all.ymin = std::min(all.ymin, g.ymin);
      all.ymax = std::max(all.ymax, g.ymax);
      all.zmin = std::min(all.zmin, g.zmin);
      all.zmax = std::max(all.zmax, g.zmax);
    }
    all.begin = 0;
    all.end = n;
    groups.assign(1, all);
  }
  return groups;
}

bool planeNonzero(const Psf& p, int k) {
  const float* d = p.data.data() + static_cast<size_t>(k) * p.nx * p.ny;
  return std::any_of(d, d + static_cast<size_t>(p.nx) * p.ny, [](float v) { return v != 0.0f; });
}

int fftSize(int n) { return fastSize(n); }

bool samePsfHeader(const Psf& a, const Psf& b) {
  return a.nx == b.nx && a.ny == b.ny && a.nz == b.nz && a.dxUm == b.dxUm && a.dyUm == b.dyUm && a.dzUm == b.dzUm &&
         a.cx == b.cx && a.cy == b.cy && a.cz == b.cz;
}

CudaDevice::CudaDevice(const std::string& owner, const CudaEngine::Options& options)
    : owner_(owner), options_(options), budget_(owner) {
  std::string why;
  if (!cudaDeviceAvailable(&why)) throw Error("backend 'cuda' is not available: " + why);
  check(cudaSetDevice(0), "cudaSetDevice");
  check(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking), "cudaStreamCreate");
  check(cudaEventCreate(&ev0_), "cudaEventCreate");
  check(cudaEventCreate(&ev1_), "cudaEventCreate");
}

CudaDevice::~CudaDevice() {
  cudaStreamSynchronize(stream_);
  if (tex_) cudaDestroyTextureObject(tex_);
  if (texArray_) cudaFreeArray(texArray_);
  for (DeviceMemory* m : {&fluo_, &psfDev_, &image_, &camera_}) budget_.release(*m);
  for (PinnedMemory* m : {&pinUp_, &pinDown_, &pinSmall_, &pinCamera_}) MemoryBudget::releasePinned(*m);
  cudaEventDestroy(ev0_);
  cudaEventDestroy(ev1_);
  cudaStreamDestroy(stream_);
}

const std::string& CudaDevice::deviceName() {
  if (deviceName_.empty()) deviceName_ = cudaDeviceName();
  return deviceName_;
}

int CudaDevice::multiprocessors() {
  if (!multiprocessors_) check(cudaDeviceGetAttribute(&multiprocessors_, cudaDevAttrMultiProcessorCount, 0), "SMs");
  return multiprocessors_;
}

void CudaDevice::uploadFluorophores(const Fluorophores& f) {
  if (options_.assumeInputsUnchanged && residentFluo_ == &f && nFluo_ == f.size()) return;
  residentFluo_ = nullptr;
  validateFluorophores(f);
  nFluo_ = f.size();
  groups_ = findGroups(f, maxAbsBrightness_);
  if (nFluo_ == 0) return;
  const size_t bytes = nFluo_ * 4 * sizeof(float);
  budget_.ensure(fluo_, bytes, "the fluorophores (16 bytes each)");
  MemoryBudget::ensurePinned(pinUp_, bytes);
  check(cudaStreamSynchronize(stream_), "staging");  // the staging buffer may still be in flight
  float* p = pinUp_.as<float>();
  std::memcpy(p, f.x.data(), nFluo_ * sizeof(float));
  std::memcpy(p + nFluo_, f.y.data(), nFluo_ * sizeof(float));
  std::memcpy(p + 2 * nFluo_, f.z.data(), nFluo_ * sizeof(float));
  std::memcpy(p + 3 * nFluo_, f.brightness.data(), nFluo_ * sizeof(float));
  check(cudaMemcpyAsync(fluo_.ptr, p, bytes, cudaMemcpyHostToDevice, stream_), "fluorophore upload");
  residentFluo_ = &f;
}

FluoView CudaDevice::fluoView() const {
  const float* p = fluo_.as<float>();
  return {p, p + nFluo_, p + 2 * nFluo_, p + 3 * nFluo_};
}

bool CudaDevice::uploadPsf(const Psf& psf) {
  if (options_.assumeInputsUnchanged && residentPsf_ == &psf && samePsfHeader(psf, psfHost_)) return false;
  if (psfDev_.ptr && samePsfHeader(psf, psfHost_) &&
      std::memcmp(psf.data.data(), psfHost_.data.data(), psf.data.size() * sizeof(float)) == 0) {
    residentPsf_ = &psf;
    return false;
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
  residentPsf_ = &psf;
  return true;
}

void CudaDevice::ensureTexture() {
  if (tex_) return;
  const Psf& p = psfWork_;
  cudaChannelFormatDesc cd = cudaCreateChannelDesc<float>();
  cudaExtent ext = make_cudaExtent(p.nx, p.ny, p.nz);
  if (p.data.size() * sizeof(float) > budget_.available())
    throw Error(owner_ + ": not enough GPU memory for the PSF texture: needs " +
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

void CudaDevice::runCamera(Image& image, const CameraKernelParams& params) {
  const size_t pixels = image.pixels.size(), bytes = pixels * sizeof(float);
  last_ = CudaEngine::DeviceImage{};
  if (pixels == 0) return;
  budget_.ensure(camera_, bytes, "the camera image (4 bytes per pixel)");
  MemoryBudget::ensurePinned(pinCamera_, bytes);
  check(cudaStreamSynchronize(stream_), "camera staging");
  std::memcpy(pinCamera_.ptr, image.pixels.data(), bytes);
  check(cudaMemcpyAsync(camera_.ptr, pinCamera_.ptr, bytes, cudaMemcpyHostToDevice, stream_), "camera upload");
  constexpr size_t kChunk = size_t(1) << 22;
  for (size_t first = 0; first < pixels; first += kChunk)
    launchCamera(camera_.as<float>(), first, std::min(kChunk, pixels - first), params, stream_);
  check(cudaMemcpyAsync(pinCamera_.ptr, camera_.ptr, bytes, cudaMemcpyDeviceToHost, stream_), "camera download");
  check(cudaStreamSynchronize(stream_), "camera");
  std::memcpy(image.pixels.data(), pinCamera_.ptr, bytes);
  last_ = {camera_.as<float>(), image.geometry.width, image.geometry.height, stream_};
}

}  // namespace cuda
}  // namespace fluorosim
