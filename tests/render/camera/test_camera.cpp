// The camera model (docs/camera.md): every stage's mean and variance against the
// analytic values, determinism, and the SNR readouts.
//
// Statistical checks use fixed seeds. Each compares an estimate with its analytic
// value at 5 standard errors (two-sided false-failure rate 5.7e-7 per check under
// the normal approximation of the estimator), so over the ~150 checks here a
// correct implementation fails for a new seed with probability < 1e-4.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "render/base/error.h"
#include "render/camera/camera.h"
#include "render/camera/camera_kernel.h"

using namespace fluorosim;

namespace {

constexpr double kZ = 5.0;  // standard errors allowed

struct Moments {
  double n = 0, mean = 0, var = 0, m4 = 0;
};

Moments moments(const std::vector<float>& x) {
  Moments m;
  m.n = static_cast<double>(x.size());
  for (float v : x) m.mean += v;
  m.mean /= m.n;
  for (float v : x) {
    double d = v - m.mean, d2 = d * d;
    m.var += d2;
    m.m4 += d2 * d2;
  }
  m.var /= m.n - 1;
  m.m4 /= m.n;
  return m;
}

// The mean against mu, with the analytic variance sigma2 giving the standard error.
bool meanMatches(const Moments& m, double mu, double sigma2) {
  return std::fabs(m.mean - mu) <= kZ * std::sqrt(sigma2 / m.n) + 1e-12 * std::fabs(mu);
}

// The sample variance against sigma2; its standard error from the sample's fourth moment.
bool varianceMatches(const Moments& m, double sigma2) {
  double se = std::sqrt(std::max(m.m4 - m.var * m.var, 0.0) / m.n);
  return std::fabs(m.var - sigma2) <= kZ * se + 1e-9 * sigma2;
}

// A constant expected image of n pixels put through the camera.
std::vector<float> sampleCamera(const CameraSpec& c, double expected, size_t n = 1 << 17, uint64_t seed = 12345) {
  Image img(ImageGeometry::centred(512, static_cast<int>(n / 512), 0.1));
  std::fill(img.pixels.begin(), img.pixels.end(), static_cast<float>(expected));
  applyCamera(img, c, seed);
  return img.pixels;
}

CameraSpec preset(const std::string& model) {
  CameraSpec c;
  applyCameraPreset(c, parseCameraModel(model));
  return c;
}

CameraSpec parseCamera(const std::string& text) {
  static Json j;  // JsonNode keeps a pointer
  j = Json::parse(text);
  return parseCameraSpec(JsonNode(j, "scene.json", "camera"));
}

std::string parseError(const std::string& text) {
  try {
    parseCamera(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool allIntegers(const std::vector<float>& x) {
  return std::all_of(x.begin(), x.end(), [](float v) { return v == std::floor(v); });
}

}  // namespace

TEST_CASE("Shot noise: Poisson mean equals variance equals qe times photons", "[camera]") {
  CameraSpec c = preset("ideal");
  for (double lambda : {0.05, 0.7, 3.0, 11.9, 12.1, 40.0, 1000.0, 1.0e6}) {
    INFO("mean photons " << lambda);
    auto x = sampleCamera(c, lambda);
    Moments m = moments(x);
    CHECK(meanMatches(m, lambda, lambda));
    CHECK(varianceMatches(m, lambda));
    CHECK(allIntegers(x));
    CHECK(*std::min_element(x.begin(), x.end()) >= 0);
  }
  // Thinning by the quantum efficiency keeps it Poisson: mean = variance = qe·λ.
  c.qe = 0.4;
  for (double lambda : {2.0, 30.0, 500.0}) {
    INFO("qe 0.4, mean photons " << lambda);
    Moments m = moments(sampleCamera(c, lambda));
    CHECK(meanMatches(m, 0.4 * lambda, 0.4 * lambda));
    CHECK(varianceMatches(m, 0.4 * lambda));
  }
  // photons_per_fluorophore scales the image, background_photons adds per pixel.
  c.qe = 1;
  c.photonsPerFluorophore = 200;
  c.backgroundPhotons = 7;
  Moments m = moments(sampleCamera(c, 0.25));
  CHECK(meanMatches(m, 57, 57));
  CHECK(varianceMatches(m, 57));
}

TEST_CASE("Shot noise follows the Poisson distribution (chi-square)", "[camera]") {
  // Both samplers (inversion below 12, PTRS above) against the pmf from std::lgamma.
  CameraSpec c = preset("ideal");
  for (double lambda : {0.9, 4.0, 11.0, 13.0, 25.0, 300.0}) {
    INFO("mean " << lambda);
    auto x = sampleCamera(c, lambda);
    const int kMax = static_cast<int>(lambda + 12 * std::sqrt(lambda) + 20);
    std::vector<double> counts(kMax + 1, 0);
    for (float v : x) counts[std::min(static_cast<int>(v), kMax)] += 1;
    // Bins merged left to right until each expects >= 20 counts; k = kMax holds the tail.
    const double n = static_cast<double>(x.size());
    std::vector<double> obs, expect;
    double o = 0, e = 0, below = 0;
    for (int k = 0; k <= kMax; ++k) {
      double pk = k < kMax ? std::exp(-lambda + k * std::log(lambda) - std::lgamma(k + 1.0)) : 1 - below;
      below += pk;
      o += counts[k];
      e += n * pk;
      if (e >= 20) {
        obs.push_back(o);
        expect.push_back(e);
        o = e = 0;
      }
    }
    obs.back() += o;
    expect.back() += e;
    double chi2 = 0;
    for (size_t b = 0; b < obs.size(); ++b) chi2 += (obs[b] - expect[b]) * (obs[b] - expect[b]) / expect[b];
    const int df = static_cast<int>(obs.size()) - 1;
    REQUIRE(df >= 2);
    // Wilson-Hilferty upper quantile at p = 1e-6 (z = 4.75): the false-failure rate.
    const double a = 2.0 / (9.0 * df), crit = df * std::pow(1 - a + 4.75 * std::sqrt(a), 3);
    INFO("chi2 " << chi2 << " df " << df << " critical " << crit);
    CHECK(chi2 < crit);
  }
}

TEST_CASE("EM gain: Gamma stage with excess noise factor 2", "[camera]") {
  // n electrons in give Gamma(n, gain) out: mean g·qe·λ, variance 2·g²·qe·λ.
  CameraSpec c = preset("emccd");
  c.readNoiseE = 0;
  c.units = CameraUnits::Electrons;
  for (double gain : {30.0, 300.0, 1000.0})
    for (double lambda : {0.5, 5.0, 60.0}) {
      c.emGain = gain;
      INFO("gain " << gain << ", photons " << lambda);
      const double pe = c.qe * lambda;
      Moments m = moments(sampleCamera(c, lambda));
      CHECK(meanMatches(m, gain * pe, 2 * gain * gain * pe));
      CHECK(varianceMatches(m, 2 * gain * gain * pe));
      const double excess = m.var / (gain * gain * pe);
      CHECK(excess == Approx(2).epsilon(0.03));
    }
  // The Gamma sampler itself: mean = variance = shape at scale 1.
  for (double shape : {1.0, 2.0, 7.0, 150.0}) {
    INFO("shape " << shape);
    CameraKernelParams p;
    std::vector<float> x(1 << 16);
    for (size_t i = 0; i < x.size(); ++i) {
      CameraPixelStream s(p, static_cast<uint32_t>(i), kCameraPurposeEm);
      x[i] = static_cast<float>(cameraGamma(shape, s));
    }
    Moments m = moments(x);
    CHECK(meanMatches(m, shape, shape));
    CHECK(varianceMatches(m, shape));
  }
}

TEST_CASE("Read noise adds Gaussian variance in electrons", "[camera]") {
  for (const char* model : {"scmos", "ccd", "emccd"}) {
    CameraSpec c = preset(model);
    c.units = CameraUnits::Electrons;
    INFO(model << " read noise " << c.readNoiseE);
    const double r2 = c.readNoiseE * c.readNoiseE;
    Moments dark = moments(sampleCamera(c, 0));
    CHECK(meanMatches(dark, 0, r2));
    CHECK(varianceMatches(dark, r2));
    CHECK(dark.m4 / (dark.var * dark.var) == Approx(3).epsilon(0.05));  // Gaussian kurtosis
  }
  // With light: Poisson plus read noise, variances add.
  CameraSpec c = preset("ccd");
  c.units = CameraUnits::Electrons;
  const double pe = c.qe * 80;
  Moments m = moments(sampleCamera(c, 80));
  CHECK(meanMatches(m, pe, pe + 36));
  CHECK(varianceMatches(m, pe + 36));
}

TEST_CASE("A zero-photon image gives offset plus read noise only", "[camera]") {
  for (const char* model : {"scmos", "emccd", "ccd"}) {
    CameraSpec c = preset(model);
    INFO(model);
    const double s = c.readNoiseE / c.gainEPerAdu;  // read noise in ADU
    // Through the ADC: integers, mean = offset, variance = s² + 1/12 (Sheppard).
    auto x = sampleCamera(c, 0);
    CHECK(allIntegers(x));
    Moments m = moments(x);
    CHECK(meanMatches(m, c.offsetAdu, s * s + 1.0 / 12));
    CHECK(varianceMatches(m, s * s + 1.0 / 12));
    // Without the ADC: exactly offset + Gaussian(read noise).
    c.bits = 0;
    m = moments(sampleCamera(c, 0));
    CHECK(meanMatches(m, c.offsetAdu, s * s));
    CHECK(varianceMatches(m, s * s));
  }
  // And with no read noise it is the offset exactly.
  CameraSpec c = preset("scmos");
  c.readNoiseE = 0;
  auto x = sampleCamera(c, 0, 4096);
  CHECK(std::all_of(x.begin(), x.end(), [](float v) { return v == 100.0f; }));
}

TEST_CASE("Quantisation rounds and clips at the bit depth", "[camera]") {
  // Noise-free conversion: x → min(2^bits − 1, max(0, round(x))).
  CameraSpec c = preset("none");
  c.units = CameraUnits::Adu;
  c.bits = 4;
  Image img(ImageGeometry::centred(64, 1, 0.1));
  for (int i = 0; i < 64; ++i) img.pixels[i] = static_cast<float>(-4.3 + 0.37 * i);
  Image in = img;
  applyCamera(img, c, 1);
  for (int i = 0; i < 64; ++i) {
    double want = std::min(15.0, std::max(0.0, std::floor(in.pixels[i] + 0.5)));
    CHECK(img.pixels[i] == want);
  }
  // A saturating signal sits at 2^bits − 1; a negative offset clips at 0.
  CameraSpec s = preset("scmos");
  s.bits = 8;
  auto x = sampleCamera(s, 1.0e5, 4096);
  CHECK(std::all_of(x.begin(), x.end(), [](float v) { return v == 255.0f; }));
  s.offsetAdu = -50;
  x = sampleCamera(s, 0, 4096);
  CHECK(std::all_of(x.begin(), x.end(), [](float v) { return v == 0.0f; }));
  // With noise: the ADC output is the rounded, clipped analogue output of the same draws.
  for (int bits : {10, 12, 16}) {
    CameraSpec q = preset("ccd");
    q.bits = bits;
    q.backgroundPhotons = 5;
    CameraSpec analogue = q;
    analogue.bits = 0;
    const double top = std::ldexp(1.0, bits) - 1;
    Image a(ImageGeometry::centred(128, 64, 0.1)), b(a.geometry);
    for (size_t i = 0; i < a.pixels.size(); ++i) a.pixels[i] = b.pixels[i] = static_cast<float>(i % 9000 * 5.0);
    applyCamera(a, q, 99);
    applyCamera(b, analogue, 99);
    size_t clipped = 0, wrong = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
      double want = std::min(top, std::max(0.0, std::floor(static_cast<double>(b.pixels[i]) + 0.5)));
      // b went through float once, so a tie (within 1e-3 of .5) may round either way.
      const bool tie = std::fabs(b.pixels[i] - std::floor(b.pixels[i]) - 0.5) < 1e-3;
      if (std::fabs(a.pixels[i] - want) > (tie ? 1 : 0)) ++wrong;
      clipped += a.pixels[i] == top;
    }
    INFO("bits " << bits << " clipped " << clipped);
    CHECK(wrong == 0);
    CHECK((bits < 16) == (clipped > 0));
  }
}

TEST_CASE("The paper's Gaussian noise: mean and sigma in the image's units", "[camera]") {
  CameraSpec c = preset("gaussian");
  c.gaussianSigma = 3;
  c.gaussianMean = 10;
  Moments m = moments(sampleCamera(c, 5));
  CHECK(meanMatches(m, 15, 9));
  CHECK(varianceMatches(m, 9));
  // The draw is the original implementation's: Box-Muller on words 0 and 1 of
  // philox(pixel, frame, "CAM1", 0).
  c.frame = 3;
  Image img(ImageGeometry::centred(8, 8, 0.1));
  applyCamera(img, c, 77);
  for (uint32_t p : {0u, 17u, 63u}) {
    Philox4 r = philox4x32(p, 3, 0x43414D31u, 0, 77, 0);
    double n = std::sqrt(-2.0 * std::log(uniformOpen(r.v[0]))) * std::cos(6.283185307179586 * uniformOpen(r.v[1]));
    CHECK(img.pixels[p] == static_cast<float>(10 + 3 * n));
  }
  // None leaves the image untouched.
  Image same(ImageGeometry::centred(16, 16, 0.1));
  for (size_t i = 0; i < same.pixels.size(); ++i) same.pixels[i] = 0.01f * i;
  Image before = same;
  applyCamera(same, CameraSpec{}, 5);
  CHECK(same.pixels == before.pixels);
}

TEST_CASE("Units photons give the noise-free expectation", "[camera]") {
  CameraSpec c = preset("emccd");
  c.units = CameraUnits::Photons;
  c.photonsPerFluorophore = 200;
  c.backgroundPhotons = 10;
  auto x = sampleCamera(c, 0.3, 4096);
  CHECK(std::all_of(x.begin(), x.end(), [](float v) { return v == 70.0f; }));
}

TEST_CASE("Noise does not depend on thread count or tiling", "[camera]") {
  Image base(ImageGeometry::centred(97, 61, 0.1));
  for (size_t i = 0; i < base.pixels.size(); ++i) base.pixels[i] = static_cast<float>((i * 37 % 101) * 0.4);
  for (const char* model : {"gaussian", "ideal", "scmos", "emccd", "ccd"}) {
    INFO(model);
    CameraSpec c = preset(model);
    c.gaussianSigma = 1.5;
    c.backgroundPhotons = 3;
    Image one = base;
    applyCamera(one, c, 2024, 1);
    for (int threads : {2, 3, 7}) {
      Image t = base;
      applyCamera(t, c, 2024, threads);
      CHECK(std::memcmp(t.pixels.data(), one.pixels.data(), t.pixels.size() * sizeof(float)) == 0);
    }
    // 16×16 tiles, last first.
    Image tiled = base;
    for (int y0 = 48; y0 >= 0; y0 -= 16)
      for (int x0 = 96; x0 >= 0; x0 -= 16)
        applyCameraRect(tiled, c, 2024, x0, y0, std::min(16, 97 - x0), std::min(16, 61 - y0));
    CHECK(std::memcmp(tiled.pixels.data(), one.pixels.data(), tiled.pixels.size() * sizeof(float)) == 0);
    // One pixel through the kernel directly.
    const CameraKernelParams p = cameraKernelParams(c, 2024);
    CHECK(static_cast<float>(cameraPixel(base.pixels[1234], p, 1234)) == one.pixels[1234]);
  }
  CHECK_THROWS_AS(applyCameraRect(base, CameraSpec{}, 1, 90, 0, 10, 1), Error);
}

TEST_CASE("The same key repeats the draw and frame and seed change it", "[camera]") {
  CameraSpec c = preset("scmos");
  c.backgroundPhotons = 100;
  c.bits = 0;  // keep the analogue values, so coincidences are impossible
  const size_t n = 1 << 14;
  auto a = sampleCamera(c, 0, n, 5);
  CHECK(sampleCamera(c, 0, n, 5) == a);
  CameraSpec next = c;
  next.frame = 1;
  auto b = sampleCamera(next, 0, n, 5);
  auto s = sampleCamera(c, 0, n, 6);
  size_t sameFrame = 0, sameSeed = 0;
  for (size_t i = 0; i < n; ++i) {
    sameFrame += a[i] == b[i];
    sameSeed += a[i] == s[i];
  }
  CHECK(sameFrame < n / 100);
  CHECK(sameSeed < n / 100);
  // Consecutive frames are uncorrelated: |r| < 5/sqrt(n).
  Moments ma = moments(a), mb = moments(b);
  double cov = 0;
  for (size_t i = 0; i < n; ++i) cov += (a[i] - ma.mean) * (b[i] - mb.mean);
  cov /= n - 1;
  CHECK(std::fabs(cov / std::sqrt(ma.var * mb.var)) < kZ / std::sqrt(static_cast<double>(n)));
}

TEST_CASE("Without fluorophores, background_photons gives a pure noise field", "[camera]") {
  CameraSpec c = parseCamera(R"({"model": "scmos", "background_photons": 20})");
  const double pe = 20 * 0.82, g = 0.46;
  auto x = sampleCamera(c, 0);
  Moments m = moments(x);
  CHECK(allIntegers(x));
  CHECK(meanMatches(m, pe / g + 100, (pe + 1.6 * 1.6) / (g * g)));
  CHECK(varianceMatches(m, (pe + 1.6 * 1.6) / (g * g) + 1.0 / 12));
}

TEST_CASE("Scene camera: preset first, explicit keys override, errors name the key", "[camera]") {
  CameraSpec d = parseCamera("{}");
  CHECK(d.model == CameraModel::None);
  CHECK(d.units == CameraUnits::Photons);
  CHECK(d.photonsPerFluorophore == 1);
  CameraSpec e = parseCamera(R"({"model": "emccd", "em_gain": 50, "units": "electrons", "frame": 9,
                                 "photons_per_fluorophore": 300, "gaussian_sigma": 2, "gaussian_mean": -1})");
  CHECK(e.model == CameraModel::Emccd);
  CHECK(e.qe == 0.95);
  CHECK(e.readNoiseE == 40);
  CHECK(e.emGain == 50);
  CHECK(e.units == CameraUnits::Electrons);
  CHECK(e.bits == 16);
  CHECK(e.frame == 9);
  CHECK(e.photonsPerFluorophore == 300);
  CHECK(e.gaussianSigma == 2);
  CHECK(e.gaussianMean == -1);
  CameraSpec s = parseCamera(R"({"model": "scmos", "qe": 0.7, "read_noise_e": 1.0, "gain_e_per_adu": 0.25,
                                 "offset_adu": 400, "bits": 12, "background_photons": 3})");
  CHECK(s.qe == 0.7);
  CHECK(s.readNoiseE == 1.0);
  CHECK(s.gainEPerAdu == 0.25);
  CHECK(s.offsetAdu == 400);
  CHECK(s.bits == 12);
  CHECK(s.units == CameraUnits::Adu);
  CHECK(s.backgroundPhotons == 3);
  CHECK_NOTHROW(validateCameraSpec(s, "camera"));

