#pragma once
// The parts of fluorosim_bench (docs/benchmarks.md) that every suite shares: the options, the
// scenes, the reference and the error against it, the rows and how one engine is timed.
// bench_common.cpp: scenes, timing, rows; bench_reference.cpp: the reference and the error;
// bench_table1.cpp: Table 1 and its scene files; bench_tradeoff.cpp: the tradeoff, stability and
// auto suites; fluorosim_bench.cpp: main and the options.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "render/engine/engine.h"
#include "render/engine/factory.h"
#include "render/engine/engine_types.h"
#include "render/psf/psf.h"
#include "render/psf/psf_model.h"
#include "sampling/fluorophores.h"

namespace fluorosim::bench {

struct Options {
  bool smoke = false;
  std::vector<std::string> suites{"table1", "tradeoff", "stability", "auto"};
  std::vector<std::string> engines{"gather", "splat", "fourier", "fourier-paper", "auto"};
  std::vector<std::string> backends{"cpu", "gl"};
  std::vector<std::string> scenes{"64-1", "512-1", "512-3"};
  std::vector<size_t> counts{50000, 100000, 200000, 400000, 800000};
  int reps = 5, threads = 1;
  std::string csv, table1Md, device;
  std::vector<std::string>
      only;               // stability cases to run (points, pixel, large, psf, borders, thin, hdr, nan); empty: all
  double refPairs = 2e8;  // largest (fluorophore, pixel) count the reference is run on
  // Largest (fluorophore, PSF pixel) count gather/splat are run on, per backend: the rest is
  // recorded as skipped (bounded time). llvmpipe GL runs ~50x slower than the CPU engines.
  double cpuPairs = 3e9, glPairs = 6e7;
  // --image-model: the model every render and reference use. The Table 1 reproduction is the paper's
  // point-lookup model (the default); pixel-integrated renders the scenes' continuous PSF (Scene::spec).
  ImageModel imageModel = ImageModel::PointLookup;
};

struct Scene {
  std::string name;  // "64-1": 64x64 of one sphere
  Fluorophores f;
  std::shared_ptr<Psf> psf;
  PsfSpec spec;  // the model the grid was made from (the pixel-integrated model renders it)
  ImageGeometry g;
  std::vector<double> focal{0.0};
  double keepEnergy = 1.0;
  // Where the reference is evaluated when the full image is too big: windows holding every
  // non-zero pixel (empty: the full image).
  std::vector<ImageGeometry> crops;
  bool cropsCoverAll = true;  // outside the crops the reference is exactly zero
  // A cheaper exact stand-in for the reference (same image by linearity), if any.
  const Fluorophores* exactStandIn = nullptr;
  std::string standInName;
};

struct ErrorResult {
  double relL2 = NAN, maxErr = NAN;
  std::string against = "-";
};

// The reference image(s) of a scene: on the crops, or the full image, or nothing when too costly.
struct Reference {
  std::vector<ImageStack> parts;  // one per crop (or the full image)
  std::vector<ImageGeometry> where;
  std::string name;
  bool available() const { return !parts.empty(); }
};

struct Row {
  std::string suite, engine, backend, scene, param, status = "ok", notes;
  int width = 0, height = 0;
  size_t n = 0;
  double wallMs = NAN, cpuMsMedian = NAN;
  int runs = 0;
  ErrorResult err;
};

struct Bench {
  Options o;
  std::string device;
  std::vector<Row> rows;
  FILE* csv = nullptr;

  // Keeps the row, prints it and writes it to the CSV (if any).
  void emit(const Row& r);
  // Emits row as skipped (not run: it would take too long) for that engine on scene s.
  void emitSkipped(Row& row, const Scene& s, const std::string& algorithm, const std::string& backend,
                   const std::string& why);
  // Times one engine on a scene: a warm-up, then repeats (fewer for slow renders), medians.
  // Returns the last image; a thrown Error becomes the row's status.
  bool measure(Row& row, const Scene& s, const std::string& algorithm, const std::string& backend, ImageStack* out,
               double accuracyTarget = 1e-5);
  // Measures each engine on a scene and its error against the reference (or gather/cpu).
  void runScene(const std::string& suite, const Scene& s, const std::vector<std::string>& algorithms,
                const std::string& param = "default", double pairScale = 1, bool withGl = true);
};

// ---- bench_common.cpp ------------------------------------------------------------------
std::vector<std::string> split(const std::string& s);  // "a,b,,c" -> {a, b, c}
double cpuMs();                                        // process CPU time
double median(std::vector<double> v);
// Where the Table 1 spheres lie (µm): the first at the origin, then x = ∓10, z = ∓1.
constexpr double kSphereXUm[3] = {0, -10, 10}, kSphereZUm[3] = {0, -1, 1};
// Surface-labelled 1 µm spheres: one at the origin, or three 10 µm apart laterally
// (more than the 9.75 µm PSF) and 1 µm apart in z. Total brightness = total count.
Fluorophores spheres(size_t total, int count, float brightness = 1.0f);
// n emitters uniformly in |x|, |y| < halfXUm, |z| < halfZUm.
Fluorophores uniformBox(size_t n, double halfXUm, double halfZUm, unsigned seed, float brightness = 1.0f);
// The Table 1 Gaussian PSF (150x150x41 at 65x65x100 nm by default), made once per grid.
std::shared_ptr<Psf> table1Psf(double dzUm = 0.1, int nz = 41, double dxUm = 0.065, int nxy = 150);
// Windows (on g's grid) of each specimen's emitters dilated by the PSF's non-zero reach.
std::vector<ImageGeometry> specimenCrops(const Fluorophores& f, const Psf& psf, const ImageGeometry& g);
// A Table 1 scene name "SIZE-COUNT" ("512-3": 512x512 of three spheres): its image size, sphere count.
int sceneImageSize(const std::string& name);
int sceneSphereCount(const std::string& name);
Scene table1Scene(const std::string& name, size_t n);
// An empty scene: the Table 1 PSF, a size x size image of 65 nm pixels, focus at z = 0.
Scene plainScene(int size);
// The first ok row of that suite, scene, engine and backend with about n fluorophores.
const Row* findRow(const Bench& b, const std::string& suite, const std::string& scene, size_t n, const std::string& e,
                   const std::string& backend);
// Rows of a CSV this program wrote (for --from-csv: tables and the auto check without re-running).
std::vector<Row> readCsv(const std::string& path, std::string& device);

// ---- bench_reference.cpp ---------------------------------------------------------------
// The reference of a scene, reused across the parameter variants of one scene.
Reference computeReference(const Scene& s, const Options& o, int threads);
// relL2 and max|d|/peak of img against ref parts; pixels outside every part count as
// reference zero when cover is set, else they are ignored ("crop only").
ErrorResult compare(const ImageStack& img, const Reference& ref, bool cover, const std::string& againstName);
Reference wholeImageAsReference(const ImageStack& st, const std::string& name);

// ---- the suites ------------------------------------------------------------------------
void exportTable1Scenes(const Options& o, const std::string& dir);  // bench_table1.cpp
void runTable1(Bench& b);
void writeTable1(const Bench& b, const std::string& path);
void runTradeoff(Bench& b);  // bench_tradeoff.cpp
// The latency suite (bench_latency.cpp): the app's worker, headless, from a change to the finished image.
void runLatency(Bench& b);
void runModels(Bench& b);    // bench_tradeoff.cpp: both image models side by side
void runStability(Bench& b);
void checkAuto(Bench& b);

}  // namespace fluorosim::bench
