// fluorosim: the interactive app. Thin main: arguments, the GLFW window, the ImGui loop
// and the headless screenshot mode; the App (app.h) draws everything.
#include <GL/glew.h>
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "app/gui/app.h"
#include "app/gui/colormap.h"
#include "app/gui/figure.h"
#include "render/base/error.h"
#include "render/base/json_util.h"
#include "render/base/version.h"
#include "render/io/atomic_file.h"

namespace {

const char* kUsage =
    "usage: fluorosim [--scene S.json] [--screenshot OUT.png [--frames N]] [--size WxH]\n"
    "                 [--lesson NAME --step K] [--compare-hypotheses] [--autosave-s S]\n"
    "                 [--restore-autosave] [--apply JSON] [--no-native-dialog] [--colormap NAME]\n"
    "       fluorosim --scene S.json --save-figure OUT.png [--figure-width N] [--frames N]\n"
    "The interactive simulator: the 3D specimen beside its live fluorescence image.\n"
    "  --scene S.json      open this scene (default: a built-in bead)\n"
    "  --screenshot F.png  draw N frames (default 3), wait for the image, save the whole window, exit\n"
    "  --frames N          frames to draw before the screenshot\n"
    "  --size WxH          window size in screen coordinates (default 1600x900)\n"
    "  --lesson NAME --step K   open a lesson (lessons/NAME.json or a path) at step K (from 0; default: the step\n"
    "                           reached last time, kept in the settings)\n"
    "  --compare-hypotheses     open the Compare hypotheses panel (B: the first specimen moved 100 nm in x)\n"
    "  --autosave-s S      seconds between autosaves of unsaved edits and the lesson step (default 10)\n"
    "  --restore-autosave  restore an autosave from an earlier run at start, without asking\n"
    "  --apply JSON        apply a JSON merge patch to the scene at start, as one edit (undoable)\n"
    "  --save-figure F.png like --screenshot, but saves File > Save figure: the image as shown, its scale bar,\n"
    "                      line profile and annotations, --figure-width N pixels wide (default 1200)\n"
    "  --no-native-dialog  the app's own file dialog, not the desktop's (also FLUOROSIM_NO_NATIVE_DIALOG=1)\n"
    "  --colormap NAME     the image's colormap at start (gray, fire, hot, viridis, magma)\n"
    "  --show WINDOW       open a window at start: shortcuts, primer, save-figure, or open (the Open scene\n"
    "                      file dialog, the desktop's where there is one)\n"
    "  --add-mesh FILE     open the Add mesh dialog on FILE at start, as dropping it does\n"
    "  --version           print the version and exit\n";

struct Args {
  std::string scene, screenshot, lesson, apply, figure, colormap, show, addMesh;
  int frames = 3, step = -1, width = 1600, height = 900, figureWidth = 1200;
  double autosaveS = 10;
  bool compareHypotheses = false, restoreAutosave = false, nativeDialog = true;
};

int parseArgs(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw fluorosim::Error(k + ": missing value");
      return argv[++i];
    };
    auto integer = [&](int lo, int hi) {
      std::string v = value();
      char* end = nullptr;
      long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end || n < lo || n > hi)
        throw fluorosim::Error(k + ": expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi) +
                               ", got '" + v + "'");
      return static_cast<int>(n);
    };
    if (k == "--help" || k == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (k == "--scene") {
      a.scene = value();
    } else if (k == "--screenshot") {
      a.screenshot = value();
    } else if (k == "--save-figure") {
      a.figure = value();
    } else if (k == "--figure-width") {
      a.figureWidth = integer(16, 16384);
    } else if (k == "--no-native-dialog") {
      a.nativeDialog = false;
    } else if (k == "--colormap") {
      a.colormap = value();
      const auto& names = fluorosim::app::colormapNames();
      const auto& menu = fluorosim::app::imageColormaps();
      const int c = static_cast<int>(std::find(names.begin(), names.end(), a.colormap) - names.begin());
      if (std::find(menu.begin(), menu.end(), c) == menu.end())
        throw fluorosim::Error("--colormap: expected gray, fire, hot, viridis or magma, got '" + a.colormap + "'");
    } else if (k == "--show") {
      a.show = value();
      if (a.show != "shortcuts" && a.show != "primer" && a.show != "save-figure" && a.show != "open")
        throw fluorosim::Error("--show: expected shortcuts, primer, save-figure or open, got '" + a.show + "'");
    } else if (k == "--add-mesh") {
      a.addMesh = value();
    } else if (k == "--frames") {
      a.frames = integer(1, 100000);
    } else if (k == "--compare-hypotheses") {
      a.compareHypotheses = true;
    } else if (k == "--lesson") {
      a.lesson = value();
    } else if (k == "--step") {
      a.step = integer(0, 100000);
    } else if (k == "--autosave-s") {
      std::string v = value();
      char* end = nullptr;
      double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(x >= 0.05 && x <= 86400))
        throw fluorosim::Error("--autosave-s: expected seconds from 0.05 to 86400, got '" + v + "'");
      a.autosaveS = x;
    } else if (k == "--restore-autosave") {
      a.restoreAutosave = true;
    } else if (k == "--apply") {
      a.apply = value();
    } else if (k == "--version") {
      std::printf("fluorosim %s\n", fluorosim::kVersion);
      return 0;
    } else if (k == "--size") {
      std::string v = value();
      if (std::sscanf(v.c_str(), "%dx%d", &a.width, &a.height) != 2 || a.width < 320 || a.height < 240)
        throw fluorosim::Error("--size: expected WxH (at least 320x240), got '" + v + "'");
    } else if (!k.empty() && k[0] != '-' && a.scene.empty()) {
      a.scene = k;
    } else {
      throw fluorosim::Error("unknown option '" + k + "' (see fluorosim --help)");
    }
  }
  return -1;
}

