// The camera on GL (shaders/camera.comp.glsl through Engine::applyCamera) against the CPU camera
// (render/camera.cpp) on the same expected images, for every model and output unit.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <set>

#include "render/base/error.h"
#include "render/base/rng.h"
#include "render/camera/camera.h"
#include "render/engine/factory.h"
#include "render/gl/gl_context.h"
#include "render/gl/gl_engines.h"
#include "render/gl/gl_program.h"
#include "render/pipeline/pipeline.h"
#include "tests/render/gl/gl_test_scenes.h"

using namespace fluorosim;

namespace {

// Expected photons over the whole range the camera sees: exact zeros, the inversion/PTRS
// boundary (11.9, 12, 12.1), and a log sweep from 0.01 to 1e5 photons (with the presets' gains
// the top clips at the ADC maximum: sCMOS above ~3.7e4 photons, EMCCD above ~920, CCD above ~1.2e5 e-).
Image sweepImage(int width, int height) {
  Image img(ImageGeometry::centred(width, height, 0.1));
  const float fixed[] = {0.0f, 0.01f, 11.9f, 12.0f, 12.1f, 0.0f, 1e4f, 1e5f};
  for (size_t i = 0; i < img.pixels.size(); ++i) {
    if (i % 16 < 8) {
      img.pixels[i] = fixed[i % 16];
    } else {
      const double t = static_cast<double>((i * 7919) % 4093) / 4092.0;  // scrambled, 0..1
      img.pixels[i] = static_cast<float>(std::pow(10.0, -2.0 + 7.0 * t));
    }
  }
  return img;
}

struct Agreement {
  size_t pixels = 0, differ = 0;
  double maxAbs = 0, maxRel = 0;  // over the differing pixels; rel: |a - b| / max(|a|, |b|)
};

Agreement agreement(const Image& a, const Image& b) {
  Agreement r;
  REQUIRE(a.pixels.size() == b.pixels.size());
  r.pixels = a.pixels.size();
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    if (std::memcmp(&a.pixels[i], &b.pixels[i], sizeof(float)) == 0) continue;
    ++r.differ;
    const double x = a.pixels[i], y = b.pixels[i], d = std::fabs(x - y);
    r.maxAbs = std::max(r.maxAbs, d);
    r.maxRel = std::max(r.maxRel, d / std::max(std::fabs(x), std::fabs(y)));
  }
  return r;
}

CameraSpec cameraOf(const std::string& model, const std::string& units) {
  CameraSpec c;
  applyCameraPreset(c, parseCameraModel(model));
  c.units = parseCameraUnits(units);
  if (c.model == CameraModel::Gaussian) {
    c.gaussianSigma = 2.5;
    c.gaussianMean = 1.0;
  }
  return c;
}

// The bound the tests hold GL to. Bit-identical for at least 99.9 % of pixels. The rest: within
// 1 ADU in adu units (a last-bit difference of a double log/exp/cos moves the analogue value by
// ~1e-13 ADU, which changes floor(x + 0.5) only where x lands that close to a half-integer), and
// within 1e-6 relative in photons and electrons: the same last-bit difference reaches the float
// output at most as one float rounding step (6e-8 relative), so 1e-6 allows a few such steps and
// nothing more. A Poisson count or rejection decision that flips (a uniform within ~1e-16 of its
// threshold, ~1e-12 expected over these tests) would exceed both and fail the test.
void checkAgreement(const Agreement& a, const CameraSpec& c, const std::string& label) {
  INFO(label << ": " << a.differ << " of " << a.pixels << " pixels differ; max abs " << a.maxAbs << ", max rel "
             << a.maxRel);
  CHECK(a.differ * 1000 <= a.pixels);
  if (c.units == CameraUnits::Adu)
    CHECK(a.maxAbs <= 1.0);
  else
    CHECK(a.maxRel <= 1e-6);
}

uint64_t seedOf(int n) { return 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(n + 1); }

}  // namespace

