// gather/gl (docs/gl.md): a compute shader over 16x16 tiles; each pixel loops over the emitters the
// host binned to its tile, in passes of bounded length, with Kahan sums.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "render/base/error.h"
#include "render/gl/gl_context.h"
#include "render/gl/gl_engine_base.h"
#include "render/psf/pixel_table.h"

namespace fluorosim {
namespace gl {

namespace {

class GlGatherEngine : public GlEngineBase {
 public:
  explicit GlGatherEngine(const GlEngineOptions& o) : GlEngineBase(o) {
    ScopedGlContext use(options_.context.get());
    program_ =
        linkProgram({compileShaderFiles(GL_COMPUTE_SHADER, {"psf_lookup.glsl", "gather.comp.glsl"})}, "gather program");
    glGenBuffers(1, &tileStartBuffer_);
    glGenBuffers(1, &tileListBuffer_);
    FLUOROSIM_GL_CHECK("building the gather program");
  }
  ~GlGatherEngine() override {
    try {
      ScopedGlContext use(options_.context.get());
      glDeleteProgram(program_);
      if (piProgram_) glDeleteProgram(piProgram_);
      if (piTexture_) glDeleteTextures(1, &piTexture_);
      glDeleteBuffers(1, &tileStartBuffer_);
      glDeleteBuffers(1, &tileListBuffer_);
    } catch (const Error&) {
    }
  }
  std::string name() const override { return "gather/gl"; }

  RenderResult render(const RenderRequest& rq) override {
    if (rq.imageModel != ImageModel::PixelIntegrated) return GlEngineBase::render(rq);
    return renderPixelIntegrated(rq);
  }

 protected:
  std::string notes() const override {
    return "compute shader over 16x16 tiles with binned emitter lists, Kahan sums, " + std::to_string(passes_) +
           " passes";
  }

  void renderPlane(const RenderRequest& rq, const PlaneEmitters& plane) override {
    std::vector<std::array<int32_t, 2>> base(plane.emitters.size());
    for (size_t n = 0; n < base.size(); ++n) base[n] = {plane.emitters[n].basePixel[0], plane.emitters[n].basePixel[1]};
    setPsfUniforms(program_);
    binAndDispatch(program_, base, reachX_, reachY_, rq.geometry,
                   static_cast<long long>(plane.emitters.size()) * sizeof(GpuEmitter));
  }

