// CUDA-GL interop (CudaGlTexture, render/cuda/cuda_engines.h): a CUDA engine's image reaches a GL
// texture device-to-device on an NVIDIA GL driver, and through the CPU copy elsewhere, with the same
// texels either way. Its own executable: exits 77 (skipped) without a CUDA device or a GL context.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <GL/glew.h>

#include <cstdio>
#include <string>

#include "render/base/error.h"
#include "render/camera/camera.h"
#include "render/cuda/cuda_engines.h"
#include "render/gl/gl_context.h"
#include "render/psf/psf_model.h"

using namespace fluorosim;

namespace {
std::shared_ptr<HeadlessGlContext> gContext;

std::vector<float> readTexture(GLuint tex, int w, int h) {
  std::vector<float> out(static_cast<size_t>(w) * h, -1.0f);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RED, GL_FLOAT, out.data());
  return out;
}
}  // namespace

TEST_CASE("A CUDA engine's image and camera image go into a GL texture unchanged", "[cuda-gl]") {
  ScopedGlContext scope(gContext.get());
  const std::string vendor = reinterpret_cast<const char*>(glGetString(GL_VENDOR));
  PsfSpec ps;
  ps.size = {41, 41, 21};
  ps.voxelUm = {0.065, 0.065, 0.1};
  Psf psf = makeGaussianPsf(ps);
  Fluorophores f;
  for (int i = 0; i < 500; ++i) f.push(-1.5 + 0.006 * i, 0.3 * std::sin(0.1 * i), 0.05 * std::cos(0.3 * i), 1.0f, 0);
  const int w = 96, h = 64;
  RenderRequest rq;
  rq.fluorophores = &f;
  rq.psf = &psf;
  rq.geometry = ImageGeometry::centred(w, h, 0.065);
  rq.focalZUm = {0.0};
  for (const char* algorithm : {"gather", "fourier", "auto"}) {
    INFO(algorithm);
    auto engine = makeCudaEngineWithOptions(algorithm, CudaEngine::Options{});
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R32F, w, h);
    {
      CudaGlTexture t(tex, w, h);
      std::printf("CUDA-GL interop on '%s' (%s): %s\n", vendor.c_str(), algorithm, t.interop() ? "on" : t.why().c_str());
      // An NVIDIA GL driver must give interop; any other driver must fall back, not fail.
      if (vendor.find("NVIDIA") != std::string::npos) CHECK(t.interop());
      Image img = engine->render(rq).stack.planes.at(0);
      CHECK(t.upload(img, engine.get()) == t.interop());
      CHECK(readTexture(tex, w, h) == img.pixels);
      CameraSpec cam;
      applyCameraPreset(cam, CameraModel::Emccd);
      cam.photonsPerFluorophore = 20;
      engine->applyCamera(img, cameraKernelParams(cam, 9));
      CHECK(t.upload(img, engine.get()) == t.interop());
      CHECK(readTexture(tex, w, h) == img.pixels);
      // Without an engine (a CPU render) the host copy is used.
      Image other(rq.geometry);
      other.pixels.assign(other.pixels.size(), 2.5f);
      CHECK_FALSE(t.upload(other, nullptr));
      CHECK(readTexture(tex, w, h) == other.pixels);
      Image wrong(ImageGeometry::centred(8, 8, 0.1));
      CHECK_THROWS_AS(t.upload(wrong, engine.get()), Error);
    }
    glDeleteTextures(1, &tex);
    CHECK(glGetError() == GL_NO_ERROR);
  }
}

int main(int argc, char* argv[]) {
  std::string why;
  if (!cudaDeviceAvailable(&why)) {
    std::printf("fluorosim_cuda_gl_tests: SKIPPED, no CUDA device (%s)\n", why.c_str());
    return 77;
  }
  try {
    gContext = HeadlessGlContext::create();
    ScopedGlContext scope(gContext.get());
    loadGlFunctions();
  } catch (const Error& e) {
    std::printf("fluorosim_cuda_gl_tests: SKIPPED, no GL context (%s)\n", e.what());
    return 77;
  }
  std::printf("fluorosim_cuda_gl_tests: %s, %s\n", cudaDeviceName().c_str(), gContext->description().c_str());
  int rc = Catch::Session().run(argc, argv);
  gContext.reset();
  return rc;
}
