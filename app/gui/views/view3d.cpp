#include "app/gui/views/view3d.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "render/base/error.h"
#include "render/gl/gl_program.h"

namespace fluorosim::app {

namespace {
// shaders/app_*.glsl, embedded with every other shader by render/gl/embed_shaders.cmake.
const char* shaderSource(const std::string& name) {
  auto it = embeddedShaders().find(name);
  if (it == embeddedShaders().end()) throw Error("app shader '" + name + "' is not embedded in this build");
  return it->second.c_str();
}

GLuint compile(GLenum type, const std::string& name) {
  GLuint sh = glCreateShader(type);
  const char* src = shaderSource(name);
  glShaderSource(sh, 1, &src, nullptr);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(sh, sizeof log, nullptr, log);
    glDeleteShader(sh);
    throw Error("shader " + name + ": " + log);
  }
  return sh;
}

float niceStep(float x) {
  if (!(x > 0)) return 1;
  float p = std::pow(10.0f, std::floor(std::log10(x)));
  float m = x / p;
  return (m < 1.5f ? 1 : m < 3.5f ? 2 : m < 7.5f ? 5 : 10) * p;
}

void vertex(std::vector<float>& d, const glm::vec3& p, const glm::vec4& c) {
  d.insert(d.end(), {p.x, p.y, p.z, c.r, c.g, c.b, c.a});
}
void line(std::vector<float>& d, const glm::vec3& a, const glm::vec3& b, const glm::vec4& c) {
  vertex(d, a, c);
  vertex(d, b, c);
}
}  // namespace

glm::vec3 OrbitCamera::eye() const {
  float az = glm::radians(azimuthDeg), el = glm::radians(elevationDeg);
  glm::vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  return targetUm + distanceUm * dir;
}
glm::mat4 OrbitCamera::view() const { return glm::lookAt(eye(), targetUm, glm::vec3(0, 0, 1)); }
glm::mat4 OrbitCamera::projection(float aspect) const {
  return glm::perspective(glm::radians(fovyDeg), aspect, distanceUm * 0.01f, distanceUm * 100.0f);
}

glm::vec3 specimenColour(int s) {
  static const glm::vec3 palette[] = {{0.30f, 0.85f, 0.40f}, {0.95f, 0.45f, 0.25f}, {0.35f, 0.60f, 1.00f},
                                      {0.95f, 0.85f, 0.25f}, {0.85f, 0.40f, 0.90f}, {0.30f, 0.85f, 0.85f},
                                      {0.90f, 0.30f, 0.45f}, {0.65f, 0.65f, 0.65f}};
  return palette[static_cast<size_t>(std::max(s, 0)) % 8];
}

GLuint buildAppProgram(const std::string& vertexName, const std::string& fragmentName) {
  GLuint vs = compile(GL_VERTEX_SHADER, vertexName), fs = compile(GL_FRAGMENT_SHADER, fragmentName);
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw Error(std::string("app shader link: ") + log);
  }
  return p;
}

void View3d::init() { program_ = buildAppProgram("app_scene.vert.glsl", "app_scene.frag.glsl"); }

View3d::~View3d() {
  auto drop = [](Buffer& b) {
    if (b.vbo) glDeleteBuffers(1, &b.vbo);
    if (b.vao) glDeleteVertexArrays(1, &b.vao);
  };
  drop(points_), drop(lines_), drop(quads_);
  for (auto& m : meshes_) drop(m);
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (colour_) glDeleteTextures(1, &colour_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
  if (program_) glDeleteProgram(program_);
}

void View3d::upload(Buffer& b, const std::vector<float>& data) {
  if (!b.vao) {
    glGenVertexArrays(1, &b.vao);
    glGenBuffers(1, &b.vbo);
    glBindVertexArray(b.vao);
    glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 7 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  }
  glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
  glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(), GL_DYNAMIC_DRAW);
  b.count = static_cast<GLsizei>(data.size() / 7);
}

void View3d::setFluorophores(const Fluorophores& f) {
  std::vector<float> d;
  d.reserve(f.size() * 7);
  for (size_t n = 0; n < f.size(); ++n) {
    glm::vec3 c = glm::min(specimenColour(f.specimen[n]) * 1.25f + 0.1f, glm::vec3(1));
    vertex(d, {f.x[n], f.y[n], f.z[n]}, glm::vec4(c, 1));
  }
  upload(points_, d);
}

