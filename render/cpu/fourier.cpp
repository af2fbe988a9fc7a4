// fourier/cpu and fourier-paper/cpu: fluorophores deposited into slabs, each slab
// convolved with its PSF slice by FFT (FFTW3, single precision, zero-padded linear
// convolution), the products summed in the frequency domain and transformed back once
// per focal plane.
//
// fourier (exact): bilinear deposit on the 4 neighbouring pixels and linear weights on
// the 2 neighbouring PSF planes, one slab per PSF plane; with pixels on the PSF grid the
// result is the trilinear gather to rounding (docs/accuracy.md). Planes of a z-stack
// whose offsets are whole PSF z steps share one set of deposits and their spectra.
// fourier-paper: nearest pixel, slabs 0.25 × dz thick, each convolved with the PSF
// interpolated at the slab centre (the published method, kept to measure its error).
#include <fftw3.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <list>
#include <map>
#include <mutex>
#include <algorithm>
#include <sstream>
#include <tuple>

#include "render/base/error.h"
#include "render/cpu/cpu_engines.h"
#include "render/cpu/fftw_util.h"
#include "render/engine/engine.h"

namespace fluorosim {

namespace {

// Spectra of the prepared PSF's slices, zero-padded to Nx x Ny and scaled by
// 1 / (Nx·Ny), cached per (PSF, lateral window, padded size) and original slice.
class SpectrumCache {
 public:
  using Spectrum = std::shared_ptr<ComplexBuf>;
  std::vector<Spectrum> get(const PreparedPsf& prep, int Nx, int Ny, const Plans& plans, int threads, int& computed) {
    const Psf& p = prep.psf;
    std::shared_ptr<std::map<int, Spectrum>> slices;
    {
      std::lock_guard<std::mutex> lock(m_);
      auto key = std::make_tuple(prep.lateralKey, Nx, Ny);
      auto it = entries_.begin();
      while (it != entries_.end() && it->first != key) ++it;
      if (it == entries_.end()) {
        entries_.emplace_front(key, std::make_shared<std::map<int, Spectrum>>());
        if (entries_.size() > 2) entries_.pop_back();
      } else {
        entries_.splice(entries_.begin(), entries_, it);
      }
      slices = entries_.front().second;
    }
    std::vector<Spectrum> out(p.nz);
    std::vector<int> missing;
    {
      std::lock_guard<std::mutex> lock(m_);
      for (int k = 0; k < p.nz; ++k) {
        auto it = slices->find(k + prep.k0);
        if (it != slices->end()) out[k] = it->second;
        else missing.push_back(k);
      }
    }
    computed = static_cast<int>(missing.size());
    const size_t bins = static_cast<size_t>(Nx / 2 + 1) * Ny;
    const float scale = 1.0f / (static_cast<float>(Nx) * Ny);
    parallelFor(threads, missing.size(), [&](size_t a, size_t b) {
      FloatBuf real(static_cast<size_t>(Nx) * Ny);
      for (size_t q = a; q < b; ++q) {
        int k = missing[q];
        std::memset(real.p, 0, sizeof(float) * Nx * Ny);
        for (int j = 0; j < p.ny; ++j)
          for (int i = 0; i < p.nx; ++i) real.p[static_cast<size_t>(j) * Nx + i] = p.at(i, j, k) * scale;
        auto s = std::make_shared<ComplexBuf>(bins);
        fftwf_execute_dft_r2c(plans.r2c, real.p, s->p);
        out[k] = s;
      }
    });
    std::lock_guard<std::mutex> lock(m_);
    for (int k : missing) (*slices)[k + prep.k0] = out[k];
    return out;
  }

