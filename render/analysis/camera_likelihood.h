#pragma once
// The exact distribution of what a camera records in one pixel, given the pixel's expected photons λ
// (docs/planning.md, "The camera's likelihood"): the camera model of docs/camera.md, stage by stage,
// turned from a sampler into a probability mass function over the values it can record.
//
// - Ideal cameras (no read noise, no EM register, no ADC that merges counts) record the photoelectron
//   count n ~ Poisson(qe·λ) itself: closed forms (poisson() is true; bin = n).
// - Every other physical camera records a value on a lattice of bins: the ADU of its ADC (grouped by
//   `group` ADU when an EM register spreads one electron over many ADU), or, without an ADC, bins of
//   a quarter (half with EM) of the Gaussian read-noise sigma. Its pmf is the Poisson mixture
//   Σ_n Poisson(n; qe·λ)·T_n of the output distributions T_n of n photoelectrons (the EM register's
//   Gamma(n, gain), read noise, the Gaussian stage, conversion, ADC rounding and clipping), exact up to
//   exactElectrons() expected photoelectrons; above that, where the counts are high, the binned Gaussian
//   of the same mean and variance (its measured gap is in docs/planning.md).
// - The paper's Gaussian camera records the deterministic conversion of λ plus Gaussian noise.
// Camera `none` is analysed as an ideal Poisson camera, and a physical camera with units `photons`
// in electrons (as the SNR readouts do); note() says so.
#include <cstdint>
#include <string>
#include <vector>

#include "render/camera/camera.h"

namespace fluorosim {

// The camera's mean record of expected photons λ in its output units (docs/camera.md: qe·λ·em_gain electrons,
// then / gain + offset for ADU, plus the Gaussian stage's mean; λ itself for units photons). Negative λ as 0.
double cameraMeanRecord(const CameraSpec& camera, double lambda);

// P(bin = first + k) = p[k]; bins outside carry less than 1e-17 each.
struct PixelPmf {
  long long first = 0;
  std::vector<double> p;
};

class CameraLikelihood {
 public:
  // Throws Error for a camera that records no noise (model gaussian with gaussian_sigma 0).
  explicit CameraLikelihood(const CameraSpec& camera);

  // True when the record is the photoelectron count (closed forms: mu()).
  bool poisson() const { return poisson_; }
  // True for the paper's Gaussian camera without an ADC: a continuous record of mean gaussianMean(λ) and sd
  // sigma() (closed forms; bin() is not used).
  bool continuousGaussian() const { return gaussianModel_ && !adc_; }
  double gaussianMean(double lambda) const;
  double sigma() const { return sigma_; }
  // Expected photoelectrons of an expected-photon value (qe·λ, negative λ as 0, floored at 1e-10).
  double mu(double lambda) const;
  // Fills out with the distribution of the recorded bin. Thread-safe after prepare().
  void pmf(double lambda, PixelPmf& out) const;
  // Builds the tables for expected photons up to maxLambda (call before pmf from several threads).
  void prepare(double maxLambda);
  // The bin of a recorded value (the camera's output in its units).
  long long bin(double recorded) const;
  // log P(bin | λ): one bin of pmf() (in its far tails too, where pmf() drops bins under 1e-17; floored at 1e-300).
  double logProbability(double lambda, long long bin) const;
  // Fisher information of the record about λ (per photon²).
  double fisher(double lambda) const;
  // An upper bound on KL(A‖B) + KL(B‖A) of the record: that of the photoelectron counts (no camera stage adds
  // information), or of the continuous Gaussian for the paper's camera.
  double klBound(double lambdaA, double lambdaB) const;

  // How the camera is analysed ("ideal Poisson camera (scene camera none)", ...), and the ADU per bin.
  const std::string& note() const { return note_; }
  int group() const { return group_; }
  // Expected photoelectrons above which the moment-matched Gaussian replaces the exact mixture.
  double exactElectrons() const { return exactElectrons_; }
  // The spec as analysed (model none as ideal, units photons as electrons).
  const CameraSpec& spec() const { return spec_; }

 private:
  struct Row {
    long long first = 0;
    std::vector<double> p;
  };
  void binnedGaussian(double mean, double sd, PixelPmf& out) const;
  void buildRow(long long n, Row& row) const;
  double lo(long long j) const;  // lower edge of bin j in output units (-inf at the bottom of an ADC)
  double hi(long long j) const;
  long long clampBin(long long j) const;

  CameraSpec spec_;
  std::string note_;
  bool poisson_ = false, gaussianModel_ = false, adc_ = false, em_ = false;
  double a_ = 1, c_ = 0, sigma_ = 0, width_ = 1, base_ = 0;  // y = a·e + c + sigma·Z; bins base + j·width
  long long jmin_ = 0, jmax_ = 0;
  int group_ = 1;
  double exactElectrons_ = 0;
  std::vector<Row> rows_;  // T_n, n = 0 .. rows_.size() − 1
};

}  // namespace fluorosim
