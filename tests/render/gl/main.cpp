// GL tests: skipped (exit 77, ctest's SKIP_RETURN_CODE) when no OpenGL 4.3 context can be
// created, so a machine without GL reports "skipped" rather than passing silently.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdio>

#include "render/base/error.h"
#include "render/gl/gl_context.h"

int main(int argc, char** argv) {
  std::shared_ptr<fluorosim::HeadlessGlContext> context;
  try {
    context = fluorosim::sharedHeadlessContext();  // kept alive for every test
  } catch (const fluorosim::Error& e) {
    std::fprintf(stderr, "fluorosim_gl_tests: skipped: %s\n", e.what());
    return 77;
  }
  std::fprintf(stderr, "fluorosim_gl_tests: %s\n", context->description().c_str());
  return Catch::Session().run(argc, argv);
}
