#pragma once
// The evidence one image (or a stack, or N frames of it) carries for hypothesis A against B
// (docs/planning.md): the two Kullback–Leibler divergences, per pixel and summed, and the error
// probability of the optimal test (the likelihood-ratio test, equal priors) from the distribution of
// the log-likelihood ratio Λ = Σ_pixels log pA(x)/pB(x) — a saddle-point (Lugannani–Rice) tail from
// its exact cumulant generating function, summed pixel by pixel over the camera's exact pmfs
// (render/analysis/camera_likelihood.h). The same test can be scored on data that come from other
// expected images (random samplings: the labelling noise).
#include <memory>
#include <mutex>
#include <vector>

#include "render/analysis/camera_likelihood.h"
#include "render/base/image.h"

namespace fluorosim {

// The cumulant generating function of a statistic and its first two derivatives at one u.
struct Cgf {
  double k = 0, d1 = 0, d2 = 0;
};

// P(X < 0) for a sum X of independent terms, from its CGF at the saddle point û (K'(û) = 0):
// the Lugannani–Rice formula (the normal tail where û is within 1e-6 of 0 or the evidence w is under 1e-3).
double saddlepointLowerTail(double u, const Cgf& atSaddle);

class PairEvidence {
 public:
  // Expected photons per plane for A and for B (the same planes and geometry). The camera is prepared for
  // the largest value here (and wrongCall prepares it for its data): call from one thread at a time.
  PairEvidence(CameraLikelihood& camera, std::vector<Image> lambdaA, std::vector<Image> lambdaB, int threads = 0);

  size_t planes() const { return a_.size(); }
  // KL(A‖B) and KL(B‖A) of one plane (nats), and the per-pixel map of KL(A‖B).
  double klAB(size_t plane) const { return klAB_[plane]; }
  double klBA(size_t plane) const { return klBA_[plane]; }
  const Image& klMapAB(size_t plane) const { return mapAB_[plane]; }
  // Pixels in the statistic (the others' Poisson bound on both divergences is under 1e-12 of the total).
  size_t activePixels() const { return active_.size(); }

  struct Errors {
    double a = 0.5, b = 0.5;  // P_A(call B), P_B(call A)
    double chernoff = 0;      // −min_s log Σ pA^(1−s) pB^s over the observation (nats)
    double total() const { return 0.5 * (a + b); }
  };
  // The optimal test's error probabilities from the planes listed, each recorded in `frames` frames.
  Errors errorProbability(const std::vector<int>& planes, double frames) const;
  // The normal approximation of the same (mean and variance of Λ under each hypothesis).
  double gaussianErrorProbability(const std::vector<int>& planes, double frames) const;
  // The same test (Λ of A's and B's expectations) on data whose expected photons are `data` instead:
  // P(Λ < 0) (fromA) or P(Λ > 0) (from B).
  double wrongCall(const std::vector<Image>& data, bool fromA, const std::vector<int>& planes, double frames) const;
  // Λ of recorded images (the camera's output), over the planes listed (the first call tabulates each active pixel's
  // log-ratio over the bins; thread-safe).
  double logLikelihoodRatio(const std::vector<Image>& recorded, const std::vector<int>& planes) const;

 private:
  struct Pixel {
    int plane;
    size_t index;
  };
  // frames × Σ over the listed planes' active pixels of the pixel's CGF of sign·Λ at u (data: expected photons of
  // the data, null for A's own; dataPmf: their log pmfs per active pixel, when precomputed).
  Cgf total(double u, const std::vector<Image>* data, const std::vector<PixelPmf>* dataPmf, double sign,
            const std::vector<char>& planeOn, double frames) const;
  // A pixel's CGF of sign·Λ at u under the data (logQ: their log pmf, when precomputed; neither: A's own).
  Cgf pixelCgf(size_t k, double u, const std::vector<Image>* data, const PixelPmf* logQ, double sign) const;
  // Solves K'(u) = 0 for sign·Λ under data; returns û and fills the CGF there.
  double saddle(const std::vector<Image>* data, double sign, const std::vector<char>& planeOn, double frames,
                Cgf& at) const;
  std::vector<char> planeMask(const std::vector<int>& planes) const;

  CameraLikelihood& camera_;
  std::vector<Image> a_, b_, mapAB_;
  std::vector<double> klAB_, klBA_;
  std::vector<Pixel> active_;
  int threads_;
  // Lattice cameras: per active pixel, log pA − log pB over the union of the supports (NaN where either pmf was cut)
  // and the log of A's pmf; built on first use when under kTableEntries entries, else each pass recomputes them.
  struct Table {
    std::once_flag once;
    bool cached = false;
    std::vector<PixelPmf> ratio, pa;
  };
  void pixelTable(size_t k, PixelPmf& ratio, PixelPmf& pa) const;
  const Table& table() const;
  std::unique_ptr<Table> table_ = std::make_unique<Table>();
};

}  // namespace fluorosim
