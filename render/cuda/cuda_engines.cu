// The CUDA engines: gather, splat, fourier, fourier-paper, auto (docs/cuda.md). This file: what
// every render does, the auto engine and the factories. The device context: cuda_device.cu; the
// algorithms: cuda_gather_splat.cu, cuda_fourier.cu.
#include "render/cuda/cuda_engines.h"

#include <chrono>
#include <cmath>
#include <cstring>

#include "render/base/error.h"
#include "render/cuda/cuda_engine_impl.cuh"
#include "render/cuda/cuda_util.cuh"

namespace fluorosim {

namespace cuda {

CudaEngineBase::CudaEngineBase(Algorithm algorithm, const Options& options)
    : CudaDevice(std::string(algorithmName(algorithm)) + "/cuda", options), algorithm_(algorithm) {}

std::string CudaEngineBase::name() const { return owner_; }

void CudaEngineBase::applyCamera(Image& image, const CameraKernelParams& params, int) { runCamera(image, params); }

RenderResult CudaEngineBase::render(const RenderRequest& rq) {
  auto t0 = std::chrono::steady_clock::now();
  last_ = DeviceImage{};
  budget_.setLimit(options_.deviceMemoryLimitBytes);
  const bool pixelIntegrated = rq.imageModel == ImageModel::PixelIntegrated;
  if (!computes(rq.imageModel)) requirePointLookup(rq, owner_ + " (the paper's method)");
  // Everything but the fluorophores is checked here; they are checked when uploaded.
  static const Fluorophores kNone;
  RenderRequest shallow = rq;
  shallow.fluorophores = &kNone;
  validateRequest(shallow);
  if (!rq.fluorophores) throw Error("render: missing fluorophores or PSF");
  if (pixelIntegrated && !rq.field->radial())
    throw Error(owner_ + ": the pixel-integrated model of a measured PSF renders on the CPU's engines");
  RenderResult out;
  out.report.engine = name();
  out.report.threads = 1;
  uploadFluorophores(*rq.fluorophores);
  if (!pixelIntegrated && uploadPsf(*rq.psf)) psfChanged();
  const ImageGeometry& g = rq.geometry;
  notes_.str("");
  check(cudaEventRecord(ev0_, stream_), "cudaEventRecord");
  const size_t pixels = g.pixelCount();
  MemoryBudget::ensurePinned(pinDown_, pixels * rq.focalZUm.size() * sizeof(float));
  if (nFluo_ == 0)
    std::memset(pinDown_.ptr, 0, pixels * rq.focalZUm.size() * sizeof(float));
  else if (pixelIntegrated)
    renderPixelPlanes(rq, out.report);
  else
    renderPlanes(rq, out.report);
  check(cudaEventRecord(ev1_, stream_), "cudaEventRecord");
  check(cudaStreamSynchronize(stream_), "render");
  float gpuMs = 0;
  cudaEventElapsedTime(&gpuMs, ev0_, ev1_);
  for (size_t m = 0; m < rq.focalZUm.size(); ++m) {
    Image img(g);
    std::memcpy(img.pixels.data(), pinDown_.as<float>() + m * pixels, pixels * sizeof(float));
    out.stack.planes.push_back(std::move(img));
    out.stack.zUm.push_back(rq.focalZUm[m]);
  }
  // image_ holds the last plane on the device (both paths download it from there).
  last_ = nFluo_ == 0 ? DeviceImage{} : DeviceImage{image_.as<float>(), g.width, g.height, stream_};
  notes_ << (notes_.tellp() > 0 ? "; " : "") << "gpu " << gpuMs << " ms on " << deviceName();
  out.report.notes = notes_.str();
  out.report.psfCrop = pixelIntegrated ? std::string() : psfCrop_;
  out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace cuda

namespace {

// The engine of one algorithm (not auto): gather and splat, or the Fourier engines.
std::unique_ptr<CudaEngine> makeAlgorithmEngine(Algorithm algorithm, const CudaEngine::Options& options) {
  if (algorithm == Algorithm::Gather || algorithm == Algorithm::Splat)
    return std::make_unique<cuda::CudaPairsEngine>(algorithm, options);
  return std::make_unique<cuda::CudaFourierEngine>(algorithm, options);
}

// auto: fourier when pixels lie on the PSF's lateral grid or the model is pixel-integrated (exact and fastest),
// else gather; gather also when fourier does not fit the device.
class CudaAutoEngine : public CudaEngine {
 public:
  explicit CudaAutoEngine(const Options& o)
      : fourier_(makeAlgorithmEngine(Algorithm::Fourier, o)), gather_(makeAlgorithmEngine(Algorithm::Gather, o)) {}
  std::string name() const override { return "auto/cuda"; }
  Options& options() override { return fourier_->options(); }
  void applyCamera(Image& image, const CameraKernelParams& params, int threads) override {
    fourier_->applyCamera(image, params, threads);
    last_ = fourier_->lastDeviceImage();
  }
  DeviceImage lastDeviceImage() const override { return last_; }
  RenderResult render(const RenderRequest& rq) override {
    gather_->options() = fourier_->options();
    // Pixel-integrated: fourier (the type-1 NUFFT) is exact to its kernel's tolerance at any pixel size.
    const bool pixelIntegrated = rq.imageModel == ImageModel::PixelIntegrated;
    bool onGrid = pixelIntegrated || (rq.psf && std::fabs(rq.geometry.pixelUm - rq.psf->dxUm) <= 1e-9 * rq.psf->dxUm &&
                                      std::fabs(rq.geometry.pixelUm - rq.psf->dyUm) <= 1e-9 * rq.psf->dyUm);
    // fourier keeps every slab's PSF spectrum on the device; when that does not fit, gather (which
    // needs only the image, the PSF and the fluorophores) renders the same image exactly.
    std::string tooBig;
    if (onGrid) {
      try {
        RenderResult r = fourier_->render(rq);
        last_ = fourier_->lastDeviceImage();
        r.report.notes = std::string("auto chose fourier (") +
                         (pixelIntegrated ? "pixel-integrated: exact to the NUFFT's tolerance" : "pixels on the PSF grid: exact") +
                         ", fastest); " + r.report.notes;
        return r;
      } catch (const cuda::GpuMemoryError& e) {
        tooBig = e.what();
        // Free what fourier had already placed on the device (fluorophores, PSF) for gather.
        const Options keep = fourier_->options();
        fourier_.reset();
        fourier_ = makeAlgorithmEngine(Algorithm::Fourier, keep);
      }
    }
    RenderResult r = gather_->render(rq);
    last_ = gather_->lastDeviceImage();
    r.report.notes = std::string("auto chose gather (") +
                     (onGrid ? "fourier did not fit: " + tooBig : std::string("pixels off the PSF grid")) + "); " +
                     r.report.notes;
    return r;
  }

 private:
  std::unique_ptr<CudaEngine> fourier_, gather_;
  DeviceImage last_;
};

// The error for an algorithm CUDA does not have (named as the caller spelled it).
Error notOnCuda(const std::string& algorithm) {
  return Error("algorithm '" + algorithm +
               "' is not available on backend 'cuda' (choose gather, splat, fourier, fourier-paper or auto)");
}

}  // namespace

std::unique_ptr<CudaEngine> makeCudaEngineWithOptions(Algorithm algorithm, const CudaEngine::Options& options) {
  switch (algorithm) {
    case Algorithm::Auto:
      return std::make_unique<CudaAutoEngine>(options);
    case Algorithm::Gather:
    case Algorithm::Splat:
    case Algorithm::Fourier:
    case Algorithm::FourierPaper:
      return makeAlgorithmEngine(algorithm, options);
    case Algorithm::Reference:
      break;
  }
  throw notOnCuda(algorithmName(algorithm));
}

std::unique_ptr<CudaEngine> makeCudaEngineWithOptions(const std::string& algorithm,
                                                      const CudaEngine::Options& options) {
  for (Algorithm a : allAlgorithms())  // parseAlgorithm, with this backend's message for an unknown name
    if (algorithm == algorithmName(a)) return makeCudaEngineWithOptions(a, options);
  throw notOnCuda(algorithm);
}

std::unique_ptr<Engine> makeCudaEngine(Algorithm algorithm) {
  return makeCudaEngineWithOptions(algorithm, CudaEngine::Options{});
}

std::unique_ptr<Engine> makeCudaEngine(const std::string& algorithm) {
  return makeCudaEngineWithOptions(algorithm, CudaEngine::Options{});
}

}  // namespace fluorosim
