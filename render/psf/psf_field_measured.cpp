// The continuous PSF of a measured stack (psf_field.h, PsfField::fromMeasured; docs/psf.md, "Measured PSFs under
// the pixel-integrated model").
//
// Each slice's samples A (the stack as read: background, centre and normalisation applied) define the point PSF
//   I(x) = F⁻¹[ Â(f) · W(f) ] / d²,  |f| < 1/(2d)   (0 beyond: the disc of the sampling's Nyquist frequency)
// Â the DFT of the slice zero-padded to twice its size, W = 1/(sinc(π fx d) sinc(π fy d)) for area samples (the
// voxel's box divided out) and 1 for point samples. It is tabulated at pitch d/6 over the stack's window plus
// 4.5 voxels, times a cos² taper over the last 3.5 voxels (so the cut adds no edge), zero beyond; every engine
// evaluates that table (6 x 6 Lagrange), and pixelPlane integrates it over a pixel by its own FFT.
#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

#include "render/base/error.h"
#include "render/base/parallel.h"
#include "render/psf/nufft_grid.h"
#include "render/psf/psf_field.h"

namespace fluorosim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kRefine = 6;           // table pitch = voxel / kRefine
constexpr double kMarginVoxels = 4.5;  // the table reaches this far beyond the data window
constexpr double kTaperVoxels = 3.5;   // cos² taper over the outer part of that margin

std::mutex& planMutex() {
  static std::mutex m;
  return m;
}

// A complex double 2D transform of n1 x n0 (rows x columns), planned once per call under the planner's lock.
struct Fft2 {
  int n0 = 0, n1 = 0;
  fftw_complex* buf = nullptr;
  fftw_plan forward = nullptr, backward = nullptr;
  Fft2(int cols, int rows) : n0(cols), n1(rows) {
    buf = fftw_alloc_complex(static_cast<size_t>(n0) * n1);
    std::lock_guard<std::mutex> lock(planMutex());
    forward = fftw_plan_dft_2d(n1, n0, buf, buf, FFTW_FORWARD, FFTW_ESTIMATE);
    backward = fftw_plan_dft_2d(n1, n0, buf, buf, FFTW_BACKWARD, FFTW_ESTIMATE);
  }
  ~Fft2() {
    std::lock_guard<std::mutex> lock(planMutex());
    fftw_destroy_plan(forward);
    fftw_destroy_plan(backward);
    fftw_free(buf);
  }
  Fft2(const Fft2&) = delete;
  Fft2& operator=(const Fft2&) = delete;
  fftw_complex& at(int col, int row) { return buf[static_cast<size_t>(row) * n0 + col]; }
};

int signedIndex(int k, int n) { return k <= n / 2 ? k : k - n; }
int wrap(int k, int n) { return ((k % n) + n) % n; }
double sinc(double x) { return std::fabs(x) < 1e-12 ? 1.0 : std::sin(x) / x; }

// cos² from 1 (at |s| <= a) to 0 (at |s| >= b).
double taper(double s, double a, double b) {
  s = std::fabs(s);
  if (s <= a) return 1;
  if (s >= b) return 0;
  double c = std::cos(0.5 * kPi * (s - a) / (b - a));
  return c * c;
}

}  // namespace

namespace {
// How far the table reaches from the centre, in voxels: the data window's farthest side plus the margin.
double tableHalfVoxels(const Psf& P) { return std::max({P.cx, P.nx - 1 - P.cx, P.cy, P.ny - 1 - P.cy}) + kMarginVoxels; }
// Half the table's side in table samples (plus the Lagrange taps' margin).
int tableHalf(const Psf& P) { return static_cast<int>(std::ceil(tableHalfVoxels(P) * kRefine)) + 3; }
}  // namespace

std::string PsfField::measuredProblem(const Psf& P) {
  if (P.nz < 6)
    return "the pixel-integrated model of a measured PSF needs at least 6 slices (this one has " + std::to_string(P.nz) + ")";
  if (!(std::fabs(P.dxUm - P.dyUm) <= 1e-6 * P.dxUm))
    return "the pixel-integrated model of a measured PSF needs square voxels (this one is " + std::to_string(P.dxUm) +
           " x " + std::to_string(P.dyUm) + " um)";
  const double values = std::pow(2.0 * tableHalf(P) + 1, 2) * P.nz;
  if (values > 2.0e8)
    return "the measured PSF's continuous table would hold " + std::to_string(static_cast<long long>(values)) +
           " values (over 2e8; crop the stack)";
  return "";
}