  CHECK(parseError(R"({"model": "sCMOS"})").find("camera.model") != std::string::npos);
  CHECK(parseError(R"({"qe": 1.5})").find("camera.qe") != std::string::npos);
  CHECK(parseError(R"({"em_gain": 0.5})").find("camera.em_gain") != std::string::npos);
  CHECK(parseError(R"({"bits": 40})").find("camera.bits") != std::string::npos);
  CHECK(parseError(R"({"units": "volts"})").find("camera.units") != std::string::npos);
  CHECK(parseError(R"({"gain_e_per_adu": 0})").find("camera.gain_e_per_adu") != std::string::npos);
  CHECK(parseError(R"({"background_photons": -1})").find("camera.background_photons") != std::string::npos);
  CHECK(parseError(R"({"read_noise": 2})").find("read_noise") != std::string::npos);
  CHECK(parseError(R"({"frame": -1})").find("camera.frame") != std::string::npos);
  CHECK(parseError(R"({"model": "ccd"})").empty());

  CameraSpec bad = s;
  bad.bits = 33;
  CHECK_THROWS_AS(validateCameraSpec(bad, "camera"), Error);
  CHECK_THROWS_WITH(parseCameraModel("film"),
                    "camera model 'film': expected none, gaussian, ideal, scmos, emccd or ccd");
  CHECK_THROWS_WITH(parseCameraUnits("volts"), "camera units 'volts': expected photons, electrons or adu");
  for (CameraModel m : allCameraModels()) CHECK(parseCameraModel(cameraModelName(m)) == m);
  for (CameraUnits u : allCameraUnits()) CHECK(parseCameraUnits(cameraUnitsName(u)) == u);
}

