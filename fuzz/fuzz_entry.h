#pragma once
// The loader entry points the fuzz targets and the corpus regression test
// (tests/render/io/test_fuzz_corpus.cpp) feed bytes to, so both exercise the same code.
// Each call either returns (the input loaded) or throws fluorosim::Error.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "lessons/lesson.h"
#include "render/base/error.h"
#include "render/base/json_util.h"
#include "render/io/tiff_io.h"
#include "render/scene/scene.h"
#include "sampling/geometry.h"

namespace fluorosim {
namespace fuzz {

// The fuzz target names, which are also the fuzz/corpus/<name>/ folders.
inline const char* const kTargets[] = {"obj", "ply", "vtk", "stl", "scene", "lesson", "tiff"};

// A per-process scratch file with the given extension (in /dev/shm when present), removed on destruction.
class TempFile {
 public:
  TempFile(const std::string& bytes, const std::string& ext) {
    std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    path_ = dir + "/fluorosim_fuzz_" + std::to_string(getpid()) + "." + ext;
    std::ofstream f(path_, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Feeds bytes to the loader of target (one of kTargets). Files that a scene or lesson
// references resolve against baseDir.
inline void loadInput(const std::string& target, const std::string& bytes, const std::string& baseDir = "/nonexistent") {
  if (target == "obj" || target == "ply" || target == "vtk" || target == "stl") {
    TempFile f(bytes, target);
    loadMesh(f.path(), 1.0);
  } else if (target == "scene") {
    parseScene(parseJsonText(bytes, "fuzz.json"), "fuzz.json", baseDir);
  } else if (target == "lesson") {
    parseLesson(parseJsonText(bytes, "fuzz.json"), "fuzz.json", baseDir);
  } else if (target == "tiff") {
    TempFile f(bytes, "tif");
    readPsfTiff(f.path());
  } else {
    throw Error("fuzz: unknown target '" + target + "'");
  }
}

}  // namespace fuzz
}  // namespace fluorosim
