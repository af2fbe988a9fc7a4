// The benchmark suite (docs/benchmarks.md): the paper's Table 1 scenes, speed-against-accuracy
// sweeps, a stability sweep at the engines' edges and the check of `auto` against the sweep.
// One CSV row per measurement (median of repeats after a warm-up; wall and process-CPU ms),
// errors against reference/cpu (on crops that hold every non-zero pixel where the full image
// would be too slow, else against gather/cpu, which the row names).
// usage: fluorosim_bench [--smoke] [--suite table1,tradeoff,stability,auto] [--engines a,b]
//        [--backends cpu,gl] [--scenes 64-1,512-1,512-3] [--counts 50000,...] [--reps N]
//        [--threads N] [--csv FILE] [--table1-md FILE] [--device NAME]
//        [--gl-pairs X] [--cpu-pairs X] [--ref-pairs X]   (time bounds: pixel-emitter pairs)
//        [--only points,pixel,large,psf,borders,thin,hdr,nan]   (stability cases)
//        [--from-csv FILE]   (write --table1-md and the auto check from an earlier CSV)
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "render/engine.h"
#include "render/engines_cpu.h"
#include "render/psf_crop.h"
#include "render/psf_model.h"
#include "render/scene_write.h"
#include "sampling/error.h"
#include "sampling/labeling.h"
#include "sampling/mesh.h"
#ifdef FLUOROSIM_WITH_GL
#include "render/gl/gl_context.h"
#endif

using namespace fluorosim;

