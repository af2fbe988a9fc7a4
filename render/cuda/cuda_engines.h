#pragma once
// The CUDA engines (docs/cuda.md): gather, splat, fourier and fourier-paper on the GPU, with the
// interface and accuracy contract of render/engine.h. Plain C++: no CUDA header reaches callers.
#include <cstddef>
#include <memory>
#include <string>

#include "render/engine/engine.h"
#include "render/engine/engine_types.h"

namespace fluorosim {

// True when a CUDA device can be used; otherwise false and *why (if given) says what is missing.
bool cudaDeviceAvailable(std::string* why = nullptr);

// Name of CUDA device 0 ("NVIDIA H100 80GB HBM3"); empty when there is none.
std::string cudaDeviceName();

// What a benchmark needs to know about CUDA device 0 (zeros when there is none).
struct CudaDeviceInfo {
  std::string name;
  int multiprocessors = 0;
  double clockGHz = 0;  // SM clock the driver reports as its maximum
  size_t memoryBytes = 0;
  int computeMajor = 0, computeMinor = 0;
};
CudaDeviceInfo cudaDeviceInfo();

// A CUDA engine, with knobs beyond Engine's for tests, benchmarks and the app.
class CudaEngine : public Engine {
 public:
  struct Options {
    // Upper bound of (pixel, fluorophore) pairs one gather/splat launch evaluates; keeps every
    // launch far below the ~50 ms a display driver tolerates. Results do not depend on it.
    long long maxPairsPerLaunch = 1LL << 28;
    // Upper bound of fluorophores one deposit launch handles (fourier engines).
    long long maxFluorophoresPerLaunch = 1LL << 22;
    // Device memory the engine may use, in bytes (0: what the device reports free). Work that does
    // not fit is split (slab groups); work that cannot be split throws Error naming the bytes needed.
    size_t deviceMemoryLimitBytes = 0;
    // The caller promises that the Fluorophores and Psf objects a request points to are not changed
    // while their addresses stay the same: they are then uploaded once and stay on the device
    // (interactive use: moving the focal plane re-uploads nothing). Off: every render re-uploads
    // the fluorophores and compares the PSF with the cached copy.
    bool assumeInputsUnchanged = false;
    // gather only: PSF lookups through the hardware's 3D texture trilinear filter (8-bit fixed-point
    // weights) instead of software trilinear in float. Breaks the 1e-5 contract (docs/cuda.md);
    // kept to measure it.
    bool hardwareTexture = false;
  };
  virtual Options& options() = 0;

  // The image this engine last left on the device: render's last plane, or applyCamera's
  // result. pixels is null when there is none (nothing rendered yet, an empty scene). Valid
  // until the engine's next call; stream is the engine's cudaStream_t.
  struct DeviceImage {
    const float* pixels = nullptr;
    int width = 0, height = 0;
    void* stream = nullptr;
  };
  virtual DeviceImage lastDeviceImage() const = 0;
};

// A GL texture (GL_TEXTURE_2D, GL_R32F, of one image size) that a CUDA
// engine's result goes into without a trip through host memory (CUDA-GL interop:
// cudaGraphicsGLRegisterImage), and through a CPU copy (glTexSubImage2D) where interop is not
// possible: no CUDA device, or a GL driver that is not NVIDIA's (Mesa llvmpipe). Create, use and
// destroy it with the texture's GL context current. Built when OpenGL is found (render/cuda).
class CudaGlTexture {
 public:
  CudaGlTexture(unsigned glTexture, int width, int height);
  ~CudaGlTexture();
  CudaGlTexture(const CudaGlTexture&) = delete;
  CudaGlTexture& operator=(const CudaGlTexture&) = delete;
  // True when the texture is registered with CUDA (device-to-device copies).
  bool interop() const { return resource_ != nullptr; }
  // Why interop is off ("" when on).
  const std::string& why() const { return why_; }
  // Puts an image into the texture: engine's lastDeviceImage() device-to-device when interop is on
  // and it has the texture's size; otherwise host by glTexSubImage2D. host must be that same image
  // (the engine's last render plane or camera result, as returned to the caller): the device path
  // does not read it. The caller's texture binding and unpack alignment are kept.
  // Returns true when the device path was taken. Throws Error on a size mismatch or a CUDA failure.
  bool upload(const Image& host, const CudaEngine* engine);

 private:
  unsigned texture_;
  int width_, height_;
  void* resource_ = nullptr;  // cudaGraphicsResource_t
  std::string why_;
};

// Creates the CUDA engine for an algorithm (gather, splat, fourier, fourier-paper, auto); throws
// Error when no CUDA device is present or the algorithm has no CUDA version (reference).
std::unique_ptr<Engine> makeCudaEngine(Algorithm algorithm);

// As makeCudaEngine, with options.
std::unique_ptr<CudaEngine> makeCudaEngineWithOptions(Algorithm algorithm, const CudaEngine::Options& options);

// The same by name ("gather", ...; parseAlgorithm's names); a name that is not an algorithm gets
// the same "not available on backend 'cuda'" Error as reference.
std::unique_ptr<Engine> makeCudaEngine(const std::string& algorithm);
std::unique_ptr<CudaEngine> makeCudaEngineWithOptions(const std::string& algorithm, const CudaEngine::Options& options);

}  // namespace fluorosim
