// PSF flags of fluorosim-cli (psf and render verbs): the scene's psf keys with dashes (docs/psf.md).
#include <cmath>
#include <memory>

#include "app/cli/args.h"

namespace fluorosim {

namespace {

// Scalar flags and the spec field each sets.
struct NumberFlag {
  const char* name;
  double PsfSpec::*field;
};

const NumberFlag kNumberFlags[] = {
    {"--na", &PsfSpec::na},
    {"--wavelength-nm", &PsfSpec::wavelengthNm},
    {"--ni0", &PsfSpec::ni0},
    {"--ns", &PsfSpec::ns},
    {"--ng", &PsfSpec::ng},
    {"--ng0", &PsfSpec::ng0},
    {"--tg-um", &PsfSpec::tgUm},
    {"--tg0-um", &PsfSpec::tg0Um},
    {"--ti0-um", &PsfSpec::ti0Um},
    {"--depth-um", &PsfSpec::depthUm},
    {"--pinhole-au", &PsfSpec::pinholeAu},
    {"--excitation-nm", &PsfSpec::excitationNm},
};

std::string oneOf(const Args& a, const char* flag, std::initializer_list<const char*> choices) {
  std::string v = a.get(flag), known;
  for (const char* c : choices) {
    if (v == c) return v;
    known += (known.empty() ? "" : ", ") + std::string(c);
  }
  throw UsageError(std::string(flag) + ": unknown value '" + v + "' (available: " + known + ")");
}

// The flag that sets a scene key ("depth_um" -> "--depth-um"; sub-model keys keep their prefix).
std::string flagOf(const std::string& key) {
  std::string f = "--" + key;
  for (char& c : f)
    if (c == '_') c = '-';
  return f;
}

}  // namespace

const std::vector<std::string>& psfFlagNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n{"--model",
                               "--ni",
                               "--size",
                               "--voxel-um",
                               "--normalize",
                               "--emission-model",
                               "--excitation-model",
                               "--psf",
                               "--psf-background",
                               "--psf-center",
                               "--psf-channel",
                               "--psf-frame",
                               "--psf-samples",
                               "--depth-variant",
                               "--coverslip-z-um"};
    for (const auto& f : kNumberFlags) n.push_back(f.name);
    return n;
  }();
  return names;
}

void applyPsfFlags(const Args& a, PsfSpec& psf) {
  if (a.has("--psf")) {
    // A measured PSF (the render verb sets it too); its voxel size comes from the file unless given.
    psf.model = PsfModel::Measured;
    psf.file = a.get("--psf");
    psf.voxelGiven = a.has("--psf-voxel-um");
  }
  if (a.has("--model")) {
    psf.model = parsePsfModel(oneOf(a, "--model", {"gaussian", "born-wolf", "gibson-lanni", "confocal", "vectorial"}));
    psf.file.clear();
  }
  if (a.has("--ni")) {
    // As in a scene: the design immersion and sample indices follow ni unless given.
    psf.ni = psf.ni0 = psf.ns = toNumber("--ni", a.get("--ni"));
  }
  for (const auto& f : kNumberFlags)
    if (a.has(f.name)) psf.*f.field = toNumber(f.name, a.get(f.name));
  // Depth variance (docs/psf.md, "Depth-variant PSFs"), as the scene's psf.depth_variant and psf.coverslip_z_um.
  if (a.has("--coverslip-z-um")) {
    psf.coverslipZUm = toNumber("--coverslip-z-um", a.get("--coverslip-z-um"));
    if (!std::isfinite(psf.coverslipZUm) || std::fabs(psf.coverslipZUm) > 1e6)
      throw UsageError("--coverslip-z-um: expected a finite z (um)");
    psf.coverslipGiven = true;
  }
  if (a.has("--depth-variant")) psf.depthVariant = oneOf(a, "--depth-variant", {"true", "false"}) == "true";
  if (psf.depthVariant && psf.coverslipGiven && a.has("--depth-um"))
    throw UsageError("--depth-um: with depth variance give the coverslip once: --coverslip-z-um (or the scene's "
                     "psf.coverslip_z_um) or --depth-um");
  if (psf.depthVariant && psf.model == PsfModel::Measured)
    throw UsageError("--depth-variant: a measured PSF is one PSF for every depth; depth variance needs a generated model");
  if (a.has("--size")) {
    auto v = toList("--size", a.get("--size"), ',', 3);
    for (int i = 0; i < 3; ++i) {
      if (v[i] < 1 || v[i] > 4096 || std::floor(v[i]) != v[i])
        throw UsageError("--size: expected integers from 1 to 4096");
      psf.size[i] = static_cast<int>(v[i]);
    }
  }
  if (a.has("--voxel-um")) {
    auto v = toList("--voxel-um", a.get("--voxel-um"), ',', 3);
    for (double d : v)
      if (!(d > 0)) throw UsageError("--voxel-um: voxel sizes must be positive");
    psf.voxelUm = {v[0], v[1], v[2]};
    psf.voxelGiven = true;
  }
  if (a.has("--normalize")) psf.normalize = oneOf(a, "--normalize", {"slice", "peak", "none"});
  for (const char* flag : {"--emission-model", "--excitation-model"})
    if (a.has(flag)) {
      if (psf.model != PsfModel::Confocal) throw UsageError(std::string(flag) + ": only with --model confocal");
      PsfSpec sub = psf;
      sub.emission.reset();
      sub.excitation.reset();
      sub.model = parsePsfModel(oneOf(a, flag, {"gaussian", "born-wolf", "gibson-lanni", "vectorial"}));
      if (std::string(flag) == "--emission-model") {
        psf.emission = std::make_shared<PsfSpec>(sub);
      } else {
        sub.wavelengthNm = psf.excitationNm;
        psf.excitation = std::make_shared<PsfSpec>(sub);
      }
    }
  if (a.has("--psf-background")) {
    std::string b = a.get("--psf-background");
    if (b == "none" || b == "edge") {
      psf.background = b;
    } else {
      psf.background = "value";
      psf.backgroundValue = toNumber("--psf-background", b);
      if (!(psf.backgroundValue >= 0)) throw UsageError("--psf-background: expected none, edge or a number >= 0");
    }
  }
  if (a.has("--psf-center")) psf.center = oneOf(a, "--psf-center", {"none", "peak", "centroid"});
  // The channel and frame of a hyperstack PSF (0-based), as the scene's psf.channel and psf.frame.
  if (a.has("--psf-channel"))
    psf.channel = static_cast<int>(toInteger("--psf-channel", a.get("--psf-channel"), 0, 65535));
  if (a.has("--psf-frame")) psf.frame = static_cast<int>(toInteger("--psf-frame", a.get("--psf-frame"), 0, 65535));
  // What a measured voxel holds, as the scene's psf.samples.
  if (a.has("--psf-samples"))
    psf.samples = oneOf(a, "--psf-samples", {"area", "point"}) == "point" ? PsfSpec::Samples::Point : PsfSpec::Samples::Area;
  if (psf.file.empty()) {
    if (psf.normalize == "none") throw UsageError("--normalize none: only for a measured PSF (--psf)");
    PsfProblem p = checkPsfSpec(psf);
    if (!p.key.empty()) throw UsageError(flagOf(p.key) + ": " + p.message);
  }
}

}  // namespace fluorosim
