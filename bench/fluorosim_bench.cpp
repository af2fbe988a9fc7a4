// The benchmark suite (docs/benchmarks.md): the paper's Table 1 scenes, speed-against-accuracy
// sweeps, a stability sweep at the engines' edges and the check of `auto` against the sweep.
// One CSV row per measurement (median of repeats after a warm-up; wall and process-CPU ms),
// errors against reference/cpu (on crops that hold every non-zero pixel where the full image
// would be too slow, else against gather/cpu, which the row names).
// usage: fluorosim_bench [--smoke] [--suite table1,tradeoff,models,stability,auto,latency] [--engines a,b]
//        [--backends cpu,gl] [--scenes 64-1,512-1,512-3] [--counts 50000,...] [--reps N]
//        [--threads N] [--csv FILE] [--table1-md FILE] [--device NAME]
//        [--gl-pairs X] [--cpu-pairs X] [--ref-pairs X]   (time bounds: pixel-emitter pairs)
//        [--only points,pixel,large,psf,borders,thin,hdr,nan]   (stability cases)
//        [--from-csv FILE]   (write --table1-md and the auto check from an earlier CSV)
//        [--export-scenes DIR]   (write the Table 1 scenes as scene files, nothing rendered)
//        [--image-model point-lookup|pixel-integrated]   (default point-lookup: the paper's model)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_common.h"
#include "render/base/error.h"
#include "render/engine/engine.h"
#include "render/engine/factory.h"
#ifdef FLUOROSIM_WITH_GL
#include "render/gl/gl_context.h"
#endif

namespace fluorosim::bench {

namespace {

// What the command line asks for beyond Options.
struct CommandLine {
  bool scenesGiven = false, countsGiven = false;
  std::string fromCsv;    // tables and the auto check from an earlier run's CSV, nothing rendered
  std::string exportDir;  // --export-scenes DIR: write the Table 1 scenes as scene files, nothing rendered
};

// Reads the options into o and cl; false on an unknown option (a missing value exits with 2).
bool parseArgs(int argc, char** argv, Options& o, CommandLine& cl) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "fluorosim_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--smoke")
      o.smoke = true;
    else if (a == "--suite") {
      o.suites = split(next());
      for (const std::string& name : o.suites)
        if (name != "table1" && name != "tradeoff" && name != "models" && name != "stability" && name != "auto" &&
            name != "latency") {
          std::fprintf(stderr,
                       "fluorosim_bench: --suite: unknown suite '%s' (table1, tradeoff, models, stability, auto, latency)\n",
                       name.c_str());
          std::exit(2);
        }
    }
    else if (a == "--engines")
      o.engines = split(next());
    else if (a == "--backends")
      o.backends = split(next());
    else if (a == "--scenes")
      o.scenes = split(next()), cl.scenesGiven = true;
    else if (a == "--counts") {
      o.counts.clear();
      for (auto& c : split(next())) o.counts.push_back(std::stoull(c));
      cl.countsGiven = true;
    } else if (a == "--reps")
      o.reps = std::atoi(next().c_str());
    else if (a == "--threads")
      o.threads = std::atoi(next().c_str());
    else if (a == "--csv")
      o.csv = next();
    else if (a == "--table1-md")
      o.table1Md = next();
    else if (a == "--device")
      o.device = next();
    else if (a == "--only")
      o.only = split(next());
    else if (a == "--from-csv")
      cl.fromCsv = next();
    else if (a == "--gl-pairs")
      o.glPairs = std::atof(next().c_str());
    else if (a == "--cpu-pairs")
      o.cpuPairs = std::atof(next().c_str());
    else if (a == "--ref-pairs")
      o.refPairs = std::atof(next().c_str());
    else if (a == "--export-scenes")
      cl.exportDir = next();
    else if (a == "--image-model") {
      try {
        o.imageModel = parseImageModel(next());
      } catch (const Error& e) {
        std::fprintf(stderr, "fluorosim_bench: --image-model: %s\n", e.what());
        std::exit(2);
      }
    }
    else
      return false;
  }
  return true;
}

