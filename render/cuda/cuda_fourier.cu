// fourier and fourier-paper on the GPU (docs/cuda.md): jobs of focal planes sharing a deposit,
// fixed-point deposits into slabs, batched cuFFT R2C, a fused spectral multiply-accumulate against
// cached PSF spectra, one C2R and crop per focal plane, and the edge-strip correction.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "render/base/error.h"
#include "render/cuda/cuda_engine_impl.cuh"
#include "render/cuda/cuda_fourier_kernels.cuh"
#include "render/psf/psf_crop.h"

namespace fluorosim {
namespace cuda {

CudaFourierEngine::~CudaFourierEngine() {
  cudaStreamSynchronize(stream_);
  for (auto& kv : plans_) cufftDestroy(kv.second);
  for (DeviceMemory* m :
       {&fourierPsfDev_, &spectra_, &grid_, &real_, &slabSpec_, &acc_, &full_, &corr_, &small_, &work_})
    budget_.release(*m);
}

void CudaFourierEngine::psfChanged() {
  spectraKey_ = {};
  edgeKey_ = nullptr;
  fourierPsfPixelUm_ = -1;
}

cufftHandle CudaFourierEngine::plan(cufftType type, int nx, int ny, int batch) {
  auto key = std::make_tuple(static_cast<int>(type), nx, ny, batch);
  auto it = plans_.find(key);
  if (it != plans_.end()) return it->second;
  cufftHandle h;
  checkFft(cufftCreate(&h), "cufftCreate");
  checkFft(cufftSetAutoAllocation(h, 0), "cufftSetAutoAllocation");
  int n[2] = {ny, nx};
  size_t ws = 0;
  cufftResult r = cufftMakePlanMany(h, 2, n, nullptr, 1, 0, nullptr, 1, 0, type, batch, &ws);
  if (r != CUFFT_SUCCESS) {
    cufftDestroy(h);
    checkFft(r, "cufftMakePlanMany");
  }
  checkFft(cufftSetStream(h, stream_), "cufftSetStream");
  if (ws > work_.bytes) {
    check(cudaStreamSynchronize(stream_), "work area");
    budget_.ensure(work_, ws, "the cuFFT work area");
  }
  plans_[key] = h;
  return h;
}

cufftHandle CudaFourierEngine::planReady(cufftType type, int nx, int ny, int batch) {
  cufftHandle h = plan(type, nx, ny, batch);
  checkFft(cufftSetWorkArea(h, work_.ptr), "cufftSetWorkArea");
  return h;
}

// The PSF the Fourier engines convolve with: the original when pixels lie on its lateral grid,
// else resampled onto the pixel grid once (cached until the PSF or pixel size changes).
const Psf& CudaFourierEngine::fourierPsf(double pixelUm, const float*& dev) {
  const Psf& p = psfWork_;
  if (std::fabs(pixelUm - p.dxUm) <= 1e-9 * p.dxUm && std::fabs(pixelUm - p.dyUm) <= 1e-9 * p.dyUm) {
    dev = psfDev_.as<float>();
    return p;
  }
  if (fourierPsfPixelUm_ != pixelUm) {
    fourierPsf_ = resamplePsfLaterally(psfHost_, pixelUm);
    PsfBox box = lateralCrop(fourierPsf_, 0, fourierPsf_.nz - 1, 1.0);
    if (!box.empty()) fourierPsf_ = cropPsf(fourierPsf_, box, false);
    budget_.ensure(fourierPsfDev_, fourierPsf_.data.size() * sizeof(float), "the resampled PSF");
    check(cudaMemcpy(fourierPsfDev_.ptr, fourierPsf_.data.data(), fourierPsf_.data.size() * sizeof(float),
                     cudaMemcpyHostToDevice),
          "resampled PSF upload");
    fourierPsfPixelUm_ = pixelUm;
    spectraKey_ = {};
    edgeKey_ = nullptr;
  }
  notes_ << "PSF resampled laterally to the pixel grid (" << psfHost_.nx << "x" << psfHost_.ny << " -> "
         << fourierPsf_.nx << "x" << fourierPsf_.ny << "): exact against a gather on the resampled PSF; ";
  dev = fourierPsfDev_.as<float>();
  return fourierPsf_;
}

void CudaFourierEngine::renderPlanes(const RenderRequest& rq, RenderReport& report) {
  edgeNoted_ = false;
  const ImageGeometry& g = rq.geometry;
  Frame f;
  f.rq = &rq;
  f.paper = algorithm_ == Algorithm::FourierPaper;
  const Psf& p = fourierPsf(g.pixelUm, f.psfDev);
  f.p = &p;
  f.nx = fftSize(g.width + p.nx - 1);
  f.ny = fftSize(g.height + p.ny - 1);
  f.cells = static_cast<size_t>(f.nx) * f.ny;
  f.bins = static_cast<size_t>(f.nx / 2 + 1) * f.ny;
  f.pixels = g.pixelCount();
  const std::vector<Job> jobs = planJobs(rq, p, f.paper);

  // PSF spectra for this padded size (cached).
  budget_.ensure(image_, f.pixels * sizeof(float), "the image");
  f.key = std::make_tuple(f.nx, f.ny, static_cast<const void*>(f.psfDev));
  f.spectraBytes = static_cast<size_t>(p.nz) * f.bins * sizeof(cufftComplex);
  f.spectraCached = spectraKey_ == f.key;
  if (!f.spectraCached) budget_.ensure(spectra_, f.spectraBytes, "the PSF spectra");

  for (const Job& job : jobs) renderJob(f, job, &job == &jobs.front());
  report.slabsConvolved = f.convolved;
  report.slabsSkipped = f.paper ? 0 : std::max(0LL, f.skipped);
  notes_ << "fft " << f.nx << "x" << f.ny << ", " << jobs.size() << " deposit(s), " << f.groupsRun
         << " slab group(s), fixed-point deposits";
  if (f.paper) notes_ << ", nearest pixel, slabs " << 0.25 * p.dzUm << " um";
}

// Jobs: fourier deposits once for planes a whole number of PSF steps apart; fourier-paper, as on
// the CPU, once per plane.
std::vector<CudaFourierEngine::Job> CudaFourierEngine::planJobs(const RenderRequest& rq, const Psf& p,
                                                                bool paper) const {
  std::vector<Job> jobs;
  for (size_t m = 0; m < rq.focalZUm.size(); ++m) {
    bool placed = false;
    for (Job& j : jobs) {
      if (paper) break;
      double s = (rq.focalZUm[m] - j.zRef) / p.dzUm;
      if (std::fabs(s - std::round(s)) < 1e-6) {
        j.planeIndex.push_back(static_cast<int>(m));
        j.shift.push_back(static_cast<int>(std::lround(s)));
        placed = true;
        break;
      }
    }
    if (!placed) {
      Job j;
      j.zRef = rq.focalZUm[m];
      j.planeIndex.push_back(static_cast<int>(m));
      j.shift.push_back(0);
      jobs.push_back(j);
    }
  }
  // Shared deposits interpolate towards zero beyond the first and last PSF planes, where the
  // convention has a step: a job that could see a non-zero edge plane is split into single planes.
  double zmin = groups_[0].zmin, zmax = groups_[0].zmax;
  for (const Group& gr : groups_) zmin = std::min(zmin, gr.zmin), zmax = std::max(zmax, gr.zmax);
  std::vector<Job> split;
  for (Job& j : jobs) {
    int lo = *std::min_element(j.shift.begin(), j.shift.end()), hi = *std::max_element(j.shift.begin(), j.shift.end());
    double w0 = j.zRef / p.dzUm + p.cz, uLo = w0 - zmax / p.dzUm + lo, uHi = w0 - zmin / p.dzUm + hi;
    bool step =
        (uLo < 0 && uHi > -1 && planeNonzero(p, 0)) || (uHi > p.nz - 1 && uLo < p.nz && planeNonzero(p, p.nz - 1));
    if (j.planeIndex.size() > 1 && step) {
      for (size_t q = 0; q < j.planeIndex.size(); ++q) {
        Job one;
        one.zRef = rq.focalZUm[j.planeIndex[q]];
        one.planeIndex = {j.planeIndex[q]};
        one.shift = {0};
        split.push_back(one);
      }
    } else {
      split.push_back(j);
    }
  }
  jobs = split;
  for (Job& j : jobs) j.exactAxial = j.planeIndex.size() == 1;
  return jobs;
}

// PSF taps of slab sigma for focal plane jm of the job: fourier, plane sigma + shift; fourier-paper,
// the PSF interpolated at the quarter slab's centre (sigma + 0.5) / 4, as fourier-paper/cpu.
CudaFourierEngine::Taps CudaFourierEngine::tapsOf(const Frame& f, const Job& job, int sigma, size_t jm) const {
  const Psf& p = *f.p;
  Taps t;
  if (f.paper) {
    double uc = (sigma + 0.5) / 4;
    int k = static_cast<int>(std::floor(uc));
    float w = static_cast<float>(uc - k);
    if (k >= 0 && k < p.nz) t.k0 = k, t.c0 = 1 - w;
    if (w > 0 && k + 1 >= 0 && k + 1 < p.nz) t.k1 = k + 1, t.c1 = w;
  } else {
    int k = sigma + job.shift[jm];
    if (k >= 0 && k < p.nz) t.k0 = k, t.c0 = 1;
  }
  return t;
}

// One job: its slabs, the memory they may use, the PSF spectra if not cached yet, the slab maps,
// the deposits and transforms, and its focal planes.
void CudaFourierEngine::renderJob(Frame& f, const Job& job, bool firstJob) {
  JobSlabs s;
  s.wRef = job.zRef / f.p->dzUm + f.p->cz;
  s.slabs = jobSlabs(f, job, s.wRef);
  if (!f.paper) f.skipped += static_cast<long long>(f.p->nz) * job.planeIndex.size();
  const int nSlabs = static_cast<int>(s.slabs.size());
  s.slots = slabSlots(f, job, nSlabs);
  if (!f.spectraCached) computeSpectra(f, s.slots);
  uploadSlabMaps(f, job, firstJob, s);
  depositGroups(f, job, s);
  finishPlanes(f, job, nSlabs);
}

// The slabs this job needs: per specimen group, the slab index range; slabs no focal plane of the
// job takes a PSF tap from are skipped.
std::vector<int> CudaFourierEngine::jobSlabs(const Frame& f, const Job& job, double wRef) const {
  const Psf& p = *f.p;
  int sigLo = INT32_MAX, sigHi = INT32_MIN;
  std::vector<std::pair<int, int>> ranges;
  int shiftMin = 0, shiftMax = 0;
  if (!f.paper) {
    shiftMin = *std::min_element(job.shift.begin(), job.shift.end());
    shiftMax = *std::max_element(job.shift.begin(), job.shift.end());
  }
  for (const Group& gr : groups_) {
    int a, b;
    double wlo = wRef - gr.zmax / p.dzUm, whi = wRef - gr.zmin / p.dzUm;
    if (f.paper) {
      wlo = std::max(wlo, 0.0);
      whi = std::min(whi, p.nz - 1.0);
      if (wlo > whi) continue;
      a = static_cast<int>(std::floor(4 * wlo));
      b = static_cast<int>(std::floor(4 * whi));
    } else {
      a = static_cast<int>(std::floor(wlo));
      b = static_cast<int>(std::floor(whi)) + 1;
      a = std::max(a, -shiftMax);
      b = std::min(b, p.nz - 1 - shiftMin);
    }
    if (a > b) continue;
    ranges.push_back({a, b});
    sigLo = std::min(sigLo, a);
    sigHi = std::max(sigHi, b);
  }
  std::vector<int> slabs;
  if (ranges.empty()) return slabs;
  std::vector<char> used(static_cast<size_t>(sigHi - sigLo + 1), 0);
  for (auto& r : ranges)
    for (int s = r.first; s <= r.second; ++s) used[s - sigLo] = 1;
  for (int s = sigLo; s <= sigHi; ++s) {
    if (!used[s - sigLo]) continue;
    bool any = false;
    for (size_t jm = 0; jm < job.planeIndex.size(); ++jm) {
      Taps t = tapsOf(f, job, s, jm);
      any = any || t.k0 >= 0 || t.k1 >= 0;
    }
    if (any) slabs.push_back(s);
  }
  return slabs;
}

// Slots: slabs transformed per batched R2C, as many as memory allows; fewer than needed splits the
// work into slab groups. Sizes the slab buffers; throws when not even one slab fits.
int CudaFourierEngine::slabSlots(const Frame& f, const Job& job, int nSlabs) {
  // Memory: per slab a fixed-point grid, a float grid and its spectrum; per plane an accumulator.
  const size_t cells = f.cells, bins = f.bins;
  const size_t perSlab = cells * (sizeof(long long) + sizeof(float)) + bins * sizeof(cufftComplex) +
                         cells * sizeof(double);  // + room for cuFFT's work area
  const size_t fixedBytes = job.planeIndex.size() * bins * sizeof(cufftComplex) + cells * sizeof(float);
  size_t have = budget_.available() + grid_.bytes + real_.bytes + slabSpec_.bytes + acc_.bytes + full_.bytes;
  size_t needOne = fixedBytes + perSlab;
  if (have < needOne)
    throw Error(name() + ": not enough GPU memory: one " + std::to_string(f.nx) + "x" + std::to_string(f.ny) +
                " slab needs " + std::to_string(needOne) + " bytes beyond the PSF spectra (" +
                std::to_string(f.spectraBytes) + " bytes), " + std::to_string(have) + " bytes available");
  const int want = std::max(1, f.spectraCached ? nSlabs : std::max(nSlabs, f.p->nz));
  const size_t launchCap = std::max<size_t>(1, (size_t(1) << 28) / cells);
  const int slots =
      static_cast<int>(std::min<size_t>({static_cast<size_t>(want), (have - fixedBytes) / perSlab, launchCap}));
  ensureSlabBuffers(slots, cells, bins, job.planeIndex.size());
  return slots;
}

// The PSF spectra of every plane for this padded size, slots planes per batched R2C.
void CudaFourierEngine::computeSpectra(Frame& f, int slots) {
  const Psf& p = *f.p;
  for (int k0 = 0; k0 < p.nz; k0 += slots) {
    int count = std::min(slots, p.nz - k0);
    size_t total = f.cells * count;
    padPsfPlanes<<<static_cast<unsigned>((total + 255) / 256), 256, 0, stream_>>>(
        f.psfDev, p.nx, p.ny, k0, count, f.nx, f.ny, real_.as<float>(), static_cast<float>(1.0 / f.cells));
    check(cudaGetLastError(), "PSF padding launch");
    checkFft(cufftExecR2C(planReady(CUFFT_R2C, f.nx, f.ny, count), real_.as<cufftReal>(),
                          spectra_.as<cufftComplex>() + static_cast<size_t>(k0) * f.bins),
             "PSF spectra R2C");
  }
  spectraKey_ = f.key;
  f.spectraCached = true;
  notes_ << "PSF spectra computed for " << f.nx << "x" << f.ny << "; ";
}

// Slab maps and taps of every slab group, in one small upload: per group the map (padded to 4 ints),
// then nPlanes x count taps (int4).
void CudaFourierEngine::uploadSlabMaps(Frame& f, const Job& job, bool firstJob, JobSlabs& s) {
  const std::vector<int>& slabs = s.slabs;
  const int nSlabs = static_cast<int>(slabs.size()), slots = s.slots;
  const size_t nPlanes = job.planeIndex.size();
  size_t smallInts = 0;
  for (int first = 0; first < nSlabs; first += slots) {
    const int count = std::min(slots, nSlabs - first);
    s.offset.push_back(smallInts);
    smallInts += (slabs[first + count - 1] - slabs[first] + 1 + 3) / 4 * 4;
    s.tapOffset.push_back(smallInts);
    smallInts += 4 * count * nPlanes;
  }
  if (!firstJob) check(cudaStreamSynchronize(stream_), "slab map staging");  // still in flight
  MemoryBudget::ensurePinned(pinSmall_, std::max<size_t>(smallInts, 1) * sizeof(int));
  budget_.ensure(small_, std::max<size_t>(smallInts * sizeof(int), 4096), "the slab map");
  for (int first = 0, gi = 0; first < nSlabs; first += slots, ++gi) {
    const int count = std::min(slots, nSlabs - first);
    const int mapLen = slabs[first + count - 1] - slabs[first] + 1;
    int* hmap = pinSmall_.as<int>() + s.offset[gi];
    std::fill(hmap, hmap + mapLen, -1);
    for (int q = 0; q < count; ++q) hmap[slabs[first + q] - slabs[first]] = q;
    int* htap = pinSmall_.as<int>() + s.tapOffset[gi];
    for (size_t jm = 0; jm < nPlanes; ++jm)
      for (int q = 0; q < count; ++q) {
        Taps t = tapsOf(f, job, slabs[first + q], jm);
        int* e = htap + 4 * (jm * count + q);
        e[0] = t.k0;
        e[1] = t.k1;
        std::memcpy(e + 2, &t.c0, sizeof(float));
        std::memcpy(e + 3, &t.c1, sizeof(float));
        if (t.k0 >= 0 || t.k1 >= 0) {
          ++f.convolved;
          if (!f.paper) --f.skipped;
        }
      }
  }
  if (smallInts)
    check(cudaMemcpyAsync(small_.ptr, pinSmall_.ptr, smallInts * sizeof(int), cudaMemcpyHostToDevice, stream_),
          "slab map upload");
}

// Per slab group: the fixed-point deposit (in launches of at most maxFluorophoresPerLaunch), the
// conversion to float, the batched R2C and, per focal plane, the multiply-accumulate.
void CudaFourierEngine::depositGroups(Frame& f, const Job& job, const JobSlabs& s) {
  const ImageGeometry& g = f.rq->geometry;
  const Psf& p = *f.p;
  const std::vector<int>& slabs = s.slabs;
  const int nSlabs = static_cast<int>(slabs.size()), slots = s.slots;
  const double scale = fixedPointScale();
  for (int first = 0, gi = 0; first < nSlabs; first += slots, ++gi) {
    const int count = std::min(slots, nSlabs - first);
    const int mapLen = slabs[first + count - 1] - slabs[first] + 1;
    const int* dmap = small_.as<int>() + s.offset[gi];
    const int4* dtaps = reinterpret_cast<const int4*>(small_.as<int>() + s.tapOffset[gi]);
    ++f.groupsRun;
    if (!gridClean_) check(cudaMemsetAsync(grid_.ptr, 0, grid_.bytes, stream_), "memset");
    gridClean_ = false;
    DepositArgs d{};
    d.f = fluoView();
    d.pc0x = g.pixelCentreX(0);
    d.pc0y = g.pixelCentreY(0);
    d.invDx = 1 / p.dxUm;
    d.invDy = 1 / p.dyUm;
    d.cx = p.cx;
    d.cy = p.cy;
    d.wFocal = s.wRef;
    d.invDz = 1 / p.dzUm;
    d.nz = p.nz;
    d.exactAxial = job.exactAxial ? 1 : 0;
    d.paper = f.paper ? 1 : 0;
    d.pnx = p.nx;
    d.pny = p.ny;
    d.lx = g.width + p.nx - 1;
    d.ly = g.height + p.ny - 1;
    d.gridNx = f.nx;
    d.slabCells = f.cells;
    d.sigmaMin = slabs[first];
    d.mapLen = mapLen;
    d.map = dmap;
    d.grid = grid_.as<long long>();
    d.scale = scale;
    const long long chunk = std::max<long long>(1, options_.maxFluorophoresPerLaunch);
    for (long long b = 0; b < static_cast<long long>(nFluo_); b += chunk) {
      d.begin = b;
      d.end = std::min<long long>(nFluo_, b + chunk);
      depositKernel<<<static_cast<unsigned>((d.end - d.begin + 255) / 256), 256, 0, stream_>>>(d);
      check(cudaGetLastError(), "deposit launch");
    }
    const size_t total = f.cells * count;
    fixedToFloat<<<static_cast<unsigned>((total + 255) / 256), 256, 0, stream_>>>(grid_.as<long long>(),
                                                                                  real_.as<float>(), total, 1 / scale);
    check(cudaGetLastError(), "fixed-point launch");
    gridClean_ = true;
    checkFft(cufftExecR2C(planReady(CUFFT_R2C, f.nx, f.ny, count), real_.as<cufftReal>(), slabSpec_.as<cufftComplex>()),
             "slab R2C");
    for (size_t jm = 0; jm < job.planeIndex.size(); ++jm) {
      multiplyAccumulate<<<static_cast<unsigned>((f.bins + 255) / 256), 256, 0, stream_>>>(
          slabSpec_.as<cufftComplex>(), count, dtaps + jm * count, spectra_.as<cufftComplex>(), f.bins,
          acc_.as<cufftComplex>() + jm * f.bins, first > 0 ? 1 : 0);
      check(cudaGetLastError(), "multiply-accumulate launch");
    }
  }
}

// Each focal plane of the job: C2R of its accumulated spectrum, the crop into image_, the edge
// strips, the download (zeros when the job has no slab).
void CudaFourierEngine::finishPlanes(const Frame& f, const Job& job, int nSlabs) {
  const ImageGeometry& g = f.rq->geometry;
  const Psf& p = *f.p;
  for (size_t jm = 0; jm < job.planeIndex.size(); ++jm) {
    const size_t m = job.planeIndex[jm];
    if (nSlabs == 0) {
      check(cudaMemsetAsync(image_.ptr, 0, f.pixels * sizeof(float), stream_), "memset");
    } else {
      checkFft(cufftExecC2R(planReady(CUFFT_C2R, f.nx, f.ny, 1), acc_.as<cufftComplex>() + jm * f.bins,
                            full_.as<cufftReal>()),
               "C2R");
      dim3 blk(32, 8), grd((g.width + 31) / 32, (g.height + 7) / 8);
      cropImage<<<grd, blk, 0, stream_>>>(full_.as<float>(), f.nx, p.nx, p.ny, g.width, g.height, image_.as<float>());
      check(cudaGetLastError(), "crop launch");
      if (!f.paper && edgeNonzero(p)) edgeCorrect(f.rq->focalZUm[m], p, f.psfDev, g);
    }
    check(cudaMemcpyAsync(pinDown_.as<float>() + m * f.pixels, image_.ptr, f.pixels * sizeof(float),
                          cudaMemcpyDeviceToHost, stream_),
          "image download");
  }
}

// True when the outermost lateral ring of the Fourier PSF holds a non-zero voxel (cached per PSF).
bool CudaFourierEngine::edgeNonzero(const Psf& p) {
  if (edgeKey_ == &p.data && edgeKeySize_ == p.data.size() && edgeKeyNx_ == p.nx) return edgeNonzero_;
  bool any = false;
  for (int k = 0; k < p.nz && !any; ++k)
    for (int j = 0; j < p.ny && !any; ++j)
      for (int i = 0; i < p.nx && !any; ++i)
        if ((i == 0 || j == 0 || i == p.nx - 1 || j == p.ny - 1) && p.at(i, j, k) != 0.0f) any = true;
  maxAbsPsf_ = 0;
  for (float v : p.data) maxAbsPsf_ = std::max<double>(maxAbsPsf_, std::fabs(v));
  edgeKey_ = &p.data;
  edgeKeySize_ = p.data.size();
  edgeKeyNx_ = p.nx;
  edgeNonzero_ = any;
  return any;
}

// Subtracts the edge strips' spurious values from image_ for focal plane zf (see edgeCorrection).
void CudaFourierEngine::edgeCorrect(double zf, const Psf& p, const float* psfDev, const ImageGeometry& g) {
  const size_t pixels = g.pixelCount();
  if (corr_.bytes < pixels * sizeof(long long)) {
    budget_.ensure(corr_, pixels * sizeof(long long), "the edge correction");
    check(cudaMemsetAsync(corr_.ptr, 0, corr_.bytes, stream_), "memset");
  }
  EdgeArgs e{};
  e.f = fluoView();
  e.psf = psfDev;
  e.nx = p.nx;
  e.ny = p.ny;
  e.nz = p.nz;
  e.pc0x = g.pixelCentreX(0);
  e.pc0y = g.pixelCentreY(0);
  e.invDx = 1 / p.dxUm;
  e.invDy = 1 / p.dyUm;
  e.cx = p.cx;
  e.cy = p.cy;
  e.wFocal = zf / p.dzUm + p.cz;
  e.invDz = 1 / p.dzUm;
  e.width = g.width;
  e.height = g.height;
  e.corr = corr_.as<long long>();
  double bound =
      std::max(1.0, static_cast<double>(nFluo_)) * std::max(maxAbsBrightness_, 1e-30) * std::max(maxAbsPsf_, 1e-30);
  e.scale = std::ldexp(1.0, 62 - static_cast<int>(std::ceil(std::log2(bound))) - 1);
  const long long chunk = std::max<long long>(1, options_.maxFluorophoresPerLaunch / 4);
  for (long long b = 0; b < static_cast<long long>(nFluo_); b += chunk) {
    e.begin = b;
    e.end = std::min<long long>(nFluo_, b + chunk);
    edgeCorrection<<<static_cast<unsigned>((e.end - e.begin + 127) / 128), 128, 0, stream_>>>(e);
    check(cudaGetLastError(), "edge correction launch");
  }
  addCorrection<<<static_cast<unsigned>((pixels + 255) / 256), 256, 0, stream_>>>(
      image_.as<float>(), corr_.as<long long>(), pixels, 1 / e.scale);
  check(cudaGetLastError(), "edge correction launch");
  if (!edgeNoted_) notes_ << "edge strips corrected (non-zero PSF border); ";
  edgeNoted_ = true;
}

void CudaFourierEngine::ensureSlabBuffers(int slots, size_t cells, size_t bins, size_t planes) {
  if (grid_.bytes < slots * cells * sizeof(long long)) {
    check(cudaStreamSynchronize(stream_), "grid");
    budget_.release(grid_);
    budget_.ensure(grid_, slots * cells * sizeof(long long), "the fixed-point slab grid");
    gridClean_ = false;
  }
  budget_.ensure(real_, slots * cells * sizeof(float), "the slab grid");
  budget_.ensure(slabSpec_, slots * bins * sizeof(cufftComplex), "the slab spectra");
  budget_.ensure(acc_, planes * bins * sizeof(cufftComplex), "the spectral accumulator");
  budget_.ensure(full_, cells * sizeof(float), "the convolution output");
}

// A power of two such that n * max|b| * scale < 2^62: no cell can overflow int64.
double CudaFourierEngine::fixedPointScale() const {
  double bound = std::max(1.0, static_cast<double>(nFluo_)) * std::max(maxAbsBrightness_, 1e-30);
  return std::ldexp(1.0, 62 - static_cast<int>(std::ceil(std::log2(bound))) - 1);
}

}  // namespace cuda
}  // namespace fluorosim