 private:
  std::mutex m_;
  std::list<std::pair<std::tuple<uint64_t, int, int>, std::shared_ptr<std::map<int, Spectrum>>>> entries_;
};

SpectrumCache& spectrumCache() {
  static SpectrumCache c;
  return c;
}

// Padded-grid columns c0..c1 and rows r0..r1 (inclusive) that hold deposits.
struct Window {
  int c0, c1, r0, r1;
};

struct Entry {
  uint32_t n;
  float w;  // axial weight
};
struct Slab {
  std::vector<std::pair<int, float>> coefs;  // (prepared PSF slice at offset 0, weight)
  std::vector<Entry> entries;
  // A correction slab of one stack offset only (its coefs are absolute slices).
  bool oneOffset = false;
  int offset = 0;
};

// One padded 1D tap set at fractional PSF index u: zero outside [0, n-1].
struct PadTap {
  int i, a, b;  // pixel, PSF indices of the two taps (-1: zero)
  float wa, wb;
  bool inside;  // u in [0, n-1]: the convention's lookup is defined there
};
void paddedSpan(double originUm, double pixelUm, int npix, double posUm, double spacingUm, double c, int n,
                std::vector<PadTap>& out) {
  out.clear();
  double lo = (posUm - (c + 1) * spacingUm - originUm) / pixelUm - 0.5, hi = (posUm + (n - c) * spacingUm - originUm) / pixelUm - 0.5;
  int a = static_cast<int>(std::max(0.0, std::floor(lo) - 1)), b = static_cast<int>(std::min(npix - 1.0, std::ceil(hi) + 1));
  for (int i = a; i <= b; ++i) {
    double u = (originUm + (i + 0.5) * pixelUm - posUm) / spacingUm + c;
    if (!(u > -1 && u < n)) continue;
    int f = static_cast<int>(std::floor(u));
    float w = static_cast<float>(u - f);
    out.push_back({i, f >= 0 ? f : -1, f + 1 <= n - 1 ? f + 1 : -1, 1 - w, w, u >= 0 && u <= n - 1});
  }
}

// The zero-padded interpolation that the convolution computes differs from the
// convention (zero outside [0, n-1]) only in the one-pixel strips just outside the
// grid, and only when the PSF's outer lateral ring is non-zero: subtract it there.
void edgeCorrection(const PreparedPsf& prep, const Fluorophores& f, const ImageGeometry& g, double zf, int threads,
                    Image& img) {
  const Psf& p = prep.psf;
  std::vector<double> corr(g.pixelCount(), 0.0);
  parallelFor(threads, static_cast<size_t>(threads), [&](size_t b0, size_t b1) {
    std::vector<PadTap> tx, ty;
    for (size_t band = b0; band < b1; ++band) {
      int r0 = static_cast<int>(band * g.height / threads), r1 = static_cast<int>((band + 1) * g.height / threads);
      for (size_t n = 0; n < f.size(); ++n) {
        int k;
        double wz;
        if (!axialTaps(prep, zf, f.z[n], k, wz)) continue;
        paddedSpan(g.originYUm, g.pixelUm, g.height, f.y[n], p.dyUm, p.cy, p.ny, ty);
        if (ty.empty() || ty.front().i >= r1 || ty.back().i < r0) continue;
        paddedSpan(g.originXUm, g.pixelUm, g.width, f.x[n], p.dxUm, p.cx, p.nx, tx);
        const int k1 = std::min(k + 1, p.nz - 1);
        const double b = f.brightness[n];
        for (const PadTap& y : ty) {
          if (y.i < r0 || y.i >= r1) continue;
          for (const PadTap& x : tx) {
            if (x.inside && y.inside) continue;
            double v = 0;
            for (int s = 0; s < 2; ++s) {
              int kk = s ? k1 : k;
              double wk = s ? wz : 1 - wz;
              if (wk == 0) continue;
              double t = 0;
              if (y.a >= 0 && x.a >= 0) t += y.wa * x.wa * p.at(x.a, y.a, kk);
              if (y.a >= 0 && x.b >= 0) t += y.wa * x.wb * p.at(x.b, y.a, kk);
              if (y.b >= 0 && x.a >= 0) t += y.wb * x.wa * p.at(x.a, y.b, kk);
              if (y.b >= 0 && x.b >= 0) t += y.wb * x.wb * p.at(x.b, y.b, kk);
              v += wk * t;
            }
            corr[static_cast<size_t>(y.i) * g.width + x.i] -= b * v;
          }
        }
      }
    }
  });
  for (size_t i = 0; i < corr.size(); ++i) img.pixels[i] = static_cast<float>(img.pixels[i] + corr[i]);
}

class FourierEngine : public Engine {
 public:
  explicit FourierEngine(bool paper) : paper_(paper) {}
  std::string name() const override { return paper_ ? "fourier-paper/cpu" : "fourier/cpu"; }