TEST_CASE("SNR readouts from the model", "[camera]") {
  // Ideal camera: SNR = S / sqrt(S + B) in photons.
  CameraSpec ideal = preset("ideal");
  ideal.photonsPerFluorophore = 100;
  ideal.backgroundPhotons = 20;
  CHECK(cameraSignalNoise(0.5, ideal).signal == Approx(50));
  CHECK(cameraSignalNoise(0.5, ideal).variance == Approx(70));
  // EMCCD: signal g·qe·S, variance 2·g²·qe·(S + B) + read², quantisation gain²/12.
  CameraSpec em = preset("emccd");
  em.photonsPerFluorophore = 100;
  em.backgroundPhotons = 20;
  PixelSignalNoise sn = cameraSignalNoise(0.5, em);
  CHECK(sn.signal == Approx(300 * 0.95 * 50));
  CHECK(sn.variance == Approx(2 * 300.0 * 300 * 0.95 * 70 + 1600 + 16.0 / 12));

  Image expected(ImageGeometry::centred(8, 4, 0.1));
  std::fill(expected.pixels.begin(), expected.pixels.end(), 0.5f);
  expected.pixels[0] = 0;
  Image snr = cameraSnrMap(expected, ideal);
  CHECK(snr.pixels[1] == Approx(50 / std::sqrt(70.0)).epsilon(1e-6));
  CHECK(snr.pixels[0] == 0);
  // A uniform region of k pixels: sqrt(k) times the pixel SNR; mask and rectangle agree.
  CHECK(cameraRegionSnr(expected, ideal, 2, 1, 3, 2) == Approx(std::sqrt(6.0) * 50 / std::sqrt(70.0)));
  std::vector<uint8_t> mask(expected.pixels.size(), 0);
  for (int j = 1; j < 3; ++j)
    for (int i = 2; i < 5; ++i) mask[j * 8 + i] = 1;
  CHECK(cameraRegionSnr(expected, ideal, mask) == Approx(cameraRegionSnr(expected, ideal, 2, 1, 3, 2)));
  CHECK_THROWS_AS(cameraRegionSnr(expected, ideal, 6, 0, 3, 1), Error);
  CHECK_THROWS_AS(cameraRegionSnr(expected, ideal, 0, 0, 0, 1), Error);
  CHECK_THROWS_AS(cameraRegionSnr(expected, ideal, std::vector<uint8_t>(expected.pixels.size(), 0)), Error);
  // No noise at all: infinite SNR where there is signal.
  CHECK(std::isinf(cameraSnrMap(expected, CameraSpec{}).pixels[1]));
  // The paper's Gaussian noise: S / sigma.
  CameraSpec gauss = preset("gaussian");
  gauss.gaussianSigma = 4;
  gauss.photonsPerFluorophore = 100;
  CHECK(cameraSnrMap(expected, gauss).pixels[1] == Approx(12.5));

  // Against the sampled camera: (mean with signal − mean without) / sd with signal.
  for (const char* model : {"scmos", "emccd", "ccd"}) {
    INFO(model);
    CameraSpec c = preset(model);
    c.photonsPerFluorophore = 40;
    c.backgroundPhotons = 10;
    auto on = sampleCamera(c, 1.0, 1 << 17, 1), off = sampleCamera(c, 0.0, 1 << 17, 2);
    Moments mon = moments(on), moff = moments(off);
    const double measured = (mon.mean - moff.mean) / std::sqrt(mon.var);
    PixelSignalNoise model1 = cameraSignalNoise(1.0, c);
    const double predicted = model1.signal / std::sqrt(model1.variance);
    // Standard error of the measured SNR (delta method): sqrt((var_on + var_off)/n / var_on + SNR² (kurt−1)/(4n)).
    const double n = mon.n, kurt = mon.m4 / (mon.var * mon.var);
    const double se = std::sqrt((mon.var + moff.var) / n / mon.var + predicted * predicted * (kurt - 1) / (4 * n));
    INFO("measured " << measured << " predicted " << predicted << " se " << se);
    CHECK(std::fabs(measured - predicted) < kZ * se);
  }
}