std::shared_ptr<const PsfField> PsfField::fromMeasured(const Psf& P, PsfSpec::Samples samples, int threads) {
  const std::string problem = measuredProblem(P);
  if (!problem.empty()) throw Error("psf: " + problem + "; --image-model point-lookup renders it");
  const double d = P.dxUm;
  const double halfVox = tableHalfVoxels(P);
  const int tHalf = tableHalf(P);
  auto f = std::shared_ptr<PsfField>(new PsfField);
  f->radial_ = false;
  f->spec_.model = PsfModel::Measured;
  f->spec_.samples = samples;
  f->tableH_ = d / kRefine;
  f->tc_ = tHalf;
  f->tn_ = 2 * tHalf + 1;
  f->w0Um_ = -P.cz * P.dzUm;
  f->dzUm_ = P.dzUm;
  f->lateralBand_ = 1 / (2 * d);
  f->axialBand_ = 1 / (2 * P.dzUm);
  f->reachUm_ = (halfVox * d) * std::sqrt(2.0);
  f->nodeScale_.assign(P.nz, 1.0);
  for (int k = 0; k < P.nz; ++k) f->profiles_.offsetsUm.push_back(f->w0Um_ + k * P.dzUm);
  const int mx = fastSize(2 * P.nx), my = fastSize(2 * P.ny), ux = kRefine * mx, uy = kRefine * my;
  const int tn = f->tn_;
  f->planes_.assign(static_cast<size_t>(tn) * tn * P.nz, 0.0f);
  // Taper limits in table samples from the centre, per side (the window need not be centred): 1 up to the data
  // window's edge (half a voxel beyond its outer samples), 0 from kTaperVoxels beyond it.
  const double xLo = -(P.cx + 0.5) * kRefine, xHi = (P.nx - 1 - P.cx + 0.5) * kRefine;
  const double yLo = -(P.cy + 0.5) * kRefine, yHi = (P.ny - 1 - P.cy + 0.5) * kRefine;
  const double tw = kTaperVoxels * kRefine;
  auto side = [&](double s, double lo, double hi) { return s < 0 ? taper(s, -lo, -lo + tw) : taper(s, hi, hi + tw); };
  const int workers = std::max(1, std::min(resolveThreads(threads), P.nz));
  parallelFor(workers, static_cast<size_t>(workers), [&](size_t w0, size_t) {
    Fft2 small(mx, my), big(ux, uy);
    for (int k = static_cast<int>(w0); k < P.nz; k += workers) {
      std::memset(small.buf, 0, sizeof(fftw_complex) * mx * my);
      for (int j = 0; j < P.ny; ++j)
        for (int i = 0; i < P.nx; ++i) small.at(i, j)[0] = P.at(i, j, k);
      fftw_execute(small.forward);
      std::memset(big.buf, 0, sizeof(fftw_complex) * static_cast<size_t>(ux) * uy);
      for (int b = 0; b < my; ++b)
        for (int a = 0; a < mx; ++a) {
          const int ka = signedIndex(a, mx), kb = signedIndex(b, my);
          if ((mx % 2 == 0 && 2 * ka == mx) || (my % 2 == 0 && 2 * kb == my)) continue;  // the Nyquist bins
          const double fx = static_cast<double>(ka) / mx, fy = static_cast<double>(kb) / my;  // cycles per voxel
          if (fx * fx + fy * fy >= 0.25) continue;
          double wgt = 1 / (d * d * static_cast<double>(mx) * my);
          if (samples == PsfSpec::Samples::Area) wgt /= sinc(kPi * fx) * sinc(kPi * fy);
          // Shift the centre (cx, cy) to the table's origin.
          const double ph = 2 * kPi * (fx * P.cx + fy * P.cy);
          const std::complex<double> v = std::complex<double>(small.at(a, b)[0], small.at(a, b)[1]) * wgt *
                                         std::complex<double>(std::cos(ph), std::sin(ph));
          fftw_complex& o = big.at(wrap(ka, ux), wrap(kb, uy));
          o[0] = v.real(), o[1] = v.imag();
        }
      fftw_execute(big.backward);
      float* out = &f->planes_[static_cast<size_t>(k) * tn * tn];
      for (int ty = 0; ty < tn; ++ty)
        for (int tx = 0; tx < tn; ++tx) {
          const int sx = tx - tHalf, sy = ty - tHalf;
          const double t = side(sx, xLo, xHi) * side(sy, yLo, yHi);
          if (t > 0) out[static_cast<size_t>(ty) * tn + tx] = static_cast<float>(t * big.at(wrap(sx, ux), wrap(sy, uy))[0]);
        }
    }
  });
  // The content's fingerprint (FNV-1a over the geometry and every table value).
  uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&h](double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = (h ^ bits) * 0x100000001b3ull;
  };
  for (double v : {f->w0Um_, f->dzUm_, f->reachUm_, f->tableH_, double(tn), double(P.nz), 2.0})
    mix(v);
  for (float v : f->planes_) mix(v);
  f->id_ = h;
  return f;
}

void PsfField::pixelPlane(int k, double pixelUm, std::vector<float>& out) const {
  if (radial_) throw Error("psf: pixelPlane is for measured fields");
  const int tn = tn_, spread = pixelUm > 0 ? static_cast<int>(std::ceil(pixelUm / (2 * tableH_))) + 1 : 0;
  const int nf = tn + 2 * spread, cf = nf / 2;
  const int n = fastSize(nf + 8);
  Fft2 fft(n, n);
  std::memset(fft.buf, 0, sizeof(fftw_complex) * n * n);
  const float* src = &planes_[static_cast<size_t>(k) * tn * tn];
  for (int ty = 0; ty < tn; ++ty)
    for (int tx = 0; tx < tn; ++tx) fft.at(wrap(tx - tc_, n), wrap(ty - tc_, n))[0] = src[static_cast<size_t>(ty) * tn + tx];
  if (pixelUm > 0) {
    fftw_execute(fft.forward);
    std::vector<double> box(n);
    for (int a = 0; a < n; ++a) box[a] = pixelUm * sinc(kPi * signedIndex(a, n) * pixelUm / (n * tableH_));
    const double norm = 1.0 / (static_cast<double>(n) * n);
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a) {
        const double m = box[a] * box[b] * norm;
        fft.at(a, b)[0] *= m, fft.at(a, b)[1] *= m;
      }
    fftw_execute(fft.backward);
  }
  out.assign(static_cast<size_t>(nf) * nf, 0.0f);
  for (int ty = 0; ty < nf; ++ty)
    for (int tx = 0; tx < nf; ++tx)
      out[static_cast<size_t>(ty) * nf + tx] = static_cast<float>(fft.at(wrap(tx - cf, n), wrap(ty - cf, n))[0]);
}

}  // namespace fluorosim
