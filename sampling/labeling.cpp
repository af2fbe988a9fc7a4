#include "sampling/labeling.h"

#include "render/base/parallel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/base/error.h"
#include "render/base/limits.h"
#include "render/base/rng.h"
#include "sampling/expectation.h"
#include "sampling/sampling_schema.h"
#include "sampling/warnings.h"
#include "sampling/winding.h"

namespace fluorosim {

namespace {
// Philox words for a (purpose, point) draw of one specimen.
constexpr uint32_t kPurposeCount = 1, kPurposeSurface = 2, kPurposeVolumeTet = 3, kPurposeVolumePoint = 4;

// 64 random bits as a uniform in (0, 1).
double uniform64(uint32_t hi, uint32_t lo) {
  return (static_cast<double>(hi) * 4294967296.0 + lo + 0.5) * (1.0 / 18446744073709551616.0);
}

// Running sums of weight(0..n-1), non-finite weights counted as 0: the sampling CDF.
template <typename Weight>
std::vector<double> prefixSums(size_t n, Weight weight) {
  std::vector<double> cdf(n);
  double total = 0;
  for (size_t i = 0; i < n; ++i) {
    double w = weight(i);
    total += std::isfinite(w) ? w : 0.0;
    cdf[i] = total;
  }
  return cdf;
}

// The first CDF entry above u (never one of zero weight), found as std::upper_bound would but in O(1)
// expected time: a guide table (Chen & Asau 1974) holds, for each of n equal slices of [0, total), the
// first entry above the slice's start, and a short walk from there finds the entry.
class CdfPicker {
 public:
  explicit CdfPicker(const std::vector<double>& cdf) : cdf_(cdf), guide_(cdf.size() + 1) {
    total_ = cdf.empty() ? 0.0 : cdf.back();
    if (!(total_ > 0)) return;
    scale_ = static_cast<double>(cdf.size()) / total_;
    size_t t = 0;
    for (size_t k = 0; k < guide_.size(); ++k) {
      double start = static_cast<double>(k) / scale_;
      while (t + 1 < cdf.size() && cdf[t] <= start) ++t;
      guide_[k] = t;
    }
  }
  double total() const { return total_; }
  size_t pick(double u) const {
    size_t k = std::min(guide_.size() - 1, static_cast<size_t>(u * scale_));
    size_t t = guide_[k];
    while (t > 0 && cdf_[t - 1] > u) --t;  // rounding put the slice start above u
    while (t + 1 < cdf_.size() && cdf_[t] <= u) ++t;
    while (t > 0 && cdf_[t] == cdf_[t - 1]) --t;
    return t;
  }