TEST_CASE("Log-factorial without lgamma is accurate", "[camera]") {
  for (double k : {0.0, 1.0, 2.0, 5.0, 9.0, 10.0, 11.0, 50.0, 1234.0, 1.0e6, 3.0e9}) {
    INFO(k);
    CHECK(cameraLogFactorial(k) == Approx(std::lgamma(k + 1)).epsilon(1e-10).margin(1e-12));
  }
}

TEST_CASE("SNR summary: the brightest pixel and a disc around it, from the model", "[camera]") {
  // Ideal camera: SNR = S / sqrt(S + B) per pixel; a region sums S and S + B.
  CameraSpec c;
  applyCameraPreset(c, CameraModel::Ideal);
  c.photonsPerFluorophore = 100;
  c.backgroundPhotons = 4;
  Image img(ImageGeometry::centred(32, 24, 0.1));
  img.pixels[10 * 32 + 20] = 2.0f;  // peak at (20, 10): S = 200
  img.pixels[10 * 32 + 21] = 1.0f;  // a neighbour (S = 100)
  img.pixels[12 * 32 + 20] = 0.5f;  // two rows below (S = 50), outside radius 1
  SnrSummary s = snrSummary(img, c, 1);
  CHECK(s.peakX == 20);
  CHECK(s.peakY == 10);
  CHECK(s.peakPixel == Approx(200.0 / std::sqrt(204.0)));
  CHECK(s.pixels == 5);  // the centre and its four neighbours
  CHECK(s.region == Approx(300.0 / std::sqrt(300.0 + 5 * 4.0)));
  CHECK(snrSummary(img, c, 2).pixels == 13);
  CHECK(snrSummary(img, c, 2).region == Approx(350.0 / std::sqrt(350.0 + 13 * 4.0)));
  // A disc at the border is clipped to the image.
  Image corner(ImageGeometry::centred(8, 8, 0.1));
  corner.pixels[0] = 1;
  CHECK(snrSummary(corner, c, 1).pixels == 3);
  CHECK(snrSummary(Image(ImageGeometry::centred(8, 8, 0.1)), c, 3).pixels == 0);

  CHECK(cameraDrawsNoise(c));
  CameraSpec none;
  CHECK_FALSE(cameraDrawsNoise(none));
  none.gaussianSigma = 1;
  CHECK(cameraDrawsNoise(none));
  c.units = CameraUnits::Photons;  // the noise-free expectation
  CHECK_FALSE(cameraDrawsNoise(c));
}
