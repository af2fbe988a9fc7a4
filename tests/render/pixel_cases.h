#pragma once
// The shared cases of the pixel-integrated engine tests (CPU, CUDA): random emitters and a request for a field.
#include <random>
#include <vector>

#include "render/engine/engine.h"
#include "render/psf/psf_field.h"

namespace fluorosim::pixel_test {

inline Fluorophores randomEmitters(size_t n, double halfUm, double zHalfUm, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-halfUm, halfUm), z(-zHalfUm, zHalfUm), b(0.5, 2.0);
  Fluorophores f;
  for (size_t i = 0; i < n; ++i)
    f.push(static_cast<float>(u(rng)), static_cast<float>(u(rng)), static_cast<float>(z(rng)),
           static_cast<float>(b(rng)), 0);
  return f;
}

inline RenderRequest pixelRequest(const Fluorophores& f, const PsfField& field, const ImageGeometry& g,
                                  std::vector<double> planes) {
  RenderRequest rq;
  rq.fluorophores = &f;
  rq.imageModel = ImageModel::PixelIntegrated;
  rq.field = &field;
  rq.geometry = g;
  rq.focalZUm = std::move(planes);
  rq.threads = 2;
  return rq;
}

}  // namespace fluorosim::pixel_test
