// fluorosim_bench's reference images and the error against them (docs/benchmarks.md, "Error"),
// summed by the project's one accuracy metric (render/accuracy_metric.h).
#include <algorithm>
#include <map>
#include <sstream>

#include "bench_common.h"
#include "render/analysis/accuracy_metric.h"
#include "render/pipeline/pipeline.h"

namespace fluorosim::bench {

namespace {

Reference computeReferenceUncached(const Scene& s, const Options& o, int threads) {
  Reference ref;
  const Fluorophores& f = s.exactStandIn ? *s.exactStandIn : s.f;
  std::vector<ImageGeometry> where = s.crops.empty() ? std::vector<ImageGeometry>{s.g} : s.crops;
  double pairs = 0;
  for (auto& w : where) pairs += static_cast<double>(f.size()) * w.pixelCount() * s.focal.size();
  if (pairs > o.refPairs) {
    where = {s.g};  // maybe the full image is cheap enough (few emitters)
    pairs = static_cast<double>(f.size()) * s.g.pixelCount() * s.focal.size();
    if (pairs > o.refPairs) return ref;
  }
  Pipeline pipeline;  // reference/cpu through the one pipeline
  RenderSettings rs;
  rs.threads = threads;
  rs.imageModel = o.imageModel;
  const std::shared_ptr<const Fluorophores> fp(std::shared_ptr<const Fluorophores>(), &f);  // not owned
  for (auto& w : where) {
    ref.parts.push_back(*pipeline.expected(fp, s.psf, w, s.focal, rs, &s.spec).stack);
    ref.where.push_back(w);
  }
  ref.name = s.exactStandIn ? "reference/cpu (" + s.standInName + ")" : "reference/cpu";
  if (where.size() > 1 || where[0].width != s.g.width || where[0].height != s.g.height) ref.name += " on crops";
  return ref;
}

// The relative L2 of one plane. Where the reference is zero on every compared pixel (a crop the
// PSF does not reach), this benchmark has always reported the absolute L2 norm sqrt(Σ d²) where
// ErrorAccumulator says INFINITY (or 0), and any non-finite sum (a NaN pixel) as INFINITY: kept so
// that its CSVs stay comparable. Elsewhere (ref2 > 0) this is exactly ErrorAccumulator's relL2.
double planeRelL2(const ErrorAccumulator& acc) {
  double rel = acc.ref2 > 0 ? acc.result().relL2 : std::sqrt(acc.diff2);
  return std::isfinite(rel) ? rel : INFINITY;
}

// Adds the pixels of im that lie in one reference part and were not added yet (crops may overlap).
void addPart(ErrorAccumulator& acc, const Image& im, const Image& r, std::vector<char>& inside) {
  const ImageGeometry& g = im.geometry;
  int ox = static_cast<int>(std::lround((r.geometry.originXUm - g.originXUm) / g.pixelUm));
  int oy = static_cast<int>(std::lround((r.geometry.originYUm - g.originYUm) / g.pixelUm));
  for (int j = 0; j < r.geometry.height; ++j)
    for (int i = 0; i < r.geometry.width; ++i) {
      size_t k = static_cast<size_t>(j + oy) * g.width + (i + ox);
      if (inside[k]) continue;
      inside[k] = 1;
      acc.add(im.pixels[k], r.at(i, j));
    }
}

}  // namespace

// The same, reused across the parameter variants of one scene (the reference ignores
// psfKeepEnergy): keyed by PSF, geometry and fluorophores.
Reference computeReference(const Scene& s, const Options& o, int threads) {
  static std::map<std::string, Reference> cache;
  std::ostringstream key;
  key << s.psf.get() << "/" << s.g.width << "x" << s.g.height << "@" << s.g.pixelUm << "/" << s.f.size() << "/"
      << (s.f.size() ? s.f.x[0] + 7 * s.f.y.back() : 0) << "/" << s.focal.size() << "/" << s.exactStandIn << "/"
      << imageModelName(o.imageModel);
  auto it = cache.find(key.str());
  if (it != cache.end()) return it->second;
  Reference r = computeReferenceUncached(s, o, threads);
  if (cache.size() > 8) cache.clear();
  return cache[key.str()] = r;
}

ErrorResult compare(const ImageStack& img, const Reference& ref, bool cover, const std::string& againstName) {
  ErrorResult e;
  e.against = againstName;
  double worstRel = 0, worstMax = 0;
  for (size_t p = 0; p < img.planes.size(); ++p) {
    const Image& im = img.planes[p];
    std::vector<char> inside(im.geometry.pixelCount(), 0);
    ErrorAccumulator acc;
    for (size_t c = 0; c < ref.parts.size(); ++c) addPart(acc, im, ref.parts[c].planes[p], inside);
    if (cover)  // outside every part the reference is zero
      for (size_t k = 0; k < inside.size(); ++k)
        if (!inside[k]) acc.add(im.pixels[k], 0.0);
    worstRel = std::max(worstRel, planeRelL2(acc));
    worstMax = std::max(worstMax, acc.result().maxOverPeak);
  }
  e.relL2 = worstRel;
  e.maxErr = worstMax;
  return e;
}

Reference wholeImageAsReference(const ImageStack& st, const std::string& name) {
  Reference r;
  r.parts.push_back(st);
  r.where.push_back(st.planes[0].geometry);
  r.name = name;
  return r;
}

}  // namespace fluorosim::bench