TEST_CASE("GL camera equals the CPU camera for every model and output unit", "[gl][gl-camera]") {
  auto engine = makeEngine("gather", "gl");
  const Image expected = sweepImage(128, 64);
  int n = 0;
  size_t totalDiffer = 0, total = 0;
  for (CameraModel m : allCameraModels()) {
    const std::string model = cameraModelName(m);
    for (const std::string units : {"photons", "electrons", "adu"}) {
      CameraSpec c = cameraOf(model, units);
      c.frame = static_cast<uint32_t>(n * 3);
      const CameraKernelParams params = cameraKernelParams(c, seedOf(n++));
      Image cpu = expected, gl = expected;
      applyCamera(cpu, params, 2);
      engine->applyCamera(gl, params, 0);
      const Agreement a = agreement(gl, cpu);
      totalDiffer += a.differ;
      total += a.pixels;
      std::printf("[gl-camera] %-8s %-9s: %zu of %zu pixels differ from the CPU (max abs %g)\n", model.c_str(),
                  units.c_str(), a.differ, a.pixels, a.maxAbs);
      checkAgreement(a, c, model + " in " + units);
      if ((c.model != CameraModel::None && c.units != CameraUnits::Photons) || c.model == CameraModel::Gaussian) {
        // The noise is really there: pixels of the same expected value (12 photons) differ.
        std::set<float> values;
        for (size_t i = 3; i < gl.pixels.size(); i += 16) values.insert(gl.pixels[i]);
        CHECK(values.size() > 3);
      }
    }
  }
  std::printf("[gl-camera] all models and units: %zu of %zu pixels differ\n", totalDiffer, total);
}

TEST_CASE("GL camera equals the CPU camera with background, scaling and noise stages combined", "[gl][gl-camera]") {
  auto engine = makeEngine("splat", "gl");
  const Image expected = sweepImage(96, 64);
  struct Variant {
    const char* label;
    CameraSpec spec;
  };
  std::vector<Variant> variants;
  {
    CameraSpec c = cameraOf("scmos", "adu");
    c.photonsPerFluorophore = 3.5;
    c.backgroundPhotons = 20;
    c.gaussianSigma = 4;  // the paper's stage on top of a physical camera
    c.gaussianMean = -2;
    variants.push_back({"scmos, scaled, background, extra Gaussian", c});
  }
  {
    CameraSpec c = cameraOf("emccd", "electrons");
    c.emGain = 1000;
    c.readNoiseE = 0;
    c.backgroundPhotons = 0.5;
    variants.push_back({"emccd gain 1000, no read noise", c});
  }
  {
    CameraSpec c = cameraOf("ideal", "adu");
    c.bits = 8;  // clips at 255
    c.gainEPerAdu = 2;
    c.offsetAdu = 10;
    variants.push_back({"ideal, 8-bit ADC", c});
  }
  {
    CameraSpec c = cameraOf("ccd", "adu");
    c.bits = 32;
    c.frame = 0xFFFFFFFFu;
    variants.push_back({"ccd, 32-bit ADC, last frame", c});
  }
  int n = 100;
  for (const Variant& v : variants) {
    const CameraKernelParams params = cameraKernelParams(v.spec, seedOf(n++));
    Image cpu = expected, gl = expected;
    applyCamera(cpu, params, 2);
    engine->applyCamera(gl, params, 0);
    const Agreement a = agreement(gl, cpu);
    std::printf("[gl-camera] %s: %zu of %zu pixels differ\n", v.label, a.differ, a.pixels);
    checkAgreement(a, v.spec, v.label);
  }
}

TEST_CASE("GL engines apply the camera on GL, not through the CPU default", "[gl][gl-camera]") {
  // An engine on the caller's context, called with no context current: the GL override must throw
  // (Engine::applyCamera's CPU default would not), so the tests above compare GL with the CPU.
  std::unique_ptr<Engine> engine;
  {
    ScopedGlContext use(sharedHeadlessContext().get());
    GlEngineOptions o;
    o.useCurrentContext = true;
    engine = makeGlEngine("gather", o);
  }
  Image img = sweepImage(16, 16);
  REQUIRE_THROWS_AS(engine->applyCamera(img, cameraKernelParams(cameraOf("scmos", "adu"), 1), 0), Error);
  {
    ScopedGlContext use(sharedHeadlessContext().get());
    engine.reset();
  }
}

