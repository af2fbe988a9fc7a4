// gather/gl and splat/gl: the image model of docs/conventions.md in GLSL (docs/gl.md).
#include "render/gl/gl_engines.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "render/gl/gl_context.h"
#include "render/gl/gl_program.h"
#include "render/psf_crop.h"
#include "sampling/error.h"

namespace fluorosim {

namespace {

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
  explicit GlEngineBase(const GlEngineOptions& o) : options_(o) {
    if (!options_.useCurrentContext && !options_.context) options_.context = sharedHeadlessContext();
    ScopedGlContext use(options_.context.get());
    if (options_.useCurrentContext) loadGlFunctions();
    contextDescription_ = options_.context ? options_.context->description() : "current context: " + currentGlDescription();
    glGetIntegerv(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &maxSsboBytes_);
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3d_);
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &emitterBuffer_);
    glGenBuffers(1, &accumulator_);
    glGenTextures(1, &psfTexture_);
    FLUOROSIM_GL_CHECK("creating engine objects");
  }

  ~GlEngineBase() override {
    try {
      ScopedGlContext use(options_.context.get());
      glDeleteVertexArrays(1, &vao_);
      glDeleteBuffers(1, &emitterBuffer_);
      glDeleteBuffers(1, &accumulator_);
      glDeleteTextures(1, &psfTexture_);
      if (cameraProgram_) glDeleteProgram(cameraProgram_);
      if (cameraBuffer_) glDeleteBuffers(1, &cameraBuffer_);
    } catch (const Error&) {
      // No context current any more (the app closed it): its objects died with it.
    }
  }

  // The camera (render/camera_kernel.h) in shaders/camera.comp.glsl: the image goes up as a float
  // storage buffer, is transformed in place in dispatches of at most cameraPixelsPerPass pixels
  // (each flushed on its own, so none runs past a watchdog) and comes back. `threads` is unused.
  void applyCamera(Image& image, const CameraKernelParams& p, int /*threads*/) override {
    const size_t n = image.pixels.size();
    if (n == 0) return;
    if (n > 0xFFFFFFFFull) throw Error("gl: camera: an image of " + std::to_string(n) + " pixels exceeds 2^32");
    ScopedGlContext use(options_.context.get());
    if (!buildCameraProgram()) return Engine::applyCamera(image, p, 0);  // no doubles in shaders: the CPU's image
    const long long bytes = static_cast<long long>(n) * sizeof(float);
    if (bytes > maxSsboBytes_)
      throw Error("gl: camera: a " + std::to_string(image.geometry.width) + "x" +
                  std::to_string(image.geometry.height) + " image exceeds this GPU's storage-buffer limit of " +
                  std::to_string(maxSsboBytes_) + " bytes");
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, cameraBuffer_);
    glBufferData(GL_SHADER_STORAGE_BUFFER, bytes, image.pixels.data(), GL_DYNAMIC_COPY);
    FLUOROSIM_GL_CHECK("uploading the camera image");
    const GLuint prog = cameraProgram_;
    glUseProgram(prog);
    auto u = [&](const char* name) { return glGetUniformLocation(prog, name); };
    glUniform1d(u("photonsPerFluorophore"), p.photonsPerFluorophore);
    glUniform1d(u("backgroundPhotons"), p.backgroundPhotons);
    glUniform1d(u("qe"), p.qe);
    glUniform1d(u("readNoiseE"), p.readNoiseE);
    glUniform1d(u("emGain"), p.emGain);
    glUniform1d(u("gainEPerAdu"), p.gainEPerAdu);
    glUniform1d(u("offsetAdu"), p.offsetAdu);
    glUniform1d(u("gaussianSigma"), p.gaussianSigma);
    glUniform1d(u("gaussianMean"), p.gaussianMean);
    glUniform1i(u("physicalNoise"), p.physicalNoise);
    glUniform1i(u("bits"), p.bits);
    glUniform1i(u("units"), p.units);
    glUniform1ui(u("key0"), p.key0);
    glUniform1ui(u("key1"), p.key1);
    glUniform1ui(u("frame"), p.frame);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, cameraBuffer_);
    FLUOROSIM_GL_CHECK("camera uniforms");
    constexpr long long kGroup = 64;  // = the shader's local_size_x
    const long long perPass = std::max<long long>(1, std::min(options_.cameraPixelsPerPass, maxCameraGroups_ * kGroup));
    for (long long first = 0; first < static_cast<long long>(n); first += perPass) {
      const long long count = std::min<long long>(perPass, static_cast<long long>(n) - first);
      glUniform1ui(u("firstPixel"), static_cast<GLuint>(first));
      glUniform1ui(u("pixelCount"), static_cast<GLuint>(count));
      glDispatchCompute(static_cast<GLuint>((count + kGroup - 1) / kGroup), 1, 1);
      glFlush();
      FLUOROSIM_GL_CHECK("camera pass");
    }
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, bytes, image.pixels.data());
    checkGlError("applying the camera");  // once per call in every build
  }

  RenderResult render(const RenderRequest& rq) override {
    validateRequest(rq);
    ScopedGlContext use(options_.context.get());
    auto t0 = std::chrono::steady_clock::now();
    const ImageGeometry& g = rq.geometry;
    prepare(rq);
    RenderResult out;
    out.report.engine = name();
    out.report.threads = 1;
    out.report.psfCrop = psfCrop_;
    std::vector<float> acc(2 * g.pixelCount());
    const std::vector<size_t> order = spatialOrder(rq);
    for (double zf : rq.focalZUm) {
      PlaneEmitters plane = planeEmitters(rq, order, zf);
      float zero[2] = {0.0f, 0.0f};
      glBindBuffer(GL_SHADER_STORAGE_BUFFER, accumulator_);
      glClearBufferData(GL_SHADER_STORAGE_BUFFER, GL_RG32F, GL_RG, GL_FLOAT, zero);
      FLUOROSIM_GL_CHECK("clearing the accumulator");
      if (!plane.emitters.empty()) {
        glBindBuffer(GL_ARRAY_BUFFER, emitterBuffer_);
        glBufferData(GL_ARRAY_BUFFER, plane.emitters.size() * sizeof(GpuEmitter), plane.emitters.data(),
                     GL_STREAM_DRAW);
        FLUOROSIM_GL_CHECK("uploading emitters");
        renderPlane(rq, plane);
      }
      glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
      glBindBuffer(GL_SHADER_STORAGE_BUFFER, accumulator_);
      glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, acc.size() * sizeof(float), acc.data());
      FLUOROSIM_GL_CHECK("reading the image back");
      Image img(g);
      for (size_t p = 0; p < img.pixels.size(); ++p) img.pixels[p] = acc[2 * p];
      out.stack.planes.push_back(std::move(img));
      out.stack.zUm.push_back(zf);
    }
    checkGlError("rendering");  // once per render in every build
    out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.report.notes = notes() + "; trilinear: " +
                       (options_.hardwareTrilinear ? "hardware texture filtering (~8-bit weights, not 1e-5)"
                                                   : "software (8 texelFetch, float weights)") +
                       "; " + contextDescription_;
    return out;
  }

 protected:
  virtual void renderPlane(const RenderRequest& rq, const PlaneEmitters& plane) = 0;
  virtual std::string notes() const = 0;

  // Sets the PSF uniforms of a program using shaders/psf_lookup.glsl and binds the texture.
  void setPsfUniforms(GLuint program) const {
    glUseProgram(program);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_3D, psfTexture_);
    glUniform1i(glGetUniformLocation(program, "psfTexture"), 0);
    glUniform3i(glGetUniformLocation(program, "psfSize"), psfNx_, psfNy_, psfNz_);
    glUniform1i(glGetUniformLocation(program, "hardwareTrilinear"), options_.hardwareTrilinear ? 1 : 0);
    glUniform2f(glGetUniformLocation(program, "pixelStep"), stepX_, stepY_);
    glUniform2i(glGetUniformLocation(program, "reachPixels"), reachX_, reachY_);
  }

  // The pixels that emitters [b, e) of a plane can reach, clipped to the image.
  PixelRect reachRect(const PlaneEmitters& plane, size_t b, size_t e, const ImageGeometry& g) const {
    PixelRect r{g.width, g.height, -1, -1};
    for (size_t n = b; n < e; ++n) {
      r.x0 = std::min(r.x0, plane.emitters[n].basePixel[0]);
      r.x1 = std::max(r.x1, plane.emitters[n].basePixel[0]);
      r.y0 = std::min(r.y0, plane.emitters[n].basePixel[1]);
      r.y1 = std::max(r.y1, plane.emitters[n].basePixel[1]);
    }
    if (b >= e) return PixelRect{};
    r.x0 = std::max(0, r.x0 - reachX_);
    r.y0 = std::max(0, r.y0 - reachY_);
    r.x1 = std::min(g.width - 1, r.x1 + reachX_);
    r.y1 = std::min(g.height - 1, r.y1 + reachY_);
    return r;
  }

  // Binds the accumulator to binding 2 for the compute shaders.
  void bindAccumulator() const { glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, accumulator_); }

  GlEngineOptions options_;
  GLuint vao_ = 0, emitterBuffer_ = 0, accumulator_ = 0, psfTexture_ = 0;
  GLint maxSsboBytes_ = 0, max3d_ = 0;
  int reachX_ = 0, reachY_ = 0;
  float stepX_ = 1, stepY_ = 1;

 private:
  // Uploads the PSF when it changed and sizes the accumulator for the image.
  void prepare(const RenderRequest& rq) {
    const Psf& psf = *rq.psf;
    const ImageGeometry& g = rq.geometry;
    if (psf.nz > max3d_)
      throw Error("gl: the PSF's " + std::to_string(psf.nz) + " slices exceed this GPU's 3D texture limit of " +
                  std::to_string(max3d_));
    const Psf& u = uploadedFrom_;
    if (psf.nx != u.nx || psf.ny != u.ny || psf.nz != u.nz || psf.dxUm != u.dxUm || psf.dyUm != u.dyUm ||
        psf.dzUm != u.dzUm || psf.cx != u.cx || psf.cy != u.cy || psf.cz != u.cz || psf.data != u.data) {
      // All-zero lateral borders are cropped (keeping one zero ring): exact, lookups there are 0.
      box_ = lateralCrop(psf, 0, psf.nz - 1, 1.0);
      if (box_.empty()) box_ = PsfBox{0, 0, 0, 0, 0, psf.nz - 1};  // an all-zero PSF: one voxel of it
      work_ = cropPsf(psf, box_, false);
      if (work_.nx > max3d_ || work_.ny > max3d_)
        throw Error("gl: the PSF's non-zero window (" + std::to_string(work_.nx) + "x" + std::to_string(work_.ny) +
                    ") exceeds this GPU's 3D texture limit of " + std::to_string(max3d_));
      psfCrop_ = "psf " + std::to_string(psf.nx) + "x" + std::to_string(psf.ny) + "x" + std::to_string(psf.nz) +
                 " -> " + std::to_string(work_.nx) + "x" + std::to_string(work_.ny) + "x" +
                 std::to_string(work_.nz) + " (all-zero borders, exact)";
      glBindTexture(GL_TEXTURE_3D, psfTexture_);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
      glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, work_.nx, work_.ny, work_.nz, 0, GL_RED, GL_FLOAT, work_.data.data());
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
      for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
      FLUOROSIM_GL_CHECK("uploading the PSF texture");
      psfNx_ = work_.nx;
      psfNy_ = work_.ny;
      psfNz_ = work_.nz;
      uploadedFrom_ = psf;
    }
    long long accBytes = static_cast<long long>(g.pixelCount()) * 2 * sizeof(float);
    if (accBytes > maxSsboBytes_)
      throw Error("gl: a " + std::to_string(g.width) + "x" + std::to_string(g.height) +
                  " image exceeds this GPU's storage-buffer limit of " + std::to_string(maxSsboBytes_) + " bytes");
    if (accBytes != accBytes_) {
      glBindBuffer(GL_SHADER_STORAGE_BUFFER, accumulator_);
      glBufferData(GL_SHADER_STORAGE_BUFFER, accBytes, nullptr, GL_DYNAMIC_COPY);
      FLUOROSIM_GL_CHECK("allocating the accumulator");
      accBytes_ = accBytes;
    }
    const Psf& w = work_;
    double sx = g.pixelUm / w.dxUm, sy = g.pixelUm / w.dyUm;
    stepX_ = static_cast<float>(sx);
    stepY_ = static_cast<float>(sy);
    // |pixel - basePixel| ≤ reach covers every u in [0, n - 1] (u = d·step + c0, |c0 - c| ≤ step/2).
    reachX_ = static_cast<int>(std::ceil(std::max(std::fabs(w.cx), std::fabs(w.nx - 1 - w.cx)) / sx + 0.5)) + 1;
    reachY_ = static_cast<int>(std::ceil(std::max(std::fabs(w.cy), std::fabs(w.ny - 1 - w.cy)) / sy + 0.5)) + 1;
  }

  // Fluorophore order for every plane: by specimen, then along a Morton curve of 16-pixel
  // tiles, so consecutive emitters are close and each pass's bounding rectangle is small.
  static std::vector<size_t> spatialOrder(const RenderRequest& rq) {
    const Fluorophores& f = *rq.fluorophores;
    const ImageGeometry& g = rq.geometry;
    auto tileKey = [&](size_t n) {
      auto tile = [](double pixels) {
        return static_cast<uint32_t>(std::min(65535.0, std::max(0.0, std::floor(pixels / 16.0) + 1.0)));
      };
      uint32_t tx = tile((f.x[n] - g.originXUm) / g.pixelUm), ty = tile((f.y[n] - g.originYUm) / g.pixelUm);
      uint64_t key = 0;
      for (int b = 0; b < 16; ++b) key |= static_cast<uint64_t>(((tx >> b) & 1u) | (((ty >> b) & 1u) << 1)) << (2 * b);
      return key;
    };
    std::vector<std::pair<uint64_t, size_t>> keyed(f.size());
    for (size_t n = 0; n < f.size(); ++n) keyed[n] = {tileKey(n), n};
    std::stable_sort(keyed.begin(), keyed.end(), [&](const auto& a, const auto& b) {
      if (f.specimen[a.second] != f.specimen[b.second]) return f.specimen[a.second] < f.specimen[b.second];
      return a.first < b.first;
    });
    std::vector<size_t> order(f.size());
    for (size_t n = 0; n < f.size(); ++n) order[n] = keyed[n].second;
    return order;
  }

  // Emitters that can reach the image at focal plane zf, in `order`, computed in double.
  PlaneEmitters planeEmitters(const RenderRequest& rq, const std::vector<size_t>& order, double zf) const {
    const Fluorophores& f = *rq.fluorophores;
    const Psf& psf = work_;
    const ImageGeometry& g = rq.geometry;
    PlaneEmitters out;
    out.emitters.reserve(f.size());
    int32_t lastSpecimen = 0;
    for (size_t n : order) {
      int k0;
      double wz;
      if (f.brightness[n] == 0.0f || !axisWeights((zf - f.z[n]) / psf.dzUm + psf.cz, psf.nz, k0, wz)) continue;
      double px = (f.x[n] - g.originXUm) / g.pixelUm, py = (f.y[n] - g.originYUm) / g.pixelUm;
      double bx = std::floor(px), by = std::floor(py);
      if (bx + reachX_ < 0 || bx - reachX_ >= g.width || by + reachY_ < 0 || by - reachY_ >= g.height) continue;
      GpuEmitter e;
      e.basePixel[0] = static_cast<int32_t>(bx);
      e.basePixel[1] = static_cast<int32_t>(by);
      e.c0[0] = static_cast<float>((0.5 - (px - bx)) * g.pixelUm / psf.dxUm + psf.cx);
      e.c0[1] = static_cast<float>((0.5 - (py - by)) * g.pixelUm / psf.dyUm + psf.cy);
      e.k0 = k0;
      e.wz = static_cast<float>(wz);
      e.brightness = f.brightness[n];
      e.pad = 0;
      if (out.emitters.empty() || f.specimen[n] != lastSpecimen) out.specimenStart.push_back(out.emitters.size());
      lastSpecimen = f.specimen[n];
      out.emitters.push_back(e);
    }
    out.specimenStart.push_back(out.emitters.size());
    return out;
  }

  // Compiles the camera program on first use; false when shaders lack doubles (the camera then
  // runs on the CPU, with the same result).
  bool buildCameraProgram() {
    if (cameraProgram_) return true;
    if (noFp64_) return false;
    bool fp64 = false;
    GLint extensions = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &extensions);
    for (GLint i = 0; i < extensions && !fp64; ++i) {
      const GLubyte* e = glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i));
      fp64 = e && std::strcmp(reinterpret_cast<const char*>(e), "GL_ARB_gpu_shader_fp64") == 0;
    }
    if (!fp64) {
      noFp64_ = true;
      return false;
    }
    cameraProgram_ = linkProgram({compileShaderFiles(GL_COMPUTE_SHADER, {"camera_math.glsl", "camera.comp.glsl"})},
                                 "camera program");
    GLint groups = 0;
    glGetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_COUNT, 0, &groups);
    maxCameraGroups_ = std::max(1, groups);
    glGenBuffers(1, &cameraBuffer_);
    FLUOROSIM_GL_CHECK("building the camera program");
    return true;
  }

  GLuint cameraProgram_ = 0, cameraBuffer_ = 0;
  long long maxCameraGroups_ = 65535;
  bool noFp64_ = false;  // the context has no GL_ARB_gpu_shader_fp64: the camera runs on the CPU
  int psfNx_ = 0, psfNy_ = 0, psfNz_ = 0;  // of the uploaded (cropped) PSF
  Psf uploadedFrom_;                       // the caller's PSF last uploaded
  Psf work_;                               // the cropped PSF the shaders see
  PsfBox box_;
  std::string psfCrop_;
  long long accBytes_ = 0;
  std::string contextDescription_;
};

