#pragma once
// The CUDA engine classes (docs/cuda.md): CudaEngineBase does what every algorithm does per render
// (validation, uploads, timing, the download of the planes, the report); CudaPairsEngine renders
// gather and splat (cuda_gather_splat.cu), CudaFourierEngine fourier and fourier-paper
// (cuda_fourier.cu). render/cuda only (CUDA headers).
#include <cufft.h>

#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "render/cuda/cuda_device.cuh"
#include "render/engine/engine_types.h"
#include "render/psf/nufft_grid.h"
#include "render/psf/pixel_table.h"

namespace fluorosim {
namespace cuda {

class CudaEngineBase : public CudaEngine, protected CudaDevice {
 public:
  CudaEngineBase(Algorithm algorithm, const Options& options);
  std::string name() const override;
  // fourier-paper is the paper's method: point-lookup only.
  bool computes(ImageModel model) const override {
    return model == ImageModel::PointLookup || algorithm_ != Algorithm::FourierPaper;
  }
  Options& options() override { return options_; }
  DeviceImage lastDeviceImage() const override { return last_; }
  void applyCamera(Image& image, const CameraKernelParams& params, int threads) override;
  RenderResult render(const RenderRequest& rq) override;

 protected:
  // Renders every focal plane of rq (at least one fluorophore, uploaded) into pinDown_, plane m at
  // m * pixels, leaving the last plane in image_.
  virtual void renderPlanes(const RenderRequest& rq, RenderReport& report) = 0;
  // The same under the pixel-integrated model (rq.field; no PSF grid): cuda_pixel.cu.
  virtual void renderPixelPlanes(const RenderRequest& rq, RenderReport& report) = 0;
  // A new PSF was uploaded: drop what was derived from the old one.
  virtual void psfChanged() {}

  const Algorithm algorithm_;
};

// gather and splat: (pixel, fluorophore) pairs over each specimen's rectangle, sliced, with Kahan
// partials reduced in slice order.
class CudaPairsEngine : public CudaEngineBase {
 public:
  CudaPairsEngine(Algorithm algorithm, const Options& options) : CudaEngineBase(algorithm, options) {}
  ~CudaPairsEngine() override;

 protected:
  void renderPlanes(const RenderRequest& rq, RenderReport& report) override;
  void renderPixelPlanes(const RenderRequest& rq, RenderReport& report) override;

 private:
  // Which kernel: splat or gather; gather through the hardware texture; pixels on the PSF grid.
  struct Mode {
    bool splat = false, tex = false, unit = false;
  };
  struct Counts {
    long long launches = 0, pairs = 0, skipped = 0;
  };
  PairArgs planeArgs(const ImageGeometry& g, double zf, double rx, double ry) const;
  void renderGroup(PairArgs& a, const Group& gr, const ImageGeometry& g, const Mode& mode, Counts& counts);
  void launch(const PairArgs& a, long long slices, const Mode& mode);

  DeviceMemory sum_, comp_, partSum_, partComp_;
  // Pixel-integrated: the plane's emitters, the table's nodes in use (held, so its address stays its own),
  // the node map (slot, scale), the splat accumulator.
  DeviceMemory pixEmit_, tableDev_, nodeSlot_, acc64_;
  std::shared_ptr<PixelTable> tableUploaded_;
  int tableLo_ = 0, tableHi_ = -1;
};

// fourier and fourier-paper: fixed-point deposits into slabs, batched R2C, a spectral
// multiply-accumulate against cached PSF spectra, one C2R per focal plane.
class CudaFourierEngine : public CudaEngineBase {
 public:
  CudaFourierEngine(Algorithm algorithm, const Options& options) : CudaEngineBase(algorithm, options) {}
  ~CudaFourierEngine() override;

 protected:
  void renderPlanes(const RenderRequest& rq, RenderReport& report) override;
  void renderPixelPlanes(const RenderRequest& rq, RenderReport& report) override;
  void psfChanged() override;
  void pixelMultipliers(const PsfField& field, const NufftGrid& G, const SpreadKernel& K, double pixelUm,
                        const std::vector<double>& planes, double zmin, double zmax);

