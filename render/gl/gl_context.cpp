// Headless EGL contexts and GLEW loading for the GL engines.
#include "render/gl/gl_context.h"

#include <GL/glew.h>
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <mutex>
#include <vector>

#include "render/base/error.h"

namespace fluorosim {

namespace {

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error " + std::to_string(e);
  }
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

struct Candidate {
  EGLDisplay display;
  std::string platform;
};

// Displays to try, best first: each EGL device (the NVIDIA driver, Mesa's devices),
// Mesa's surfaceless platform, then the default display.
std::vector<Candidate> candidateDisplays() {
  std::vector<Candidate> out;
  const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (getPlatformDisplay && hasExtension(clientExt, "EGL_EXT_platform_device")) {
    auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (queryDevices && queryDevices(16, devices, &count)) {
      for (EGLint d = 0; d < count; ++d) {
        EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[d], nullptr);
        if (dpy != EGL_NO_DISPLAY) out.push_back({dpy, "device " + std::to_string(d)});
      }
    }
  }
  if (getPlatformDisplay && hasExtension(clientExt, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (dpy != EGL_NO_DISPLAY) out.push_back({dpy, "surfaceless"});
  }
  EGLDisplay dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (dpy != EGL_NO_DISPLAY) out.push_back({dpy, "default display"});
  return out;
}

// Creates a 4.3+ core context on dpy (already initialised), or returns EGL_NO_CONTEXT.
EGLContext createCoreContext(EGLDisplay dpy, std::string& why) {
  const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n = 0;
  if (!eglChooseConfig(dpy, configAttribs, &config, 1, &n) || n < 1) {
    // Surfaceless contexts need no pbuffer support: ask for any GL-renderable config.
    const EGLint anyAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    if (!eglChooseConfig(dpy, anyAttribs, &config, 1, &n) || n < 1) {
      why = "no OpenGL-renderable EGL config";
      return EGL_NO_CONTEXT;
    }
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    why = "eglBindAPI(EGL_OPENGL_API) failed: " + eglErrorName(eglGetError());
    return EGL_NO_CONTEXT;
  }
  const int versions[][2] = {{4, 6}, {4, 5}, {4, 3}};
  for (const auto& v : versions) {
    const EGLint ctxAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                 v[0],
                                 EGL_CONTEXT_MINOR_VERSION,
                                 v[1],
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctxAttribs);
    if (ctx != EGL_NO_CONTEXT) return ctx;
    why = "eglCreateContext(OpenGL 4.3+ core) failed: " + eglErrorName(eglGetError());
  }
  return EGL_NO_CONTEXT;
}

}  // namespace

std::shared_ptr<HeadlessGlContext> HeadlessGlContext::create() {
  std::vector<std::string> tried;
  for (const Candidate& c : candidateDisplays()) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(c.display, &major, &minor)) {
      tried.push_back(c.platform + ": eglInitialize failed (" + eglErrorName(eglGetError()) + ")");
      continue;
    }
    std::string why;
    EGLContext ctx = createCoreContext(c.display, why);
    if (ctx == EGL_NO_CONTEXT) {
      tried.push_back(c.platform + ": " + why);
      continue;  // displays are reference-counted per platform; leave them initialised
    }
    if (!eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
      tried.push_back(c.platform + ": eglMakeCurrent without a surface failed (" + eglErrorName(eglGetError()) + ")");
      eglDestroyContext(c.display, ctx);
      continue;
    }
    std::shared_ptr<HeadlessGlContext> out(new HeadlessGlContext());
    out->display_ = c.display;
    out->context_ = ctx;
    try {
      loadGlFunctions();
    } catch (const Error& e) {
      tried.push_back(c.platform + ": " + e.what());
      continue;  // the destructor of out releases the context
    }
    out->description_ = "EGL " + c.platform + ": " + currentGlDescription();
    return out;
  }
  std::string msg = "gl: cannot create a headless OpenGL 4.3 context";
  if (tried.empty()) msg += " (no EGL display available)";
  for (const std::string& t : tried) msg += "; " + t;
  throw Error(msg);
}

HeadlessGlContext::~HeadlessGlContext() {
  if (context_) {
    if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
  }
}

void HeadlessGlContext::makeCurrent() {
  if (eglGetCurrentContext() == context_) return;
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw Error("gl: eglMakeCurrent failed (" + eglErrorName(eglGetError()) + ")");
}

std::shared_ptr<HeadlessGlContext> sharedHeadlessContext() {
  static std::mutex m;
  static std::weak_ptr<HeadlessGlContext> shared;
  std::lock_guard<std::mutex> lock(m);
  std::shared_ptr<HeadlessGlContext> ctx = shared.lock();
  if (!ctx) {
    ctx = HeadlessGlContext::create();
    // create() leaves it current; engines make it current when they use it.
    ctx->releaseCurrent();
    shared = ctx;
  }
  return ctx;
}

ScopedGlContext::ScopedGlContext(HeadlessGlContext* context) : context_(context) {
  if (!context_) {
    if (!hasCurrentGlContext()) throw Error("gl: no OpenGL context is current on this thread");
    return;
  }
  lock_ = std::unique_lock<std::mutex>(context_->mutex_);
  prevDisplay_ = eglGetCurrentDisplay();
  prevContext_ = eglGetCurrentContext();
  prevDraw_ = eglGetCurrentSurface(EGL_DRAW);
  prevRead_ = eglGetCurrentSurface(EGL_READ);
  context_->makeCurrent();
}

ScopedGlContext::~ScopedGlContext() {
  if (!context_ || prevContext_ == context_->context_) return;
  if (prevContext_ != EGL_NO_CONTEXT)
    eglMakeCurrent(prevDisplay_, prevDraw_, prevRead_, prevContext_);
  else
    eglMakeCurrent(context_->display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

void HeadlessGlContext::releaseCurrent() {
  if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

bool hasCurrentGlContext() {
  if (eglGetCurrentContext() != EGL_NO_CONTEXT) return true;
  // A GLX/WGL context (the app's GLFW window): GLVND answers NULL without one.
  return glGetString(GL_VERSION) != nullptr;
}

std::string currentGlDescription() {
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + ", OpenGL " + (v ? v : "?");
}

void loadGlFunctions() {
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  glewExperimental = GL_TRUE;
  GLenum rc = glewInit();
  // GLEW built for GLX reports GLEW_ERROR_NO_GLX_DISPLAY (4) on an EGL context
  // although every entry point loads.
  if (rc != GLEW_OK && rc != GLEW_ERROR_NO_GLX_DISPLAY)
    throw Error(std::string("gl: glewInit failed: ") + reinterpret_cast<const char*>(glewGetErrorString(rc)));
  while (glGetError() != GL_NO_ERROR) {
  }
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 43 || !glDispatchCompute || !glBindBufferBase || !glTexImage3D)
    throw Error("gl: OpenGL 4.3 (compute shaders, storage buffers) is required; the context offers " +
                currentGlDescription());
}

}  // namespace fluorosim
