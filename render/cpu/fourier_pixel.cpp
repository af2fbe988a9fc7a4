// fourier/cpu under the pixel-integrated model (docs/accuracy.md, "fourier, pixel-integrated"): a type-1
// non-uniform FFT per axial slab, as FINUFFT does it.
//
// The image is g(c) = Σ_n b_n H(c − x_n, w_n), H the continuous PSF integrated over a pixel. Axially, each
// emitter's offset w_n is spread over the six field nodes around it with its 6-point Lagrange weights (the
// field's own interpolation, so this step is exact). Laterally, for each node's slab:
//   1. every emitter is spread onto a grid of pitch h = pixel/m by the "exponential of semicircle" kernel
//      φ(t) = exp(β(sqrt(1 − t²) − 1)) of w taps, m chosen so the grid oversamples the PSF's band by σ ≥ 1.5;
//   2. the grid's FFT is multiplied by Ĥ/φ̂: Ĥ = Î (the DFT of the intensity sampled on the grid, exact for a
//      band-limited PSF) × the pixel's box (p·sinc per axis), φ̂ the kernel's transform, zero beyond 1.25 × band;
//   3. the slabs' products are summed, transformed back once per plane and read at the pixel centres (every
//      m-th grid point). The grid spans the output plus twice the reach of H: the periodic sum never wraps.
// The kernel's width follows FINUFFT's rule for a tolerance of 1e-7 at the actual σ; FFTs are single precision.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <tuple>

#include "render/base/error.h"
#include "render/cpu/cpu_engines.h"
#include "render/cpu/fftw_util.h"
#include "render/psf/nufft_grid.h"

namespace fluorosim {

namespace {

// The real multipliers Ĥ/φ̂/(Nx·Ny) of one slab on one grid.
using Multiplier = std::shared_ptr<std::vector<float>>;

// Cache of multipliers per (field, grid) and field node.
class MultiplierCache {
 public:
  using Key = std::tuple<uint64_t, int, int, double, double, int>;
  std::shared_ptr<std::map<int, Multiplier>> slices(const Key& key) {
    std::lock_guard<std::mutex> lock(m_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->first == key) {
        entries_.splice(entries_.begin(), entries_, it);
        return entries_.front().second;
      }
    entries_.emplace_front(key, std::make_shared<std::map<int, Multiplier>>());
    if (entries_.size() > 2) entries_.pop_back();
    return entries_.front().second;
  }
  std::mutex& mutex() { return m_; }