// Dispatches rect in 8x8 work groups with the rect uniforms set.
void dispatchRect(GLuint program, const PixelRect& r, int imageWidth) {
  glUniform2i(glGetUniformLocation(program, "rectMin"), r.x0, r.y0);
  glUniform2i(glGetUniformLocation(program, "rectSize"), r.x1 - r.x0 + 1, r.y1 - r.y0 + 1);
  glUniform1i(glGetUniformLocation(program, "imageWidth"), imageWidth);
  glDispatchCompute(static_cast<GLuint>((r.x1 - r.x0 + 8) / 8), static_cast<GLuint>((r.y1 - r.y0 + 8) / 8), 1);
}

class GlGatherEngine : public GlEngineBase {
 public:
  explicit GlGatherEngine(const GlEngineOptions& o) : GlEngineBase(o) {
    ScopedGlContext use(options_.context.get());
    program_ = linkProgram({compileShaderFiles(GL_COMPUTE_SHADER, {"psf_lookup.glsl", "gather.comp.glsl"})},
                           "gather program");
    glGenBuffers(1, &tileStartBuffer_);
    glGenBuffers(1, &tileListBuffer_);
    FLUOROSIM_GL_CHECK("building the gather program");
  }
  ~GlGatherEngine() override {
    try {
      ScopedGlContext use(options_.context.get());
      glDeleteProgram(program_);
      glDeleteBuffers(1, &tileStartBuffer_);
      glDeleteBuffers(1, &tileListBuffer_);
    } catch (const Error&) {
    }
  }
  std::string name() const override { return "gather/gl"; }

