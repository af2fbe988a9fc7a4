// Desktop habits (issue 23): the desktop's file dialog run through a fake `zenity` / `kdialog` on PATH (a path
// chosen, cancelled, a failure, absent: the app's own dialog), the Add mesh dialog's checks and sizing, and the
// Help menu's shortcuts and primer.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <thread>

#include "app/gui/native_dialog.h"
#include "app/gui/scene_document.h"
#include "app/gui/state/help.h"
#include "app/gui/state/mesh_dialog.h"
#include "render/scene/scene.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;
using namespace fluorosim::app;

namespace {
// Sets environment variables for the test's scope and puts them back after.
struct Env {
  std::vector<std::pair<std::string, std::string>> saved;
  std::vector<std::string> unset;
  void set(const std::string& k, const char* v) {
    const char* old = std::getenv(k.c_str());
    if (old)
      saved.push_back({k, old});
    else
      unset.push_back(k);
    if (v)
      setenv(k.c_str(), v, 1);
    else
      unsetenv(k.c_str());
  }
  ~Env() {
    for (auto& [k, v] : saved) setenv(k.c_str(), v.c_str(), 1);
    for (auto& k : unset) unsetenv(k.c_str());
  }
};

// A fake dialog program: writes its arguments (one a line) to ARGS, prints out and exits with status.
void fakeProgram(const std::string& path, const std::string& argsFile, const std::string& out, int status) {
  std::ofstream(path) << "#!/bin/sh\nfor a in \"$@\"; do echo \"$a\"; done > '" << argsFile << "'\n"
                      << (out.empty() ? "" : "echo '" + out + "'\n") << "exit " << status << "\n";
  chmod(path.c_str(), 0755);
}

NativeDialog::State waitFor(NativeDialog& d) {
  for (int k = 0; k < 500 && d.poll() == NativeDialog::State::Running; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return d.state();
}

// A cube of side `side` (file units) from (lo, lo, lo), outward triangles, as OBJ text; drop leaves out the last
// `drop` triangles (an open box).
std::string cubeObj(double lo, int drop = 0, int firstVertex = 1, double side = 2) {
  std::string s;
  for (int v = 0; v < 8; ++v)
    s += "v " + std::to_string(lo + side * (v & 1)) + " " + std::to_string(lo + side * ((v >> 1) & 1)) + " " +
         std::to_string(lo + side * ((v >> 2) & 1)) + "\n";
  const int f[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                        {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (int t = 0; t < 12 - drop; ++t)
    s += "f " + std::to_string(f[t][0] + firstVertex) + " " + std::to_string(f[t][1] + firstVertex) + " " +
         std::to_string(f[t][2] + firstVertex) + "\n";
  return s;
}

MeshDialogState checked(const std::string& path) {
  MeshDialogState d;
  openMeshDialog(d, path);
  for (int k = 0; k < 1000 && !pollMeshDialog(d); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  REQUIRE(d.checked);
  return d;
}
}  // namespace

TEST_CASE("native dialog: which program, and none when disabled, without a display or absent", "[appstate]") {
  test::TempDir dir;
  Env env;
  env.set("PATH", dir.path.c_str());
  env.set("DISPLAY", ":99");
  env.set("WAYLAND_DISPLAY", nullptr);
  env.set("XDG_CURRENT_DESKTOP", "GNOME");
  env.set("FLUOROSIM_NO_NATIVE_DIALOG", nullptr);
  CHECK(findNativeDialogTool() == NativeDialogTool::None);  // neither program: the app's own dialog
  fakeProgram(dir.file("kdialog"), dir.file("args"), "", 0);
  CHECK(findNativeDialogTool() == NativeDialogTool::KDialog);
  fakeProgram(dir.file("zenity"), dir.file("args"), "", 0);
  CHECK(findNativeDialogTool() == NativeDialogTool::Zenity);
  env.set("XDG_CURRENT_DESKTOP", "KDE");
  CHECK(findNativeDialogTool() == NativeDialogTool::KDialog);
  env.set("FLUOROSIM_NO_NATIVE_DIALOG", "1");
  CHECK(findNativeDialogTool() == NativeDialogTool::None);
  env.set("FLUOROSIM_NO_NATIVE_DIALOG", "0");
  env.set("DISPLAY", nullptr);
  CHECK(findNativeDialogTool() == NativeDialogTool::None);
}

TEST_CASE("native dialog: a fake zenity returns a path, a cancel, a failure, and an absent one cannot start",
          "[appstate]") {
  test::TempDir dir;
  Env env;
  env.set("PATH", (dir.path + ":/usr/bin:/bin").c_str());
  const std::string zenity = dir.file("zenity"), args = dir.file("args");
  NativeDialogRequest r{"Save scene", true, {"json"}, dir.path, "scene.json"};
  NativeDialog d;
  SECTION("a path") {
    fakeProgram(zenity, args, dir.path + "/my scene.json", 0);
    REQUIRE(d.start(NativeDialogTool::Zenity, r, 7));
    CHECK(waitFor(d) == NativeDialog::State::Chosen);
    CHECK(d.path() == dir.path + "/my scene.json");
    CHECK(d.tag() == 7);
    const std::string a = test::readText(args);
    CHECK(a == "--file-selection\n--title=Save scene\n--filename=" + dir.path + "/scene.json\n--save\n" +
                   "--file-filter=Save scene | *.json *.JSON\n--file-filter=All files | *\n");
  }
  SECTION("cancel (status 1), and status 0 with nothing printed") {
    fakeProgram(zenity, args, "", 1);
    REQUIRE(d.start(NativeDialogTool::Zenity, r));
    CHECK(waitFor(d) == NativeDialog::State::Cancelled);
    fakeProgram(zenity, args, "", 0);
    REQUIRE(d.start(NativeDialogTool::Zenity, r));
    CHECK(waitFor(d) == NativeDialog::State::Cancelled);
  }
  SECTION("a failure: any other status") {
    fakeProgram(zenity, args, "", 5);
    REQUIRE(d.start(NativeDialogTool::Zenity, r));
    CHECK(waitFor(d) == NativeDialog::State::Failed);
    CHECK(d.error() == "zenity exited with status 5");
  }
  SECTION("absent: start fails, so the app opens its own dialog") {
    env.set("PATH", dir.path.c_str());
    CHECK_FALSE(d.start(NativeDialogTool::Zenity, r));
    CHECK(d.state() == NativeDialog::State::Failed);
    CHECK_THAT(d.error(), Catch::StartsWith("zenity: "));
  }
  SECTION("open mode, and kdialog's command line") {
    NativeDialogRequest open{"Add mesh", false, {"obj", "stl"}, "/data", ""};
    auto z = nativeDialogCommand(NativeDialogTool::Zenity, open);
    CHECK(std::find(z.begin(), z.end(), "--save") == z.end());
    CHECK(std::find(z.begin(), z.end(), "--filename=/data/") != z.end());
    auto k = nativeDialogCommand(NativeDialogTool::KDialog, r);
    CHECK(k == std::vector<std::string>{"kdialog", "--title", "Save scene", "--getsavefilename",
                                        dir.path + "/scene.json", "Save scene (*.json *.JSON)"});
    CHECK(nativeDialogCommand(NativeDialogTool::KDialog, open)[3] == "--getopenfilename");
  }
}

TEST_CASE("mesh dialog: extent, triangles and closedness before the mesh is added", "[appstate]") {
  test::TempDir dir;
  test::writeText(dir.file("cube.obj"), cubeObj(-1));
  test::writeText(dir.file("open.obj"), cubeObj(-1, 2));
  test::writeText(dir.file("two.obj"), cubeObj(-1) + cubeObj(0, 0, 9));  // two cubes through each other
  test::writeText(dir.file("big.obj"), cubeObj(0, 0, 1, 5000));          // 5 µm in nm, say
  MeshDialogState d = checked(dir.file("cube.obj"));
  CHECK(d.mesh.triangles == 12);
  CHECK(d.mesh.vertices == 8);
  CHECK(d.mesh.extent() == Vec3{2, 2, 2});
  CHECK(d.mesh.bounds[0] == Vec3{-1, -1, -1});
  CHECK(d.mesh.edges.closedManifold());
  CHECK(d.mesh.volumeLabellingPossible());
  CHECK(d.sizing == MeshDialogState::Scale);  // 2 file units: plausibly µm
  CHECK(d.name == "cube.obj");
  MeshDialogState open = checked(dir.file("open.obj"));
  CHECK(open.mesh.edges.boundaryEdges == 4);  // the missing face's rim
  CHECK_FALSE(open.mesh.volumeLabellingPossible());
  open.volume = true;
  CHECK_THAT(meshDialogProblem(open), Catch::Contains("closed, manifold"));
  MeshDialogState two = checked(dir.file("two.obj"));
  CHECK(two.mesh.edges.closedManifold());
  CHECK(two.mesh.selfIntersectingPairs > 0);
  CHECK_FALSE(two.mesh.volumeLabellingPossible());
  MeshDialogState big = checked(dir.file("big.obj"));
  CHECK(big.mesh.largestExtent() == Approx(5000));
  CHECK(big.sizing == MeshDialogState::FitUm);  // 5000 units is not likely µm: fit_um is offered first
  CHECK(meshSpecimenJson(big)["geometry"]["fit_um"] == 10);
  MeshDialogState missing = checked(dir.file("nope.obj"));
  CHECK_THAT(missing.mesh.error, Catch::Contains("nope.obj"));
  CHECK(meshDialogProblem(missing) == missing.mesh.error);
}

TEST_CASE("mesh dialog: fit to N µm sets geometry.fit_um and the scene's mesh is N µm", "[appstate]") {
  test::TempDir dir;
  test::writeText(dir.file("mm.obj"), cubeObj(3000) + "v 3000 3000 3010\nf 1 2 9\n");  // 2 x 2 x 10 units
  MeshDialogState d = checked(dir.file("mm.obj"));
  CHECK(d.mesh.largestExtent() == Approx(10));
  CHECK(d.sizing == MeshDialogState::Scale);  // 10 units: plausibly µm, so scale 1 is offered first
  d.sizing = MeshDialogState::FitUm, d.fitUm = 4;
  CHECK(meshDialogProblem(d).empty());
  CHECK(meshDialogLargestUm(d) == Approx(4));
  Json s = meshSpecimenJson(d);
  CHECK(s["geometry"]["fit_um"] == 4);
  CHECK_FALSE(s["geometry"].contains("scale"));
  SceneDocument doc;
  REQUIRE(doc.edit("add", [&](Json& j) { j["specimens"] = Json::array({s}); }).empty());
  Mesh m = specimenMesh(doc.scene(), 0);
  auto b = bounds(m);
  CHECK(b[1][2] - b[0][2] == Approx(4));  // the largest side (z, 10 units) is 4 µm
  CHECK(b[1][0] - b[0][0] == Approx(0.8));
  // Scale instead: 0.5 µm a unit.
  d.sizing = MeshDialogState::Scale, d.scale = 0.5;
  CHECK(meshDialogLargestUm(d) == Approx(5));
  CHECK(meshSpecimenJson(d)["geometry"]["scale"] == 0.5);
  d.scale = 0;
  CHECK_THAT(meshDialogProblem(d), Catch::Contains("positive"));
}

TEST_CASE("help: every key the app handles is in the shortcuts list", "[appstate]") {
  std::string src = test::readText(std::string(FLUOROSIM_SOURCE_DIR) + "/app/gui/app_actions.cpp");
  REQUIRE(!src.empty());
  std::string listed;
  for (const Shortcut& s : keyboardShortcuts()) listed += " " + s.keys + " ";
  const std::map<std::string, std::string> names{{"PageUp", "PgUp"}, {"PageDown", "PgDn"}};
  std::regex key(R"((GLFW_KEY_|ImGuiKey_)([A-Za-z0-9]+))");
  int found = 0;
  for (auto it = std::sregex_iterator(src.begin(), src.end(), key); it != std::sregex_iterator(); ++it, ++found) {
    std::string k = (*it)[2];
    if (names.count(k)) k = names.at(k);
    INFO(k);
    CHECK(std::regex_search(listed, std::regex("(^|[ +])" + k + "([ ,]|$)")));
  }
  CHECK(found >= 10);
  CHECK(listed.find("Ctrl+Shift+Z") != std::string::npos);
}

TEST_CASE("help: the primer is docs/primer.md, five topics, each linking lessons that exist", "[appstate]") {
  const std::string file = test::readText(std::string(FLUOROSIM_SOURCE_DIR) + "/docs/primer.md");
  CHECK(primerMarkdown() == file);  // embedded at build time: one source of truth
  Primer p = parsePrimer(primerMarkdown());
  CHECK_FALSE(p.title.empty());
  int topics = 0;
  for (const char* t : {"NA", "PSF", "Nyquist", "noise", "confocal"})
    for (const PrimerSection& s : p.sections)
      if (s.title.find(t) != std::string::npos) {
        ++topics;
        INFO(s.title);
        CHECK_FALSE(s.lessons.empty());
        for (const PrimerLesson& l : s.lessons)
          CHECK(test::fileExists(std::string(FLUOROSIM_SOURCE_DIR) + "/lessons/" + l.name + ".json"));
        break;
      }
  CHECK(topics == 5);
  // What the app shows is in the default font's range: ASCII, and Latin-1 as two UTF-8 bytes (C2 or C3 first).
  for (const PrimerSection& s : p.sections)
    for (const std::string& para : s.paragraphs)
      for (size_t i = 0; i < para.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(para[i]);
        if (c < 0x80) continue;
        CHECK((c == 0xC2 || c == 0xC3));
        ++i;
      }
}

TEST_CASE("help: primer markdown as plain text", "[appstate]") {
  CHECK(primerPlainText("see [the Abbe limit](../lessons/abbe-limit.json): d = λ/(2 NA)") ==
        "see the Abbe limit: d = lambda/(2 NA)");
  CHECK(primerPlainText("**SNR** = `√N` ≈ 10, *65* µm²") == "SNR = sqrtN ~ 10, 65 µm²");
  Primer p = parsePrimer("# T\nintro\n## A\none\ntwo [x](../lessons/pixel-size.json)\n\n- item\n  more\n## B\n");
  CHECK(p.title == "T");
  REQUIRE(p.sections.size() == 3);
  CHECK(p.sections[0].title.empty());
  CHECK(p.sections[1].title == "A");
  CHECK(p.sections[1].paragraphs == std::vector<std::string>{"one two x", "- item more"});
  REQUIRE(p.sections[1].lessons.size() == 1);
  CHECK(p.sections[1].lessons[0].name == "pixel-size");
  CHECK(p.sections[1].lessons[0].text == "x");
  CHECK(p.sections[2].title == "B");
}