TEST_CASE("GL camera gives the same image however the dispatches are split", "[gl][gl-camera]") {
  const Image expected = sweepImage(100, 37);  // 3700 pixels: not a multiple of the pass or group size
  const CameraKernelParams params = cameraKernelParams(cameraOf("emccd", "adu"), 42);
  GlEngineOptions small;
  small.cameraPixelsPerPass = 1000;
  GlEngineOptions tiny;
  tiny.cameraPixelsPerPass = 1;
  Image whole = expected, split = expected, single = expected;
  makeGlEngine("gather", GlEngineOptions{})->applyCamera(whole, params, 0);
  makeGlEngine("gather", small)->applyCamera(split, params, 0);
  Image head = expected;
  head.pixels.resize(64);  // one pixel per dispatch is slow: check the first 64 pixels
  makeGlEngine("splat", tiny)->applyCamera(head, params, 0);
  CHECK(std::memcmp(whole.pixels.data(), split.pixels.data(), whole.pixels.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(whole.pixels.data(), head.pixels.data(), head.pixels.size() * sizeof(float)) == 0);
  Image empty;
  makeGlEngine("gather", GlEngineOptions{})->applyCamera(empty, params, 0);  // no pixels: nothing to do
  CHECK(empty.pixels.empty());
}

TEST_CASE("GL camera through the pipeline: rendered planes, per-plane frames", "[gl][gl-camera]") {
  gltest::Scene s = gltest::randomScene(21, 200, 2, 48, 40, 0.065, gltest::gaussianPsf(25, 11, 0.065, 0.1));
  auto glEngine = makeEngine("gather", "gl");
  auto cpuEngine = makeEngine("reference", "cpu");  // Engine::applyCamera's default: the CPU
  RenderResult rendered = glEngine->render(s.request());
  REQUIRE(rendered.stack.planes.size() == 3);
  for (const std::string model : {"scmos", "emccd", "gaussian"}) {
    CameraSpec c = cameraOf(model, model == "gaussian" ? "photons" : "adu");
    c.photonsPerFluorophore = 200;
    c.backgroundPhotons = 3;
    c.frame = 7;
    std::vector<Image> onGl = rendered.stack.planes, onCpu = rendered.stack.planes;
    applyCameraToPlanes(*glEngine, onGl, c, 1234, 5);
    applyCameraToPlanes(*cpuEngine, onCpu, c, 1234, 5);
    for (size_t p = 0; p < onGl.size(); ++p) {
      const Agreement a = agreement(onGl[p], onCpu[p]);
      std::printf("[gl-camera] pipeline %s plane %zu: %zu of %zu pixels differ\n", model.c_str(), p, a.differ,
                  a.pixels);
      checkAgreement(a, c, "pipeline " + model + " plane " + std::to_string(p));
    }
    // Every plane has its own draw (frame + offset + plane index).
    CHECK(onGl[0].pixels != onGl[1].pixels);
  }
}

TEST_CASE("GL camera on a 512x512 EMCCD frame: identical to the CPU, timed", "[gl][gl-camera]") {
  auto engine = makeEngine("gather", "gl");
  Image expected = sweepImage(512, 512);
  for (float& v : expected.pixels) v = std::min(v, 2000.0f);  // a realistic EMCCD frame, not mostly clipped
  const CameraKernelParams params = cameraKernelParams(cameraOf("emccd", "adu"), 2024);
  Image warm = sweepImage(8, 8);
  engine->applyCamera(warm, params, 0);  // compiles the program
  Image gl = expected, cpu = expected;
  auto t0 = std::chrono::steady_clock::now();
  engine->applyCamera(gl, params, 0);
  auto t1 = std::chrono::steady_clock::now();
  applyCamera(cpu, params, 0);
  auto t2 = std::chrono::steady_clock::now();
  const Agreement a = agreement(gl, cpu);
  std::printf(
      "[gl-camera] 512x512 emccd adu: GL %.1f ms (upload, dispatch, read-back), CPU (all threads) %.1f ms; "
      "%zu pixels differ\n",
      std::chrono::duration<double, std::milli>(t1 - t0).count(),
      std::chrono::duration<double, std::milli>(t2 - t1).count(), a.differ);
  checkAgreement(a, cameraOf("emccd", "adu"), "512x512 emccd");
}

namespace {

// Runs fsLog (0), fsExp (1) or fsCos (2) of shaders/camera_math.glsl on `values` in a compute shader.
std::vector<double> runMath(int function, const std::vector<double>& values) {
  ScopedGlContext use(sharedHeadlessContext().get());
  const char* body = R"(
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer Values { double values[]; };
uniform int function;
uniform uint count;
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= count) return;
  precise double x = values[i];
  precise double r = function == 0 ? fsLog(x) : (function == 1 ? fsExp(x) : fsCos(x));
  values[i] = r;
}
)";
  GLuint program = linkProgram(
      {compileShaderSources(GL_COMPUTE_SHADER, {{"shaders/camera_math.glsl", embeddedShaders().at("camera_math.glsl")},
                                                {"math test", body}})},
      "math test");
  GLuint buffer = 0;
  glGenBuffers(1, &buffer);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffer);
  glBufferData(GL_SHADER_STORAGE_BUFFER, values.size() * sizeof(double), values.data(), GL_DYNAMIC_COPY);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buffer);
  glUseProgram(program);
  glUniform1i(glGetUniformLocation(program, "function"), function);
  glUniform1ui(glGetUniformLocation(program, "count"), static_cast<GLuint>(values.size()));
  glDispatchCompute(static_cast<GLuint>((values.size() + 63) / 64), 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::vector<double> out(values.size());
  glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, out.size() * sizeof(double), out.data());
  glDeleteBuffers(1, &buffer);
  glDeleteProgram(program);
  checkGlError("math test");
  return out;
}

