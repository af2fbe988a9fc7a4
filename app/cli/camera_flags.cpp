// Camera flags of fluorosim-cli (render verb): the scene's "camera" keys with dashes.
// --camera MODEL applies the model's preset first (replacing the scene's preset keys);
// every other flag then overrides one key.
#include "app/cli/args.h"
#include "render/base/error.h"

namespace fluorosim {

const std::vector<std::string>& cameraFlagNames() {
  static const std::vector<std::string> names{
      "--camera", "--photons-per-fluorophore", "--background-photons", "--gaussian-sigma", "--gaussian-mean",
      "--qe",     "--read-noise-e",            "--em-gain",            "--gain-e-per-adu", "--offset-adu",
      "--bits",   "--units",                   "--frame"};
  return names;
}

namespace {
double nonNegativeFlag(const Args& a, const char* flag) {
  double v = toNumber(flag, a.get(flag));
  if (v < 0) throw UsageError(std::string(flag) + ": must be >= 0");
  return v;
}
}  // namespace

void applyCameraFlags(const Args& a, CameraSpec& c) {
  if (a.has("--camera")) {
    try {
      applyCameraPreset(c, parseCameraModel(a.get("--camera")));
    } catch (const Error&) {
      throw UsageError("--camera: expected none, gaussian, ideal, scmos, emccd or ccd");
    }
  }
  if (a.has("--photons-per-fluorophore")) c.photonsPerFluorophore = nonNegativeFlag(a, "--photons-per-fluorophore");
  if (a.has("--background-photons")) c.backgroundPhotons = nonNegativeFlag(a, "--background-photons");
  if (a.has("--gaussian-sigma")) c.gaussianSigma = nonNegativeFlag(a, "--gaussian-sigma");
  if (a.has("--gaussian-mean")) c.gaussianMean = toNumber("--gaussian-mean", a.get("--gaussian-mean"));
  if (a.has("--qe")) {
    c.qe = toNumber("--qe", a.get("--qe"));
    if (!(c.qe >= 0 && c.qe <= 1)) throw UsageError("--qe: must be from 0 to 1");
  }
  if (a.has("--read-noise-e")) c.readNoiseE = nonNegativeFlag(a, "--read-noise-e");
  if (a.has("--em-gain")) {
    c.emGain = toNumber("--em-gain", a.get("--em-gain"));
    if (!(c.emGain >= 1)) throw UsageError("--em-gain: must be >= 1 (1: no EM register)");
  }
  if (a.has("--gain-e-per-adu")) {
    c.gainEPerAdu = toNumber("--gain-e-per-adu", a.get("--gain-e-per-adu"));
    if (!(c.gainEPerAdu > 0)) throw UsageError("--gain-e-per-adu: must be positive");
  }
  if (a.has("--offset-adu")) c.offsetAdu = toNumber("--offset-adu", a.get("--offset-adu"));
  if (a.has("--bits")) c.bits = static_cast<int>(toInteger("--bits", a.get("--bits"), 0, 32));
  if (a.has("--units")) {
    try {
      c.units = parseCameraUnits(a.get("--units"));
    } catch (const Error&) {
      throw UsageError("--units: expected photons, electrons or adu");
    }
  }
  if (a.has("--frame")) c.frame = static_cast<uint32_t>(toInteger("--frame", a.get("--frame"), 0, 4294967295ll));
}

}  // namespace fluorosim