void printUsage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s [--smoke] [--suite table1,tradeoff,models,stability,auto,latency] [--engines a,b] "
               "[--backends cpu,gl,cuda] [--scenes 64-1,512-1,512-3] [--counts N,...] [--reps N] "
               "[--threads N] [--csv FILE] [--table1-md FILE] [--device NAME] [--gl-pairs X] [--cpu-pairs X] "
               "[--ref-pairs X] [--export-scenes DIR] [--image-model point-lookup|pixel-integrated]\n",
               argv0);
}

// --smoke: one small scene, one repeat, a cheaper reference (unless --scenes or --counts say otherwise).
void applySmoke(Options& o, const CommandLine& cl) {
  if (!cl.countsGiven) o.counts = {2000};
  if (!cl.scenesGiven) o.scenes = {"64-1"};
  o.reps = 1;
  o.refPairs = 5e7;
}

// Drops backends this build or machine lacks (said once, not per row).
void dropMissingBackends(Options& o) {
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
}

// The CPU's model name and thread count, and the GL renderer where GL is benchmarked.
std::string describeDevice(const Options& o) {
  std::string device;
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      device = line.substr(line.find(':') + 2);
      break;
    }
  device += " (" + std::to_string(std::thread::hardware_concurrency()) + " threads)";
#ifdef FLUOROSIM_WITH_GL
  if (std::find(o.backends.begin(), o.backends.end(), "gl") != o.backends.end()) {
    try {
      device += "; GL " + sharedHeadlessContext()->description();
    } catch (const std::exception&) {
    }
  }
#endif
  return device;
}

// Opens --csv (if given) and writes its header; false when it cannot be written.
bool openCsv(Bench& b) {
  if (b.o.csv.empty()) return true;
  b.csv = std::fopen(b.o.csv.c_str(), "w");
  if (!b.csv) {
    std::fprintf(stderr, "fluorosim_bench: cannot write %s\n", b.o.csv.c_str());
    return false;
  }
  std::fprintf(b.csv,
               "suite,engine,backend,scene,image_size,fluorophores,param,median_ms,median_cpu_ms,runs,"
               "rel_l2,max_err,error_against,status,device,notes\n");
  return true;
}

void printHeader(const Bench& b) {
  std::printf("fluorosim_bench on %s; threads %d%s\n", b.device.c_str(), b.o.threads, b.o.smoke ? " (smoke)" : "");
  std::printf("%-9s %-22s %-4s %-26s %11s %9s %-22s %10s %10s %3s %10s %10s %-8s %s\n", "suite", "engine", "be",
              "scene", "size", "fluoro", "param", "wall ms", "cpu ms", "n", "relL2", "max/peak", "status", "notes");
}

// Runs the suites asked for (or, with fromCsv, only the tables and the auto check); the exit code.
int runSuites(Bench& b, const std::string& fromCsv) {
  const Options& o = b.o;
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
    if (has("models")) runModels(b);
    if (has("stability")) runStability(b);
    if (has("latency")) runLatency(b);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fluorosim_bench: %s\n", e.what());
    return 1;
  }
  if (b.csv) std::fclose(b.csv);
  int wrong = 0;
  for (const Row& r : b.rows) wrong += r.status.rfind("WRONG", 0) == 0;
  return wrong ? 1 : 0;
}

}  // namespace

}  // namespace fluorosim::bench

int main(int argc, char** argv) {
  using namespace fluorosim::bench;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  Bench b;
  Options& o = b.o;
  CommandLine cl;
  if (!parseArgs(argc, argv, o, cl)) {
    printUsage(argv[0]);
    return 2;
  }
  if (!cl.exportDir.empty()) {
    try {
      std::filesystem::create_directories(cl.exportDir);
      exportTable1Scenes(o, cl.exportDir);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fluorosim_bench: --export-scenes %s: %s\n", cl.exportDir.c_str(), e.what());
      return 1;
    }
    return 0;
  }
  if (o.smoke) applySmoke(o, cl);
  dropMissingBackends(o);
  b.device = o.device.empty() ? describeDevice(o) : o.device;
  if (!openCsv(b)) return 1;
  printHeader(b);
  return runSuites(b, cl.fromCsv);
}
