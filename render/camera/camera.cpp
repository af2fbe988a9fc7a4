#include "render/camera/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/base/error.h"
#include "render/engine/engine.h"
#include "render/scene/scene_schema.h"

namespace fluorosim {

namespace {

struct Preset {
  CameraModel model;
  const char* name;
  int physicalNoise;
  double qe, readNoiseE, emGain, gainEPerAdu, offsetAdu;
  int bits;
  CameraUnits units;
};

// Typical published values (docs/camera.md gives the sources), in the order of CameraModel.
constexpr Preset kPresets[] = {
    {CameraModel::None, "none", 0, 1.0, 0.0, 1.0, 1.0, 0.0, 0, CameraUnits::Photons},
    {CameraModel::Gaussian, "gaussian", 0, 1.0, 0.0, 1.0, 1.0, 0.0, 0, CameraUnits::Photons},
    {CameraModel::Ideal, "ideal", 1, 1.0, 0.0, 1.0, 1.0, 0.0, 0, CameraUnits::Electrons},
    // Hamamatsu ORCA-Flash4.0 V3 class sCMOS.
    {CameraModel::Scmos, "scmos", 1, 0.82, 1.6, 1.0, 0.46, 100.0, 16, CameraUnits::Adu},
    // Andor iXon Ultra 888/897 class EMCCD at 10 MHz (read noise at the output, before
    // division by the EM gain).
    {CameraModel::Emccd, "emccd", 1, 0.95, 40.0, 300.0, 4.0, 100.0, 16, CameraUnits::Adu},
    // Sony ICX285 interline CCD (e.g. ORCA-ER, CoolSNAP HQ2 class): 18000 e- full well
    // spread over 12 bits.
    {CameraModel::Ccd, "ccd", 1, 0.65, 6.0, 1.0, 4.5, 100.0, 12, CameraUnits::Adu},
};

constexpr bool presetsInEnumOrder() {
  int i = 0;
  for (const Preset& p : kPresets)
    if (static_cast<int>(p.model) != i++) return false;
  return true;
}
static_assert(presetsInEnumOrder(), "kPresets must list the camera models in the order of CameraModel");

const Preset& presetOf(CameraModel model) { return kPresets[static_cast<size_t>(model)]; }

int unitsCode(CameraUnits units) {
  switch (units) {
    case CameraUnits::Photons:
      return kCameraPhotons;
    case CameraUnits::Electrons:
      return kCameraElectrons;
    case CameraUnits::Adu:
      return kCameraAdu;
  }
  return kCameraPhotons;
}

}  // namespace

const char* cameraModelName(CameraModel m) { return presetOf(m).name; }

const char* cameraUnitsName(CameraUnits u) {
  switch (u) {
    case CameraUnits::Photons:
      return "photons";
    case CameraUnits::Electrons:
      return "electrons";
    case CameraUnits::Adu:
      return "adu";
  }
  return "?";
}

const std::vector<CameraModel>& allCameraModels() {
  static const std::vector<CameraModel> all{CameraModel::None,  CameraModel::Gaussian, CameraModel::Ideal,
                                            CameraModel::Scmos, CameraModel::Emccd,    CameraModel::Ccd};
  return all;
}

const std::vector<CameraUnits>& allCameraUnits() {
  static const std::vector<CameraUnits> all{CameraUnits::Photons, CameraUnits::Electrons, CameraUnits::Adu};
  return all;
}

CameraModel parseCameraModel(const std::string& name) {
  for (CameraModel m : allCameraModels())
    if (name == cameraModelName(m)) return m;
  throw Error("camera model '" + name + "': expected none, gaussian, ideal, scmos, emccd or ccd");
}

CameraUnits parseCameraUnits(const std::string& name) {
  for (CameraUnits u : allCameraUnits())
    if (name == cameraUnitsName(u)) return u;
  throw Error("camera units '" + name + "': expected photons, electrons or adu");
}

void applyCameraPreset(CameraSpec& c, CameraModel model) {
  const Preset& p = presetOf(model);
  c.model = p.model;
  c.qe = p.qe;
  c.readNoiseE = p.readNoiseE;
  c.emGain = p.emGain;
  c.gainEPerAdu = p.gainEPerAdu;
  c.offsetAdu = p.offsetAdu;
  c.bits = p.bits;
  c.units = p.units;
}

void validateCameraSpec(const CameraSpec& c, const std::string& where) {
  auto bad = [&](const std::string& what) { throw Error(where + ": " + what); };
  if (!(c.photonsPerFluorophore >= 0) || !std::isfinite(c.photonsPerFluorophore))
    bad("photons_per_fluorophore: expected a number >= 0");
  if (!(c.backgroundPhotons >= 0) || !std::isfinite(c.backgroundPhotons))
    bad("background_photons: expected a number >= 0");
  if (!(c.gaussianSigma >= 0) || !std::isfinite(c.gaussianSigma)) bad("gaussian_sigma: expected a number >= 0");
  if (!std::isfinite(c.gaussianMean)) bad("gaussian_mean: expected a finite number");
  if (!(c.qe >= 0 && c.qe <= 1)) bad("qe: expected a number from 0 to 1");
  if (!(c.readNoiseE >= 0) || !std::isfinite(c.readNoiseE)) bad("read_noise_e: expected a number >= 0");
  if (!(c.emGain >= 1) || !std::isfinite(c.emGain)) bad("em_gain: expected a number >= 1");
  if (!(c.gainEPerAdu > 0) || !std::isfinite(c.gainEPerAdu)) bad("gain_e_per_adu: expected a positive number");
  if (!std::isfinite(c.offsetAdu)) bad("offset_adu: expected a finite number");
  if (c.bits < 0 || c.bits > 32) bad("bits: expected an integer from 0 to 32");
}

CameraSpec parseCameraSpec(const JsonNode& node) {
  const SchemaObject& table = sceneSchemaObject("camera");
  requireObject(node, table);
  CameraSpec c;
  if (node.has("model")) applyCameraPreset(c, parseCameraModel(oneOf(node["model"], table.key("model").choices)));
  if (node.has("photons_per_fluorophore")) c.photonsPerFluorophore = node["photons_per_fluorophore"].nonNegative();
  if (node.has("background_photons")) c.backgroundPhotons = node["background_photons"].nonNegative();
  if (node.has("gaussian_sigma")) c.gaussianSigma = node["gaussian_sigma"].nonNegative();
  c.gaussianMean = node.number("gaussian_mean", c.gaussianMean);
  if (node.has("qe")) {
    c.qe = node["qe"].number();
    if (!table.key("qe").inRange(c.qe)) node["qe"].expected("a number from 0 to 1");
  }
  if (node.has("read_noise_e")) c.readNoiseE = node["read_noise_e"].nonNegative();
  if (node.has("em_gain")) {
    c.emGain = node["em_gain"].number();
    if (!table.key("em_gain").inRange(c.emGain)) node["em_gain"].expected("a number >= 1 (1: no EM register)");
  }
  if (node.has("gain_e_per_adu")) c.gainEPerAdu = node["gain_e_per_adu"].positive();
  c.offsetAdu = node.number("offset_adu", c.offsetAdu);
  if (node.has("bits")) {
    long long b = node["bits"].integer();
    if (!table.key("bits").inRange(static_cast<double>(b)))
      node["bits"].expected("an integer " + table.key("bits").integerRange() + " (0: no ADC)");
    c.bits = static_cast<int>(b);
  }
  if (node.has("units")) c.units = parseCameraUnits(oneOf(node["units"], table.key("units").choices));
  if (node.has("frame")) {
    long long f = node["frame"].integer();
    if (!table.key("frame").inRange(static_cast<double>(f)))
      node["frame"].expected("a frame number " + table.key("frame").integerRange());
    c.frame = static_cast<uint32_t>(f);
  }
  if (node.has("pixel_pitch_um")) {
    c.pixelPitchUm = node["pixel_pitch_um"].positive();
    if (!table.key("pixel_pitch_um").inRange(c.pixelPitchUm))
      node["pixel_pitch_um"].expected("a positive pixel pitch up to 1000 um");
  }
  return c;
}

CameraKernelParams cameraKernelParams(const CameraSpec& c, uint64_t seed) {
  CameraKernelParams p;
  p.photonsPerFluorophore = c.photonsPerFluorophore;
  p.backgroundPhotons = c.backgroundPhotons;
  p.physicalNoise = presetOf(c.model).physicalNoise;
  p.qe = c.qe;
  p.readNoiseE = c.readNoiseE;
  p.emGain = c.emGain;
  p.gainEPerAdu = c.gainEPerAdu;
  p.offsetAdu = c.offsetAdu;
  p.bits = c.bits;
  p.units = unitsCode(c.units);
  p.gaussianSigma = c.gaussianSigma;
  p.gaussianMean = c.gaussianMean;
  p.key0 = static_cast<uint32_t>(seed);
  p.key1 = static_cast<uint32_t>(seed >> 32);
  p.frame = c.frame;
  return p;
}

void applyCamera(Image& image, const CameraSpec& camera, uint64_t seed, int threads) {
  applyCamera(image, cameraKernelParams(camera, seed), threads);
}

void applyCamera(Image& image, const CameraKernelParams& p, int threads) {
  float* px = image.pixels.data();
  parallelFor(resolveThreads(threads), image.pixels.size(), [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) px[i] = static_cast<float>(cameraPixel(px[i], p, static_cast<uint32_t>(i)));
  });
}