 private:
  const std::vector<double>& cdf_;
  std::vector<size_t> guide_;
  double total_ = 0, scale_ = 0;
};

// Each cell's corner coordinates side by side (N × 3 doubles per cell): drawing a point then reads one
// contiguous run instead of an index triple and three scattered vertices.
template <size_t N>
std::vector<double> packedCorners(const std::vector<Vec3>& verts, const std::vector<std::array<uint32_t, N>>& cells) {
  std::vector<double> out(cells.size() * N * 3);
  for (size_t c = 0; c < cells.size(); ++c)
    for (size_t k = 0; k < N; ++k)
      for (size_t a = 0; a < 3; ++a) out[(c * N + k) * 3 + a] = verts[cells[c][k]][a];
  return out;
}

// Sizes the output for count points of one specimen with the given brightness.
void resizeOutput(Fluorophores& out, uint64_t count, float brightness, const SampleKey& key) {
  out.x.resize(count);
  out.y.resize(count);
  out.z.resize(count);
  out.brightness.assign(count, brightness);
  out.specimen.assign(count, static_cast<int32_t>(key.specimen));
}

// Runs fn(begin, end) over [0, count) in contiguous chunks on up to every hardware thread (one
// thread below 2^16 points), through the project's parallelFor (a worker's error reaches the
// caller). Every point depends only on its index, so the result is the same for any split.
template <class Fn>
void forEachChunk(uint64_t count, const Fn& fn) {
  const uint64_t hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = static_cast<int>(std::min<uint64_t>(hw, std::max<uint64_t>(1, count >> 16)));
  parallelFor(threads, static_cast<size_t>(count), [&fn](size_t b, size_t e) { fn(uint64_t{b}, uint64_t{e}); });
}

// FNV-1a over the mesh's bytes: the volume cache key.
uint64_t meshHash(const Mesh& m) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  mix(m.vertices.data(), m.vertices.size() * sizeof(Vec3));
  mix(m.triangles.data(), m.triangles.size() * sizeof(m.triangles[0]));
  return h;
}

// labelCount, refused (Error "<mode> labeling: N fluorophores needs ...") when the expected count (density × size,
// checked before any draw) or the drawn one is over max_fluorophores, so no point is allocated for it.
uint64_t checkedCount(const LabelingSpec& spec, double area, double volume, const SampleKey& key) {
  const ResourceLimits limits = resourceLimits();
  const char* what = spec.mode == LabelingSpec::Mode::Surface ? "surface labeling" : "volume labeling";
  double mean = spec.amount == LabelingSpec::Amount::Count           ? spec.value
                : spec.amount == LabelingSpec::Amount::DensityPerUm2 ? spec.value * area
                                                                     : spec.value * volume;
  if (!(mean <= static_cast<double>(limits.maxFluorophores)))
    checkFluorophores(mean < 1.8e19 ? static_cast<uint64_t>(std::ceil(mean)) : UINT64_MAX, "", what, limits);
  uint64_t count = labelCount(spec, area, volume, key);
  checkFluorophores(count, "", what, limits);
  return count;
}
}  // namespace

LabelingSpec parseLabeling(const JsonNode& node) {
  const SchemaObject& table = labelingSchema();
  requireObject(node, table);
  LabelingSpec s;
  std::string mode = node.has("mode") ? oneOf(node["mode"], table.key("mode").choices) : "surface";
  s.mode = mode == "surface" ? LabelingSpec::Mode::Surface : LabelingSpec::Mode::Volume;
  int given = node.has("density_per_um2") + node.has("density_per_um3") + node.has("count");
  if (given != 1) node.fail("give exactly one of density_per_um2, density_per_um3 or count");
  if (node.has("count")) {
    long long c = node["count"].integer();
    if (c < 0) node["count"].expected("a count >= 0");
    s.amount = LabelingSpec::Amount::Count;
    s.value = static_cast<double>(c);
    s.exactCount = true;
  } else if (node.has("density_per_um2")) {
    if (s.mode != LabelingSpec::Mode::Surface) node["density_per_um2"].fail("a per-µm² density needs mode \"surface\"");
    s.amount = LabelingSpec::Amount::DensityPerUm2;
    s.value = node["density_per_um2"].nonNegative();
  } else {
    if (s.mode != LabelingSpec::Mode::Volume) node["density_per_um3"].fail("a per-µm³ density needs mode \"volume\"");
    s.amount = LabelingSpec::Amount::DensityPerUm3;
    s.value = node["density_per_um3"].nonNegative();
  }
  if (node.has("exact_count")) s.exactCount = node["exact_count"].boolean() || s.amount == LabelingSpec::Amount::Count;
  s.expectation = node.boolean("expectation", false);
  if (node.has("spacing_um")) {
    if (!s.expectation) node["spacing_um"].fail("spacing_um needs \"expectation\": true");
    s.spacingUm = node["spacing_um"].positive();
  }
  return s;
}

uint64_t labelCount(const LabelingSpec& spec, double area, double volume, const SampleKey& key) {
  if (spec.amount == LabelingSpec::Amount::Count) return static_cast<uint64_t>(spec.value);
  double mean = spec.value * (spec.amount == LabelingSpec::Amount::DensityPerUm2 ? area : volume);
  if (spec.exactCount) return static_cast<uint64_t>(std::llround(mean));
  Rng rng(key.seed, key.specimen, kPurposeCount);
  return poisson(rng, mean);
}

