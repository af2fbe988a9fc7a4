// CUDA tests main: with no CUDA device the run reports "skipped" (exit 77, ctest's SKIP_RETURN_CODE)
// before Catch runs anything, so a machine without a GPU never shows these tests as passed.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "render/cuda/cuda_engines.h"

int main(int argc, char* argv[]) {
  std::string why;
  if (!fluorosim::cudaDeviceAvailable(&why)) {
    std::printf("fluorosim_cuda_tests: SKIPPED, no CUDA device (%s)\n", why.c_str());
    return 77;
  }
  std::printf("fluorosim_cuda_tests: running on %s\n", fluorosim::cudaDeviceName().c_str());
  return Catch::Session().run(argc, argv);
}