 private:
  // One deposit shared by a set of focal planes: plane m reads slab sigma through PSF plane
  // sigma + shift[m] (fourier, step a multiple of dz) or planeOfSlab (fourier-paper).
  struct Job {
    std::vector<int> planeIndex;  // into the request's focal planes
    std::vector<int> shift;       // fourier: PSF plane = sigma + shift
    double zRef = 0;              // fourier: the focal z the slabs are indexed against
    bool exactAxial = false;
  };
  // The PSF taps of one slab for one focal plane (k < 0: none).
  struct Taps {
    int k0 = -1, k1 = -1;
    float c0 = 0, c1 = 0;
  };
  // One render: the PSF convolved with, the padded FFT size, the spectra cache state, the counts.
  struct Frame {
    const RenderRequest* rq = nullptr;
    const Psf* p = nullptr;
    const float* psfDev = nullptr;
    bool paper = false;
    int nx = 0, ny = 0;
    size_t cells = 0, bins = 0, pixels = 0, spectraBytes = 0;
    std::tuple<int, int, const void*> key{};
    bool spectraCached = false;
    long long convolved = 0, skipped = 0;
    int groupsRun = 0;
  };
  // One job's slabs: the non-empty ones, how many are transformed at once (slots), and per slab
  // group where its slab map and taps lie in small_ (ints).
  struct JobSlabs {
    double wRef = 0;
    std::vector<int> slabs;
    int slots = 0;
    std::vector<size_t> offset, tapOffset;
  };

  cufftHandle plan(cufftType type, int nx, int ny, int batch);
  cufftHandle planReady(cufftType type, int nx, int ny, int batch);
  const Psf& fourierPsf(double pixelUm, const float*& dev);
  std::vector<Job> planJobs(const RenderRequest& rq, const Psf& p, bool paper) const;
  Taps tapsOf(const Frame& f, const Job& job, int sigma, size_t jm) const;
  void renderJob(Frame& f, const Job& job, bool firstJob);
  std::vector<int> jobSlabs(const Frame& f, const Job& job, double wRef) const;
  int slabSlots(const Frame& f, const Job& job, int nSlabs);
  void computeSpectra(Frame& f, int slots);
  void uploadSlabMaps(Frame& f, const Job& job, bool firstJob, JobSlabs& s);
  void depositGroups(Frame& f, const Job& job, const JobSlabs& s);
  void finishPlanes(const Frame& f, const Job& job, int nSlabs);
  bool edgeNonzero(const Psf& p);
  void edgeCorrect(double zf, const Psf& p, const float* psfDev, const ImageGeometry& g);
  void ensureSlabBuffers(int slots, size_t cells, size_t bins, size_t planes);
  double fixedPointScale() const;

  // The PSF resampled onto the pixel grid (pixels off the PSF's lateral grid).
  Psf fourierPsf_;
  double fourierPsfPixelUm_ = -1;
  DeviceMemory fourierPsfDev_;
  // Spectra, slabs, accumulators, cuFFT plans.
  std::tuple<int, int, const void*> spectraKey_{};
  DeviceMemory spectra_, grid_, real_, slabSpec_, acc_, full_, small_, work_;
  bool gridClean_ = false;
  std::map<std::tuple<int, int, int, int>, cufftHandle> plans_;
  // Edge strips.
  DeviceMemory corr_;
  const void* edgeKey_ = nullptr;
  size_t edgeKeySize_ = 0;
  int edgeKeyNx_ = 0;
  bool edgeNonzero_ = false, edgeNoted_ = false;
  double maxAbsPsf_ = 0;
  // Pixel-integrated (type-1 NUFFT): multipliers per field node of one (field, grid) key, kept; slot of
  // node k in mult_ (-1: not made); axis factors, node scales, a profile, the slabs and their spectra.
  std::tuple<uint64_t, int, int, double, double, int> multKey_{};
  std::vector<int> multSlot_;
  int multCount_ = 0;
  DeviceMemory mult_, axes_, nodeScale_, rowDev_, sumSpec_, slotDev_, slabReal_, piReal_, piSpec_;
};

}  // namespace cuda
}  // namespace fluorosim
