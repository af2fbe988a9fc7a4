// CUDA engines on the paper's Table 1 scenes (docs/cuda.md): surface-labelled 1 µm spheres, PSF
// 150 x 150 x 41 at 65 x 65 x 100 nm, 65 nm pixels, 50k..800k fluorophores; 64 x 64 and 512 x 512 of
// one sphere, 512 x 512 of three spheres 11 µm apart laterally and 1 µm apart in z.
// Usage: bench_cuda [DUMP_DIR] [--quick] | bench_cuda --pixel-integrated (the same scenes under the
// pixel-integrated model, Gibson-Lanni's continuous PSF, fourier/cuda against fourier/cpu) |
// bench_cuda --stability (the GPU cases of docs/accuracy.md's
// stability sweep: 10 million fluorophores, a 4096 x 4096 image, GPU memory nearly full, and the
// camera on the GPU). Times are medians in ms: "resident" with the fluorophores
// and PSF kept on the device (the interactive case), "full" re-uploading them every frame. Errors are
// relative L2 against a float64 reference on sampled pixels. DUMP_DIR receives the 512 x 512, 800k
// scene for bench/torch_compare.py.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <cuda_runtime.h>

#include "render/analysis/accuracy_metric.h"
#include "render/base/error.h"
#include "render/camera/camera.h"
#include "render/cuda/cuda_engines.h"
#include "render/engine/factory.h"
#include "render/pipeline/pipeline.h"
#include "render/psf/psf_model.h"
#include "sampling/labeling.h"
#include "sampling/mesh.h"

using namespace fluorosim;

namespace {

struct BenchScene {
  std::string name;
  ImageGeometry geometry;
  Fluorophores f;
};

BenchScene makeScene(int size, int spheres, size_t n) {
  BenchScene s;
  s.geometry = ImageGeometry::centred(size, size, 0.065);
  Mesh sphere = makeIcosphere(0.5, 5);
  for (int k = 0; k < spheres; ++k) {
    size_t count = n / spheres + (k < static_cast<int>(n % spheres) ? 1 : 0);
    Fluorophores part = sampleSurface(sphere, count, 1.0f, SampleKey{42, static_cast<uint32_t>(k)});
    double dx = spheres == 1 ? 0.0 : (k - 1) * 11.0, dz = spheres == 1 ? 0.0 : (k - 1) * 1.0;
    for (size_t q = 0; q < part.size(); ++q) {
      part.x[q] += static_cast<float>(dx);
      part.z[q] += static_cast<float>(dz);
      part.specimen[q] = k;
    }
    s.f.append(part);
  }
  s.name = std::to_string(size) + "^2 " + (spheres == 1 ? "1 sphere" : "3 spheres");
  return s;
}

// Float64 reference (the image model of docs/conventions.md) at the given pixels, on all cores.
std::vector<double> referenceAt(const BenchScene& s, const Psf& psf, double zf, const std::vector<int>& pixels) {
  std::vector<double> out(pixels.size());
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (size_t q = t; q < pixels.size(); q += threads) {
        int i = pixels[q] % s.geometry.width, j = pixels[q] / s.geometry.width;
        double px = s.geometry.pixelCentreX(i), py = s.geometry.pixelCentreY(j), sum = 0;
        for (size_t n = 0; n < s.f.size(); ++n)
          sum += static_cast<double>(s.f.brightness[n]) * psf.sample(px - s.f.x[n], py - s.f.y[n], zf - s.f.z[n]);
        out[q] = sum;
      }
    });
  for (auto& th : pool) th.join();
  return out;
}

// Sampled pixels: all of a small image; else 1536 where the signal is (the specimens' neighbourhood)
// and 512 anywhere, from a fixed seed.
std::vector<int> samplePixels(const BenchScene& s, const Image& truthLike) {
  const int w = s.geometry.width, h = s.geometry.height;
  std::vector<int> px;
  if (w * h <= 4096) {
    for (int k = 0; k < w * h; ++k) px.push_back(k);
    return px;
  }
  float peak = *std::max_element(truthLike.pixels.begin(), truthLike.pixels.end());
  std::vector<int> bright;
  for (int k = 0; k < w * h; ++k)
    if (truthLike.pixels[k] > 1e-4f * peak) bright.push_back(k);
  std::mt19937 rng(3);
  for (int q = 0; q < 1536 && !bright.empty(); ++q) px.push_back(bright[rng() % bright.size()]);
  for (int q = 0; q < 512; ++q) px.push_back(static_cast<int>(rng() % (w * h)));
  return px;
}

