#pragma once
// What gather/gl and splat/gl share (docs/gl.md): the context, the PSF texture, the Kahan
// accumulator, the per-plane emitters computed on the host, the render loop and the camera shader.
// The algorithms: gl_gather.cpp, gl_splat.cpp. render/gl only (it includes GL headers).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/gl/gl_engines.h"
#include "render/gl/gl_program.h"
#include "render/psf/pixel_table.h"
#include "render/psf/psf_crop.h"

namespace fluorosim {
namespace gl {

// One emitter for one focal plane, as the shaders read it (std430 and vertex attributes).
struct GpuEmitter {
  int32_t basePixel[2];  // floor of the emitter's position in pixels from the image corner
  float c0[2];           // PSF index of basePixel's centre: (0.5 - frac)·pixel/d + c
  int32_t k0;            // PSF slice below the focal plane's offset
  float wz;              // weight of slice k0 + 1
  float brightness;
  float pad;
};
static_assert(sizeof(GpuEmitter) == 32, "std430 layout of Emitter in shaders/gather.comp.glsl");

struct PixelRect {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // inclusive
  bool empty() const { return x1 < x0 || y1 < y0; }
  long long pixels() const { return empty() ? 0 : static_cast<long long>(x1 - x0 + 1) * (y1 - y0 + 1); }
};

// The emitters of one plane, grouped by specimen, with what the passes need.
struct PlaneEmitters {
  std::vector<GpuEmitter> emitters;
  std::vector<size_t> specimenStart;  // segment boundaries; last = emitters.size()
};

// The shared part of both GL engines: context, PSF texture, accumulator, per-plane emitters.
class GlEngineBase : public Engine {
 public:
  explicit GlEngineBase(const GlEngineOptions& o);
  ~GlEngineBase() override;

  // The camera (render/camera_kernel.h) in shaders/camera.comp.glsl: the image goes up as a float
  // storage buffer, is transformed in place in dispatches of at most cameraPixelsPerPass pixels
  // (each flushed on its own, so none runs past a watchdog) and comes back. `threads` is unused.
  void applyCamera(Image& image, const CameraKernelParams& p, int threads) override;

  RenderResult render(const RenderRequest& rq) override;

 protected:
  // One emitter of the pixel-integrated programs (std430 / vertex layout of the PIXEL_INTEGRATED builds of
  // shaders/gather.comp.glsl and splat.*.glsl).
  struct PixelEmitter {
    int32_t basePixel[2];
    float c0[2];  // table coordinate of basePixel's centre from the emitter
    int32_t k0;   // first axial node, of the uploaded ones
    float brightness;
    float a[6];  // axial weights
  };
  static_assert(sizeof(PixelEmitter) == 48, "layout of the pixel-integrated Emitter");
  // The emitters of one plane under the pixel-integrated model, their base pixels and the uploaded nodes.
  struct PixelPlane {
    std::vector<PixelEmitter> emitters;
    std::vector<std::array<int32_t, 2>> base;
    int nodes = 0;  // uploaded table slices
  };

  virtual void renderPlane(const RenderRequest& rq, const PlaneEmitters& plane) = 0;
  // One plane of the pixel-integrated model: the emitters are in emitterBuffer_, the table's nodes in use in
  // the texture that setPixelUniforms binds; reach in pixels from an emitter's base pixel.
  virtual void renderPixelPlane(const RenderRequest& rq, const PixelPlane& plane, const PixelTable& table,
                                int reach) = 0;
  // A stage of a pixel-integrated program: "#define PIXEL_INTEGRATED", shaders/pixel_lookup.glsl, then file.
  GLuint compilePixelShader(GLenum stage, const std::string& file) const;
  void setPixelUniforms(GLuint program, const PixelTable& table, const PixelPlane& plane, int reach) const;
  virtual std::string notes() const = 0;

  // Sets the PSF uniforms of a program using shaders/psf_lookup.glsl and binds the texture.
  void setPsfUniforms(GLuint program) const;

  // The pixels that emitters [b, e) of a plane can reach, clipped to the image.
  PixelRect reachRect(const PlaneEmitters& plane, size_t b, size_t e, const ImageGeometry& g) const;

  // Binds the accumulator to binding 2 for the compute shaders.
  void bindAccumulator() const { glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, accumulator_); }
  // Sizes the accumulator for the image (throws when it exceeds the storage-buffer limit).
  void ensureAccumulator(const ImageGeometry& g);
  // Clears the accumulator / reads it back as the image.
  void clearAccumulator();
  Image readAccumulator(const ImageGeometry& g);

  GlEngineOptions options_;
  GLuint vao_ = 0, emitterBuffer_ = 0, accumulator_ = 0, psfTexture_ = 0;
  GLint maxSsboBytes_ = 0, max3d_ = 0;
  int reachX_ = 0, reachY_ = 0;
  float stepX_ = 1, stepY_ = 1;

 private:
  // Uploads the PSF when it changed and sizes the accumulator for the image.
  void prepare(const RenderRequest& rq);
  // The pixel-integrated model (docs/accuracy.md): the table of render/psf/pixel_table.h as a 3D texture of
  // the nodes in use, 6 x 6 x 6 Lagrange taps per pair in the shaders, the same Kahan accumulator.
  RenderResult renderPixelIntegrated(const RenderRequest& rq);
  PixelPlane pixelPlane(const RenderRequest& rq, const PixelTable& table, int reach, double zf, int& kLo,
                        int& kHi) const;
  // Uploads nodes kLo .. kHi of the table as the slices of pixelTexture_ (when they are not already there).
  void uploadNodes(const std::shared_ptr<PixelTable>& table, int kLo, int kHi);
  GLuint pixelTexture_ = 0;
  std::shared_ptr<PixelTable> uploadedTable_;  // held, so its address stays its own
  int uploadedLo_ = 0, uploadedHi_ = -1;
  // Fluorophore order for every plane: by specimen, then along a Morton curve of 16-pixel
  // tiles, so consecutive emitters are close and each pass's bounding rectangle is small.
  static std::vector<size_t> spatialOrder(const RenderRequest& rq);
  // Emitters that can reach the image at focal plane zf, in `order`, computed in double.
  PlaneEmitters planeEmitters(const RenderRequest& rq, const std::vector<size_t>& order, double zf) const;
  // Compiles the camera program on first use; false when shaders lack doubles (the camera then
  // runs on the CPU, with the same result).
  bool buildCameraProgram();

  GLuint cameraProgram_ = 0, cameraBuffer_ = 0;
  long long maxCameraGroups_ = 65535;
  bool noFp64_ = false;                    // the context has no GL_ARB_gpu_shader_fp64: the camera runs on the CPU
  int psfNx_ = 0, psfNy_ = 0, psfNz_ = 0;  // of the uploaded (cropped) PSF
  Psf uploadedFrom_;                       // the caller's PSF last uploaded
  Psf work_;                               // the cropped PSF the shaders see
  PsfBox box_;
  std::string psfCrop_;
  long long accBytes_ = 0;
  std::string contextDescription_;
};

// gather/gl (gl_gather.cpp) and splat/gl (gl_splat.cpp).
std::unique_ptr<Engine> makeGlGatherEngine(const GlEngineOptions& options);
std::unique_ptr<Engine> makeGlSplatEngine(const GlEngineOptions& options);

}  // namespace gl
}  // namespace fluorosim
