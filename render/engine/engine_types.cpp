#include "render/engine/engine_types.h"

#include "render/base/error.h"

namespace fluorosim {

const char* algorithmName(Algorithm a) {
  switch (a) {
    case Algorithm::Reference:
      return "reference";
    case Algorithm::Gather:
      return "gather";
    case Algorithm::Splat:
      return "splat";
    case Algorithm::Fourier:
      return "fourier";
    case Algorithm::FourierPaper:
      return "fourier-paper";
    case Algorithm::Auto:
      return "auto";
  }
  return "?";
}

const char* backendName(Backend b) {
  switch (b) {
    case Backend::Cpu:
      return "cpu";
    case Backend::Cuda:
      return "cuda";
    case Backend::Gl:
      return "gl";
    case Backend::Auto:
      return "auto";
  }
  return "?";
}

const char* imageModelName(ImageModel m) {
  return m == ImageModel::PixelIntegrated ? "pixel-integrated" : "point-lookup";
}

ImageModel parseImageModel(const std::string& name) {
  if (name == "pixel-integrated") return ImageModel::PixelIntegrated;
  if (name == "point-lookup") return ImageModel::PointLookup;
  throw Error("unknown image model '" + name + "' (choose pixel-integrated or point-lookup)");
}

const std::vector<Algorithm>& allAlgorithms() {
  static const std::vector<Algorithm> all{Algorithm::Reference, Algorithm::Gather,       Algorithm::Splat,
                                          Algorithm::Fourier,   Algorithm::FourierPaper, Algorithm::Auto};
  return all;
}

const std::vector<Backend>& allBackends() {
  static const std::vector<Backend> all{Backend::Cpu, Backend::Cuda, Backend::Gl, Backend::Auto};
  return all;
}

Algorithm parseAlgorithm(const std::string& name) {
  for (Algorithm a : allAlgorithms())
    if (name == algorithmName(a)) return a;
  throw Error("unknown algorithm '" + name + "' (choose reference, gather, splat, fourier, fourier-paper or auto)");
}

Backend parseBackend(const std::string& name) {
  for (Backend b : allBackends())
    if (name == backendName(b)) return b;
  throw Error("unknown backend '" + name + "' (choose cpu, cuda, gl or auto)");
}

}  // namespace fluorosim
