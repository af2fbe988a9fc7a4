#pragma once
// The evidence one image (or a stack, or N frames of it) carries for hypothesis A against B
// (docs/planning.md): the two Kullback–Leibler divergences, per pixel and summed, and the error
// probability of the optimal test (the likelihood-ratio test, equal priors) from the distribution of
// the log-likelihood ratio Λ = Σ_pixels log pA(x)/pB(x) — a saddle-point (Lugannani–Rice) tail from
// its exact cumulant generating function, summed pixel by pixel over the camera's exact pmfs
// (render/analysis/camera_likelihood.h). The same test can be scored on data that come from other
// expected images (random samplings: the labelling noise).
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "render/analysis/camera_likelihood.h"
#include "render/base/image.h"

namespace fluorosim {

// A pmf q and the log-ratio ℓ = log pA − log pB on its bins (q = ℓ = 0 where ℓ is not known), with ℓ's range:
// what a pass over one pixel reads.
struct Tilt {
  std::vector<double> q, ell;
  double lmin = 0, lmax = -1;  // lmax < lmin: no bin
};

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
  // The same from images per unit photons_per_fluorophore (the engine's planes): expected photons
  // λ = perFluorophore·max(0, v) + background, re-set by setPhotons without re-reading every pixel.
  PairEvidence(CameraLikelihood& camera, std::vector<Image> unitA, std::vector<Image> unitB, double perFluorophore,
               double background, int threads = 0);
  // A new photon budget: λ = perFluorophore·max(0, v) + background (the pixels where A and B differ are found once).
  void setPhotons(double perFluorophore, double background);

  size_t planes() const { return unitA_.size(); }
  // KL(A‖B) and KL(B‖A) of one plane (nats), and the per-pixel map of KL(A‖B).
  double klAB(size_t plane) const { return klAB_[plane]; }
  double klBA(size_t plane) const { return klBA_[plane]; }
  Image klMapAB(size_t plane) const;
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
  // The same for data given per unit photons_per_fluorophore (λ = perFluorophore·max(0, v) + background).
  double wrongCall(const std::vector<Image>& unitData, double perFluorophore, double background, bool fromA,
                   const std::vector<int>& planes, double frames) const;
  // Λ of recorded images (the camera's output), over the planes listed (the first call tabulates each active pixel's
  // log-ratio over the bins; thread-safe).
  double logLikelihoodRatio(const std::vector<Image>& recorded, const std::vector<int>& planes) const;

 private:
  struct Pixel {
    int plane;
    size_t index;
  };
  // Expected photons of the data: scale·max(0, v) + offset of the images' pixels.
  struct Data {
    const std::vector<Image>* images;
    double scale, offset;
    double at(const Pixel& p) const;
  };
  // frames × Σ over the listed planes' active pixels of the pixel's CGF of sign·Λ at u (data: the data, null for
  // A's own; dataPmf: their pmfs per active pixel with the log-ratio on the same bins, when precomputed).
  Cgf total(double u, const Data* data, const std::vector<Tilt>* dataPmf, double sign,
            const std::vector<char>& planeOn, double frames) const;
  // A pixel's CGF of sign·Λ at u under the data (given: their pmf with the log-ratio, when precomputed; neither:
  // A's own).
  Cgf pixelCgf(size_t k, double u, const Data* data, const Tilt* given, double sign) const;
  // Solves K'(u) = 0 for sign·Λ under data by safeguarded Newton from guess; returns û and fills the CGF there.
  double saddle(const Data* data, double sign, const std::vector<char>& planeOn, double frames, Cgf& at,
                double guess) const;
  double wrongCall(const Data& data, bool fromA, const std::vector<int>& planes, double frames) const;
  std::vector<char> planeMask(const std::vector<int>& planes) const;

  CameraLikelihood& camera_;
  std::vector<Image> unitA_, unitB_;
  double scale_ = 1, offset_ = 0;
  bool photonsSet_ = false;
  std::vector<Pixel> candidates_;  // pixels where A's and B's images differ
  std::vector<Pixel> active_;
  std::vector<double> la_, lb_, kab_;      // per active pixel: expected photons of A and B, KL(A‖B)
  std::vector<double> mx_, my_, logRatio_;  // Poisson cameras: photoelectrons of A and B, log(mx/my)
  std::vector<double> klAB_, klBA_;
  int threads_;
  mutable double ownSaddle_ = -0.5;        // the last û under A's own data (a start for the next solve)
  mutable std::vector<Tilt> dataTilt_;      // wrongCall's data pmfs (buffers reused from call to call)
  // Lattice cameras: per active pixel, log pA − log pB over the union of the supports (NaN where either pmf was cut),
  // and A's pmf with that log-ratio on its bins; built on first use when under kTableEntries entries, else each pass
  // recomputes them.
  struct Table {
    std::mutex m;
    std::atomic<bool> built{false};  // set once the table is decided for the current photon budget
    bool cached = false;
    std::vector<PixelPmf> ratio;     // kept across budgets: their buffers are reused
    std::vector<Tilt> tiltA;
  };
  void pixelTable(size_t k, PixelPmf& ratio, PixelPmf& pa) const;
  const Table& table() const;
  std::unique_ptr<Table> table_ = std::make_unique<Table>();
};

}  // namespace fluorosim