Fluorophores sampleSurface(const Mesh& mesh, uint64_t count, float brightness, const SampleKey& key) {
  Fluorophores out;
  if (count == 0) return out;
  std::vector<double> cdf = prefixSums(mesh.triangles.size(), [&](size_t t) { return triangleArea(mesh, t); });
  CdfPicker picker(cdf);
  double total = picker.total();
  if (!(total > 0)) throw Error("surface labeling: the mesh has no area");
  std::vector<double> corners = packedCorners(mesh.vertices, mesh.triangles);
  resizeOutput(out, count, brightness, key);
  const uint32_t k0 = static_cast<uint32_t>(key.seed), k1 = static_cast<uint32_t>(key.seed >> 32);
  forEachChunk(count, [&](uint64_t begin, uint64_t end) {
    for (uint64_t n = begin; n < end; ++n) {
      Philox4 r =
          philox4x32(static_cast<uint32_t>(n), static_cast<uint32_t>(n >> 32), key.specimen, kPurposeSurface, k0, k1);
      // Triangle: first CDF entry above r·total (zero-area triangles are never chosen).
      size_t t = picker.pick(uniform64(r.v[0], r.v[1]) * total);
      // Turk (1990): p = (1 - sqrt(r1)) A + sqrt(r1)(1 - r2) B + sqrt(r1) r2 C.
      double s1 = std::sqrt(uniformOpen(r.v[2])), r2 = uniformOpen(r.v[3]);
      const double *A = &corners[9 * t], *B = A + 3, *C = A + 6;
      double wa = 1 - s1, wb = s1 * (1 - r2), wc = s1 * r2;
      out.x[n] = static_cast<float>(wa * A[0] + wb * B[0] + wc * C[0]);
      out.y[n] = static_cast<float>(wa * A[1] + wb * B[1] + wc * C[1]);
      out.z[n] = static_cast<float>(wa * A[2] + wb * B[2] + wc * C[2]);
    }
  });
  return out;
}

Fluorophores sampleVolume(const TetMesh& tm, uint64_t count, float brightness, const SampleKey& key) {
  Fluorophores out;
  if (count == 0) return out;
  std::vector<double> cdf = prefixSums(tm.tets.size(), [&](size_t t) { return tetVolume(tm, t); });
  CdfPicker picker(cdf);
  double total = picker.total();
  if (!(total > 0)) throw Error("volume labeling: the mesh encloses no volume");
  std::vector<double> corners = packedCorners(tm.vertices, tm.tets);
  resizeOutput(out, count, brightness, key);
  const uint32_t k0 = static_cast<uint32_t>(key.seed), k1 = static_cast<uint32_t>(key.seed >> 32);
  forEachChunk(count, [&](uint64_t begin, uint64_t end) {
    for (uint64_t n = begin; n < end; ++n) {
      uint32_t lo = static_cast<uint32_t>(n), hi = static_cast<uint32_t>(n >> 32);
      Philox4 r = philox4x32(lo, hi, key.specimen, kPurposeVolumeTet, k0, k1);
      Philox4 r2 = philox4x32(lo, hi, key.specimen, kPurposeVolumePoint, k0, k1);
      size_t q = picker.pick(uniform64(r.v[0], r.v[1]) * total);
      // Rocchini & Cignoni (2000): fold the unit cube into the unit tetrahedron, keeping uniformity.
      double s = uniformOpen(r.v[2]), t = uniformOpen(r.v[3]), u = uniformOpen(r2.v[0]);
      if (s + t > 1) s = 1 - s, t = 1 - t;
      if (t + u > 1) {
        double tmp = u;
        u = 1 - s - t;
        t = 1 - tmp;
      } else if (s + t + u > 1) {
        double tmp = u;
        u = s + t + u - 1;
        s = 1 - t - tmp;
      }
      double a = 1 - s - t - u;
      const double *A = &corners[12 * q], *B = A + 3, *C = A + 6, *D = A + 9;
      out.x[n] = static_cast<float>(a * A[0] + s * B[0] + t * C[0] + u * D[0]);
      out.y[n] = static_cast<float>(a * A[1] + s * B[1] + t * C[1] + u * D[1]);
      out.z[n] = static_cast<float>(a * A[2] + s * B[2] + t * C[2] + u * D[2]);
    }
  });
  return out;
}