  RenderResult render(const RenderRequest& rq) override {
    if (rq.imageModel == ImageModel::PixelIntegrated) {
      if (paper_) requirePointLookup(rq, name() + " (the paper's method)");
      return renderFourierPixelIntegrated(rq, name());
    }
    auto t0 = std::chrono::steady_clock::now();
    PreparedPsf prep;
    RenderResult out = beginRender(rq, name(), prep);
    const Fluorophores& f = *rq.fluorophores;
    const ImageGeometry& g = rq.geometry;
    if (prep.empty()) {
      out.report.ms = ms(t0);
      return out;
    }
    const Psf& p = prep.psf;
    const int threads = out.report.threads;
    // Convolve only the window of the padded grid that holds deposits: the linear
    // convolution of a Dw-wide deposit with an nx-wide PSF needs Dw + nx - 1 points.
    Window win{0, g.width + p.nx - 2, 0, g.height + p.ny - 2};
    {
      double c0 = INFINITY, c1 = -INFINITY, r0 = INFINITY, r1 = -INFINITY;
      for (size_t n = 0; n < f.size(); ++n) {
        double ax = std::floor((f.x[n] - g.originXUm) / g.pixelUm - 0.5 - p.cx + (p.nx - 1));
        double ay = std::floor((f.y[n] - g.originYUm) / g.pixelUm - 0.5 - p.cy + (p.ny - 1));
        c0 = std::min(c0, ax), c1 = std::max(c1, ax + 1), r0 = std::min(r0, ay), r1 = std::max(r1, ay + 1);
      }
      win.c0 = static_cast<int>(std::max<double>(win.c0, c0)), win.c1 = static_cast<int>(std::min<double>(win.c1, c1));
      win.r0 = static_cast<int>(std::max<double>(win.r0, r0)), win.r1 = static_cast<int>(std::min<double>(win.r1, r1));
      if (win.c1 < win.c0 || win.r1 < win.r0) {  // every deposit misses the image's reach
        out.report.notes = "no fluorophore reaches the image";
        out.report.ms = ms(t0);
        return out;
      }
    }
    const int Nx = fastSize(win.c1 - win.c0 + p.nx), Ny = fastSize(win.r1 - win.r0 + p.ny);
    const Plans plans = plansFor(Nx, Ny);
    int computed = 0;
    std::vector<SpectrumCache::Spectrum> psfSpec = spectrumCache().get(prep, Nx, Ny, plans, threads, computed);
    std::vector<std::vector<std::pair<size_t, int>>> groups = planeGroups(rq, prep);
    for (const auto& group : groups) renderGroup(rq, prep, group, win, Nx, Ny, plans, psfSpec, out);
    if (prep.edgeNonzero && !paper_)
      for (size_t q = 0; q < rq.focalZUm.size(); ++q) edgeCorrection(prep, f, g, rq.focalZUm[q], threads, out.stack.planes[q]);
    std::ostringstream notes;
    notes << "padded " << Nx << "x" << Ny << ", " << computed << " PSF slice spectra computed";
    if (rq.focalZUm.size() > 1) notes << ", " << rq.focalZUm.size() << " planes from " << groups.size() << " deposit set" << (groups.size() == 1 ? "" : "s");
    if (prep.edgeNonzero && !paper_) notes << ", edge strips corrected (non-zero PSF border)";
    out.report.notes = notes.str();
    out.report.ms = ms(t0);
    return out;
  }

 private:
  static double ms(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }

  // Planes (index, offset in PSF z steps) that share one set of deposits.
  std::vector<std::vector<std::pair<size_t, int>>> planeGroups(const RenderRequest& rq, const PreparedPsf& prep) const {
    std::vector<std::vector<std::pair<size_t, int>>> groups;
    const double dz = prep.psf.dzUm;
    for (size_t q = 0; q < rq.focalZUm.size(); ++q) {
      bool placed = false;
      for (auto& grp : groups) {
        if (paper_) break;
        double r = (rq.focalZUm[q] - rq.focalZUm[grp[0].first]) / dz;
        if (std::fabs(r - std::round(r)) < 1e-7) {
          grp.push_back({q, static_cast<int>(std::round(r))});
          placed = true;
          break;
        }
      }
      if (!placed) groups.push_back({{q, 0}});
    }
    return groups;
  }

