#pragma once
// CUDA error checks, device-memory accounting and buffers for the CUDA engines (render/cuda only).
#include <cuda_runtime.h>
#include <cufft.h>

#include <cstddef>
#include <string>

#include "render/base/error.h"

namespace fluorosim {
namespace cuda {

// Throws Error("CUDA: <what>: <cuda message>") on failure; CUDA failures never exit.
inline void check(cudaError_t e, const char* what) {
  if (e != cudaSuccess) throw Error(std::string("CUDA: ") + what + ": " + cudaGetErrorString(e));
}

// Throws Error naming the cuFFT call and its status code.
inline void checkFft(cufftResult r, const char* what) {
  if (r != CUFFT_SUCCESS) throw Error(std::string("cuFFT: ") + what + " failed (status " + std::to_string(r) + ")");
}

// Thrown when work does not fit the device memory an engine may use (the message states the bytes
// needed and available); other engines may still fit (auto falls back from fourier to gather).
class GpuMemoryError : public Error {
 public:
  using Error::Error;
};

// A device allocation; bytes is its capacity.
struct DeviceMemory {
  void* ptr = nullptr;
  size_t bytes = 0;
  template <class T>
  T* as() const {
    return static_cast<T*>(ptr);
  }
};

// A page-locked host allocation (cudaHostAlloc), for asynchronous copies.
struct PinnedMemory {
  void* ptr = nullptr;
  size_t bytes = 0;
  template <class T>
  T* as() const {
    return static_cast<T*>(ptr);
  }
};

// Device memory accounting of one engine: every allocation asks first, and a request that does not
// fit throws Error stating the bytes needed and available.
class MemoryBudget {
 public:
  // limitBytes 0: what the device reports free (less a safety margin).
  explicit MemoryBudget(const std::string& owner) : owner_(owner) {}
  void setLimit(size_t limitBytes) { limit_ = limitBytes; }
  // Bytes that can still be allocated.
  size_t available() const {
    size_t freeB = 0, totalB = 0;
    check(cudaMemGetInfo(&freeB, &totalB), "cudaMemGetInfo");
    const size_t margin = size_t(64) << 20;
    size_t dev = freeB > margin ? freeB - margin : 0;
    if (limit_ == 0) return dev;
    size_t lim = limit_ > used_ ? limit_ - used_ : 0;
    return lim < dev ? lim : dev;
  }
  // Grows m to at least bytes (contents are not kept).
  void ensure(DeviceMemory& m, size_t bytes, const char* what) {
    if (m.bytes >= bytes) return;
    release(m);
    size_t avail = available();
    if (bytes > avail)
      throw GpuMemoryError(owner_ + ": not enough GPU memory for " + what + ": needs " + std::to_string(bytes) +
                  " bytes, " + std::to_string(avail) + " bytes available");
    check(cudaMalloc(&m.ptr, bytes), what);
    m.bytes = bytes;
    used_ += bytes;
  }
  void release(DeviceMemory& m) {
    if (m.ptr) {
      cudaFree(m.ptr);
      used_ -= m.bytes;
    }
    m = DeviceMemory{};
  }
  // Grows a pinned host buffer to at least bytes (contents are not kept).
  static void ensurePinned(PinnedMemory& m, size_t bytes) {
    if (m.bytes >= bytes) return;
    releasePinned(m);
    check(cudaHostAlloc(&m.ptr, bytes, cudaHostAllocDefault), "cudaHostAlloc (pinned staging)");
    m.bytes = bytes;
  }
  static void releasePinned(PinnedMemory& m) {
    if (m.ptr) cudaFreeHost(m.ptr);
    m = PinnedMemory{};
  }
  size_t used() const { return used_; }

 private:
  std::string owner_;
  size_t limit_ = 0;
  size_t used_ = 0;
};

}  // namespace cuda
}  // namespace fluorosim