// The back buffer as RGB, top row first.
fluorosim::app::RgbImage readWindow(int w, int h) {
  fluorosim::app::RgbImage im;
  im.width = w, im.height = h;
  std::vector<unsigned char> px(static_cast<size_t>(w) * h * 3);
  im.rgb.resize(px.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, px.data());
  for (int j = 0; j < h; ++j)
    std::memcpy(&im.rgb[static_cast<size_t>(j) * w * 3], &px[static_cast<size_t>(h - 1 - j) * w * 3],
                static_cast<size_t>(w) * 3);
  return im;
}

// Writes the back buffer as RGB PNG, plus OUT.json with the panel rectangles so tests can find the views, and the
// document (scene, lesson, step) as the app holds it.
void saveScreenshot(const std::string& path, int w, int h, const fluorosim::app::App& app) {
  const fluorosim::app::PanelRects& r = app.rects();
  fluorosim::app::writePngFile(path, readWindow(w, h));
  fluorosim::Json j{{"width", w},
                    {"height", h},
                    {"view3d", r.view3d},
                    {"image", r.image},
                    {"image_drawn", r.imageDrawn},
                    {"document", app.documentReport()},
                    {"file_dialog", app.dialogReport()}};
  fluorosim::writeFileAtomically(path + ".json", j.dump(1) + "\n");
}

void glfwError(int code, const char* msg) { std::fprintf(stderr, "fluorosim: GLFW error %d: %s\n", code, msg); }

fluorosim::app::App* gApp = nullptr;

// Opens the window (GL 4.3, else 3.3 core) and the worker's hidden shared context; null when none.
GLFWwindow* createWindow(const Args& args, GLFWwindow** worker) {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
  // Ask for 4.3 first so the GL engines can run on the app's context; fall back to 3.3.
  GLFWwindow* window = nullptr;
  for (int minor : {3, -1}) {
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, minor < 0 ? 3 : 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, minor < 0 ? 3 : minor);
    window = glfwCreateWindow(args.width, args.height, "FluoroSim", nullptr, nullptr);
    if (window) break;
  }
  if (!window) return nullptr;
  // A hidden context shared with the window's, current on the render worker (GL engines).
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  *worker = glfwCreateWindow(16, 16, "fluorosim-worker", nullptr, window);
  return window;
}

// Dear ImGui on the window, scaled by the content scale where the window system does not scale.
void initImGui(GLFWwindow* window) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  ImGui::StyleColorsDark();
  float xs = 1, ys = 1;
  glfwGetWindowContentScale(window, &xs, &ys);
  // HiDPI where the window system scales coordinates (macOS) is handled by the
  // framebuffer scale; elsewhere the content scale enlarges fonts and sizes.
  int fw, fh, ww, wh;
  glfwGetFramebufferSize(window, &fw, &fh);
  glfwGetWindowSize(window, &ww, &wh);
  float uiScale = (ww > 0 && fw > ww) ? 1.0f : std::max(1.0f, xs);
  if (uiScale > 1) {
    ImGui::GetStyle().ScaleAllSizes(uiScale);
    io.FontGlobalScale = uiScale;
  }
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