  void renderGroup(const RenderRequest& rq, const PreparedPsf& prep, const std::vector<std::pair<size_t, int>>& group,
                   const Window& win,
                   int Nx, int Ny, const Plans& plans, const std::vector<SpectrumCache::Spectrum>& psfSpec,
                   RenderResult& out) const {
    const Fluorophores& f = *rq.fluorophores;
    const ImageGeometry& g = rq.geometry;
    const Psf& p = prep.psf;
    const int threads = out.report.threads;
    const double zRef = rq.focalZUm[group[0].first];
    int mMin = 0, mMax = 0;
    for (auto& e : group) mMin = std::min(mMin, e.second), mMax = std::max(mMax, e.second);

    // Slab keys: exact, the PSF slice s at offset 0 (a stack spans -mMax .. nz-1-mMin);
    // paper, the quarter-step index q of the emitter's fractional slice.
    const int keyMin = paper_ ? -4 : -mMax, keyMax = paper_ ? 4 * p.nz + 3 : p.nz - 1 - mMin;
    std::vector<Slab> slabs(keyMax - keyMin + 1);
    for (int key = keyMin; key <= keyMax; ++key) {
      Slab& s = slabs[key - keyMin];
      if (!paper_) {
        s.coefs = {{key, 1.0f}};
      } else {
        double uc = (key + 0.5) / 4;
        int k = static_cast<int>(std::floor(uc));
        float t = static_cast<float>(uc - k);
        if (k >= 0 && k < p.nz) s.coefs.push_back({k, 1 - t});
        if (t > 0 && k + 1 >= 0 && k + 1 < p.nz) s.coefs.push_back({k + 1, t});
      }
    }
    // Correction slabs per stack offset m: slice `first` (the original slice 0) and
    // `last` (the original last slice), when inside the crop and not all zero.
    const int firstSlice = -prep.k0, lastSlice = prep.originalNz - 1 - prep.k0;
    auto sliceNonzero = [&](int k) {
      if (k < 0 || k >= p.nz) return false;
      for (size_t i = 0; i < static_cast<size_t>(p.nx) * p.ny; ++i)
        if (p.data[static_cast<size_t>(k) * p.nx * p.ny + i] != 0) return true;
      return false;
    };
    std::map<int, std::array<Slab, 2>> corrections;
    if (!paper_ && group.size() > 1 && (sliceNonzero(firstSlice) || sliceNonzero(lastSlice)))
      for (auto& e : group) {
        auto& c = corrections[e.second];
        c[0].oneOffset = c[1].oneOffset = true;
        c[0].offset = c[1].offset = e.second;
        if (sliceNonzero(firstSlice)) c[0].coefs = {{firstSlice, -1.0f}};
        if (sliceNonzero(lastSlice)) c[1].coefs = {{lastSlice, -1.0f}};
      }
    // Bucket the fluorophores (in order, so deposits do not depend on threads).
    // One focal plane: buckets built per contiguous chunk in parallel, joined in chunk order.
    if (paper_ || group.size() == 1) {
      std::mutex m;
      std::vector<std::pair<size_t, std::vector<std::vector<Entry>>>> parts;
      parallelFor(threads, f.size(), [&](size_t b, size_t e) {
        std::vector<std::vector<Entry>> local(slabs.size());
        for (size_t n = b; n < e; ++n) {
          int k;
          double wz;
          if (!axialTaps(prep, zRef, f.z[n], k, wz)) continue;
          if (paper_) {
            int q = static_cast<int>(std::floor(4 * (k + wz)));
            local[std::clamp(q, keyMin, keyMax) - keyMin].push_back({static_cast<uint32_t>(n), 1.0f});
            continue;
          }
          local[k - keyMin].push_back({static_cast<uint32_t>(n), static_cast<float>(1 - wz)});
          if (wz > 0) local[k + 1 - keyMin].push_back({static_cast<uint32_t>(n), static_cast<float>(wz)});
        }
        std::lock_guard<std::mutex> lock(m);
        parts.emplace_back(b, std::move(local));
      });
      std::sort(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (size_t q = 0; q < slabs.size(); ++q) {
        size_t total = 0;
        for (auto& part : parts) total += part.second[q].size();
        slabs[q].entries.reserve(total);
        for (auto& part : parts) slabs[q].entries.insert(slabs[q].entries.end(), part.second[q].begin(), part.second[q].end());
      }
    }
    for (size_t n = 0; n < f.size() && !(paper_ || group.size() == 1); ++n) {
      if (paper_ || group.size() == 1) {
        int k;
        double wz;
        if (!axialTaps(prep, zRef, f.z[n], k, wz)) continue;
        if (paper_) {
          int q = static_cast<int>(std::floor(4 * (k + wz)));
          slabs[std::clamp(q, keyMin, keyMax) - keyMin].entries.push_back({static_cast<uint32_t>(n), 1.0f});
          continue;
        }
        slabs[k - keyMin].entries.push_back({static_cast<uint32_t>(n), static_cast<float>(1 - wz)});
        if (wz > 0) slabs[k + 1 - keyMin].entries.push_back({static_cast<uint32_t>(n), static_cast<float>(wz)});
      } else {
        double u = (zRef - f.z[n]) / p.dzUm + p.cz;
        double kf = std::floor(u), w = u - kf;
        if (!(kf + 1 >= keyMin && kf <= keyMax)) continue;
        int k = static_cast<int>(kf);
        if (k >= keyMin && w < 1) slabs[k - keyMin].entries.push_back({static_cast<uint32_t>(n), static_cast<float>(1 - w)});
        if (k + 1 <= keyMax && w > 0) slabs[k + 1 - keyMin].entries.push_back({static_cast<uint32_t>(n), static_cast<float>(w)});
        // Shared deposits interpolate towards zero beyond the original grid's first and
        // last slices, where the convention steps to zero: at the offsets m that put this
        // emitter there, subtract what the shared deposits added.
        if (w > 0) {
          auto c = corrections.find(firstSlice - 1 - k);  // u + m in (first - 1, first)
          if (c != corrections.end()) c->second[0].entries.push_back({static_cast<uint32_t>(n), static_cast<float>(w)});
          c = corrections.find(lastSlice - k);  // u + m in (last, last + 1)
          if (c != corrections.end()) c->second[1].entries.push_back({static_cast<uint32_t>(n), static_cast<float>(1 - w)});
        }
      }
    }
    for (auto& c : corrections)
      for (Slab& s : c.second)
        if (!s.entries.empty() && !s.coefs.empty()) slabs.push_back(std::move(s));
    std::vector<int> live;
    for (size_t s = 0; s < slabs.size(); ++s)
      if (!slabs[s].entries.empty() && !slabs[s].coefs.empty()) live.push_back(static_cast<int>(s));
    out.report.slabsConvolved += live.size();
    out.report.slabsSkipped += slabs.size() - live.size();

    // Deposit and transform every live slab.
    const size_t bins = static_cast<size_t>(Nx / 2 + 1) * Ny;
    std::vector<std::unique_ptr<ComplexBuf>> dep(live.size());
    std::atomic<size_t> next{0};
    const int W = g.width, H = g.height, nx = p.nx, ny = p.ny;
    const int colLo = win.c0, colHi = win.c1, rowLo = win.r0, rowHi = win.r1;
    parallelFor(threads, static_cast<size_t>(threads), [&](size_t, size_t) {
      std::vector<double> acc(static_cast<size_t>(Nx) * Ny);
      FloatBuf real(static_cast<size_t>(Nx) * Ny);
      for (size_t q; (q = next++) < live.size();) {
        const Slab& s = slabs[live[q]];
        std::fill(acc.begin(), acc.end(), 0.0);
        for (const Entry& e : s.entries) {
          const double b = static_cast<double>(f.brightness[e.n]) * e.w;
          double ax = (f.x[e.n] - g.originXUm) / g.pixelUm - 0.5 - p.cx + (nx - 1);
          double ay = (f.y[e.n] - g.originYUm) / g.pixelUm - 0.5 - p.cy + (ny - 1);
          if (paper_) {
            double cx = std::floor(ax + 0.5), cy = std::floor(ay + 0.5);
            if (cx >= colLo && cx <= colHi && cy >= rowLo && cy <= rowHi)
              acc[static_cast<size_t>(cy - rowLo) * Nx + static_cast<size_t>(cx - colLo)] += b;
            continue;
          }
          double fx0 = std::floor(ax), fy0 = std::floor(ay);
          if (fx0 < colLo - 1 || fx0 > colHi || fy0 < rowLo - 1 || fy0 > rowHi) continue;
          const int cx = static_cast<int>(fx0), cy = static_cast<int>(fy0);
          const double wx = ax - fx0, wy = ay - fy0;
          const double w[2][2] = {{(1 - wy) * (1 - wx), (1 - wy) * wx}, {wy * (1 - wx), wy * wx}};
          for (int dy = 0; dy < 2; ++dy) {
            int r = cy + dy;
            if (r < rowLo || r > rowHi) continue;
            for (int dx = 0; dx < 2; ++dx) {
              int c = cx + dx;
              if (c < colLo || c > colHi) continue;
              acc[static_cast<size_t>(r - rowLo) * Nx + (c - colLo)] += b * w[dy][dx];
            }
          }
        }
        for (size_t i = 0; i < acc.size(); ++i) real.p[i] = static_cast<float>(acc[i]);
        dep[q] = std::make_unique<ComplexBuf>(bins);
        fftwf_execute_dft_r2c(plans.r2c, real.p, dep[q]->p);
      }
    });

    // Each plane: sum over slabs of deposit spectrum x PSF spectrum, in slab order, then back.
    auto sumPlane = [&](int m, fftwf_complex* accSpec, size_t b0, size_t b1) {
      for (size_t i = b0; i < b1; ++i) accSpec[i][0] = accSpec[i][1] = 0;
      for (size_t q = 0; q < live.size(); ++q) {
        const Slab& s = slabs[live[q]];
        const fftwf_complex* d = dep[q]->p;
        if (s.oneOffset && s.offset != m) continue;
        for (const auto& c : s.coefs) {
          int k = s.oneOffset ? c.first : c.first + m;
          if (k < 0 || k >= p.nz) continue;
          const fftwf_complex* ps = psfSpec[k]->p;
          const float wc = c.second;
          for (size_t i = b0; i < b1; ++i) {
            float re = d[i][0] * ps[i][0] - d[i][1] * ps[i][1], im = d[i][0] * ps[i][1] + d[i][1] * ps[i][0];
            accSpec[i][0] += wc * re;
            accSpec[i][1] += wc * im;
          }
        }
      }
    };
    auto finishPlane = [&](size_t plane, fftwf_complex* accSpec, float* real) {
      fftwf_execute_dft_c2r(plans.c2r, accSpec, real);
      // Image pixel (i, j) is padded point (i + nx - 1, j + ny - 1), shifted by the window;
      // the linear result spans window + PSF - 1 points, zero elsewhere.
      Image& img = out.stack.planes[plane];
      const int i0 = std::max(0, colLo - (nx - 1)), i1 = std::min(W - 1, colHi);
      for (int j = std::max(0, rowLo - (ny - 1)); j <= std::min(H - 1, rowHi); ++j)
        std::memcpy(&img.pixels[static_cast<size_t>(j) * W + i0],
                    &real[static_cast<size_t>(j + ny - 1 - rowLo) * Nx + (i0 + nx - 1 - colLo)], sizeof(float) * (i1 - i0 + 1));
    };
    if (live.empty()) return;
    if (group.size() == 1) {
      ComplexBuf accSpec(bins);
      FloatBuf real(static_cast<size_t>(Nx) * Ny);
      parallelFor(threads, bins, [&](size_t b0, size_t b1) { sumPlane(group[0].second, accSpec.p, b0, b1); });
      finishPlane(group[0].first, accSpec.p, real.p);
    } else {
      std::atomic<size_t> nextPlane{0};
      parallelFor(threads, static_cast<size_t>(threads), [&](size_t, size_t) {
        ComplexBuf accSpec(bins);
        FloatBuf real(static_cast<size_t>(Nx) * Ny);
        for (size_t q; (q = nextPlane++) < group.size();) {
          sumPlane(group[q].second, accSpec.p, 0, bins);
          finishPlane(group[q].first, accSpec.p, real.p);
        }
      });
    }
  }

  bool paper_;
};
}  // namespace

std::unique_ptr<Engine> makeFourierEngine(bool paper) { return std::make_unique<FourierEngine>(paper); }

}  // namespace fluorosim