namespace {

struct Options {
  bool smoke = false;
  std::vector<std::string> suites{"table1", "tradeoff", "stability", "auto"};
  std::vector<std::string> engines{"gather", "splat", "fourier", "fourier-paper", "auto"};
  std::vector<std::string> backends{"cpu", "gl"};
  std::vector<std::string> scenes{"64-1", "512-1", "512-3"};
  std::vector<size_t> counts{50000, 100000, 200000, 400000, 800000};
  int reps = 5, threads = 1;
  std::string csv, table1Md, device;
  std::vector<std::string> only;  // stability cases to run (points, pixel, large, psf, borders, thin, hdr, nan); empty: all
  double refPairs = 2e8;  // largest (fluorophore, pixel) count the reference is run on
  // Largest (fluorophore, PSF pixel) count gather/splat are run on, per backend: the rest is
  // recorded as skipped (bounded time). llvmpipe GL runs ~50x slower than the CPU engines.
  double cpuPairs = 3e9, glPairs = 6e7;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

double cpuMs() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Surface-labelled 1 µm spheres: one at the origin, or three 10 µm apart laterally
// (more than the 9.75 µm PSF) and 1 µm apart in z. Total brightness = total count.
Fluorophores spheres(size_t total, int count, float brightness = 1.0f) {
  Fluorophores f;
  const double cx[3] = {0, -10, 10}, cz[3] = {0, -1, 1};
  for (int s = 0; s < count; ++s) {
    Mesh m = makeIcosphere(0.5, 4);
    for (auto& v : m.vertices) {
      v[0] += cx[s];
      v[2] += cz[s];
    }
    f.append(sampleSurface(m, total / count, brightness, SampleKey{2026, static_cast<uint32_t>(s)}));
  }
  return f;
}

struct Scene {
  std::string name;  // "64-1": 64x64 of one sphere
  Fluorophores f;
  std::shared_ptr<Psf> psf;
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

std::shared_ptr<Psf> table1Psf(double dzUm = 0.1, int nz = 41, double dxUm = 0.065, int nxy = 150) {
  static std::map<std::string, std::shared_ptr<Psf>> cache;
  std::string key = std::to_string(dzUm) + "/" + std::to_string(nz) + "/" + std::to_string(dxUm) + "/" + std::to_string(nxy);
  auto& p = cache[key];
  if (!p) {
    PsfSpec spec;
    spec.size = {nxy, nxy, nz};
    spec.voxelUm = {dxUm, dxUm, dzUm};
    p = std::make_shared<Psf>(makePsf(spec));
  }
  return p;
}

// Windows (on g's grid) of each specimen's emitters dilated by the PSF's non-zero reach.
std::vector<ImageGeometry> specimenCrops(const Fluorophores& f, const Psf& psf, const ImageGeometry& g) {
  PsfBox box = lateralCrop(psf, 0, psf.nz - 1, 1.0);
  Psf small = cropPsf(psf, box, false);
  std::vector<ImageGeometry> out;
  for (const PixelRect& r : specimenRects(f, small, g)) {
    ImageGeometry c = g;
    c.width = r.x1 - r.x0 + 1;
    c.height = r.y1 - r.y0 + 1;
    c.originXUm = g.originXUm + r.x0 * g.pixelUm;
    c.originYUm = g.originYUm + r.y0 * g.pixelUm;
    out.push_back(c);
  }
  return out;
}

Scene table1Scene(const std::string& name, size_t n) {
  Scene s;
  s.name = name;
  int size = std::atoi(name.c_str()), count = std::atoi(name.c_str() + name.find('-') + 1);
  s.f = spheres(n, count);
  s.psf = table1Psf();
  s.g = ImageGeometry::centred(size, size, 0.065);
  s.crops = specimenCrops(s.f, *s.psf, s.g);
  return s;
}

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

Reference computeReferenceUncached(const Scene& s, const Options& o, int threads) {
  Reference ref;
  const Fluorophores& f = s.exactStandIn ? *s.exactStandIn : s.f;
  std::vector<ImageGeometry> where = s.crops.empty() ? std::vector<ImageGeometry>{s.g} : s.crops;
  double pairs = 0;
  for (auto& w : where) pairs += static_cast<double>(f.size()) * w.pixelCount() * s.focal.size();
  if (pairs > o.refPairs) {
    where = {s.g};  // maybe the full image is cheap enough (few emitters)
    pairs = static_cast<double>(f.size()) * s.g.pixelCount() * s.focal.size();
    if (pairs > o.refPairs) return ref;
  }
  auto engine = makeEngine("reference", "cpu");
  for (auto& w : where) {
    RenderRequest rq;
    rq.fluorophores = &f;
    rq.psf = s.psf.get();
    rq.geometry = w;
    rq.focalZUm = s.focal;
    rq.threads = threads;
    ref.parts.push_back(engine->render(rq).stack);
    ref.where.push_back(w);
  }
  ref.name = s.exactStandIn ? "reference/cpu (" + s.standInName + ")" : "reference/cpu";
  if (where.size() > 1 || where[0].width != s.g.width || where[0].height != s.g.height) ref.name += " on crops";
  return ref;
}

// The same, reused across the parameter variants of one scene (the reference ignores
// psfKeepEnergy): keyed by PSF, geometry and fluorophores.
Reference computeReference(const Scene& s, const Options& o, int threads) {
  static std::map<std::string, Reference> cache;
  std::ostringstream key;
  key << s.psf.get() << "/" << s.g.width << "x" << s.g.height << "@" << s.g.pixelUm << "/" << s.f.size() << "/"
      << (s.f.size() ? s.f.x[0] + 7 * s.f.y.back() : 0) << "/" << s.focal.size() << "/" << s.exactStandIn;
  auto it = cache.find(key.str());
  if (it != cache.end()) return it->second;
  Reference r = computeReferenceUncached(s, o, threads);
  if (cache.size() > 8) cache.clear();
  return cache[key.str()] = r;
}

// relL2 and max|d|/peak of img against ref parts; pixels outside every part count as
// reference zero when cover is set, else they are ignored ("crop only").
ErrorResult compare(const ImageStack& img, const Reference& ref, bool cover, const std::string& againstName) {
  ErrorResult e;
  e.against = againstName;
  double worstRel = 0, worstMax = 0;
  for (size_t p = 0; p < img.planes.size(); ++p) {
    const Image& im = img.planes[p];
    const ImageGeometry& g = im.geometry;
    std::vector<char> inside(g.pixelCount(), 0);
    double num = 0, den = 0, maxErr = 0, peak = 0;
    for (size_t c = 0; c < ref.parts.size(); ++c) {
      const Image& r = ref.parts[c].planes[p];
      int ox = static_cast<int>(std::lround((r.geometry.originXUm - g.originXUm) / g.pixelUm));
      int oy = static_cast<int>(std::lround((r.geometry.originYUm - g.originYUm) / g.pixelUm));
      for (int j = 0; j < r.geometry.height; ++j)
        for (int i = 0; i < r.geometry.width; ++i) {
          size_t k = static_cast<size_t>(j + oy) * g.width + (i + ox);
          if (inside[k]) continue;
          inside[k] = 1;
          double rv = r.at(i, j), d = static_cast<double>(im.pixels[k]) - rv;
          num += d * d;
          den += rv * rv;
          maxErr = std::max(maxErr, std::fabs(d));
          peak = std::max(peak, std::fabs(rv));
        }
    }
    if (cover)
      for (size_t k = 0; k < inside.size(); ++k)
        if (!inside[k]) {
          double d = im.pixels[k];
          num += d * d;
          maxErr = std::max(maxErr, std::fabs(d));
        }
    double rel = den > 0 ? std::sqrt(num / den) : std::sqrt(num), mx = peak > 0 ? maxErr / peak : maxErr;
    if (!std::isfinite(rel)) rel = INFINITY;
    worstRel = std::max(worstRel, rel);
    worstMax = std::max(worstMax, mx);
  }
  e.relL2 = worstRel;
  e.maxErr = worstMax;
  return e;
}

Reference wholeImageAsReference(const ImageStack& st, const std::string& name) {
  Reference r;
  r.parts.push_back(st);
  r.where.push_back(st.planes[0].geometry);
  r.name = name;
  return r;
}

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

  void emit(const Row& r) {
    rows.push_back(r);
    std::printf("%-9s %-22s %-4s %-26s %5dx%-5d %9zu %-22s %10.2f %10.2f %3d %10.3g %10.3g %-8s %s\n", r.suite.c_str(),
                r.engine.c_str(), r.backend.c_str(), r.scene.c_str(), r.width, r.height, r.n, r.param.c_str(), r.wallMs,
                r.cpuMsMedian, r.runs, r.err.relL2, r.err.maxErr, r.status.c_str(), r.notes.c_str());
    std::fflush(stdout);
    if (csv) {
      auto q = [](std::string s) {
        for (char& c : s)
          if (c == '"') c = '\'';
        return "\"" + s + "\"";
      };
      std::fprintf(csv, "%s,%s,%s,%s,%dx%d,%zu,%s,%.4f,%.4f,%d,%.6g,%.6g,%s,%s,%s,%s\n", r.suite.c_str(), r.engine.c_str(),
                   r.backend.c_str(), q(r.scene).c_str(), r.width, r.height, r.n, q(r.param).c_str(), r.wallMs,
                   r.cpuMsMedian, r.runs, r.err.relL2, r.err.maxErr, q(r.err.against).c_str(), q(r.status).c_str(),
                   q(device).c_str(), q(r.notes).c_str());
      std::fflush(csv);
    }
  }