 protected:
  std::string notes() const override {
    return "compute shader over 16x16 tiles with binned emitter lists, Kahan sums, " + std::to_string(passes_) +
           " passes";
  }

  void renderPlane(const RenderRequest& rq, const PlaneEmitters& plane) override {
    const ImageGeometry& g = rq.geometry;
    constexpr int kTile = 16;  // = the shader's work-group size
    const int tilesX = (g.width + kTile - 1) / kTile, tilesY = (g.height + kTile - 1) / kTile;
    // Bin emitters to the tiles their reach touches (a specimen's emitters only enter tiles of its
    // bounding rectangle), keeping each list in emitter order.
    std::vector<int32_t> start(static_cast<size_t>(tilesX) * tilesY + 1, 0);
    auto tileSpan = [&](const GpuEmitter& e, int& tx0, int& tx1, int& ty0, int& ty1) {
      auto floorDiv = [](int a) { return a >= 0 ? a / kTile : -((-a + kTile - 1) / kTile); };
      tx0 = std::max(0, floorDiv(e.basePixel[0] - reachX_));
      tx1 = std::min(tilesX - 1, floorDiv(e.basePixel[0] + reachX_));
      ty0 = std::max(0, floorDiv(e.basePixel[1] - reachY_));
      ty1 = std::min(tilesY - 1, floorDiv(e.basePixel[1] + reachY_));
    };
    for (const GpuEmitter& e : plane.emitters) {
      int tx0, tx1, ty0, ty1;
      tileSpan(e, tx0, tx1, ty0, ty1);
      for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx) ++start[static_cast<size_t>(ty) * tilesX + tx + 1];
    }
    int maxLen = 0, tminX = tilesX, tminY = tilesY, tmaxX = -1, tmaxY = -1;
    long long activeTiles = 0;
    for (int t = 0; t < tilesX * tilesY; ++t) {
      int len = start[t + 1];
      if (len > 0) {
        ++activeTiles;
        tminX = std::min(tminX, t % tilesX);
        tmaxX = std::max(tmaxX, t % tilesX);
        tminY = std::min(tminY, t / tilesX);
        tmaxY = std::max(tmaxY, t / tilesX);
      }
      maxLen = std::max(maxLen, len);
      start[t + 1] += start[t];
    }
    passes_ = 0;
    if (maxLen == 0) return;
    std::vector<int32_t> list(static_cast<size_t>(start.back()));
    std::vector<int32_t> fill(start.begin(), start.end() - 1);
    for (size_t n = 0; n < plane.emitters.size(); ++n) {
      int tx0, tx1, ty0, ty1;
      tileSpan(plane.emitters[n], tx0, tx1, ty0, ty1);
      for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx) list[fill[static_cast<size_t>(ty) * tilesX + tx]++] = static_cast<int32_t>(n);
    }
    const long long emitterBytes = static_cast<long long>(plane.emitters.size()) * sizeof(GpuEmitter);
    const long long listBytes = static_cast<long long>(list.size()) * sizeof(int32_t);
    if (emitterBytes > maxSsboBytes_ || listBytes > maxSsboBytes_)
      throw Error("gl: gather needs " + std::to_string(std::max(emitterBytes, listBytes)) +
                  " bytes in one storage buffer; this GPU allows " + std::to_string(maxSsboBytes_) +
                  " (use splat/gl or fewer fluorophores)");
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, tileStartBuffer_);
    glBufferData(GL_SHADER_STORAGE_BUFFER, start.size() * sizeof(int32_t), start.data(), GL_STREAM_DRAW);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, tileListBuffer_);
    glBufferData(GL_SHADER_STORAGE_BUFFER, listBytes, list.data(), GL_STREAM_DRAW);
    FLUOROSIM_GL_CHECK("uploading tile lists");
    setPsfUniforms(program_);
    bindAccumulator();
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, emitterBuffer_);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, tileStartBuffer_);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, tileListBuffer_);
    glUniform2i(glGetUniformLocation(program_, "tileMin"), tminX, tminY);
    glUniform1i(glGetUniformLocation(program_, "tilesX"), tilesX);
    glUniform2i(glGetUniformLocation(program_, "imageSize"), g.width, g.height);
    // Multi-pass: every pass takes the next `perPass` entries of every tile's list.
    long long perPass = options_.gatherPairsPerPass / std::max<long long>(1, activeTiles * kTile * kTile);
    perPass = std::max<long long>(1, std::min<long long>(perPass, std::max(1, options_.gatherEmittersPerPass)));
    for (long long offset = 0; offset < maxLen; offset += perPass) {
      glUniform1i(glGetUniformLocation(program_, "listOffset"), static_cast<int>(offset));
      glUniform1i(glGetUniformLocation(program_, "listCount"), static_cast<int>(perPass));
      glDispatchCompute(static_cast<GLuint>(tmaxX - tminX + 1), static_cast<GLuint>(tmaxY - tminY + 1), 1);
      glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
      glFlush();  // each pass reaches the GPU on its own: no single submission runs long
      ++passes_;
      FLUOROSIM_GL_CHECK("gather pass");
    }
  }

 private:
  GLuint program_ = 0, tileStartBuffer_ = 0, tileListBuffer_ = 0;
  long long passes_ = 0;
};

