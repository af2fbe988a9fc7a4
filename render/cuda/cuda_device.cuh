#pragma once
// The device side every CUDA engine shares (docs/cuda.md): its stream and timing events, the memory
// budget, the fluorophores and the cropped PSF on the device (uploads and residency), the PSF
// texture, pinned staging, the image buffer and the camera. render/cuda only (CUDA headers).
#include <sstream>
#include <string>
#include <vector>

#include "render/cuda/cuda_engines.h"
#include "render/cuda/cuda_kernels.cuh"
#include "render/cuda/cuda_util.cuh"

namespace fluorosim {
namespace cuda {

// A run of fluorophores of one specimen, with its bounds (the per-specimen bounding rectangle).
struct Group {
  size_t begin = 0, end = 0;
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0, zmin = 0, zmax = 0;
};

// Runs of equal specimen id in index order; more than 256 runs (interleaved specimens) become one.
std::vector<Group> findGroups(const Fluorophores& f, double& maxAbsBrightness);

// True when PSF plane k holds a non-zero voxel.
bool planeNonzero(const Psf& p, int k);

// Smallest 2^a 3^b 5^c 7^d >= n (sizes cuFFT handles fastest).
int fftSize(int n);

// Same sizes, voxel sizes and centre.
bool samePsfHeader(const Psf& a, const Psf& b);

// The device context of one engine. owner names it in errors ("gather/cuda").
class CudaDevice {
 public:
  CudaDevice(const std::string& owner, const CudaEngine::Options& options);
  ~CudaDevice();
  CudaDevice(const CudaDevice&) = delete;
  CudaDevice& operator=(const CudaDevice&) = delete;

 protected:
  const std::string& deviceName();
  int multiprocessors();

  // Fluorophores as four float arrays [x | y | z | b] on the device, through pinned staging.
  void uploadFluorophores(const Fluorophores& f);
  FluoView fluoView() const;

  // The PSF on the device, cropped to its non-zero lateral window (plus a zero ring where the grid
  // has one): exact, since every lookup outside it is zero either way. A changed PSF drops the
  // texture; returns true then (whatever was derived from the old PSF is stale).
  bool uploadPsf(const Psf& psf);
  // The hardware-trilinear 3D texture of the cropped PSF (gather's measurement variant).
  void ensureTexture();

  // The camera on the device: upload through pinned staging, one kernel per chunk of pixels
  // (each far under the 50 ms launch bound even for EMCCD's gamma draws), download; last_ is the
  // result on the device.
  void runCamera(Image& image, const CameraKernelParams& params);

  std::string owner_;
  CudaEngine::Options options_;
  MemoryBudget budget_;
  cudaStream_t stream_ = nullptr;
  cudaEvent_t ev0_ = nullptr, ev1_ = nullptr;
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
  // The rendered plane (downloaded from here; lastDeviceImage), pinned staging, the camera.
  DeviceMemory image_;
  PinnedMemory pinUp_, pinDown_, pinSmall_, pinCamera_;
  DeviceMemory camera_;
  CudaEngine::DeviceImage last_;

 private:
  std::string deviceName_;
  int multiprocessors_ = 0;
};

}  // namespace cuda
}  // namespace fluorosim