  // Times one engine on a scene: a warm-up, then repeats (fewer for slow renders), medians.
  // Returns the last image; a thrown Error becomes the row's status.
  bool measure(Row& row, const Scene& s, const std::string& algorithm, const std::string& backend, ImageStack* out,
               double accuracyTarget = 1e-5) {
    row.engine = algorithm;
    row.backend = backend;
    row.scene = s.name;
    row.width = s.g.width;
    row.height = s.g.height;
    row.n = s.f.size();
    try {
      auto engine = makeEngine(algorithm, backend);
      RenderRequest rq;
      rq.fluorophores = &s.f;
      rq.psf = s.psf.get();
      rq.geometry = s.g;
      rq.focalZUm = s.focal;
      rq.threads = o.threads;
      rq.psfKeepEnergy = s.keepEnergy;
      rq.accuracyTarget = accuracyTarget;
      auto t0 = std::chrono::steady_clock::now();
      double c0 = cpuMs();
      RenderResult res = engine->render(rq);  // warm-up: plans, spectra, uploads, calibration
      double firstWall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      double firstCpu = cpuMs() - c0;
      int reps = o.smoke ? 1 : firstWall < 300 ? o.reps : firstWall < 2000 ? 2 : 0;
      std::vector<double> wall, cpu;
      for (int r = 0; r < reps; ++r) {
        t0 = std::chrono::steady_clock::now();
        c0 = cpuMs();
        res = engine->render(rq);
        wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        cpu.push_back(cpuMs() - c0);
      }
      if (wall.empty()) {
        wall.push_back(firstWall);
        cpu.push_back(firstCpu);
        row.notes = "one render (slow), includes warm-up";
      }
      row.wallMs = median(wall);
      row.cpuMsMedian = median(cpu);
      row.runs = static_cast<int>(wall.size());
      std::string what = res.report.engine + "; " + res.report.psfCrop;
      if (algorithm == "auto") {
        size_t p = res.report.notes.find("auto picked ");
        if (p != std::string::npos) what += "; picked " + res.report.notes.substr(p + 12, res.report.notes.find(':', p) - p - 12);
      }
      row.notes = row.notes.empty() ? what : row.notes + "; " + what;
      if (out) *out = std::move(res.stack);
      return true;
    } catch (const std::exception& e) {
      row.status = std::string("error: ") + e.what();
      return false;
    }
  }

