// GlEngineBase (render/gl/gl_engine_base.h): what gather/gl and splat/gl share (docs/gl.md).
#include "render/gl/gl_engine_base.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "render/base/error.h"
#include "render/gl/gl_context.h"

namespace fluorosim {
namespace gl {

GlEngineBase::GlEngineBase(const GlEngineOptions& o) : options_(o) {
  if (!options_.useCurrentContext && !options_.context) options_.context = sharedHeadlessContext();
  ScopedGlContext use(options_.context.get());
  if (options_.useCurrentContext) loadGlFunctions();
  contextDescription_ =
      options_.context ? options_.context->description() : "current context: " + currentGlDescription();
  glGetIntegerv(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &maxSsboBytes_);
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3d_);
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &emitterBuffer_);
  glGenBuffers(1, &accumulator_);
  glGenTextures(1, &psfTexture_);
  glGenTextures(1, &pixelTexture_);
  FLUOROSIM_GL_CHECK("creating engine objects");
}

GlEngineBase::~GlEngineBase() {
  try {
    ScopedGlContext use(options_.context.get());
    glDeleteVertexArrays(1, &vao_);
    glDeleteBuffers(1, &emitterBuffer_);
    glDeleteBuffers(1, &accumulator_);
    glDeleteTextures(1, &psfTexture_);
    glDeleteTextures(1, &pixelTexture_);
    if (cameraProgram_) glDeleteProgram(cameraProgram_);
    if (cameraBuffer_) glDeleteBuffers(1, &cameraBuffer_);
  } catch (const Error&) {
    // No context current any more (the app closed it): its objects died with it.
  }
}

