#include "render/cuda/cuda_camera.cuh"

#include "render/cuda/cuda_util.cuh"

namespace fluorosim {
namespace cuda {

namespace {
__global__ void cameraKernel(float* pixels, size_t first, size_t count, CameraKernelParams p) {
  const size_t i = first + static_cast<size_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < first + count) pixels[i] = static_cast<float>(cameraPixel(pixels[i], p, static_cast<uint32_t>(i)));
}
}  // namespace

void launchCamera(float* pixels, size_t first, size_t count, const CameraKernelParams& params, cudaStream_t stream) {
  if (count == 0) return;
  const unsigned blocks = static_cast<unsigned>((count + 255) / 256);
  cameraKernel<<<blocks, 256, 0, stream>>>(pixels, first, count, params);
  check(cudaGetLastError(), "camera kernel launch");
}

}  // namespace cuda
}  // namespace fluorosim
