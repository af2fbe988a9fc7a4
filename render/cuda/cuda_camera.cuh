#pragma once
// The camera transform on the GPU (docs/camera.md): render/camera_kernel.h's cameraPixel, one
// thread per pixel. Compiled without FMA contraction (CMakeLists.txt) so the arithmetic is the
// host's; results match the CPU bit for bit where the device's log/exp/cos round as glibc's.
#include <cuda_runtime.h>

#include <cstddef>

#include "render/camera/camera_kernel.h"

namespace fluorosim {
namespace cuda {

// Applies cameraPixel to pixels [first, first + count) of a device image (row-major, whole-image
// pixel indices) on the stream.
void launchCamera(float* pixels, size_t first, size_t count, const CameraKernelParams& params, cudaStream_t stream);

}  // namespace cuda
}  // namespace fluorosim