class GlSplatEngine : public GlEngineBase {
 public:
  explicit GlSplatEngine(const GlEngineOptions& o) : GlEngineBase(o) {
    ScopedGlContext use(options_.context.get());
    drawProgram_ = linkProgram({compileShaderFiles(GL_VERTEX_SHADER, {"psf_lookup.glsl", "splat.vert.glsl"}),
                                compileShaderFiles(GL_FRAGMENT_SHADER, {"psf_lookup.glsl", "splat.frag.glsl"})},
                               "splat program");
    accumulateProgram_ =
        linkProgram({compileShaderFiles(GL_COMPUTE_SHADER, {"splat_accumulate.comp.glsl"})}, "splat accumulate program");
    glGenFramebuffers(1, &framebuffer_);
    glGenTextures(1, &batchTexture_);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture_);
    GLint dims[2] = {0, 0};
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
    maxTexture_ = std::min({maxTexture_, dims[0], dims[1]});
    FLUOROSIM_GL_CHECK("building the splat programs");
  }
  ~GlSplatEngine() override {
    try {
      ScopedGlContext use(options_.context.get());
      glDeleteProgram(drawProgram_);
      glDeleteProgram(accumulateProgram_);
      glDeleteFramebuffers(1, &framebuffer_);
      glDeleteTextures(1, &batchTexture_);
    } catch (const Error&) {
    }
  }
  std::string name() const override { return "splat/gl"; }

 protected:
  std::string notes() const override {
    std::string batch = options_.splatBatch > 0 ? "batches of " + std::to_string(options_.splatBatch) + " emitters"
                                                : "one batch per plane";
    return "instanced billboards, r32f additive blending in " + batch + " (" + std::to_string(batches_) +
           " batches), Kahan sum across batches";
  }

  void renderPlane(const RenderRequest& rq, const PlaneEmitters& plane) override {
    const ImageGeometry& g = rq.geometry;
    ensureFramebuffer(g);
    GLint previousFramebuffer = 0, viewport[4];
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previousFramebuffer);
    glGetIntegerv(GL_VIEWPORT, viewport);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glViewport(0, 0, g.width, g.height);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_ONE, GL_ONE);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, emitterBuffer_);
    const GLsizei stride = sizeof(GpuEmitter);
    glVertexAttribIPointer(0, 2, GL_INT, stride, reinterpret_cast<void*>(offsetof(GpuEmitter, basePixel)));
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(GpuEmitter, c0)));
    glVertexAttribIPointer(2, 1, GL_INT, stride, reinterpret_cast<void*>(offsetof(GpuEmitter, k0)));
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(GpuEmitter, wz)));
    for (GLuint a = 0; a < 4; ++a) {
      glEnableVertexAttribArray(a);
      glVertexAttribDivisor(a, 1);
    }
    FLUOROSIM_GL_CHECK("splat setup");
    const size_t n = plane.emitters.size();
    const size_t batch = options_.splatBatch > 0 ? static_cast<size_t>(options_.splatBatch) : n;
    batches_ = 0;
    for (size_t b = 0; b < n; b += batch) {
      size_t e = std::min(n, b + batch);
      PixelRect r = reachRect(plane, b, e, g);
      const float zero[1] = {0.0f};
      glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
      glClearBufferfv(GL_COLOR, 0, zero);
      setPsfUniforms(drawProgram_);
      glUniform2i(glGetUniformLocation(drawProgram_, "imageSize"), g.width, g.height);
      glDrawArraysInstancedBaseInstance(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(e - b), static_cast<GLuint>(b));
      FLUOROSIM_GL_CHECK("splat draw");
      if (!r.empty()) {
        glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previousFramebuffer));  // no feedback loop
        glUseProgram(accumulateProgram_);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_2D, batchTexture_);
        glUniform1i(glGetUniformLocation(accumulateProgram_, "batchImage"), 1);
        bindAccumulator();
        dispatchRect(accumulateProgram_, r, g.width);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        FLUOROSIM_GL_CHECK("splat accumulate");
      }
      glFlush();
      ++batches_;
    }
    for (GLuint a = 0; a < 4; ++a) glDisableVertexAttribArray(a);
    glBindVertexArray(0);
    glDisable(GL_BLEND);
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previousFramebuffer));
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
  }

 private:
  void ensureFramebuffer(const ImageGeometry& g) {
    if (g.width == fbWidth_ && g.height == fbHeight_) return;
    if (g.width > maxTexture_ || g.height > maxTexture_)
      throw Error("gl: a " + std::to_string(g.width) + "x" + std::to_string(g.height) +
                  " image exceeds this GPU's framebuffer limit of " + std::to_string(maxTexture_));
    glBindTexture(GL_TEXTURE_2D, batchTexture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, g.width, g.height, 0, GL_RED, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    GLint previous = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, batchTexture_, 0);
    GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous));
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw Error("gl: an r32f framebuffer is not supported here (status " + std::to_string(status) + ")");
    FLUOROSIM_GL_CHECK("creating the splat framebuffer");
    fbWidth_ = g.width;
    fbHeight_ = g.height;
  }

  GLuint drawProgram_ = 0, accumulateProgram_ = 0, framebuffer_ = 0, batchTexture_ = 0;
  GLint maxTexture_ = 0;
  int fbWidth_ = 0, fbHeight_ = 0;
  long long batches_ = 0;
};

}  // namespace

std::unique_ptr<Engine> makeGlEngine(const std::string& algorithm, const GlEngineOptions& options) {
  if (algorithm == "gather") return std::make_unique<GlGatherEngine>(options);
  if (algorithm == "splat") return std::make_unique<GlSplatEngine>(options);
  throw Error("algorithm '" + algorithm + "' is not available on backend 'gl' (choose gather or splat)");
}

std::unique_ptr<Engine> makeGlEngine(const std::string& algorithm) { return makeGlEngine(algorithm, GlEngineOptions{}); }

}  // namespace fluorosim