  // Measures each engine on a scene and its error against the reference (or gather/cpu).
  void runScene(const std::string& suite, const Scene& s, const std::vector<std::string>& algorithms,
                const std::string& param = "default", double pairScale = 1, bool withGl = true) {
    Reference ref = computeReference(s, o, 0);
    ImageStack gatherImage;
    bool haveGather = false;
    for (const std::string& backend : o.backends)
      for (const std::string& a : algorithms) {
        if (backend == "gl" && ((a != "gather" && a != "splat") || !withGl)) continue;
        Row row;
        row.suite = suite;
        double maxPairs = (backend == "gl" ? o.glPairs : o.cpuPairs) * pairScale;
        row.param = param;
        PsfBox box = lateralCrop(*s.psf, 0, s.psf->nz - 1, 1.0);
        double pairs = static_cast<double>(s.f.size()) * (box.i1 - box.i0 + 1) * (box.j1 - box.j0 + 1) * s.focal.size();
        if ((a == "gather" || a == "splat") && pairs > maxPairs) {
          row.engine = a, row.backend = backend, row.scene = s.name, row.width = s.g.width, row.height = s.g.height;
          row.n = s.f.size();
          row.status = "skipped";
          row.notes = "bounded time: " + std::to_string(static_cast<long long>(pairs)) + " pixel-emitter pairs";
          emit(row);
          continue;
        }
        ImageStack img;
        if (measure(row, s, a, backend, &img)) {
          if (ref.available())
            row.err = compare(img, ref, s.cropsCoverAll, ref.name);
          else if (haveGather && s.keepEnergy >= 1 && std::fabs(s.g.pixelUm - s.psf->dxUm) < 1e-9)
            row.err = compare(img, wholeImageAsReference(gatherImage, "gather/cpu"), true, "gather/cpu");
          if (a == "gather" && backend == "cpu" && !haveGather) {
            gatherImage = img;
            haveGather = true;
            if (!ref.available()) row.err.against = "(itself: the stand-in reference)";
          }
        }
        emit(row);
      }
  }
};

// ---- Table 1 ---------------------------------------------------------------------------

struct PaperRow {
  const char* scene;
  size_t n;
  double billboard, gather, fourier;  // ms; NAN: failed
};
const PaperRow kPaper[] = {
    {"64-1", 50000, 242.1, 112.0, 125.7},      {"64-1", 100000, 483.5, 217.5, 133.2},
    {"64-1", 200000, 964.8, 429.5, 146.7},     {"64-1", 400000, 1932.0, 852.9, 174.3},
    {"64-1", 800000, 3857.8, 1711.5, 231.4},   {"512-1", 50000, 1307.3, 499.5, 1398.9},
    {"512-1", 100000, 2613.6, 993.4, 1404.4},  {"512-1", 200000, 5226.0, 1982.0, 1428.2},
    {"512-1", 400000, 10452.6, 3976.6, 1445.6}, {"512-1", 800000, NAN, 7949.0, 1503.7},
    {"512-3", 50000, 1307.2, 505.3, 4092.2},   {"512-3", 100000, 2617.1, 1000.1, 4131.7},
    {"512-3", 200000, 5230.6, 1985.6, 4170.4}, {"512-3", 400000, 10458.8, 3961.5, 4182.5},
    {"512-3", 800000, NAN, 7894.6, 4299.7},
};

std::string sceneTitle(const std::string& s) {
  if (s == "64-1") return "64x64, one sphere";
  if (s == "512-1") return "512x512, one sphere";
  if (s == "512-3") return "512x512, three spheres";
  return s;
}

// The Table 1 scenes as scene files (DIR/table1-SCENE-N.json): the same spheres, PSF and image, with
// the scene's own surface sampling of N fluorophores (the benchmark samples a level-4 icosphere itself).
void exportTable1Scenes(const Options& o, const std::string& dir) {
  const double cx[3] = {0, -10, 10}, cz[3] = {0, -1, 1};
  for (const std::string& sc : o.scenes)
    for (size_t n : o.counts) {
      int size = std::atoi(sc.c_str()), count = std::atoi(sc.c_str() + sc.find('-') + 1);
      PsfSpec spec;
      spec.size = {150, 150, 41};
      spec.voxelUm = {0.065, 0.065, 0.1};
      Json j;
      j["name"] = "table1-" + sc + "-" + std::to_string(n);
      j["description"] = "Table 1 of the paper: " + sceneTitle(sc) + ", " + std::to_string(n) + " fluorophores";
      j["seed"] = 2026;
      j["image"] = {{"width", size}, {"height", size}, {"pixel_um", 0.065}};
      j["focus"] = {{"z_um", 0.0}};
      j["psf"] = psfSpecToJson(spec, "");
      j["specimens"] = Json::array();
      for (int k = 0; k < count; ++k)
        j["specimens"].push_back({{"name", "sphere" + std::to_string(k)},
                                  {"geometry", {{"type", "sphere"}, {"radius_um", 0.5}}},
                                  {"position_um", {cx[k], 0.0, cz[k]}},
                                  {"labeling", {{"mode", "surface"}, {"count", n / count}}}});
      std::string path = dir + "/" + j["name"].get<std::string>() + ".json";
      std::ofstream f(path);
      f << j.dump(2) << "\n";
      if (!f) throw Error(path + ": cannot write");
      std::printf("wrote %s\n", path.c_str());
    }
}

void runTable1(Bench& b) {
  for (const std::string& sc : b.o.scenes)
    for (size_t n : b.o.counts) {
      Scene s = table1Scene(sc, n);
      b.runScene("table1", s, b.o.engines);
    }
}

const Row* findRow(const Bench& b, const std::string& suite, const std::string& scene, size_t n, const std::string& e,
                   const std::string& backend) {
  for (const Row& r : b.rows)
    // (three spheres of n / 3 each: the count may be up to 2 short of n)
    if (r.suite == suite && r.scene == scene && r.n <= n && r.n + 3 > n && r.engine == e && r.backend == backend &&
        r.status == "ok")
      return &r;
  return nullptr;
}

void writeTable1(const Bench& b, const std::string& path) {
  std::ofstream md(path);
  md << "# Table 1 on " << b.device << "\n\n"
     << "Generated by `bench/run.sh` (`fluorosim_bench --suite table1`). Paper: Core 2 Duo 2.33 GHz + GeForce 8800 GTX "
        "(billboarding = splat, gather, Fourier; GPU). Ours: median CPU time (ms) of the render, one thread per CPU engine "
        "(`--threads "
     << b.o.threads
     << "`); the machine was shared with other jobs, so CPU time is the stable figure (wall time is in the CSV). "
        "Speed-up = paper ms / our ms for the same algorithm (paper billboarding vs our splat, gather vs gather, "
        "Fourier vs fourier-paper, the published method). Error: relative L2 against reference/cpu, evaluated on "
        "windows around each sphere that hold every non-zero pixel (exact: the rest is checked to be zero) where "
        "that is affordable (≤ 2e8 pixel-emitter pairs), otherwise against gather/cpu (marked *).\n\n";
  for (const std::string& sc : b.o.scenes) {
    md << "## " << sceneTitle(sc) << "\n\n| fluorophores | paper splat | paper gather | paper Fourier |";
    std::vector<std::pair<std::string, std::string>> cols;
    for (const std::string& backend : b.o.backends)
      for (const std::string& e : b.o.engines)
        if (backend == "cpu" || e == "gather" || e == "splat") cols.push_back({e, backend});
    for (auto& c : cols) md << " " << c.first << "/" << c.second << " ms (×paper, err) |";
    md << "\n|---|---|---|---|";
    for (size_t i = 0; i < cols.size(); ++i) md << "---|";
    md << "\n";
    for (size_t n : b.o.counts) {
      const PaperRow* p = nullptr;
      for (const PaperRow& r : kPaper)
        if (sc == r.scene && n == r.n) p = &r;
      char buf[256];
      auto ms = [](double v) {
        char t[32];
        if (std::isnan(v)) return std::string("failed");
        std::snprintf(t, sizeof t, "%.1f", v);
        return std::string(t);
      };
      md << "| " << n << " | " << (p ? ms(p->billboard) : "-") << " | " << (p ? ms(p->gather) : "-") << " | "
         << (p ? ms(p->fourier) : "-") << " |";
      for (auto& c : cols) {
        const Row* r = findRow(b, "table1", sc, n, c.first, c.second);
        if (!r) {
          md << " - |";
          continue;
        }
        double paperMs = !p ? NAN
                         : c.first == "splat" ? p->billboard
                         : c.first == "gather" ? p->gather
                         : c.first == "fourier-paper" ? p->fourier
                                                      : NAN;
        std::string speed = std::isnan(paperMs) ? "" : "×" + std::to_string(paperMs / r->cpuMsMedian).substr(0, 5) + ", ";
        bool proxy = r->err.against.rfind("gather", 0) == 0;
        std::snprintf(buf, sizeof buf, " %.1f (%s%.2g%s) |", r->cpuMsMedian, speed.c_str(), r->err.relL2, proxy ? "*" : "");
        if (std::isnan(r->err.relL2)) std::snprintf(buf, sizeof buf, " %.1f (%sself) |", r->cpuMsMedian, speed.c_str());
        md << buf;
      }
      md << "\n";
    }
    md << "\n";
  }
}

// ---- speed against accuracy ------------------------------------------------------------

void runTradeoff(Bench& b) {
  for (const std::string& sc : b.o.scenes) {
    const size_t n = b.o.smoke ? 2000 : 100000;
    Options wide = b.o;  // the sweep needs the reference on every variant: allow it more pairs
    wide.refPairs = std::max(b.o.refPairs, 5e8);
    std::swap(b.o, wide);
    // Engines at their defaults.
    Scene base = table1Scene(sc, n);
    b.runScene("tradeoff", base, {"gather", "splat", "fourier", "fourier-paper"}, "default");
    // PSF crop fraction (all fast engines).
    for (double keep : {0.99999, 0.9999, 0.999, 0.99, 0.95}) {
      Scene s = base;
      s.keepEnergy = keep;
      // (the GL engines crop only all-zero borders: psfKeepEnergy does not apply to them)
      b.runScene("tradeoff", s, {"gather", "splat", "fourier"}, "keep " + std::to_string(keep).substr(0, 7), 1, false);
    }
    // Slab thickness of fourier-paper: fixed at dz/4, so set through the PSF's z step
    // (reference on the same PSF: only the slab rounding is measured).
    for (double dz : {0.025, 0.05, 0.2, 0.4}) {
      Scene s = base;
      int nz = static_cast<int>(std::lround(4.0 / dz)) + 1;
      s.psf = table1Psf(dz, nz);
      s.crops = specimenCrops(s.f, *s.psf, s.g);
      char p[64];
      std::snprintf(p, sizeof p, "slab %.4g nm", dz * 250);
      b.runScene("tradeoff", s, {"fourier-paper"}, p);
    }
    // Fluorophore count vs sampling noise: same total brightness, error against the densest labelling.
    {
      const size_t dense = b.o.smoke ? 4000 : 800000;
      Scene d = table1Scene(sc, dense);
      Row dr;
      ImageStack denseImg;
      b.measure(dr, d, "fourier", "cpu", &denseImg);  // cannot fail: a plain sphere
      Reference ref = wholeImageAsReference(denseImg, "fourier/cpu at " + std::to_string(dense));
      for (size_t m : {dense / 160, dense / 80, dense / 32, dense / 16, dense / 8, dense / 4, dense / 2}) {
        Scene s = base;
        int count = std::atoi(sc.c_str() + sc.find('-') + 1);
        s.f = spheres(m, count, static_cast<float>(dense) / m);
        Row row;
        row.suite = "tradeoff";
        row.param = "count (sampling noise)";
        ImageStack img;
        if (b.measure(row, s, "fourier", "cpu", &img)) row.err = compare(img, ref, true, ref.name);
        b.emit(row);
      }
    }
    // Resampled vs native PSF grid: 80 nm pixels from the 65 nm PSF (resampled once, cached),
    // against a PSF generated at 80 nm (native). Each against reference on the PSF it was given.
    {
      Scene s = base;
      s.g = ImageGeometry::centred(s.g.width, s.g.height, 0.08);
      s.crops = specimenCrops(s.f, *s.psf, s.g);
      b.runScene("tradeoff", s, {"gather", "fourier"}, "resampled 65->80 nm", 1, false);
      s.psf = table1Psf(0.1, 41, 0.08, 122);
      s.crops = specimenCrops(s.f, *s.psf, s.g);
      b.runScene("tradeoff", s, {"gather", "fourier"}, "native 80 nm", 1, false);
    }
    std::swap(b.o, wide);
  }
}

// ---- where methods fail ----------------------------------------------------------------

Fluorophores uniformBox(size_t n, double halfXUm, double halfZUm, unsigned seed, float brightness = 1.0f) {
  Fluorophores f;
  f.reserve(n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> xy(-halfXUm, halfXUm), z(-halfZUm, halfZUm);
  for (size_t k = 0; k < n; ++k) f.push(xy(rng), xy(rng), z(rng), brightness, 0);
  return f;
}

// An empty scene: the Table 1 PSF, a size x size image of 65 nm pixels, focus at z = 0.
Scene plainScene(int size) {
  Scene s;
  s.psf = table1Psf();
  s.g = ImageGeometry::centred(size, size, 0.065);
  return s;
}

void runStability(Bench& b) {
  const bool smoke = b.o.smoke;
  const std::vector<std::string> all{"gather", "splat", "fourier", "fourier-paper", "auto"};
  auto want = [&](const char* key) {
    return b.o.only.empty() || std::find(b.o.only.begin(), b.o.only.end(), key) != b.o.only.end();
  };
  auto stab = [&](Scene& s, const std::string& what) {
    s.name = what;
    b.runScene("stability", s, all, "-");
  };
  if (want("points")) {  // 10 million fluorophores at 10 points (1M each): reference by linearity on 10 emitters.
    size_t n = smoke ? 5000 : 10000000;
    Scene s = plainScene(64);
    static Fluorophores points;
    points = Fluorophores();
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> xy(-1.5f, 1.5f), z(-0.8f, 0.8f);
    for (int p = 0; p < 10; ++p) points.push(xy(rng), xy(rng), z(rng), static_cast<float>(n / 10), 0);
    s.f.reserve(n);
    for (size_t k = 0; k < n; ++k) s.f.push(points.x[k % 10], points.y[k % 10], points.z[k % 10], 1.0f, 0);
    s.exactStandIn = &points;
    s.standInName = "10 emitters × n/10 brightness";
    stab(s, std::to_string(n) + " at 10 points");
  }
  if (want("pixel")) {  // all fluorophores in one pixel
    size_t n = smoke ? 2000 : 1000000;
    Scene s = plainScene(64);
    static Fluorophores one;
    one = Fluorophores();
    one.push(0.01f, -0.02f, 0.03f, static_cast<float>(n), 0);
    for (size_t k = 0; k < n; ++k) s.f.push(0.01f, -0.02f, 0.03f, 1.0f, 0);
    s.exactStandIn = &one;
    s.standInName = "1 emitter × N";
    stab(s, "all in one pixel");
  }
  if (want("large")) {  // a 4096x4096 image of uniform emitters: reference on a 64x64 window only
    int size = smoke ? 256 : 4096;
    Scene s;
    s.psf = table1Psf();
    s.g = ImageGeometry::centred(size, size, 0.065);
    s.f = uniformBox(smoke ? 500 : 20000, 0.5 * size * 0.065, 1.0, 11);
    ImageGeometry w = ImageGeometry::centred(64, 64, 0.065);
    w.originXUm = s.g.originXUm + (smoke ? 100 : 1000) * 0.065;
    w.originYUm = s.g.originYUm + (smoke ? 150 : 1500) * 0.065;
    s.crops = {w};
    s.cropsCoverAll = false;
    stab(s, std::to_string(size) + "x" + std::to_string(size) + " (64x64 window checked)");
  }
  if (want("psf")) {  // PSF larger than the image, non-zero to its borders (a wide synthetic Gaussian)
    Scene s;
    auto p = std::make_shared<Psf>();
    p->resize(150, 150, 21, 0.065, 0.065, 0.1);
    for (int k = 0; k < p->nz; ++k)
      for (int j = 0; j < p->ny; ++j)
        for (int i = 0; i < p->nx; ++i) {
          double dx = (i - p->cx) * 0.065, dy = (j - p->cy) * 0.065, dz = (k - p->cz) * 0.1, sg = 2.0 + 0.5 * std::fabs(dz);
          p->at(i, j, k) = static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2 * sg * sg)) / (2 * M_PI * sg * sg / 0.065 / 0.065));
        }
    s.psf = p;
    s.g = ImageGeometry::centred(32, 32, 0.065);
    s.f = spheres(smoke ? 500 : 20000, 1);
    stab(s, "PSF 150x150 > image 32x32");
  }
  if (want("borders")) {  // fluorophores exactly on the PSF borders (lateral and axial edges of the grid)
    Scene s = plainScene(64);
    const Psf& p = *s.psf;
    for (int a = 0; a < 8; ++a) {
      // Pixel centre (i + 0.5) px minus the PSF reach: the lookup index is exactly 0 or n-1.
      float x = static_cast<float>(s.g.pixelCentreX(8 * a) + (a % 2 ? 1 : -1) * p.cx * p.dxUm);
      float y = static_cast<float>(s.g.pixelCentreY(8 * a));
      float z = static_cast<float>((a % 3 == 0 ? 1 : -1) * p.cz * p.dzUm * (a % 4 == 0 ? 1.0 : 0.5));
      s.f.push(x, y, z, 1.0f, 0);
      s.f.push(static_cast<float>(s.g.pixelCentreX(8 * a)), y, static_cast<float>(p.maxZUm()), 1.0f, 0);
    }
    stab(s, "on PSF borders");
  }
  if (want("thin")) {  // very thin slabs: PSF z step 5 nm (fourier-paper slab 1.25 nm)
    Scene s;
    s.psf = table1Psf(0.005, smoke ? 201 : 801);
    s.g = ImageGeometry::centred(64, 64, 0.065);
    s.f = spheres(smoke ? 500 : 50000, 1);
    s.crops = specimenCrops(s.f, *s.psf, s.g);
    stab(s, "PSF dz 5 nm (slab 1.25 nm)");
  }
  if (want("hdr")) {  // high dynamic range: one emitter 1e7 times brighter than each of many faint ones.
    Scene s = plainScene(64);
    s.f = uniformBox(smoke ? 500 : 48000, 2.0, 1.0, 13);  // 48001 x 4096 pairs: within --ref-pairs
    s.f.push(0.0f, 0.0f, 0.0f, 1e7f, 0);
    Reference ref = computeReference(s, b.o, 0);
    // Faint-region error: only pixels the bright emitter does not reach (> 13 px away).
    s.name = "HDR 1e7 beside " + std::to_string(s.f.size() - 1) + " faint";
    for (const std::string& backend : b.o.backends)
      for (const std::string& a : all) {
        if (backend == "gl" && a != "gather" && a != "splat") continue;
        Row row;
        row.suite = "stability";
        row.param = "-";
        if (backend == "gl" && s.f.size() * 576.0 > b.o.glPairs) {
          row.engine = a, row.backend = backend, row.scene = s.name, row.n = s.f.size(), row.status = "skipped";
          row.width = row.height = 64;
          row.notes = "bounded time";
          b.emit(row);
          continue;
        }
        ImageStack img;
        if (b.measure(row, s, a, backend, &img) && ref.available()) {
          row.err = compare(img, ref, true, ref.name);
          const Image& im = img.planes[0];
          const Image& r = ref.parts[0].planes[0];
          double num = 0, den = 0;
          for (int j = 0; j < 64; ++j)
            for (int i = 0; i < 64; ++i)
              if (std::hypot(i - 31.5, j - 31.5) > 13) {
                double d = static_cast<double>(im.at(i, j)) - r.at(i, j);
                num += d * d;
                den += static_cast<double>(r.at(i, j)) * r.at(i, j);
              }
          char t[96];
          std::snprintf(t, sizeof t, "faint-region relL2 %.3g; ", std::sqrt(num / std::max(den, 1e-300)));
          row.notes = t + row.notes;
        }
        b.emit(row);
      }
  }
  if (want("nan")) {  // a clear error: NaN coordinates must throw before any work
    Scene s = plainScene(64);
    s.f = spheres(100, 1);
    s.f.x[7] = NAN;
    s.name = "NaN coordinate";
    for (const std::string& backend : b.o.backends)
      for (const std::string& a : all) {
        if (backend == "gl" && a != "gather" && a != "splat") continue;
        Row row;
        row.suite = "stability";
        row.param = "-";
        if (b.measure(row, s, a, backend, nullptr)) row.status = "WRONG: no error for NaN";
        b.emit(row);
      }
  }
}