 private:
  std::mutex m_;
  std::list<std::pair<Key, std::shared_ptr<std::map<int, Multiplier>>>> entries_;
};

MultiplierCache& multiplierCache() {
  static MultiplierCache c;
  return c;
}

Multiplier makeMultiplier(const PsfField& field, int node, const NufftGrid& G, const SpreadKernel& K, double pixelUm,
                          const Plans& plans) {
  const int Nx = G.Nx, Ny = G.Ny, nxc = Nx / 2 + 1;
  std::vector<double> row;
  field.nodeRow(node, row);
  FloatBuf real(static_cast<size_t>(Nx) * Ny);
  const double R = field.reachUm(), h = G.hUm;
  if (field.radial()) {
    // Even in x and in y: one quadrant of signed indices, mirrored to the other three.
    std::memset(real.p, 0, sizeof(float) * static_cast<size_t>(Nx) * Ny);
    for (int b = 0; b <= Ny / 2; ++b)
      for (int a = 0; a <= Nx / 2; ++a) {
        const double x = a * h, y = b * h, r = std::sqrt(x * x + y * y);
        if (!(r < R)) break;
        const float v = static_cast<float>(field.rowAt(row, r));
        const int a2 = (Nx - a) % Nx, b2 = (Ny - b) % Ny;
        real.p[static_cast<size_t>(b) * Nx + a] = real.p[static_cast<size_t>(b) * Nx + a2] = v;
        real.p[static_cast<size_t>(b2) * Nx + a] = real.p[static_cast<size_t>(b2) * Nx + a2] = v;
      }
  } else {
    for (int b = 0; b < Ny; ++b) {
      const double y = (b <= Ny / 2 ? b : b - Ny) * h;
      for (int a = 0; a < Nx; ++a) {
        const double x = (a <= Nx / 2 ? a : a - Nx) * h, r = std::sqrt(x * x + y * y);
        real.p[static_cast<size_t>(b) * Nx + a] = r < R ? static_cast<float>(field.rowAtXY(row, x, y)) : 0.0f;
      }
    }
  }
  ComplexBuf spec(static_cast<size_t>(nxc) * Ny);
  fftwf_execute_dft_r2c(plans.r2c, real.p, spec.p);
  const std::vector<double> ax = nufftAxisFactors(Nx, nxc, G, K, pixelUm), ay = nufftAxisFactors(Ny, Ny, G, K, pixelUm);
  const double cut = kNufftBandCut * field.lateralBandPerUm(), scale = h * h / (static_cast<double>(Nx) * Ny);
  // A radial PSF is even: its spectrum is real. A measured one is not: its multiplier is complex (re, im).
  const bool complex = !field.radial();
  auto out = std::make_shared<std::vector<float>>(static_cast<size_t>(nxc) * Ny * (complex ? 2 : 1), 0.0f);
  for (int b = 0; b < Ny; ++b) {
    const double fy = (b <= Ny / 2 ? b : b - Ny) / (Ny * h);
    for (int a = 0; a < nxc; ++a) {
      const double fx = a / (Nx * h);
      if (fx * fx + fy * fy > cut * cut) continue;
      const size_t i = static_cast<size_t>(b) * nxc + a;
      const double m = scale * ax[a] * ay[b];
      if (complex)
        (*out)[2 * i] = static_cast<float>(spec.p[i][0] * m), (*out)[2 * i + 1] = static_cast<float>(spec.p[i][1] * m);
      else
        (*out)[i] = static_cast<float>(spec.p[i][0] * m);
    }
  }
  return out;
}

struct Entry {
  uint32_t n;
  float w;
};

// Each emitter's lateral kernel weights (float, w per axis) and first taps, once per render; emitters that no
// output pixel sees (beyond the reach of H from the output window) are left unseen.
struct Spread {
  std::vector<float> wx, wy;
  std::vector<int> tx, ty;
  std::vector<char> seen;
};

Spread spreadWeights(const Fluorophores& f, const NufftGrid& G, const SpreadKernel& K, double reachH,
                     const std::array<double, 4>& window, int threads) {
  const double wx0 = window[0], wx1 = window[1], wy0 = window[2], wy1 = window[3];
  const int w = K.w;
  Spread sp;
  sp.wx.resize(f.size() * w), sp.wy.resize(f.size() * w), sp.tx.resize(f.size()), sp.ty.resize(f.size());
  sp.seen.assign(f.size(), 0);
  parallelFor(threads, f.size(), [&](size_t a, size_t b) {
    for (size_t n = a; n < b; ++n) {
      double dx = std::max(0.0, std::max(wx0 - f.x[n], f.x[n] - wx1)), dy = std::max(0.0, std::max(wy0 - f.y[n], f.y[n] - wy1));
      if (dx * dx + dy * dy > reachH * reachH) continue;
      sp.seen[n] = 1;
      const double X = (f.x[n] - G.x0Um) / G.hUm, Y = (f.y[n] - G.y0Um) / G.hUm, half = 0.5 * w;
      sp.tx[n] = static_cast<int>(std::ceil(X - half));
      sp.ty[n] = static_cast<int>(std::ceil(Y - half));
      K.taps(sp.tx[n] - (X - half), &sp.wx[n * w]);
      K.taps(sp.ty[n] - (Y - half), &sp.wy[n * w]);
    }
  });
  return sp;
}

// One focal plane: slab entries per field node (in fluorophore order), each slab deposited, transformed and
// multiplied, the products summed in slab order, transformed back and read at the pixel centres. Returns
// the number of slabs convolved.
long long renderPlane(const Fluorophores& f, const PsfField& field, const NufftGrid& G, const SpreadKernel& K,
                      const Spread& spread, double zf, const Plans& plans, std::map<int, Multiplier>& cache,
                      int threads, Image& img) {
  const double p = img.geometry.pixelUm;
  const int w = K.w;
  const size_t cells = static_cast<size_t>(G.Nx) * G.Ny, bins = static_cast<size_t>(G.Nx / 2 + 1) * G.Ny;
  // Slab entries per field node, in fluorophore order.
  std::map<int, std::vector<Entry>> slabs;
  for (size_t n = 0; n < f.size(); ++n) {
    if (!spread.seen[n]) continue;
    int k0;
    double a[6];
    if (!field.axialWeights(zf - f.z[n], k0, a)) continue;
    if (field.separable()) {  // one lateral kernel: the emitter's axial factor is its weight
      double scale = 0;
      for (int j = 0; j < 6; ++j) scale += a[j] * field.nodeScale(k0 + j);
      slabs[field.shapeNode()].push_back({static_cast<uint32_t>(n), static_cast<float>(scale)});
      continue;
    }
    for (int j = 0; j < 6; ++j)
      if (a[j] != 0) slabs[k0 + j].push_back({static_cast<uint32_t>(n), static_cast<float>(a[j])});
  }
  std::vector<int> live;
  for (auto& s : slabs) live.push_back(s.first);
  // Multipliers of the live nodes (made once per grid and cached).
  std::vector<Multiplier> mult(live.size());
  std::vector<size_t> missing;
  {
    std::lock_guard<std::mutex> lock(multiplierCache().mutex());
    for (size_t q = 0; q < live.size(); ++q) {
      auto it = cache.find(live[q]);
      if (it != cache.end()) mult[q] = it->second;
      else missing.push_back(q);
    }
  }
  parallelFor(threads, missing.size(), [&](size_t a, size_t b) {
    for (size_t q = a; q < b; ++q) mult[missing[q]] = makeMultiplier(field, live[missing[q]], G, K, p, plans);
  });
  {
    std::lock_guard<std::mutex> lock(multiplierCache().mutex());
    for (size_t q : missing) cache[live[q]] = mult[q];
  }
  // Deposit and transform each live slab, times its multiplier.
  std::vector<std::unique_ptr<ComplexBuf>> prod(live.size());
  std::atomic<size_t> next{0};
  parallelFor(threads, static_cast<size_t>(threads), [&](size_t, size_t) {
    std::vector<double> acc(cells);
    FloatBuf real(cells);
    for (size_t q; (q = next++) < live.size();) {
      std::fill(acc.begin(), acc.end(), 0.0);
      for (const Entry& e : slabs[live[q]]) {
        const double b = static_cast<double>(f.brightness[e.n]) * e.w;
        const float* wx = &spread.wx[e.n * w];
        const float* wy = &spread.wy[e.n * w];
        for (int r = 0; r < w; ++r) {
          double* rowp = &acc[static_cast<size_t>(spread.ty[e.n] + r) * G.Nx + spread.tx[e.n]];
          const double by = b * wy[r];
          for (int c = 0; c < w; ++c) rowp[c] += by * wx[c];
        }
      }
      for (size_t i = 0; i < cells; ++i) real.p[i] = static_cast<float>(acc[i]);
      prod[q] = std::make_unique<ComplexBuf>(bins);
      fftwf_execute_dft_r2c(plans.r2c, real.p, prod[q]->p);
      const float* mq = mult[q]->data();
      fftwf_complex* d = prod[q]->p;
      if (field.radial()) {
        for (size_t i = 0; i < bins; ++i) d[i][0] *= mq[i], d[i][1] *= mq[i];
      } else {
        for (size_t i = 0; i < bins; ++i) {
          const float re = d[i][0] * mq[2 * i] - d[i][1] * mq[2 * i + 1], im = d[i][0] * mq[2 * i + 1] + d[i][1] * mq[2 * i];
          d[i][0] = re, d[i][1] = im;
        }
      }
    }
  });
  if (live.empty()) return 0;
  ComplexBuf sum(bins);
  parallelFor(threads, bins, [&](size_t b0, size_t b1) {
    for (size_t i = b0; i < b1; ++i) {
      float re = 0, im = 0;
      for (size_t q = 0; q < live.size(); ++q) re += prod[q]->p[i][0], im += prod[q]->p[i][1];
      sum.p[i][0] = re, sum.p[i][1] = im;
    }
  });
  FloatBuf real(cells);
  fftwf_execute_dft_c2r(plans.c2r, sum.p, real.p);
  for (int j = G.j0; j <= G.j1; ++j)
    for (int i = G.i0; i <= G.i1; ++i)
      img.at(i, j) = real.p[static_cast<size_t>(G.pad + G.m * (j - G.j0)) * G.Nx + G.pad + G.m * (i - G.i0)];
  return static_cast<long long>(live.size());
}

}  // namespace

RenderResult renderFourierPixelIntegrated(const RenderRequest& rq, const std::string& engine) {
  auto t0 = std::chrono::steady_clock::now();
  validateRequest(rq);
  RenderResult out = blackResult(rq, engine);
  const Fluorophores& f = *rq.fluorophores;
  const PsfField& field = *rq.field;
  const ImageGeometry& g = rq.geometry;
  const int threads = out.report.threads;
  const double p = g.pixelUm;
  const NufftGrid G = planNufftGrid(rq, engine);
  if (G.empty()) {
    out.report.notes = "no fluorophore reaches the image";
    out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  const SpreadKernel K = spreadKernelFor(G);
  const double sigma = G.sigma, reachH = G.reachHUm;
  const Plans plans = plansFor(G.Nx, G.Ny);
  auto cache = multiplierCache().slices(MultiplierCache::Key{field.id(), G.Nx, G.Ny, G.hUm, p, K.w});
  const Spread spread = spreadWeights(f, G, K, reachH, G.windowUm, threads);
  long long convolved = 0;
  for (size_t plane = 0; plane < rq.focalZUm.size(); ++plane)
    convolved += renderPlane(f, field, G, K, spread, rq.focalZUm[plane], plans, *cache, threads, out.stack.planes[plane]);
  out.report.slabsConvolved = convolved;
  std::ostringstream notes;
  notes << "pixel-integrated: grid " << G.Nx << "x" << G.Ny << " at pixel/" << G.m << " (oversampling "
        << std::round(sigma * 100) / 100 << "), " << K.w << "-tap spreading kernel, reach " << std::round(field.reachUm() * 100) / 100
        << " um";
  out.report.notes = notes.str();
  out.report.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace fluorosim
