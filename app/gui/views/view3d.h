#pragma once
// The app's 3D view (GL 3.3 core): specimen meshes, fluorophore points, the focal plane,
// the PSF's z reach and axes, drawn into an offscreen framebuffer shown as an ImGui image.
#include <GL/glew.h>

#include <array>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "sampling/fluorophores.h"
#include "sampling/mesh.h"

namespace fluorosim::app {

// Orbit camera about a target (z up); angles in degrees, distance in µm.
struct OrbitCamera {
  glm::vec3 targetUm{0, 0, 0};
  float azimuthDeg = 30, elevationDeg = 30, distanceUm = 10, fovyDeg = 35;
  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;
  glm::vec3 eye() const;
};

// RGB of specimen s (a fixed palette).
glm::vec3 specimenColour(int s);

struct View3dScene {
  std::vector<const Mesh*> meshes;  // transformed, one per specimen
  int selected = -1;
  bool wireframe = false, showMeshes = true, showPoints = true;
  float pointSizePx = 2;
  // Image field of view (µm) and the focal plane z.
  double fovX0 = 0, fovY0 = 0, fovX1 = 1, fovY1 = 1, focusZUm = 0;
  // Emitters that reach the focal plane: z in [focus - psfMaxZ, focus - psfMinZ].
  double psfMinZUm = -1, psfMaxZUm = 1;
  bool showPsfBox = true;
  // The coverslip surface (drawn when the scene places it: psf.coverslip_z_um or depth variance).
  bool showCoverslip = false;
  double coverslipZUm = 0;
};

class View3d {
 public:
  // Compiles the embedded app shaders; throws Error on GL failure.
  void init();
  ~View3d();
  // Re-uploads the fluorophore points (call when the sampling changed).
  void setFluorophores(const Fluorophores& f);
  // Re-uploads the meshes (call when specimens changed).
  void setMeshes(const std::vector<const Mesh*>& meshes);
  // Draws into the framebuffer of the given size (pixels); returns its colour texture.
  GLuint draw(int widthPx, int heightPx, const View3dScene& scene);
  // Fits the camera to the box (µm).
  void frame(const glm::vec3& lo, const glm::vec3& hi);
  // Mouse: orbit (left), pan (right/middle), zoom (wheel) with deltas in pixels.
  void orbit(float dxPx, float dyPx);
  void pan(float dxPx, float dyPx, int heightPx);
  void zoom(float wheel);
  // Projects a point (µm) to view pixels (top-left origin); false when behind the eye.
  bool project(const glm::vec3& p, int widthPx, int heightPx, glm::vec2& out) const;
  OrbitCamera camera;
  // Axis length and tick step (µm) from the last draw, for labels.
  float axisLengthUm = 1, tickUm = 1;

 private:
  struct Buffer {
    GLuint vao = 0, vbo = 0;
    GLsizei count = 0;
  };
  void upload(Buffer& b, const std::vector<float>& data);  // 7 floats per vertex: xyz rgba
  void drawBuffer(const Buffer& b, GLenum mode, int shading, float alpha, bool roundPoints);
  GLuint program_ = 0, fbo_ = 0, colour_ = 0, depth_ = 0;
  int fboW_ = 0, fboH_ = 0;
  Buffer points_, lines_, quads_;
  std::vector<Buffer> meshes_;
  std::vector<size_t> meshTriangles_;
  glm::mat4 viewProj_{1};
};

// Compiles and links a program from embedded app shader names; throws Error.
GLuint buildAppProgram(const std::string& vertexName, const std::string& fragmentName);

}  // namespace fluorosim::app
