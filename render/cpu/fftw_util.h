#pragma once
// FFTW3 (single precision) pieces the CPU fourier engines share: aligned buffers, one cached plan pair per
// size (made under a lock, with wisdom on disk: docs/accuracy.md, "Determinism"), fast sizes.
#include <fftw3.h>

#include <cstddef>

#include "render/psf/nufft_grid.h"

namespace fluorosim {

struct FloatBuf {
  float* p;
  explicit FloatBuf(size_t n) : p(fftwf_alloc_real(n)) {}
  ~FloatBuf() { fftwf_free(p); }
  FloatBuf(const FloatBuf&) = delete;
  FloatBuf& operator=(const FloatBuf&) = delete;
};
struct ComplexBuf {
  fftwf_complex* p;
  explicit ComplexBuf(size_t n) : p(fftwf_alloc_complex(n)) {}
  ~ComplexBuf() { fftwf_free(p); }
  ComplexBuf(const ComplexBuf&) = delete;
  ComplexBuf& operator=(const ComplexBuf&) = delete;
};

struct Plans {
  fftwf_plan r2c = nullptr, c2r = nullptr;
};

// Plans for an ny x nx real transform (row-major, nx fastest), made once per size, with wisdom read from and
// written back to disk (best effort, renamed into place).
Plans plansFor(int nx, int ny);

// Smallest size >= n whose only prime factors are 2, 3, 5 and 7 (fast FFTW sizes).
// fastSize (render/psf/nufft_grid.h): the sizes FFTW transforms fastest.

}  // namespace fluorosim