  // Bins emitters (by their base pixels, in order) to the 16 x 16 tiles their reach touches and runs the
  // program over the tiles in passes of bounded length. The program's PSF uniforms are set; the emitters
  // are in emitterBuffer_.
  void binAndDispatch(GLuint program, const std::vector<std::array<int32_t, 2>>& base, int reachX, int reachY,
                      const ImageGeometry& g, long long emitterBytes) {
    constexpr int kTile = 16;  // = the shader's work-group size
    const int tilesX = (g.width + kTile - 1) / kTile, tilesY = (g.height + kTile - 1) / kTile;
    // Bin emitters to the tiles their reach touches (a specimen's emitters only enter tiles of its
    // bounding rectangle), keeping each list in emitter order.
    std::vector<int32_t> start(static_cast<size_t>(tilesX) * tilesY + 1, 0);
    auto tileSpan = [&](const std::array<int32_t, 2>& e, int& tx0, int& tx1, int& ty0, int& ty1) {
      auto floorDiv = [](int a) { return a >= 0 ? a / kTile : -((-a + kTile - 1) / kTile); };
      tx0 = std::max(0, floorDiv(e[0] - reachX));
      tx1 = std::min(tilesX - 1, floorDiv(e[0] + reachX));
      ty0 = std::max(0, floorDiv(e[1] - reachY));
      ty1 = std::min(tilesY - 1, floorDiv(e[1] + reachY));
    };
    for (const auto& e : base) {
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
    for (size_t n = 0; n < base.size(); ++n) {
      int tx0, tx1, ty0, ty1;
      tileSpan(base[n], tx0, tx1, ty0, ty1);
      for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx)
          list[fill[static_cast<size_t>(ty) * tilesX + tx]++] = static_cast<int32_t>(n);
    }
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
    glUseProgram(program);
    bindAccumulator();
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, emitterBuffer_);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, tileStartBuffer_);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, tileListBuffer_);
    glUniform2i(glGetUniformLocation(program, "tileMin"), tminX, tminY);
    glUniform1i(glGetUniformLocation(program, "tilesX"), tilesX);
    glUniform2i(glGetUniformLocation(program, "imageSize"), g.width, g.height);
    // Multi-pass: every pass takes the next `perPass` entries of every tile's list.
    long long perPass = options_.gatherPairsPerPass / std::max<long long>(1, activeTiles * kTile * kTile);
    perPass = std::max<long long>(1, std::min<long long>(perPass, std::max(1, options_.gatherEmittersPerPass)));
    for (long long offset = 0; offset < maxLen; offset += perPass) {
      glUniform1i(glGetUniformLocation(program, "listOffset"), static_cast<int>(offset));
      glUniform1i(glGetUniformLocation(program, "listCount"), static_cast<int>(perPass));
      glDispatchCompute(static_cast<GLuint>(tmaxX - tminX + 1), static_cast<GLuint>(tmaxY - tminY + 1), 1);
      glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
      glFlush();  // each pass reaches the GPU on its own: no single submission runs long
      ++passes_;
      FLUOROSIM_GL_CHECK("gather pass");
    }
  }

 private:
  // One emitter of the pixel-integrated program (std430 Emitter of shaders/gather.comp.glsl under
  // PIXEL_INTEGRATED).
  struct PixelEmitter {
    int32_t basePixel[2];
    float c0[2];  // table coordinate of basePixel's centre from the emitter
    int32_t k0;   // first axial node, of the uploaded ones
    float brightness;
    float a[6];  // axial weights
  };
  static_assert(sizeof(PixelEmitter) == 48, "std430 layout of the pixel-integrated Emitter");