// ---- auto against the sweep ------------------------------------------------------------

// Rows of a CSV this program wrote (for --from-csv: tables and the auto check without re-running).
std::vector<Row> readCsv(const std::string& path, std::string& device) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read");
  std::string line;
  std::getline(in, line);  // header
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::string cur;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) c.push_back(cur), cur.clear();
      else cur += ch;
    }
    c.push_back(cur);
    if (c.size() < 16) throw Error(path + ": line " + std::to_string(rows.size() + 2) + ": expected 16 columns");
    Row r;
    r.suite = c[0], r.engine = c[1], r.backend = c[2], r.scene = c[3], r.param = c[6];
    std::sscanf(c[4].c_str(), "%dx%d", &r.width, &r.height);
    r.n = std::stoull(c[5]);
    r.wallMs = std::atof(c[7].c_str()), r.cpuMsMedian = std::atof(c[8].c_str()), r.runs = std::atoi(c[9].c_str());
    r.err.relL2 = std::atof(c[10].c_str()), r.err.maxErr = std::atof(c[11].c_str()), r.err.against = c[12];
    r.status = c[13], device = c[14], r.notes = c[15];
    rows.push_back(r);
  }
  return rows;
}

void checkAuto(Bench& b) {
  std::printf("\nauto against the Table 1 sweep (CPU backend, target 1e-5 relative L2, CPU ms):\n");
  int bad = 0, checked = 0;
  for (const std::string& sc : b.o.scenes)
    for (size_t n : b.o.counts) {
      const Row* a = findRow(b, "table1", sc, n, "auto", "cpu");
      if (!a) continue;
      const Row* best = nullptr;
      for (const char* e : {"gather", "splat", "fourier"}) {
        const Row* r = findRow(b, "table1", sc, n, e, "cpu");
        if (r && !(r->err.relL2 > 1e-5) && (!best || r->cpuMsMedian < best->cpuMsMedian)) best = r;
      }
      if (!best) continue;
      // The rule is about the choice: the engine auto picked, timed in the same sweep, against the
      // fastest one that meets the target. auto's own time over its pick (the choice, shared
      // caches) is reported beside it.
      std::string picked;
      size_t at = a->notes.rfind("picked ");
      if (at != std::string::npos) picked = a->notes.substr(at + 7, a->notes.find_first_of(" ;:", at + 7) - at - 7);
      const Row* pickedRow = picked.empty() ? nullptr : findRow(b, "table1", sc, n, picked, "cpu");
      double ratio = pickedRow ? pickedRow->cpuMsMedian / best->cpuMsMedian : a->cpuMsMedian / best->cpuMsMedian;
      ++checked;
      bool ok = ratio <= 1.2 && pickedRow && !(pickedRow->err.relL2 > 1e-5);
      bad += !ok;
      Row row;
      row.suite = "autocheck";
      row.engine = "auto";
      row.backend = "cpu";
      row.scene = sc;
      row.width = a->width;
      row.height = a->height;
      row.n = n;
      row.param = "fastest " + best->engine;
      row.wallMs = a->wallMs;
      row.cpuMsMedian = a->cpuMsMedian;
      row.runs = a->runs;
      row.err = a->err;
      row.status = ok ? "ok" : "SLOW";
      char t[240];
      std::snprintf(t, sizeof t, "picked %s: %.2f ms = %.3f x the fastest (%s %.2f ms); auto itself %.2f ms (%.3f x its pick)",
                    picked.empty() ? "?" : picked.c_str(), pickedRow ? pickedRow->cpuMsMedian : 0.0, ratio,
                    best->engine.c_str(), best->cpuMsMedian, a->cpuMsMedian,
                    pickedRow ? a->cpuMsMedian / pickedRow->cpuMsMedian : 0.0);
      row.notes = t;
      b.emit(row);
    }
  std::printf("auto check: %d of %d within 20%% of the fastest engine meeting 1e-5\n", checked - bad, checked);
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  Bench b;
  Options& o = b.o;
  bool scenesGiven = false, countsGiven = false;
  std::string fromCsv;  // tables and the auto check from an earlier run's CSV, nothing rendered
  std::string exportDir;  // --export-scenes DIR: write the Table 1 scenes as scene files, nothing rendered
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "fluorosim_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--smoke") o.smoke = true;
    else if (a == "--suite") o.suites = split(next());
    else if (a == "--engines") o.engines = split(next());
    else if (a == "--backends") o.backends = split(next());
    else if (a == "--scenes") o.scenes = split(next()), scenesGiven = true;
    else if (a == "--counts") {
      o.counts.clear();
      for (auto& c : split(next())) o.counts.push_back(std::stoull(c));
      countsGiven = true;
    } else if (a == "--reps") o.reps = std::atoi(next().c_str());
    else if (a == "--threads") o.threads = std::atoi(next().c_str());
    else if (a == "--csv") o.csv = next();
    else if (a == "--table1-md") o.table1Md = next();
    else if (a == "--device") o.device = next();
    else if (a == "--only") o.only = split(next());
    else if (a == "--from-csv") fromCsv = next();
    else if (a == "--gl-pairs") o.glPairs = std::atof(next().c_str());
    else if (a == "--cpu-pairs") o.cpuPairs = std::atof(next().c_str());
    else if (a == "--ref-pairs") o.refPairs = std::atof(next().c_str());
    else if (a == "--export-scenes") exportDir = next();
    else {
      std::fprintf(stderr, "usage: %s [--smoke] [--suite table1,tradeoff,stability,auto] [--engines a,b] "
                           "[--backends cpu,gl,cuda] [--scenes 64-1,512-1,512-3] [--counts N,...] [--reps N] "
                           "[--threads N] [--csv FILE] [--table1-md FILE] [--device NAME] [--gl-pairs X] [--cpu-pairs X] "
                           "[--ref-pairs X] [--export-scenes DIR]\n", argv[0]);
      return 2;
    }
  }
  if (!exportDir.empty()) {
    exportTable1Scenes(o, exportDir);
    return 0;
  }
  if (o.smoke) {
    if (!countsGiven) o.counts = {2000};
    if (!scenesGiven) o.scenes = {"64-1"};
    o.reps = 1;
    o.refPairs = 5e7;
  }
  // Drop backends this build or machine lacks (said once, not per row).
  std::vector<std::string> backends;
  for (const std::string& be : o.backends) {
    try {
      makeEngine("gather", be);
      backends.push_back(be);
    } catch (const std::exception& e) {
      std::printf("backend %s left out: %s\n", be.c_str(), e.what());
    }
  }
  o.backends = backends;
  b.device = o.device;
  if (b.device.empty()) {
    std::ifstream cpu("/proc/cpuinfo");
    std::string line;
    while (std::getline(cpu, line))
      if (line.rfind("model name", 0) == 0) {
        b.device = line.substr(line.find(':') + 2);
        break;
      }
    b.device += " (" + std::to_string(std::thread::hardware_concurrency()) + " threads)";
#ifdef FLUOROSIM_WITH_GL
    if (std::find(o.backends.begin(), o.backends.end(), "gl") != o.backends.end()) {
      try {
        b.device += "; GL " + sharedHeadlessContext()->description();
      } catch (const std::exception&) {
      }
    }
#endif
  }
  if (!o.csv.empty()) {
    b.csv = std::fopen(o.csv.c_str(), "w");
    if (!b.csv) {
      std::fprintf(stderr, "fluorosim_bench: cannot write %s\n", o.csv.c_str());
      return 1;
    }
    std::fprintf(b.csv, "suite,engine,backend,scene,image_size,fluorophores,param,median_ms,median_cpu_ms,runs,"
                        "rel_l2,max_err,error_against,status,device,notes\n");
  }
  std::printf("fluorosim_bench on %s; threads %d%s\n", b.device.c_str(), o.threads, o.smoke ? " (smoke)" : "");
  std::printf("%-9s %-22s %-4s %-26s %11s %9s %-22s %10s %10s %3s %10s %10s %-8s %s\n", "suite", "engine", "be", "scene",
              "size", "fluoro", "param", "wall ms", "cpu ms", "n", "relL2", "max/peak", "status", "notes");
  auto has = [&](const char* s) { return std::find(o.suites.begin(), o.suites.end(), s) != o.suites.end(); };
  try {
    if (!fromCsv.empty()) {
      for (const Row& r : readCsv(fromCsv, b.device))
        if (r.suite != "autocheck") b.rows.push_back(r);
      if (has("auto")) checkAuto(b);
      if (!o.table1Md.empty()) writeTable1(b, o.table1Md);
      if (b.csv) std::fclose(b.csv);
      return 0;
    }
    if (has("table1") || has("auto")) runTable1(b);
    if (has("auto")) checkAuto(b);
    if (has("table1") && !o.table1Md.empty()) writeTable1(b, o.table1Md);
    if (has("tradeoff")) runTradeoff(b);
    if (has("stability")) runStability(b);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fluorosim_bench: %s\n", e.what());
    return 1;
  }
  if (b.csv) std::fclose(b.csv);
  int wrong = 0;
  for (const Row& r : b.rows) wrong += r.status.rfind("WRONG", 0) == 0;
  return wrong ? 1 : 0;
}