namespace {
// The solid of a closed mesh: its tetrahedra, or why they could not be made (a self-intersecting
// surface, a TetGen failure) with the winding-number field that samples its inside instead.
struct VolumeSolid {
  std::shared_ptr<const TetMesh> tets;
  std::string refusal;
  std::shared_ptr<const WindingField> field;
  double insideUm3 = 0;  // the field's estimated inside volume
};

// The last few solids, cached by mesh content so re-labeling an unchanged specimen does not re-mesh it.
std::shared_ptr<const VolumeSolid> volumeSolid(const Mesh& mesh) {
  static std::mutex lock;
  static std::list<std::pair<uint64_t, std::shared_ptr<const VolumeSolid>>> cache;  // most recent first
  uint64_t h = meshHash(mesh);
  {
    std::lock_guard<std::mutex> g(lock);
    for (auto it = cache.begin(); it != cache.end(); ++it)
      if (it->first == h) {
        cache.splice(cache.begin(), cache, it);
        return cache.front().second;
      }
  }
  requireClosedManifold(mesh, "volume labeling");
  auto solid = std::make_shared<VolumeSolid>();
  try {
    solid->tets = std::make_shared<const TetMesh>(tetrahedralize(mesh, "volume labeling"));
  } catch (const Error& e) {
    solid->refusal = e.what();
    solid->field = std::make_shared<const WindingField>(mesh);
    solid->insideUm3 = insideVolume(*solid->field);
  }
  std::lock_guard<std::mutex> g(lock);
  cache.emplace_front(h, solid);
  if (cache.size() > 4) cache.pop_back();
  return solid;
}
}  // namespace

TetMesh volumeTets(const Mesh& mesh) {
  std::shared_ptr<const VolumeSolid> solid = volumeSolid(mesh);
  if (!solid->tets) throw Error(solid->refusal);
  return *solid->tets;
}

Fluorophores labelMesh(const Mesh& mesh, const LabelingSpec& spec, float brightness, const SampleKey& key) {
  const int32_t specimen = static_cast<int32_t>(key.specimen);
  if (spec.mode == LabelingSpec::Mode::Surface) {
    double area = surfaceArea(mesh);
    if (!spec.expectation) return sampleSurface(mesh, checkedCount(spec, area, 0.0, key), brightness, key);
    if (!(area > 0)) throw Error("surface labeling: the mesh has no area");
    double density = spec.amount == LabelingSpec::Amount::Count ? spec.value / area : spec.value;
    return expectationSurface(mesh, density, brightness, spec.spacingUm, specimen);
  }
  std::shared_ptr<const VolumeSolid> solid = volumeSolid(mesh);
  if (!solid->tets) {  // TetGen refused the surface: its inside by winding number, with a warning
    if (spec.expectation)
      throw Error(solid->refusal + "; expectation mode needs tetrahedra (\"expectation\": false samples it by " +
                  "winding number)");
    char volume[64];
    std::snprintf(volume, sizeof volume, "%.6g", solid->insideUm3);
    samplingWarning(solid->refusal + "; labelled instead where the generalised winding number is above 1/2 (" +
                    volume + " um^3 by 2^18 stratified probes)");
    return sampleInside(*solid->field, checkedCount(spec, 0.0, solid->insideUm3, key), brightness, key.seed,
                        key.specimen);
  }
  const TetMesh& tm = *solid->tets;
  double volume = totalVolume(tm);
  if (!spec.expectation) return sampleVolume(tm, checkedCount(spec, 0.0, volume, key), brightness, key);
  double density = spec.amount == LabelingSpec::Amount::Count ? spec.value / volume : spec.value;
  return expectationVolume(tm, density, brightness, spec.spacingUm, specimen);
}

}  // namespace fluorosim