// Distance in units in the last place between two finite doubles of the same sign.
int64_t ulps(double a, double b) {
  int64_t x, y;
  std::memcpy(&x, &a, 8);
  std::memcpy(&y, &b, 8);
  if ((x < 0) != (y < 0)) return a == b ? 0 : INT64_MAX;
  return x > y ? x - y : y - x;
}

}  // namespace

TEST_CASE("GL double log, exp and cos are within 1 ulp of the host's libm", "[gl][gl-camera]") {
  Rng rng(77, 1, 2);
  std::vector<double> logIn, expIn, cosIn;
  for (int i = 0; i < 20000; ++i) {
    const double u = rng.uniform();
    logIn.push_back(u);                                  // the samplers' arguments: uniforms
    logIn.push_back(1.0 + (u - 0.5) * 1e-5);             // near 1 (fdlibm's |f| < 2^-20 branch included)
    logIn.push_back(std::ldexp(0.5 + u, i % 80));        // counts and hats up to 2^80
    expIn.push_back(-12.0 * u);                          // the Poisson inversion's exp(-mean)
    expIn.push_back((u - 0.5) * 1400.0);                 // the whole finite range
    cosIn.push_back(6.283185307179586 * rng.uniform());  // Box-Muller's angle
  }
  logIn.insert(logIn.end(), {1.0, 2.0, 0.5, 1e-300, 1.0 + 2.220446049250313e-16});
  expIn.insert(expIn.end(), {0.0, 1e-30, -1e-30, 0.3465, 0.3466, 1.0397, 1.0398, -700.0, 700.0});
  cosIn.insert(cosIn.end(),
               {0.0, 0.78539816, 1.5707963267948966, 3.141592653589793, 4.71238898038469, 6.283185307179586, 1e-9});
  struct Fn {
    const char* name;
    int code;
    const std::vector<double>* in;
    double (*host)(double);
  };
  for (const Fn& f : {Fn{"log", 0, &logIn, [](double x) { return std::log(x); }},
                      Fn{"exp", 1, &expIn, [](double x) { return std::exp(x); }},
                      Fn{"cos", 2, &cosIn, [](double x) { return std::cos(x); }}}) {
    const std::vector<double> out = runMath(f.code, *f.in);
    size_t same = 0;
    int64_t worst = 0;
    double worstAt = 0;
    for (size_t i = 0; i < out.size(); ++i) {
      const double want = f.host((*f.in)[i]);
      const int64_t d = ulps(out[i], want);
      same += d == 0 ? 1 : 0;
      if (d > worst) {
        worst = d;
        worstAt = (*f.in)[i];
      }
    }
    std::printf("[gl-camera] GLSL %s: %zu of %zu equal to the host's, worst %lld ulp (at %.17g)\n", f.name, same,
                out.size(), static_cast<long long>(worst), worstAt);
    INFO(f.name << ": worst " << worst << " ulp at " << worstAt);
    CHECK(worst <= 1);
    CHECK(same * 100 >= out.size() * 80);  // fdlibm rounds correctly in most cases (exp: ~90 %)
  }
}