void applyCameraRect(Image& image, const CameraSpec& camera, uint64_t seed, int x0, int y0, int w, int h) {
  const int width = image.geometry.width, height = image.geometry.height;
  if (x0 < 0 || y0 < 0 || w < 0 || h < 0 || x0 + w > width || y0 + h > height)
    throw Error("camera: rectangle outside the image");
  const CameraKernelParams p = cameraKernelParams(camera, seed);
  for (int j = y0; j < y0 + h; ++j)
    for (int i = x0; i < x0 + w; ++i) {
      const size_t idx = static_cast<size_t>(j) * width + i;
      image.pixels[idx] = static_cast<float>(cameraPixel(image.pixels[idx], p, static_cast<uint32_t>(idx)));
    }
}

PixelSignalNoise cameraSignalNoise(double expected, const CameraSpec& c) {
  const double signalPhotons = std::max(0.0, c.photonsPerFluorophore * expected);
  const double photons = signalPhotons + c.backgroundPhotons;
  const double gain = c.emGain;
  PixelSignalNoise r;
  r.signal = gain * c.qe * signalPhotons;
  if (presetOf(c.model).physicalNoise) {
    const double excess = gain > 1 ? 2.0 : 1.0;  // F² of the Gamma gain stage
    r.variance = excess * gain * gain * c.qe * photons + c.readNoiseE * c.readNoiseE;
  }
  // Electrons per output unit, for the Gaussian stage and quantisation.
  const double ePerUnit = c.units == CameraUnits::Adu         ? c.gainEPerAdu
                          : c.units == CameraUnits::Electrons ? 1.0
                                                              : gain * c.qe;
  r.variance += (c.gaussianSigma * ePerUnit) * (c.gaussianSigma * ePerUnit);
  if (c.units == CameraUnits::Adu && c.bits > 0) r.variance += c.gainEPerAdu * c.gainEPerAdu / 12.0;
  return r;
}

