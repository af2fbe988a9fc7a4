// splat/gl (docs/gl.md): the paper's instanced billboards with r32f additive blending, in batches
// whose images a compute pass adds to the Kahan accumulator.
#include <algorithm>
#include <array>
#include <cstddef>

#include "render/base/error.h"
#include "render/gl/gl_context.h"
#include "render/gl/gl_engine_base.h"

namespace fluorosim {
namespace gl {

namespace {

// Dispatches rect in 8x8 work groups with the rect uniforms set.
void dispatchRect(GLuint program, const PixelRect& r, int imageWidth) {
  glUniform2i(glGetUniformLocation(program, "rectMin"), r.x0, r.y0);
  glUniform2i(glGetUniformLocation(program, "rectSize"), r.x1 - r.x0 + 1, r.y1 - r.y0 + 1);
  glUniform1i(glGetUniformLocation(program, "imageWidth"), imageWidth);
  glDispatchCompute(static_cast<GLuint>((r.x1 - r.x0 + 8) / 8), static_cast<GLuint>((r.y1 - r.y0 + 8) / 8), 1);
}

class GlSplatEngine : public GlEngineBase {
 public:
  explicit GlSplatEngine(const GlEngineOptions& o) : GlEngineBase(o) {
    ScopedGlContext use(options_.context.get());
    drawProgram_ = linkProgram({compileShaderFiles(GL_VERTEX_SHADER, {"psf_lookup.glsl", "splat.vert.glsl"}),
                                compileShaderFiles(GL_FRAGMENT_SHADER, {"psf_lookup.glsl", "splat.frag.glsl"})},
                               "splat program");
    accumulateProgram_ = linkProgram({compileShaderFiles(GL_COMPUTE_SHADER, {"splat_accumulate.comp.glsl"})},
                                     "splat accumulate program");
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
      if (pixelProgram_) glDeleteProgram(pixelProgram_);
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
    std::vector<std::array<int32_t, 2>> base(plane.emitters.size());
    for (size_t n = 0; n < base.size(); ++n) base[n] = {plane.emitters[n].basePixel[0], plane.emitters[n].basePixel[1]};
    const GLsizei stride = sizeof(GpuEmitter);
    drawBatches(rq.geometry, base, reachX_, reachY_, drawProgram_, [&] {
      glVertexAttribIPointer(0, 2, GL_INT, stride, reinterpret_cast<void*>(offsetof(GpuEmitter, basePixel)));
      glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(GpuEmitter, c0)));
      glVertexAttribIPointer(2, 1, GL_INT, stride, reinterpret_cast<void*>(offsetof(GpuEmitter, k0)));
      glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(GpuEmitter, wz)));
      return 4;
    }, [&] { setPsfUniforms(drawProgram_); });
  }

  void renderPixelPlane(const RenderRequest& rq, const PixelPlane& plane, const PixelTable& table, int reach) override {
    if (!pixelProgram_)
      pixelProgram_ = linkProgram({compilePixelShader(GL_VERTEX_SHADER, "splat.vert.glsl"),
                                   compilePixelShader(GL_FRAGMENT_SHADER, "splat.frag.glsl")},
                                  "pixel-integrated splat program");
    const GLsizei stride = sizeof(PixelEmitter);
    drawBatches(rq.geometry, plane.base, reach, reach, pixelProgram_, [&] {
      glVertexAttribIPointer(0, 2, GL_INT, stride, reinterpret_cast<void*>(offsetof(PixelEmitter, basePixel)));
      glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(PixelEmitter, c0)));
      glVertexAttribIPointer(2, 1, GL_INT, stride, reinterpret_cast<void*>(offsetof(PixelEmitter, k0)));
      glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(PixelEmitter, brightness)));
      glVertexAttribPointer(4, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(PixelEmitter, a)));
      glVertexAttribPointer(5, 3, GL_FLOAT, GL_FALSE, stride,
                            reinterpret_cast<void*>(offsetof(PixelEmitter, a) + 3 * sizeof(float)));
      return 6;
    }, [&] { setPixelUniforms(pixelProgram_, table, plane, reach); });
  }

  // Draws the emitters (in emitterBuffer_, attributes set by `attributes`, which returns their count) in
  // batches of billboards with additive blending; a compute pass adds each batch to the Kahan accumulator.
  template <class Attributes, class Uniforms>
  void drawBatches(const ImageGeometry& g, const std::vector<std::array<int32_t, 2>>& base, int reachX, int reachY,
                   GLuint program, Attributes attributes, Uniforms uniforms) {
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
    const GLuint count = static_cast<GLuint>(attributes());
    for (GLuint a = 0; a < count; ++a) {
      glEnableVertexAttribArray(a);
      glVertexAttribDivisor(a, 1);
    }
    FLUOROSIM_GL_CHECK("splat setup");
    const size_t n = base.size();
    const size_t batch = options_.splatBatch > 0 ? static_cast<size_t>(options_.splatBatch) : n;
    batches_ = 0;
    for (size_t b = 0; b < n; b += batch) {
      size_t e = std::min(n, b + batch);
      PixelRect r{g.width, g.height, -1, -1};
      for (size_t k = b; k < e; ++k) {
        r.x0 = std::min(r.x0, base[k][0]), r.x1 = std::max(r.x1, base[k][0]);
        r.y0 = std::min(r.y0, base[k][1]), r.y1 = std::max(r.y1, base[k][1]);
      }
      r = PixelRect{std::max(0, r.x0 - reachX), std::max(0, r.y0 - reachY), std::min(g.width - 1, r.x1 + reachX),
                    std::min(g.height - 1, r.y1 + reachY)};
      const float zero[1] = {0.0f};
      glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
      glClearBufferfv(GL_COLOR, 0, zero);
      uniforms();
      glUniform2i(glGetUniformLocation(program, "imageSize"), g.width, g.height);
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
    for (GLuint a = 0; a < count; ++a) glDisableVertexAttribArray(a);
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

  GLuint drawProgram_ = 0, accumulateProgram_ = 0, framebuffer_ = 0, batchTexture_ = 0, pixelProgram_ = 0;
  GLint maxTexture_ = 0;
  int fbWidth_ = 0, fbHeight_ = 0;
  long long batches_ = 0;
};

}  // namespace

std::unique_ptr<Engine> makeGlSplatEngine(const GlEngineOptions& options) {
  return std::make_unique<GlSplatEngine>(options);
}

}  // namespace gl
}  // namespace fluorosim