void GlEngineBase::applyCamera(Image& image, const CameraKernelParams& p, int /*threads*/) {
  const size_t n = image.pixels.size();
  if (n == 0) return;
  if (n > 0xFFFFFFFFull) throw Error("gl: camera: an image of " + std::to_string(n) + " pixels exceeds 2^32");
  ScopedGlContext use(options_.context.get());
  if (!buildCameraProgram()) return Engine::applyCamera(image, p, 0);  // no doubles in shaders: the CPU's image
  const long long bytes = static_cast<long long>(n) * sizeof(float);
  if (bytes > maxSsboBytes_)
    throw Error("gl: camera: a " + std::to_string(image.geometry.width) + "x" + std::to_string(image.geometry.height) +
                " image exceeds this GPU's storage-buffer limit of " + std::to_string(maxSsboBytes_) + " bytes");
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

RenderResult GlEngineBase::render(const RenderRequest& rq) {
  if (rq.imageModel == ImageModel::PixelIntegrated) return renderPixelIntegrated(rq);
  validateRequest(rq);
  ScopedGlContext use(options_.context.get());
  auto t0 = std::chrono::steady_clock::now();
  const ImageGeometry& g = rq.geometry;
  prepare(rq);
  RenderResult out;
  out.report.engine = name();
  out.report.threads = 1;
  out.report.psfCrop = psfCrop_;
  const std::vector<size_t> order = spatialOrder(rq);
  for (double zf : rq.focalZUm) {
    PlaneEmitters plane = planeEmitters(rq, order, zf);
    clearAccumulator();
    if (!plane.emitters.empty()) {
      glBindBuffer(GL_ARRAY_BUFFER, emitterBuffer_);
      glBufferData(GL_ARRAY_BUFFER, plane.emitters.size() * sizeof(GpuEmitter), plane.emitters.data(), GL_STREAM_DRAW);
      FLUOROSIM_GL_CHECK("uploading emitters");
      renderPlane(rq, plane);
    }
    out.stack.planes.push_back(readAccumulator(g));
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

RenderResult GlEngineBase::renderPixelIntegrated(const RenderRequest& rq) {
  validateRequest(rq);
  if (!rq.field->radial())
    throw Error(name() + ": the pixel-integrated model of a measured PSF renders on the CPU's engines");
  ScopedGlContext use(options_.context.get());
  auto t0 = std::chrono::steady_clock::now();
  const ImageGeometry& g = rq.geometry;
  std::shared_ptr<PixelTable> table = pixelTableFor(*rq.field, g.pixelUm);
  if (table->quadrantSize() > max3d_)
    throw Error("gl: the pixel-integrated table's " + std::to_string(table->quadrantSize()) +
                " samples a side exceed this GPU's 3D texture limit of " + std::to_string(max3d_));
  const int reach = static_cast<int>(std::ceil(table->reachUm() / g.pixelUm)) + 1;
  ensureAccumulator(g);
  RenderResult out;
  out.report.engine = name();
  out.report.threads = 1;
  for (double zf : rq.focalZUm) {
    int kLo, kHi;
    PixelPlane plane = pixelPlane(rq, *table, reach, zf, kLo, kHi);
    clearAccumulator();
    if (!plane.emitters.empty()) {
      uploadNodes(table, kLo, kHi);
      plane.nodes = kHi - kLo + 1;
      glBindBuffer(GL_ARRAY_BUFFER, emitterBuffer_);
      glBufferData(GL_ARRAY_BUFFER, plane.emitters.size() * sizeof(PixelEmitter), plane.emitters.data(),
                   GL_STREAM_DRAW);
      FLUOROSIM_GL_CHECK("uploading emitters");
      renderPixelPlane(rq, plane, *table, reach);
    }
    out.stack.planes.push_back(readAccumulator(g));
    out.stack.zUm.push_back(zf);
  }
  checkGlError("rendering");
  out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.report.notes = "pixel-integrated: table at pixel/" + std::to_string(table->refinement()) +
                     ", 6x6x6 Lagrange taps in the shader; " + notes() + "; " + contextDescription_;
  return out;
}

GlEngineBase::PixelPlane GlEngineBase::pixelPlane(const RenderRequest& rq, const PixelTable& table, int reach,
                                                  double zf, int& kLo, int& kHi) const {
  const Fluorophores& f = *rq.fluorophores;
  const PsfField& field = *rq.field;
  const ImageGeometry& g = rq.geometry;
  PixelPlane out;
  kLo = field.offsets(), kHi = -1;
  for (size_t n = 0; n < f.size(); ++n) {
    int k0;
    double a[6];
    if (f.brightness[n] == 0.0f || !field.axialWeights(zf - f.z[n], k0, a)) continue;
    const double px = (f.x[n] - g.originXUm) / g.pixelUm, py = (f.y[n] - g.originYUm) / g.pixelUm;
    const double bx = std::floor(px), by = std::floor(py);
    if (bx + reach < 0 || bx - reach >= g.width || by + reach < 0 || by - reach >= g.height) continue;
    PixelEmitter e{};
    e.basePixel[0] = static_cast<int32_t>(bx);
    e.basePixel[1] = static_cast<int32_t>(by);
    e.c0[0] = static_cast<float>((g.pixelCentreX(e.basePixel[0]) - f.x[n]) / table.pitchUm());
    e.c0[1] = static_cast<float>((g.pixelCentreY(e.basePixel[1]) - f.y[n]) / table.pitchUm());
    e.brightness = f.brightness[n];
    if (field.separable()) {  // one lateral kernel: the axial factor is the emitter's only weight
      double scale = 0;
      for (int j = 0; j < 6; ++j) scale += a[j] * field.nodeScale(k0 + j);
      e.k0 = field.shapeNode();
      e.a[0] = static_cast<float>(scale);
    } else {
      e.k0 = k0;
      for (int j = 0; j < 6; ++j) e.a[j] = static_cast<float>(a[j]);
    }
    kLo = std::min(kLo, e.k0), kHi = std::max(kHi, field.separable() ? e.k0 : e.k0 + 5);
    out.emitters.push_back(e);
    out.base.push_back({e.basePixel[0], e.basePixel[1]});
  }
  for (PixelEmitter& e : out.emitters) e.k0 -= kLo;
  return out;
}

void GlEngineBase::uploadNodes(const std::shared_ptr<PixelTable>& held, int kLo, int kHi) {
  if (held == uploadedTable_ && kLo == uploadedLo_ && kHi == uploadedHi_) return;
  PixelTable& table = *held;
  table.prepare(kLo, kHi - kLo + 1);
  const int nq = table.quadrantSize(), depth = kHi - kLo + 1;
  if (depth > max3d_)
    throw Error("gl: the pixel-integrated table's " + std::to_string(depth) +
                " axial nodes exceed this GPU's 3D texture limit of " + std::to_string(max3d_));
  std::vector<float> data(static_cast<size_t>(nq) * nq * depth);
  for (int k = kLo; k <= kHi; ++k) {
    const std::vector<float>& q = table.node(table.field().separable() ? table.field().shapeNode() : k);
    std::copy(q.begin(), q.end(), data.begin() + static_cast<size_t>(k - kLo) * nq * nq);
  }
  glBindTexture(GL_TEXTURE_3D, pixelTexture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, nq, nq, depth, 0, GL_RED, GL_FLOAT, data.data());
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
  FLUOROSIM_GL_CHECK("uploading the pixel-integrated table");
  uploadedTable_ = held;
  uploadedLo_ = kLo, uploadedHi_ = kHi;
}

GLuint GlEngineBase::compilePixelShader(GLenum stage, const std::string& file) const {
  const auto& src = embeddedShaders();
  return compileShaderSources(stage, {{"<defines>", "#define PIXEL_INTEGRATED 1"},
                                      {"pixel_lookup.glsl", src.at("pixel_lookup.glsl")},
                                      {file, src.at(file)}});
}

void GlEngineBase::setPixelUniforms(GLuint program, const PixelTable& table, const PixelPlane& plane,
                                    int reach) const {
  glUseProgram(program);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_3D, pixelTexture_);
  glUniform1i(glGetUniformLocation(program, "psfTexture"), 0);
  glUniform3i(glGetUniformLocation(program, "psfSize"), table.quadrantSize(), table.quadrantSize(), plane.nodes);
  const float m = static_cast<float>(table.refinement());
  glUniform2f(glGetUniformLocation(program, "pixelStep"), m, m);
  glUniform2i(glGetUniformLocation(program, "reachPixels"), reach, reach);
}

void GlEngineBase::setPsfUniforms(GLuint program) const {
  glUseProgram(program);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_3D, psfTexture_);
  glUniform1i(glGetUniformLocation(program, "psfTexture"), 0);
  glUniform3i(glGetUniformLocation(program, "psfSize"), psfNx_, psfNy_, psfNz_);
  glUniform1i(glGetUniformLocation(program, "hardwareTrilinear"), options_.hardwareTrilinear ? 1 : 0);
  glUniform2f(glGetUniformLocation(program, "pixelStep"), stepX_, stepY_);
  glUniform2i(glGetUniformLocation(program, "reachPixels"), reachX_, reachY_);
}

PixelRect GlEngineBase::reachRect(const PlaneEmitters& plane, size_t b, size_t e, const ImageGeometry& g) const {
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

void GlEngineBase::prepare(const RenderRequest& rq) {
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
    psfCrop_ = "psf " + std::to_string(psf.nx) + "x" + std::to_string(psf.ny) + "x" + std::to_string(psf.nz) + " -> " +
               std::to_string(work_.nx) + "x" + std::to_string(work_.ny) + "x" + std::to_string(work_.nz) +
               " (all-zero borders, exact)";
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
  ensureAccumulator(g);
  const Psf& w = work_;
  double sx = g.pixelUm / w.dxUm, sy = g.pixelUm / w.dyUm;
  stepX_ = static_cast<float>(sx);
  stepY_ = static_cast<float>(sy);
  // |pixel - basePixel| ≤ reach covers every u in [0, n - 1] (u = d·step + c0, |c0 - c| ≤ step/2).
  reachX_ = static_cast<int>(std::ceil(std::max(std::fabs(w.cx), std::fabs(w.nx - 1 - w.cx)) / sx + 0.5)) + 1;
  reachY_ = static_cast<int>(std::ceil(std::max(std::fabs(w.cy), std::fabs(w.ny - 1 - w.cy)) / sy + 0.5)) + 1;
}

void GlEngineBase::ensureAccumulator(const ImageGeometry& g) {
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
}

void GlEngineBase::clearAccumulator() {
  float zero[2] = {0.0f, 0.0f};
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, accumulator_);
  glClearBufferData(GL_SHADER_STORAGE_BUFFER, GL_RG32F, GL_RG, GL_FLOAT, zero);
  FLUOROSIM_GL_CHECK("clearing the accumulator");
}

Image GlEngineBase::readAccumulator(const ImageGeometry& g) {
  std::vector<float> acc(2 * g.pixelCount());
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, accumulator_);
  glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, acc.size() * sizeof(float), acc.data());
  FLUOROSIM_GL_CHECK("reading the image back");
  Image img(g);
  for (size_t p = 0; p < img.pixels.size(); ++p) img.pixels[p] = acc[2 * p];
  return img;
}

std::vector<size_t> GlEngineBase::spatialOrder(const RenderRequest& rq) {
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

PlaneEmitters GlEngineBase::planeEmitters(const RenderRequest& rq, const std::vector<size_t>& order, double zf) const {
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

bool GlEngineBase::buildCameraProgram() {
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
  cameraProgram_ =
      linkProgram({compileShaderFiles(GL_COMPUTE_SHADER, {"camera_math.glsl", "camera.comp.glsl"})}, "camera program");
  GLint groups = 0;
  glGetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_COUNT, 0, &groups);
  maxCameraGroups_ = std::max(1, groups);
  glGenBuffers(1, &cameraBuffer_);
  FLUOROSIM_GL_CHECK("building the camera program");
  return true;
}

}  // namespace gl
}  // namespace fluorosim