namespace {
double snrOf(double signal, double variance) {
  if (!(signal > 0)) return 0;
  if (!(variance > 0)) return std::numeric_limits<double>::infinity();
  return signal / std::sqrt(variance);
}
}  // namespace

Image cameraSnrMap(const Image& expected, const CameraSpec& camera) {
  Image out(expected.geometry);
  for (size_t i = 0; i < expected.pixels.size(); ++i) {
    PixelSignalNoise sn = cameraSignalNoise(expected.pixels[i], camera);
    out.pixels[i] = static_cast<float>(snrOf(sn.signal, sn.variance));
  }
  return out;
}

double cameraRegionSnr(const Image& expected, const CameraSpec& camera, int x0, int y0, int w, int h) {
  const int width = expected.geometry.width, height = expected.geometry.height;
  if (w <= 0 || h <= 0 || x0 < 0 || y0 < 0 || x0 + w > width || y0 + h > height)
    throw Error("camera SNR: region " + std::to_string(w) + "x" + std::to_string(h) + " at (" + std::to_string(x0) +
                ", " + std::to_string(y0) + ") is empty or outside the " + std::to_string(width) + "x" +
                std::to_string(height) + " image");
  double s = 0, v = 0;
  for (int j = y0; j < y0 + h; ++j)
    for (int i = x0; i < x0 + w; ++i) {
      PixelSignalNoise sn = cameraSignalNoise(expected.at(i, j), camera);
      s += sn.signal;
      v += sn.variance;
    }
  return snrOf(s, v);
}

double cameraRegionSnr(const Image& expected, const CameraSpec& camera, const std::vector<uint8_t>& mask) {
  if (mask.size() != expected.pixels.size())
    throw Error("camera SNR: mask has " + std::to_string(mask.size()) + " pixels, the image " +
                std::to_string(expected.pixels.size()));
  double s = 0, v = 0;
  size_t n = 0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) {
      PixelSignalNoise sn = cameraSignalNoise(expected.pixels[i], camera);
      s += sn.signal;
      v += sn.variance;
      ++n;
    }
  if (n == 0) throw Error("camera SNR: the region mask selects no pixel");
  return snrOf(s, v);
}

bool cameraDrawsNoise(const CameraSpec& c) {
  return (presetOf(c.model).physicalNoise && c.units != CameraUnits::Photons) || c.gaussianSigma > 0;
}

SnrSummary snrSummary(const Image& expected, const CameraSpec& camera, int radiusPx) {
  SnrSummary out;
  const int w = expected.geometry.width, h = expected.geometry.height;
  size_t best = expected.pixels.size();
  for (size_t i = 0; i < expected.pixels.size(); ++i)
    if (expected.pixels[i] > 0 && (best == expected.pixels.size() || expected.pixels[i] > expected.pixels[best]))
      best = i;
  if (best == expected.pixels.size()) return out;
  out.peakX = static_cast<int>(best % w);
  out.peakY = static_cast<int>(best / w);
  PixelSignalNoise sn = cameraSignalNoise(expected.pixels[best], camera);
  out.peakPixel = snrOf(sn.signal, sn.variance);
  std::vector<uint8_t> mask(expected.pixels.size(), 0);
  const int r = std::max(radiusPx, 0);
  for (int j = std::max(0, out.peakY - r); j <= std::min(h - 1, out.peakY + r); ++j)
    for (int i = std::max(0, out.peakX - r); i <= std::min(w - 1, out.peakX + r); ++i)
      if ((i - out.peakX) * (i - out.peakX) + (j - out.peakY) * (j - out.peakY) <= r * r) {
        mask[static_cast<size_t>(j) * w + i] = 1;
        ++out.pixels;
      }
  out.region = cameraRegionSnr(expected, camera, mask);
  return out;
}

}  // namespace fluorosim