// The loop of ImGui's examples (poll, new frame, build UI, render, swap) around the App; in
// screenshot mode it saves the window once N frames are drawn and the image is on screen.
void runApp(GLFWwindow* window, GLFWwindow* worker, const Args& args) {
  const bool headless = !args.screenshot.empty() || !args.figure.empty();
  fluorosim::app::AppOptions opt;
  opt.scenePath = args.scene;
  opt.headless = headless;
  opt.lesson = args.lesson;
  opt.lessonStep = args.step;
  opt.compareHypotheses = args.compareHypotheses;
  opt.autosaveS = args.autosaveS;
  opt.restoreAutosave = args.restoreAutosave;
  opt.applyPatch = args.apply;
  opt.nativeDialog = args.nativeDialog;
  opt.colormap = args.colormap;
  opt.show = args.show;
  opt.addMesh = args.addMesh;
  fluorosim::app::App app(window, worker, opt);
  gApp = &app;
  glfwSetDropCallback(window, [](GLFWwindow*, int n, const char** paths) {
    if (gApp) gApp->drop(std::vector<std::string>(paths, paths + n));
  });
  glfwSetWindowCloseCallback(window, [](GLFWwindow* w) {
    if (gApp && !gApp->requestClose()) glfwSetWindowShouldClose(w, 0);
  });
  int frames = 0, settledFrames = 0, fw = 0, fh = 0;
  double start = glfwGetTime();
  while (!glfwWindowShouldClose(window)) {
    if (headless)
      glfwPollEvents();
    else
      glfwWaitEventsTimeout(1.0 / 60);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    app.frame();
    ImGui::Render();
    glfwGetFramebufferSize(window, &fw, &fh);
    glViewport(0, 0, fw, fh);
    glClearColor(0.06f, 0.06f, 0.07f, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    ++frames;
    // Screenshot once N frames are drawn and the image for the scene is on screen
    // (two more frames after it arrives, so every panel shows it); give up after 120 s.
    settledFrames = app.settled() ? settledFrames + 1 : 0;
    if (headless && frames >= args.frames && (settledFrames >= 2 || glfwGetTime() - start > 120)) {
      if (settledFrames < 2) std::fprintf(stderr, "fluorosim: the image was not ready after 120 s; saving anyway\n");
      if (!args.screenshot.empty()) saveScreenshot(args.screenshot, fw, fh, app);
      if (!args.figure.empty()) {
        fluorosim::app::FigureOptions fo;
        fo.widthPx = args.figureWidth;
        app.saveFigure(args.figure, fo);
      }
      if (!app.lastError().empty()) std::fprintf(stderr, "fluorosim: %s\n", app.lastError().c_str());
      break;
    }
    // File > Save window: the frame just drawn.
    std::string windowPath = app.windowSaveDue();
    if (!windowPath.empty()) {
      try {
        fluorosim::app::writePngFile(windowPath, readWindow(fw, fh));
        app.windowSaved(windowPath, "");
      } catch (const std::exception& e) {
        app.windowSaved(windowPath, e.what());
      }
    }
    glfwSwapBuffers(window);
  }
  app.cleanExit();
  gApp = nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  try {
    int rc = parseArgs(argc, argv, args);
    if (rc >= 0) return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fluorosim: %s\n", e.what());
    return 2;
  }
  glfwSetErrorCallback(glfwError);
  if (!glfwInit()) {
    std::fprintf(stderr, "fluorosim: cannot open a window (no display? run under xvfb-run)\n");
    return 77;  // tests: skip
  }
  GLFWwindow* worker = nullptr;
  GLFWwindow* window = createWindow(args, &worker);
  if (!window) {
    std::fprintf(stderr, "fluorosim: cannot create an OpenGL 3.3 window\n");
    glfwTerminate();
    return 77;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(args.screenshot.empty() && args.figure.empty() ? 1 : 0);
  glewExperimental = GL_TRUE;
  GLenum ge = glewInit();
  if (ge != GLEW_OK && ge != 4 /* GLEW_ERROR_NO_GLX_DISPLAY */) {
    std::fprintf(stderr, "fluorosim: GLEW: %s\n", reinterpret_cast<const char*>(glewGetErrorString(ge)));
    return 1;
  }
  glGetError();  // GLEW may leave GL_INVALID_ENUM on core profiles
  initImGui(window);
  int rc = 0;
  try {
    runApp(window, worker, args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fluorosim: %s\n", e.what());
    rc = 1;
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  if (worker) glfwDestroyWindow(worker);
  glfwDestroyWindow(window);
  glfwTerminate();
  return rc;
}