// Relative L2 of im against the reference at the sampled pixels px (the project's metric on a
// subset of pixels). The samples include the specimens' pixels, so Σ ref² > 0: the same value as
// the earlier sqrt(Σd² / max(Σref², 1e-300)).
double relL2At(const Image& im, const std::vector<int>& px, const std::vector<double>& ref) {
  ErrorAccumulator acc;
  for (size_t q = 0; q < px.size(); ++q) acc.add(im.pixels[px[q]], ref[q]);
  return acc.result().relL2;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Timing {
  double residentMs = 0, fullMs = 0, gpuMs = 0;
  RenderResult last;
};

double gpuMsOf(const RenderReport& r) {
  size_t at = r.notes.find("gpu ");
  return at == std::string::npos ? 0 : std::atof(r.notes.c_str() + at + 4);
}

// Medians of a request on a resident engine (inputs kept on the device) and on one that re-uploads them.
Timing timeRequest(const std::string& algo, bool texture, const RenderRequest& rq, int repeats) {
  Timing t;
  CudaEngine::Options o;
  o.hardwareTexture = texture;
  o.assumeInputsUnchanged = true;
  auto resident = makeCudaEngineWithOptions(algo, o);
  for (int w = 0; w < 2; ++w) t.last = resident->render(rq);
  std::vector<double> ms, gpu;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    RenderResult res = resident->render(rq);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    gpu.push_back(gpuMsOf(res.report));
  }
  t.residentMs = median(ms);
  t.gpuMs = median(gpu);
  o.assumeInputsUnchanged = false;
  auto full = makeCudaEngineWithOptions(algo, o);
  full->render(rq);
  ms.clear();
  for (int r = 0; r < std::max(3, repeats / 3); ++r) {
    auto t0 = std::chrono::steady_clock::now();
    full->render(rq);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  t.fullMs = median(ms);
  return t;
}

Timing timeEngine(const std::string& algo, bool texture, const BenchScene& s, const Psf& psf, int repeats) {
  RenderRequest rq;
  rq.fluorophores = &s.f;
  rq.psf = &psf;
  rq.geometry = s.geometry;
  rq.focalZUm = {0.0};
  return timeRequest(algo, texture, rq, repeats);
}

long long pairsOf(const RenderReport& r) {
  size_t at = r.notes.find(" pairs");
  if (at == std::string::npos) return 0;
  size_t b = r.notes.rfind(' ', at - 1);
  return std::atoll(r.notes.c_str() + b + 1);
}

void writeFile(const std::string& path, const void* data, size_t bytes) {
  std::ofstream o(path, std::ios::binary);
  o.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  if (!o) throw Error(path + ": cannot write");
}

// One stability case: finished or a clear error, time, error against the float64 reference.
struct StabilityRow {
  std::string scene, engine, status;
  double ms = 0, relL2 = -1;
  std::string note;
};

StabilityRow stabilityCase(const std::string& label, const std::string& algo, const BenchScene& s, const Psf& psf,
                           const std::vector<int>& px, const std::vector<double>& ref, size_t memoryLimit = 0) {
  StabilityRow row{label, algo, "finished"};
  try {
    CudaEngine::Options o;
    o.deviceMemoryLimitBytes = memoryLimit;
    auto e = makeCudaEngineWithOptions(algo, o);
    RenderRequest rq;
    rq.fluorophores = &s.f;
    rq.psf = &psf;
    rq.geometry = s.geometry;
    rq.focalZUm = {0.0};
    auto t0 = std::chrono::steady_clock::now();
    RenderResult r = e->render(rq);
    row.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    row.relL2 = px.empty() ? -1 : relL2At(r.stack.planes[0], px, ref);
    bool finite = true;
    for (float v : r.stack.planes[0].pixels) finite = finite && std::isfinite(v);
    if (!finite) row.status = "NON-FINITE";
    row.note = r.report.notes.substr(0, 110);
  } catch (const std::exception& ex) {
    row.status = "error";
    row.note = ex.what();
  }
  std::printf("%-28s %-14s %-10s %10.2f ms  relL2 %9.2e  %s\n", row.scene.c_str(), row.engine.c_str(),
              row.status.c_str(), row.ms, row.relL2, row.note.c_str());
  std::fflush(stdout);
  return row;
}

// Fills device memory until about keepBytes are free; returns the allocations.
std::vector<void*> fillDeviceMemory(size_t keepBytes) {
  std::vector<void*> blocks;
  for (size_t chunk = size_t(1) << 30; chunk >= (size_t(1) << 20);) {
    size_t freeB = 0, totalB = 0;
    cudaMemGetInfo(&freeB, &totalB);
    if (freeB <= keepBytes + chunk) {
      chunk /= 2;
      continue;
    }
    void* p = nullptr;
    if (cudaMalloc(&p, chunk) != cudaSuccess) {
      cudaGetLastError();
      chunk /= 2;
      continue;
    }
    blocks.push_back(p);
  }
  return blocks;
}

int runStability() {
  CudaDeviceInfo dev = cudaDeviceInfo();
  std::printf("device: %s, %.1f GiB\n", dev.name.c_str(), dev.memoryBytes / 1073741824.0);
  PsfSpec spec;
  Psf psf = makeGaussianPsf(spec);
  std::vector<StabilityRow> rows;
  const std::vector<std::string> engines{"gather", "splat", "fourier", "fourier-paper"};
  {
    BenchScene s = makeScene(512, 1, 10000000);
    std::vector<int> px;
    for (int q = 0; q < 256; ++q) px.push_back(256 * 512 + 128 + q);  // a row through the sphere
    std::vector<double> ref = referenceAt(s, psf, 0.0, px);
    for (const auto& e : engines) rows.push_back(stabilityCase("512^2, 10M fluorophores", e, s, psf, px, ref));
  }
  BenchScene big = makeScene(512, 1, 800000);
  big.geometry = ImageGeometry::centred(4096, 4096, 0.065);
  std::vector<int> px;
  for (int q = 0; q < 512; ++q) px.push_back(2048 * 4096 + 1792 + q);
  for (int q = 0; q < 256; ++q) px.push_back(static_cast<int>((q * 2654435761u) % (4096u * 4096u)));
  std::vector<double> ref = referenceAt(big, psf, 0.0, px);
  for (const auto& e : engines) rows.push_back(stabilityCase("4096^2, 800k", e, big, psf, px, ref));
  // Memory nearly full: other allocations leave ~400 MB free; then an engine limit of 48 MB.
  {
    std::vector<void*> blocks = fillDeviceMemory(size_t(400) << 20);
    size_t freeB = 0, totalB = 0;
    cudaMemGetInfo(&freeB, &totalB);
    std::printf("memory filled: %.0f MB free of %.0f MB\n", freeB / 1048576.0, totalB / 1048576.0);
    for (const auto& e : engines) rows.push_back(stabilityCase("4096^2, 800k, 400 MB free", e, big, psf, px, ref));
    for (void* p : blocks) cudaFree(p);
  }
  for (const auto& e : engines)
    rows.push_back(stabilityCase("4096^2, 800k, 48 MB limit", e, big, psf, px, ref, size_t(48) << 20));
  // The camera on the GPU against the CPU (the same image bit for bit, docs/camera.md).
  for (int size : {512, 4096}) {
    Image img(ImageGeometry::centred(size, size, 0.065));
    for (size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = static_cast<float>((k * 7919) % 1000) * 0.01f;
    CameraSpec cam;
    applyCameraPreset(cam, CameraModel::Emccd);
    cam.photonsPerFluorophore = 10;
    const CameraKernelParams p = cameraKernelParams(cam, 5);
    auto e = makeCudaEngine("gather");
    Image gpu = img, cpu = img;
    e->applyCamera(gpu, p);
    std::vector<double> ms;
    for (int r = 0; r < 7; ++r) {
      Image t = img;
      auto t0 = std::chrono::steady_clock::now();
      e->applyCamera(t, p);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    auto t0 = std::chrono::steady_clock::now();
    applyCamera(cpu, p, 0);
    double cpuMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    size_t same = 0;
    for (size_t k = 0; k < img.pixels.size(); ++k) same += gpu.pixels[k] == cpu.pixels[k];
    StabilityRow row{std::to_string(size) + "^2 emccd camera", "camera", "finished", median(ms), -1};
    char t[160];
    std::snprintf(t, sizeof t, "%zu of %zu pixels identical to the CPU (CPU %u threads: %.1f ms)", same,
                  img.pixels.size(), std::thread::hardware_concurrency(), cpuMs);
    row.note = t;
    rows.push_back(row);
  }
  std::printf("\n%-28s %-14s %-10s %10s %10s  %s\n", "case", "engine", "status", "ms", "relL2", "note");
  for (const auto& r : rows)
    std::printf("%-28s %-14s %-10s %10.2f %10.2e  %s\n", r.scene.c_str(), r.engine.c_str(), r.status.c_str(), r.ms,
                r.relL2, r.note.c_str());
  return 0;
}

}  // namespace

// The Table 1 scenes under the pixel-integrated model: the default Gibson-Lanni PSF's continuous field (made by
// the pipeline's field stage for each scene), fourier/cuda resident and re-uploading, against fourier/cpu (itself
// within 1e-5 of reference, which is too slow at these sizes).
int runPixelIntegrated() {
  CudaDeviceInfo dev = cudaDeviceInfo();
  std::printf("device: %s; pixel-integrated, NA 1.4, 520 nm, fourier\n", dev.name.c_str());
  std::printf("%-13s %-18s %8s %12s %12s %10s %10s\n", "psf", "scene", "fluoro", "resident ms", "full ms", "gpu ms",
              "relL2");
  Pipeline pipeline;
  auto cpu = makeEngine("fourier", "cpu");
  // The paper's Table 1 PSF (the Gaussian model, separable: one slab per plane) and the default Gibson-Lanni.
  for (PsfModel model : {PsfModel::Gaussian, PsfModel::GibsonLanni})
  for (auto [size, spheres] : std::vector<std::pair<int, int>>{{64, 1}, {512, 1}, {512, 3}})
    for (size_t n : {size_t(50000), size_t(800000)}) {
      BenchScene sc = makeScene(size, spheres, n);
      PsfSpec spec = defaultPsfSpec();
      spec.model = model;
      auto field = pipeline.field(spec, sc.f, {0.0}, sc.geometry);
      RenderRequest rq;
      rq.fluorophores = &sc.f;
      rq.imageModel = ImageModel::PixelIntegrated;
      rq.field = field.get();
      rq.geometry = sc.geometry;
      rq.focalZUm = {0.0};
      const Timing t = timeRequest("fourier", false, rq, 15);
      const Image want = cpu->render(rq).stack.planes.at(0);
      ErrorAccumulator acc;
      for (size_t i = 0; i < want.pixels.size(); ++i) acc.add(t.last.stack.planes.at(0).pixels[i], want.pixels[i]);
      std::printf("%-13s %-18s %8zu %12.3f %12.3f %10.3f %10.2e\n", psfModelName(model), sc.name.c_str(), n,
                  t.residentMs, t.fullMs, t.gpuMs, acc.result().relL2);
    }
  return 0;
}

// A mode of its own: 77 without a device, 1 with its error on one line.
int runGuarded(int (*mode)()) {
  if (!cudaDeviceAvailable()) return 77;
  try {
    return mode();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_cuda: %s\n", e.what());
    return 1;
  }
}

int main(int argc, char** argv) {
  std::string dump;
  bool quick = false;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--stability") == 0) return runGuarded(runStability);
    if (std::strcmp(argv[a], "--pixel-integrated") == 0) return runGuarded(runPixelIntegrated);
    if (std::strcmp(argv[a], "--quick") == 0)
      quick = true;
    else
      dump = argv[a];
  }
  std::string why;
  if (!cudaDeviceAvailable(&why)) {
    std::printf("bench_cuda: no CUDA device (%s)\n", why.c_str());
    return 77;
  }
  try {
    CudaDeviceInfo dev = cudaDeviceInfo();
    std::printf("device: %s, %d SMs, %.2f GHz, %.1f GiB, sm_%d%d\n", dev.name.c_str(), dev.multiprocessors,
                dev.clockGHz, dev.memoryBytes / 1073741824.0, dev.computeMajor, dev.computeMinor);
    PsfSpec spec;  // 150 x 150 x 41 at 65 x 65 x 100 nm, NA 1.4, 520 nm
    Psf psf = makeGaussianPsf(spec);
    const std::vector<size_t> counts =
        quick ? std::vector<size_t>{50000, 800000} : std::vector<size_t>{50000, 100000, 200000, 400000, 800000};
    const std::vector<std::pair<std::string, bool>> engines{
        {"gather", false}, {"gather", true}, {"splat", false}, {"fourier", false}, {"fourier-paper", false}};
    struct Row {
      std::string scene, engine;
      size_t n;
      Timing t;
      double err;
      long long pairs;
    };
    std::vector<Row> rows;
    for (auto [size, spheres] : std::vector<std::pair<int, int>>{{64, 1}, {512, 1}, {512, 3}}) {
      for (size_t n : counts) {
        BenchScene s = makeScene(size, spheres, n);
        bool measureErr = n == counts.front() || n == counts.back();
        std::vector<int> px;
        std::vector<double> ref;
        for (auto& [algo, tex] : engines) {
          Timing t = timeEngine(algo, tex, s, psf, quick ? 7 : 15);
          if (measureErr && px.empty()) {
            px = samplePixels(s, t.last.stack.planes[0]);
            ref = referenceAt(s, psf, 0.0, px);
          }
          double err = measureErr ? relL2At(t.last.stack.planes[0], px, ref) : -1;
          std::string name = algo + (tex ? "-tex" : "");
          rows.push_back({s.name, name, n, t, err, pairsOf(t.last.report)});
          std::printf("%-16s %7zu %-14s resident %9.3f ms (gpu %8.3f)  full %9.3f ms  relL2 %9.2e  %s\n",
                      s.name.c_str(), n, name.c_str(), t.residentMs, t.gpuMs, t.fullMs, err,
                      t.last.report.notes.c_str());
          std::fflush(stdout);
          if (!dump.empty() && size == 512 && spheres == 1 && n == counts.back() &&
              (algo == "fourier" || algo == "gather") && !tex) {
            const Image& im = t.last.stack.planes[0];
            writeFile(dump + "/cuda_" + algo + ".f32", im.pixels.data(), im.pixels.size() * 4);
            if (algo == "gather") {
              std::vector<float> xyzb;
              for (size_t q = 0; q < s.f.size(); ++q)
                xyzb.insert(xyzb.end(), {s.f.x[q], s.f.y[q], s.f.z[q], s.f.brightness[q]});
              writeFile(dump + "/fluorophores.f32", xyzb.data(), xyzb.size() * 4);
              writeFile(dump + "/psf.f32", psf.data.data(), psf.data.size() * 4);
              std::vector<double> pr;
              for (size_t q = 0; q < px.size(); ++q) pr.insert(pr.end(), {static_cast<double>(px[q]), ref[q]});
              writeFile(dump + "/reference_samples.f64", pr.data(), pr.size() * 8);
              std::ofstream meta(dump + "/scene.txt");
              meta << s.geometry.width << " " << s.geometry.height << " " << s.geometry.pixelUm << " "
                   << s.geometry.originXUm << " " << s.geometry.originYUm << "\n"
                   << psf.nx << " " << psf.ny << " " << psf.nz << " " << psf.dxUm << " " << psf.dyUm << " " << psf.dzUm
                   << " " << psf.cx << " " << psf.cy << " " << psf.cz << "\n"
                   << s.f.size() << "\n";
            }
          }
        }
        if (!dump.empty() && size == 512 && spheres == 1 && n == counts.back()) {
          for (const Row& r : rows)
            if (r.scene == s.name && r.n == n && r.engine == "fourier") {
              std::ofstream o(dump + "/cuda_times.txt");
              o << r.t.residentMs << " " << r.t.gpuMs << " " << r.t.fullMs << "\n";
            }
        }
      }
    }
    // Gather throughput against the card's limits. Texture: 4 texture units per SM, one filtered
    // lookup each per clock. Issue: 4 schedulers x 32 lanes per SM per clock over the instructions one
    // pair costs in gatherKernel<false>'s inner loop (56 on sm_90, counted with cuobjdump -sass;
    // recount when the kernel changes).
    const double texLimit = dev.multiprocessors * 4.0 * dev.clockGHz * 1e9;
    const double issueLimit = dev.multiprocessors * 128.0 * dev.clockGHz * 1e9 / 56;
    std::printf(
        "\ntexture lookup limit (SMs x 4 x clock): %.3g/s; software-trilinear issue limit (SMs x 128 x clock / 56): "
        "%.3g pairs/s\n",
        texLimit, issueLimit);
    std::printf("\n%-16s %7s %-14s %11s %11s %11s %10s %12s\n", "scene", "n", "engine", "resident_ms", "gpu_ms",
                "full_ms", "relL2", "pairs/s");
    for (const Row& r : rows) {
      double rate = r.pairs > 0 && r.t.gpuMs > 0 ? r.pairs / (r.t.gpuMs * 1e-3) : 0;
      std::printf("%-16s %7zu %-14s %11.3f %11.3f %11.3f %10.2e %12.3g\n", r.scene.c_str(), r.n, r.engine.c_str(),
                  r.t.residentMs, r.t.gpuMs, r.t.fullMs, r.err, rate);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_cuda: %s\n", e.what());
    return 1;
  }
  return 0;
}