  // The pixel-integrated model (docs/accuracy.md): the table of render/psf/pixel_table.h as a 3D texture of
  // the nodes in use, 6 x 6 x 6 Lagrange taps per pair in the shader, the same tiles and Kahan sums.
  RenderResult renderPixelIntegrated(const RenderRequest& rq) {
    validateRequest(rq);
    ScopedGlContext use(options_.context.get());
    auto t0 = std::chrono::steady_clock::now();
    const Fluorophores& f = *rq.fluorophores;
    const PsfField& field = *rq.field;
    const ImageGeometry& g = rq.geometry;
    if (!piProgram_) {
      const auto& src = embeddedShaders();
      piProgram_ = linkProgram({compileShaderSources(GL_COMPUTE_SHADER,
                                                     {{"<defines>", "#define PIXEL_INTEGRATED 1"},
                                                      {"pixel_lookup.glsl", src.at("pixel_lookup.glsl")},
                                                      {"gather.comp.glsl", src.at("gather.comp.glsl")}})},
                               "pixel-integrated gather program");
      glGenTextures(1, &piTexture_);
    }
    std::shared_ptr<PixelTable> table = pixelTableFor(field, g.pixelUm);
    const int nq = table->quadrantSize(), m = table->refinement();
    if (nq > max3d_)
      throw Error("gl: the pixel-integrated table's " + std::to_string(nq) + " samples a side exceed this GPU's 3D "
                  "texture limit of " + std::to_string(max3d_));
    const int reach = static_cast<int>(std::ceil(table->reachUm() / g.pixelUm)) + 1;
    ensureAccumulator(g);
    RenderResult out;
    out.report.engine = name();
    out.report.threads = 1;
    for (double zf : rq.focalZUm) {
      std::vector<PixelEmitter> em;
      std::vector<std::array<int32_t, 2>> base;
      int kLo = field.offsets(), kHi = -1;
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
        e.c0[0] = static_cast<float>((g.pixelCentreX(e.basePixel[0]) - f.x[n]) / table->pitchUm());
        e.c0[1] = static_cast<float>((g.pixelCentreY(e.basePixel[1]) - f.y[n]) / table->pitchUm());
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
        em.push_back(e);
        base.push_back({e.basePixel[0], e.basePixel[1]});
      }
      clearAccumulator();
      if (!em.empty()) {
        for (PixelEmitter& e : em) e.k0 -= kLo;
        uploadNodes(table, kLo, kHi);
        glBindBuffer(GL_ARRAY_BUFFER, emitterBuffer_);
        glBufferData(GL_ARRAY_BUFFER, em.size() * sizeof(PixelEmitter), em.data(), GL_STREAM_DRAW);
        glUseProgram(piProgram_);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_3D, piTexture_);
        glUniform1i(glGetUniformLocation(piProgram_, "psfTexture"), 0);
        glUniform3i(glGetUniformLocation(piProgram_, "psfSize"), nq, nq, kHi - kLo + 1);
        glUniform2f(glGetUniformLocation(piProgram_, "pixelStep"), static_cast<float>(m), static_cast<float>(m));
        glUniform2i(glGetUniformLocation(piProgram_, "reachPixels"), reach, reach);
        binAndDispatch(piProgram_, base, reach, reach, g, static_cast<long long>(em.size()) * sizeof(PixelEmitter));
      }
      out.stack.planes.push_back(readAccumulator(g));
      out.stack.zUm.push_back(zf);
    }
    checkGlError("rendering");
    out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.report.notes = "pixel-integrated: table at pixel/" + std::to_string(m) + ", 6x6x6 Lagrange taps in the " +
                       "shader; " + notes();
    return out;
  }

  // Uploads nodes kLo .. kHi of the table as the slices of piTexture_ (when they are not already there).
  void uploadNodes(const std::shared_ptr<PixelTable>& held, int kLo, int kHi) {
    if (held == uploadedTable_ && kLo == uploadedLo_ && kHi == uploadedHi_) return;
    PixelTable& table = *held;
    table.prepare(kLo, kHi - kLo + 1);
    const int nq = table.quadrantSize(), depth = kHi - kLo + 1;
    if (depth > max3d_)
      throw Error("gl: the pixel-integrated table's " + std::to_string(depth) + " axial nodes exceed this GPU's 3D "
                  "texture limit of " + std::to_string(max3d_));
    std::vector<float> data(static_cast<size_t>(nq) * nq * depth);
    for (int k = kLo; k <= kHi; ++k) {
      const std::vector<float>& q = table.node(table.field().separable() ? table.field().shapeNode() : k);
      std::copy(q.begin(), q.end(), data.begin() + static_cast<size_t>(k - kLo) * nq * nq);
    }
    glBindTexture(GL_TEXTURE_3D, piTexture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, nq, nq, depth, 0, GL_RED, GL_FLOAT, data.data());
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
    FLUOROSIM_GL_CHECK("uploading the pixel-integrated table");
    uploadedTable_ = held;
    uploadedLo_ = kLo, uploadedHi_ = kHi;
  }

  GLuint program_ = 0, tileStartBuffer_ = 0, tileListBuffer_ = 0;
  GLuint piProgram_ = 0, piTexture_ = 0;
  std::shared_ptr<PixelTable> uploadedTable_;  // held, so its address stays its own
  int uploadedLo_ = 0, uploadedHi_ = -1;
  long long passes_ = 0;
};

}  // namespace

std::unique_ptr<Engine> makeGlGatherEngine(const GlEngineOptions& options) {
  return std::make_unique<GlGatherEngine>(options);
}

}  // namespace gl
}  // namespace fluorosim
