#pragma once
// The OpenGL engines (docs/gl.md): gather/gl (compute shader, per-pixel loop over the emitters
// binned to its tile in storage buffers, Kahan sums) and splat/gl (the paper's instanced billboards with float
// additive blending). No GL headers here: the factory and the app include this.
#include <memory>
#include <string>

#include "render/engine/engine.h"
#include "render/engine/engine_types.h"

namespace fluorosim {

class HeadlessGlContext;

// Knobs of the GL engines; the defaults meet the 1e-5 contract.
struct GlEngineOptions {
  // Use the current context of the calling thread (the app's GLFW window) instead of a
  // headless EGL one; render() and the destructor must then run with it current.
  bool useCurrentContext = false;
  // Headless context to use; null: the process-wide shared one (sharedHeadlessContext()).
  std::shared_ptr<HeadlessGlContext> context;
  // Hardware trilinear filtering (texture() on GL_LINEAR) instead of 8 texelFetch with float
  // weights: faster, but its ~8-bit weights break 1e-5 (docs/gl.md); for measurement.
  bool hardwareTrilinear = false;
  // gather: at most this many (pixel, emitter) pairs per compute dispatch, so no single
  // dispatch runs past a driver's watchdog.
  long long gatherPairsPerPass = 1LL << 24;
  // gather: at most this many entries of each 16x16 tile's emitter list per dispatch.
  int gatherEmittersPerPass = 256;
  // splat: emitters blended per batch before the batch is added to a Kahan accumulator;
  // 0: one batch per plane (pure float blending, for measuring its error).
  int splatBatch = 1024;
  // applyCamera: at most this many pixels per compute dispatch (watchdog guard); the image does
  // not depend on it.
  long long cameraPixelsPerPass = 1LL << 20;
};

// Both engines also override Engine::applyCamera: the camera of render/camera_kernel.h runs as a
// double-precision compute shader (shaders/camera.comp.glsl) and gives the CPU's image (docs/gl.md).

// gather/gl or splat/gl on a headless EGL context; throws Error when no context can be
// made or the algorithm is not available on GL.
std::unique_ptr<Engine> makeGlEngine(Algorithm algorithm);

// The same with explicit options (context choice, filtering, pass sizes).
std::unique_ptr<Engine> makeGlEngine(Algorithm algorithm, const GlEngineOptions& options);

// The same by name ("gather", "splat"); a name that is not an algorithm gets the same
// "not available on backend 'gl'" Error as the algorithms GL does not have.
std::unique_ptr<Engine> makeGlEngine(const std::string& algorithm);
std::unique_ptr<Engine> makeGlEngine(const std::string& algorithm, const GlEngineOptions& options);

}  // namespace fluorosim
