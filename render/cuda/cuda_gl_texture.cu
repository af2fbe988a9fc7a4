// CudaGlTexture (render/cuda/cuda_engines.h): CUDA-GL interop for the app's image texture, with a
// CPU-copy fallback. The only CUDA source that includes GL headers.
#include <GL/gl.h>
#include <cuda_gl_interop.h>

#include "render/cuda/cuda_engines.h"
#include "render/cuda/cuda_util.cuh"

namespace fluorosim {

CudaGlTexture::CudaGlTexture(unsigned glTexture, int width, int height)
    : texture_(glTexture), width_(width), height_(height) {
  if (!cudaDeviceAvailable(&why_)) return;
  cudaGraphicsResource_t r = nullptr;
  cudaError_t e = cudaGraphicsGLRegisterImage(&r, glTexture, GL_TEXTURE_2D, cudaGraphicsRegisterFlagsWriteDiscard);
  if (e != cudaSuccess) {
    why_ = std::string("cudaGraphicsGLRegisterImage: ") + cudaGetErrorString(e) +
           " (the GL context is not on an NVIDIA driver?)";
    cudaGetLastError();  // clear the error so later CUDA calls do not see it
    return;
  }
  resource_ = r;
}

CudaGlTexture::~CudaGlTexture() {
  if (resource_) cudaGraphicsUnregisterResource(static_cast<cudaGraphicsResource_t>(resource_));
}

bool CudaGlTexture::upload(const Image& host, const CudaEngine* engine) {
  if (host.geometry.width != width_ || host.geometry.height != height_)
    throw Error("GL texture upload: the image is " + std::to_string(host.geometry.width) + "x" +
                std::to_string(host.geometry.height) + ", the texture " + std::to_string(width_) + "x" +
                std::to_string(height_));
  const CudaEngine::DeviceImage d = engine ? engine->lastDeviceImage() : CudaEngine::DeviceImage{};
  if (resource_ && d.pixels && d.width == width_ && d.height == height_) {
    auto res = static_cast<cudaGraphicsResource_t>(resource_);
    auto stream = static_cast<cudaStream_t>(d.stream);
    cuda::check(cudaGraphicsMapResources(1, &res, stream), "map the GL texture");
    cudaArray_t array = nullptr;
    cudaError_t e = cudaGraphicsSubResourceGetMappedArray(&array, res, 0, 0);
    const size_t row = static_cast<size_t>(width_) * sizeof(float);
    if (e == cudaSuccess)
      e = cudaMemcpy2DToArrayAsync(array, 0, 0, d.pixels, row, row, height_, cudaMemcpyDeviceToDevice, stream);
    cudaError_t u = cudaGraphicsUnmapResources(1, &res, stream);
    cuda::check(e, "copy into the GL texture");
    cuda::check(u, "unmap the GL texture");
    cuda::check(cudaStreamSynchronize(stream), "GL texture copy");
    return true;
  }
  // The CPU copy, leaving the caller's texture binding and unpack alignment as they were.
  GLint boundTexture = 0, alignment = 4;
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &boundTexture);
  glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
  while (glGetError() != GL_NO_ERROR) {
  }
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, GL_RED, GL_FLOAT, host.pixels.data());
  const GLenum err = glGetError();
  glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
  glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(boundTexture));
  if (err != GL_NO_ERROR)
    throw Error("GL texture upload: glTexSubImage2D failed (GL error " + std::to_string(err) +
                "; is the texture a " + std::to_string(width_) + "x" + std::to_string(height_) + " GL_R32F?)");
  return false;
}

}  // namespace fluorosim
