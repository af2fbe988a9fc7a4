#include "render/analysis/sampling_noise.h"

#include <algorithm>
#include <cmath>

#include "render/engine/engine.h"
#include "render/engine/factory.h"

namespace fluorosim {

double SamplingNoise::densityFactorFor(double target) const {
  if (!(target > 0) || imageRelativeNoise <= target) return 1.0;
  double r = imageRelativeNoise / target;
  return r * r;
}

SamplingNoise estimateSamplingNoise(const Fluorophores& f, const Psf& psf, const ImageGeometry& g,
                                    const std::vector<double>& focalZUm, const std::string& algorithm,
                                    const std::string& backend, int threads) {
  auto engine = makeEngine(algorithm, backend);
  return estimateSamplingNoise(f, [&](const Fluorophores& half) {
    RenderRequest rq;
    rq.fluorophores = &half;
    rq.psf = &psf;
    rq.geometry = g;
    rq.focalZUm = focalZUm;
    rq.threads = threads;
    return engine->render(rq).stack;
  });
}

SamplingNoise estimateSamplingNoise(const Fluorophores& f,
                                    const std::function<ImageStack(const Fluorophores&)>& render) {
  Fluorophores half[2];
  for (size_t n = 0; n < f.size(); ++n) half[n % 2].push(f.x[n], f.y[n], f.z[n], f.brightness[n], f.specimen[n]);
  ImageStack img[2];
  for (int h = 0; h < 2; ++h) img[h] = render(half[h]);
  double diff2 = 0, sum2 = 0;
  for (size_t p = 0; p < img[0].planes.size(); ++p) {
    const auto &a = img[0].planes[p].pixels, &b = img[1].planes[p].pixels;
    for (size_t i = 0; i < a.size(); ++i) {
      double d = static_cast<double>(a[i]) - b[i], s = static_cast<double>(a[i]) + b[i];
      diff2 += d * d;
      sum2 += s * s;
    }
  }
  SamplingNoise out;
  out.fluorophores = f.size();
  if (sum2 > 0) {
    out.imageRelativeNoise = std::sqrt(diff2 / sum2);
    out.halvesRelativeL2 = 2 * out.imageRelativeNoise;
  }
  return out;
}

}  // namespace fluorosim
