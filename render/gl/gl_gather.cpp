// gather/gl (docs/gl.md): a compute shader over 16x16 tiles; each pixel loops over the emitters the
// host binned to its tile, in passes of bounded length, with Kahan sums.
#include <algorithm>
#include <array>

#include "render/base/error.h"
#include "render/gl/gl_context.h"
#include "render/gl/gl_engine_base.h"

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
    std::vector<std::array<int32_t, 2>> base(plane.emitters.size());
    for (size_t n = 0; n < base.size(); ++n) base[n] = {plane.emitters[n].basePixel[0], plane.emitters[n].basePixel[1]};
    setPsfUniforms(program_);
    binAndDispatch(program_, base, reachX_, reachY_, rq.geometry,
                   static_cast<long long>(plane.emitters.size()) * sizeof(GpuEmitter));
  }

  void renderPixelPlane(const RenderRequest& rq, const PixelPlane& plane, const PixelTable& table, int reach) override {
    if (!piProgram_)
      piProgram_ = linkProgram({compilePixelShader(GL_COMPUTE_SHADER, "gather.comp.glsl")},
                               "pixel-integrated gather program");
    setPixelUniforms(piProgram_, table, plane, reach);
    binAndDispatch(piProgram_, plane.base, reach, reach, rq.geometry,
                   static_cast<long long>(plane.emitters.size()) * sizeof(PixelEmitter));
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
  GLuint program_ = 0, tileStartBuffer_ = 0, tileListBuffer_ = 0;
  GLuint piProgram_ = 0;
  long long passes_ = 0;
};

}  // namespace

std::unique_ptr<Engine> makeGlGatherEngine(const GlEngineOptions& options) {
  return std::make_unique<GlGatherEngine>(options);
}

}  // namespace gl
}  // namespace fluorosim