void View3d::setMeshes(const std::vector<const Mesh*>& meshes) {
  meshes_.resize(std::max(meshes_.size(), meshes.size()));
  meshTriangles_.assign(meshes.size(), 0);
  for (size_t s = 0; s < meshes_.size(); ++s) {
    std::vector<float> d;
    if (s < meshes.size() && meshes[s]) {
      const Mesh& m = *meshes[s];
      d.reserve(m.triangles.size() * 21);
      glm::vec4 c(specimenColour(static_cast<int>(s)), 1);
      for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) {
          const Vec3& v = m.vertices[t[k]];
          vertex(d, {v[0], v[1], v[2]}, c);
        }
    }
    upload(meshes_[s], d);
  }
}

void View3d::drawBuffer(const Buffer& b, GLenum mode, int shading, float alpha, bool roundPoints) {
  if (!b.vao || b.count == 0) return;
  glUniform1i(glGetUniformLocation(program_, "shading"), shading);
  glUniform1f(glGetUniformLocation(program_, "alpha"), alpha);
  glUniform1i(glGetUniformLocation(program_, "roundPoints"), roundPoints ? 1 : 0);
  glBindVertexArray(b.vao);
  glDrawArrays(mode, 0, b.count);
}

GLuint View3d::draw(int w, int h, const View3dScene& sc) {
  w = std::max(w, 1), h = std::max(h, 1);
  if (!fbo_ || w != fboW_ || h != fboH_) {
    if (!fbo_) {
      glGenFramebuffers(1, &fbo_);
      glGenTextures(1, &colour_);
      glGenRenderbuffers(1, &depth_);
    }
    glBindTexture(GL_TEXTURE_2D, colour_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw Error("3D view: incomplete framebuffer");
    fboW_ = w, fboH_ = h;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, w, h);
  glClearColor(0.11f, 0.12f, 0.15f, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);

  viewProj_ = camera.projection(static_cast<float>(w) / h) * camera.view();
  glUseProgram(program_);
  glUniformMatrix4fv(glGetUniformLocation(program_, "viewProjection"), 1, GL_FALSE, glm::value_ptr(viewProj_));
  glUniform1f(glGetUniformLocation(program_, "pointSizePx"), sc.pointSizePx);
  glm::vec3 light = glm::normalize(camera.eye() - camera.targetUm + glm::vec3(0, 0, camera.distanceUm * 0.5f));
  glUniform3fv(glGetUniformLocation(program_, "lightDir"), 1, glm::value_ptr(light));

  // Axes with ticks, sized to the field of view.
  float extent = static_cast<float>(std::max(sc.fovX1 - sc.fovX0, sc.fovY1 - sc.fovY0));
  tickUm = niceStep(extent / 6);
  axisLengthUm = tickUm * 3;
  std::vector<float> lines;
  const glm::vec4 ax[3] = {{0.95f, 0.3f, 0.3f, 1}, {0.3f, 0.95f, 0.3f, 1}, {0.35f, 0.55f, 1, 1}};
  for (int a = 0; a < 3; ++a) {
    glm::vec3 e(0), n(0);
    e[a] = 1;
    n[(a + 1) % 3] = 1;
    if (a == 2) n = glm::vec3(1, 0, 0);
    line(lines, glm::vec3(0), e * axisLengthUm, ax[a]);
    for (int t = 1; t <= 3; ++t) line(lines, e * (tickUm * t), e * (tickUm * t) + n * (tickUm * 0.15f), ax[a]);
  }
  // Field-of-view outline on the focal plane, and the PSF's z-reach box.
  float z = static_cast<float>(sc.focusZUm);
  glm::vec3 c[4] = {{sc.fovX0, sc.fovY0, z}, {sc.fovX1, sc.fovY0, z}, {sc.fovX1, sc.fovY1, z}, {sc.fovX0, sc.fovY1, z}};
  glm::vec4 planeEdge(0.9f, 0.9f, 0.5f, 0.9f);
  for (int k = 0; k < 4; ++k) line(lines, c[k], c[(k + 1) % 4], planeEdge);
  if (sc.showPsfBox) {
    float z0 = static_cast<float>(sc.focusZUm - sc.psfMaxZUm), z1 = static_cast<float>(sc.focusZUm - sc.psfMinZUm);
    glm::vec4 boxC(0.8f, 0.6f, 1.0f, 0.7f);
    for (int k = 0; k < 4; ++k) {
      glm::vec3 a = c[k], b = c[(k + 1) % 4];
      line(lines, {a.x, a.y, z0}, {b.x, b.y, z0}, boxC);
      line(lines, {a.x, a.y, z1}, {b.x, b.y, z1}, boxC);
      line(lines, {a.x, a.y, z0}, {a.x, a.y, z1}, boxC);
    }
  }
  if (sc.showCoverslip) {
    // The coverslip: a cyan outline a little beyond the field of view, hatched.
    const float zc = static_cast<float>(sc.coverslipZUm), m = 0.1f * extent;
    const float x0 = static_cast<float>(sc.fovX0) - m, x1 = static_cast<float>(sc.fovX1) + m;
    const float y0 = static_cast<float>(sc.fovY0) - m, y1 = static_cast<float>(sc.fovY1) + m;
    glm::vec4 glass(0.3f, 0.85f, 0.95f, 0.8f);
    glm::vec3 g[4] = {{x0, y0, zc}, {x1, y0, zc}, {x1, y1, zc}, {x0, y1, zc}};
    for (int k = 0; k < 4; ++k) line(lines, g[k], g[(k + 1) % 4], glass);
    for (int k = 1; k < 8; ++k) {
      const float t = k / 8.0f;
      line(lines, {x0 + t * (x1 - x0), y0, zc}, {x0 + t * (x1 - x0), y1, zc}, glass * 0.6f);
    }
  }
  upload(lines_, lines);

  // Opaque first: meshes, points, lines; then the translucent focal plane.
  if (sc.showMeshes) {
    for (size_t s = 0; s < meshes_.size(); ++s) {
      bool sel = static_cast<int>(s) == sc.selected;
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1, 1);
      drawBuffer(meshes_[s], GL_TRIANGLES, 1, sc.showPoints ? 0.55f : 1.0f, false);
      glDisable(GL_POLYGON_OFFSET_FILL);
      if (sc.wireframe || sel) {
        glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
        drawBuffer(meshes_[s], GL_TRIANGLES, 0, sel ? 1.0f : 0.35f, false);
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
      }
    }
  }
  if (sc.showPoints) drawBuffer(points_, GL_POINTS, 0, 1, true);
  drawBuffer(lines_, GL_LINES, 0, 1, false);
  std::vector<float> quad;
  glm::vec4 planeC(0.95f, 0.9f, 0.4f, 0.18f);
  for (int k : {0, 1, 2, 0, 2, 3}) vertex(quad, c[k], planeC);
  upload(quads_, quad);
  glDepthMask(GL_FALSE);
  drawBuffer(quads_, GL_TRIANGLES, 0, 1, false);
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
  glUseProgram(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDisable(GL_DEPTH_TEST);
  return colour_;
}

void View3d::frame(const glm::vec3& lo, const glm::vec3& hi) {
  camera.targetUm = 0.5f * (lo + hi);
  float r = 0.5f * glm::length(hi - lo);
  camera.distanceUm = std::max(r, 0.5f) / std::sin(glm::radians(camera.fovyDeg * 0.5f)) * 1.05f;
  camera.azimuthDeg = -60;
  camera.elevationDeg = 30;
}

void View3d::orbit(float dx, float dy) {
  camera.azimuthDeg -= dx * 0.4f;
  camera.elevationDeg = std::clamp(camera.elevationDeg + dy * 0.4f, -89.0f, 89.0f);
}

void View3d::pan(float dx, float dy, int heightPx) {
  float perPx = 2 * camera.distanceUm * std::tan(glm::radians(camera.fovyDeg * 0.5f)) / std::max(heightPx, 1);
  glm::mat4 v = camera.view();
  glm::vec3 right(v[0][0], v[1][0], v[2][0]), up(v[0][1], v[1][1], v[2][1]);
  camera.targetUm += (-dx * right + dy * up) * perPx;
}

void View3d::zoom(float wheel) { camera.distanceUm *= std::pow(0.88f, wheel); }

bool View3d::project(const glm::vec3& p, int w, int h, glm::vec2& out) const {
  glm::vec4 q = viewProj_ * glm::vec4(p, 1);
  if (q.w <= 0) return false;
  out = {(q.x / q.w * 0.5f + 0.5f) * w, (1 - (q.y / q.w * 0.5f + 0.5f)) * h};
  return true;
}

}  // namespace fluorosim::app
