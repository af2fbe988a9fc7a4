// fluorosim_bench's shared parts (bench_common.h): scenes, timing, the rows and their CSV.
#include "bench_common.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "render/base/error.h"
#include "render/cpu/cpu_engines.h"
#include "render/pipeline/pipeline.h"
#include "render/psf/psf_crop.h"
#include "render/psf/psf_model.h"
#include "sampling/labeling.h"
#include "sampling/mesh.h"

namespace fluorosim::bench {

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

Fluorophores spheres(size_t total, int count, float brightness) {
  Fluorophores f;
  for (int s = 0; s < count; ++s) {
    Mesh m = makeIcosphere(0.5, 4);
    for (auto& v : m.vertices) {
      v[0] += kSphereXUm[s];
      v[2] += kSphereZUm[s];
    }
    f.append(sampleSurface(m, total / count, brightness, SampleKey{2026, static_cast<uint32_t>(s)}));
  }
  return f;
}

Fluorophores uniformBox(size_t n, double halfXUm, double halfZUm, unsigned seed, float brightness) {
  Fluorophores f;
  f.reserve(n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> xy(-halfXUm, halfXUm), z(-halfZUm, halfZUm);
  for (size_t k = 0; k < n; ++k) f.push(xy(rng), xy(rng), z(rng), brightness, 0);
  return f;
}

std::shared_ptr<Psf> table1Psf(double dzUm, int nz, double dxUm, int nxy) {
  static std::map<std::string, std::shared_ptr<Psf>> cache;
  std::string key =
      std::to_string(dzUm) + "/" + std::to_string(nz) + "/" + std::to_string(dxUm) + "/" + std::to_string(nxy);
  auto& p = cache[key];
  if (!p) {
    PsfSpec spec;
    spec.size = {nxy, nxy, nz};
    spec.voxelUm = {dxUm, dxUm, dzUm};
    p = std::make_shared<Psf>(makePsf(spec));
  }
  return p;
}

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

int sceneImageSize(const std::string& name) { return std::atoi(name.c_str()); }

int sceneSphereCount(const std::string& name) { return std::atoi(name.c_str() + name.find('-') + 1); }

Scene table1Scene(const std::string& name, size_t n) {
  Scene s;
  s.name = name;
  int size = sceneImageSize(name), count = sceneSphereCount(name);
  s.f = spheres(n, count);
  s.psf = table1Psf();
  s.spec.size = {s.psf->nx, s.psf->ny, s.psf->nz};
  s.spec.voxelUm = {s.psf->dxUm, s.psf->dyUm, s.psf->dzUm};
  s.g = ImageGeometry::centred(size, size, 0.065);
  s.crops = specimenCrops(s.f, *s.psf, s.g);
  return s;
}

Scene plainScene(int size) {
  Scene s;
  s.psf = table1Psf();
  s.spec.size = {s.psf->nx, s.psf->ny, s.psf->nz};
  s.spec.voxelUm = {s.psf->dxUm, s.psf->dyUm, s.psf->dzUm};
  s.g = ImageGeometry::centred(size, size, 0.065);
  return s;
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
      if (ch == '"')
        quoted = !quoted;
      else if (ch == ',' && !quoted)
        c.push_back(cur), cur.clear();
      else
        cur += ch;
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

// ---- Bench ---------------------------------------------------------------------------

void Bench::emit(const Row& r) {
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
    std::fprintf(csv, "%s,%s,%s,%s,%dx%d,%zu,%s,%.4f,%.4f,%d,%.6g,%.6g,%s,%s,%s,%s\n", r.suite.c_str(),
                 r.engine.c_str(), r.backend.c_str(), q(r.scene).c_str(), r.width, r.height, r.n, q(r.param).c_str(),
                 r.wallMs, r.cpuMsMedian, r.runs, r.err.relL2, r.err.maxErr, q(r.err.against).c_str(),
                 q(r.status).c_str(), q(device).c_str(), q(r.notes).c_str());
    std::fflush(csv);
  }
}

void Bench::emitSkipped(Row& row, const Scene& s, const std::string& algorithm, const std::string& backend,
                        const std::string& why) {
  row.engine = algorithm, row.backend = backend, row.scene = s.name, row.width = s.g.width, row.height = s.g.height;
  row.n = s.f.size();
  row.status = "skipped";
  row.notes = why;
  emit(row);
}

bool Bench::measure(Row& row, const Scene& s, const std::string& algorithm, const std::string& backend, ImageStack* out,
                    double accuracyTarget) {
  row.engine = algorithm;
  row.backend = backend;
  row.scene = s.name;
  row.width = s.g.width;
  row.height = s.g.height;
  row.n = s.f.size();
  try {
    // Through the one pipeline, as the CLI and the app render; its memo is cleared before every
    // render, so each one is timed in full (the engine keeps its own caches, as in the app).
    Pipeline pipeline;
    RenderSettings rs;
    rs.algorithm = parseAlgorithm(algorithm);
    rs.backend = parseBackend(backend);
    rs.threads = o.threads;
    rs.psfKeepEnergy = s.keepEnergy;
    rs.accuracyTarget = accuracyTarget;
    rs.imageModel = o.imageModel;
    const std::shared_ptr<const Fluorophores> f(std::shared_ptr<const Fluorophores>(), &s.f);  // not owned
    auto render = [&] {
      pipeline.clearResults();
      Expected e = pipeline.expected(f, s.psf, s.g, s.focal, rs, &s.spec);
      if (!e.fallback.empty()) throw Error(e.fallback);  // a CPU stand-in is no GPU measurement
      const std::string tail = "/" + backend;
      if (backend != "auto" && (e.engine.size() < tail.size() || e.engine.compare(e.engine.size() - tail.size(),
                                                                                   tail.size(), tail) != 0))
        throw Error(e.report.notes);  // the backend does not compute this image model: no measurement of it
      return e;
    };
    auto t0 = std::chrono::steady_clock::now();
    double c0 = cpuMs();
    Expected res = render();  // warm-up: plans, spectra, uploads, calibration
    double firstWall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    double firstCpu = cpuMs() - c0;
    int reps = o.smoke ? 1 : firstWall < 300 ? o.reps : firstWall < 2000 ? 2 : 0;
    std::vector<double> wall, cpu;
    for (int r = 0; r < reps; ++r) {
      t0 = std::chrono::steady_clock::now();
      c0 = cpuMs();
      res = render();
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
      if (p != std::string::npos)
        what += "; picked " + res.report.notes.substr(p + 12, res.report.notes.find(':', p) - p - 12);
    }
    row.notes = row.notes.empty() ? what : row.notes + "; " + what;
    if (out) *out = *res.stack;
    return true;
  } catch (const std::exception& e) {
    row.status = std::string("error: ") + e.what();
    return false;
  }
}

void Bench::runScene(const std::string& suite, const Scene& s, const std::vector<std::string>& algorithms,
                     const std::string& param, double pairScale, bool withGl) {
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
        emitSkipped(row, s, a, backend,
                    "bounded time: " + std::to_string(static_cast<long long>(pairs)) + " pixel-emitter pairs");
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

}  // namespace fluorosim::bench
