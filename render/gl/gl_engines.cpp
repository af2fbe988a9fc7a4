// The GL engines' factories (docs/gl.md). What both engines share: gl_engine_base.cpp; the
// algorithms: gl_gather.cpp (gather/gl), gl_splat.cpp (splat/gl).
#include "render/gl/gl_engines.h"

#include "render/base/error.h"
#include "render/gl/gl_engine_base.h"

namespace fluorosim {

namespace {

// The error for an algorithm GL does not have (named as the caller spelled it).
Error notOnGl(const std::string& algorithm) {
  return Error("algorithm '" + algorithm + "' is not available on backend 'gl' (choose gather or splat)");
}

}  // namespace

std::unique_ptr<Engine> makeGlEngine(Algorithm algorithm, const GlEngineOptions& options) {
  switch (algorithm) {
    case Algorithm::Gather:
      return gl::makeGlGatherEngine(options);
    case Algorithm::Splat:
      return gl::makeGlSplatEngine(options);
    case Algorithm::Reference:
    case Algorithm::Fourier:
    case Algorithm::FourierPaper:
    case Algorithm::Auto:
      break;
  }
  throw notOnGl(algorithmName(algorithm));
}

std::unique_ptr<Engine> makeGlEngine(Algorithm algorithm) { return makeGlEngine(algorithm, GlEngineOptions{}); }

std::unique_ptr<Engine> makeGlEngine(const std::string& algorithm, const GlEngineOptions& options) {
  for (Algorithm a : allAlgorithms())  // parseAlgorithm, with this backend's message for an unknown name
    if (algorithm == algorithmName(a)) return makeGlEngine(a, options);
  throw notOnGl(algorithm);
}

std::unique_ptr<Engine> makeGlEngine(const std::string& algorithm) {
  return makeGlEngine(algorithm, GlEngineOptions{});
}

}  // namespace fluorosim
