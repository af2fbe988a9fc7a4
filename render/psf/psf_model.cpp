#include "render/psf/psf_model.h"

#include <math.h>  // ::j0, ::j1

#include <algorithm>
#include <cmath>

#include "render/base/error.h"
#include "render/psf/psf_cache.h"
#include "render/psf/psf_measured.h"
#include "render/psf/psf_scalar.h"
#include "render/scene/scene_schema.h"

namespace fluorosim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDepthContinuationUm = 0.25;  // depthAtOffset: how far above the coverslip rows continue the model

// Fails at the first key of node the table's model does not take ("only the confocal model uses this key").
void checkModelKeys(const JsonNode& node, const SchemaObject& table, PsfModel model) {
  for (auto it = node.value().begin(); it != node.value().end(); ++it) {
    const SchemaKey& k = table.key(it.key());  // requireObject(table) passed
    if (!k.appliesTo(psfModelName(model))) node[it.key().c_str()].fail(k.onlyMessage("model"));
  }
}

// Applies the optical keys of node onto s (ni0 and ns follow ni unless given; with an objective ni0 stays its
// design index).
void parseOptics(const JsonNode& node, PsfSpec& s) {
  s.na = node.positive("na", s.na);
  s.wavelengthNm = node.positive("wavelength_nm", s.wavelengthNm);
  if (node.has("ni")) {
    s.ni = node["ni"].positive();
    if (s.objective.empty()) s.ni0 = s.ni;
    s.ns = s.ni;
  }
  s.ni0 = node.positive("ni0", s.ni0);
  s.ns = node.positive("ns", s.ns);
  s.ng = node.positive("ng", s.ng);
  s.ng0 = node.positive("ng0", s.ng0);
  if (node.has("tg_um")) s.tgUm = node["tg_um"].nonNegative();
  if (node.has("tg0_um")) s.tg0Um = node["tg0_um"].nonNegative();
  if (node.has("ti0_um")) s.ti0Um = node["ti0_um"].nonNegative();
  if (node.has("depth_um")) s.depthUm = node["depth_um"].nonNegative();
}

// psf.depth_variant and psf.coverslip_z_um (docs/psf.md, "Depth-variant PSFs").
void parseDepthKeys(const JsonNode& node, PsfSpec& s) {
  if (node.has("coverslip_z_um")) {
    s.coverslipZUm = node["coverslip_z_um"].number();
    if (!std::isfinite(s.coverslipZUm) || std::fabs(s.coverslipZUm) > 1e6)
      node["coverslip_z_um"].expected("a finite z (um)");
    s.coverslipGiven = true;
  }
  if (node.has("depth_variant")) s.depthVariant = node["depth_variant"].boolean();
  if (s.depthVariant && s.coverslipGiven && node.has("depth_um"))
    node["depth_um"].fail("with depth_variant, give the coverslip once: coverslip_z_um or depth_um (the coverslip at "
                          "z = -depth_um), not both");
}

// Fails at node.key for the problem checkPsfSpec found.
void failProblem(const JsonNode& node, const PsfProblem& p) {
  std::string path = node.path().empty() ? p.key : node.path() + "." + p.key;
  fail(node.file(), path, p.message);
}

PsfSpec parseSubModel(const JsonNode& node, const PsfSpec& base, PsfModel defaultModel) {
  const SchemaObject& table = sceneSchemaObject("psf.submodel");
  requireObject(node, table);
  PsfSpec s = base;
  s.emission.reset();
  s.excitation.reset();
  s.model = node.has("model") ? parsePsfModel(oneOf(node["model"], table.key("model").choices)) : defaultModel;
  checkModelKeys(node, table, s.model);
  if (base.depthVariant && node.has("depth_um"))
    node["depth_um"].fail("with depth_variant, every emitter's depth comes from its z and the coverslip");
  parseOptics(node, s);
  return s;
}

void lateralProfile(std::vector<double>& w, int n, double c, double d, double sigma) {
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double x = (i - c) * d;
    w[i] =
        0.5 * (std::erf((x + d / 2) / (sigma * std::sqrt(2.0))) - std::erf((x - d / 2) / (sigma * std::sqrt(2.0)))) / d;
  }
}

}  // namespace

const char* psfModelName(PsfModel m) {
  switch (m) {
    case PsfModel::Gaussian:
      return "gaussian";
    case PsfModel::BornWolf:
      return "born-wolf";
    case PsfModel::GibsonLanni:
      return "gibson-lanni";
    case PsfModel::Confocal:
      return "confocal";
    case PsfModel::Measured:
      return "";
    case PsfModel::Vectorial:
      return "vectorial";
  }
  return "?";
}

const std::vector<PsfModel>& generatedPsfModels() {
  static const std::vector<PsfModel> all{PsfModel::Gaussian, PsfModel::BornWolf, PsfModel::GibsonLanni,
                                         PsfModel::Confocal, PsfModel::Vectorial};
  return all;
}

PsfModel parsePsfModel(const std::string& name) {
  for (PsfModel m : generatedPsfModels())
    if (name == psfModelName(m)) return m;
  throw Error("unknown PSF model '" + name + "' (gaussian, born-wolf, gibson-lanni, confocal, vectorial)");
}

bool hasStratifiedMedia(PsfModel m) { return m == PsfModel::GibsonLanni || m == PsfModel::Vectorial; }

PsfSpec defaultPsfSpec() {
  PsfSpec s;
  s.model = PsfModel::GibsonLanni;
  s.na = 1.4;
  s.wavelengthNm = 520;
  s.ni = s.ni0 = s.ns = s.ng = s.ng0 = 1.515;
  s.depthUm = 0;
  s.size = {150, 150, 41};
  s.voxelUm = {0.065, 0.065, 0.1};
  return s;
}

PsfSpec parsePsfSpec(const JsonNode& node, const std::string& baseDir, const FluorophorePreset* fluorophore) {
  PsfSpec s;
  if (!node.value().is_object()) node.expected("an object");
  if (fluorophore) applyFluorophorePreset(s, *fluorophore);
  if (node.has("objective")) applyObjectivePreset(s, objectivePreset(node["objective"]));
  if (node.has("file")) {
    const SchemaObject& table = sceneSchemaObject("psf.measured");
    requireObject(node, table);
    s.model = PsfModel::Measured;
    s.file = node["file"].string();
    if (s.file.empty()) node["file"].expected("a file name");
    if (s.file[0] != '/' && !baseDir.empty()) s.file = baseDir + "/" + s.file;
    if (node.has("background")) {
      JsonNode b = node["background"];
      if (b.value().is_number()) {
        s.background = "value";
        s.backgroundValue = b.nonNegative();
      } else {
        s.background = oneOf(b, table.key("background").choices);
      }
    }
    parseDepthKeys(node, s);
    if (s.depthVariant)
      node["depth_variant"].fail("a measured PSF is one PSF for every depth: depth variance needs a generated model");
    if (node.has("center")) s.center = oneOf(node["center"], table.key("center").choices);
    if (node.has("normalize")) s.normalize = oneOf(node["normalize"], table.key("normalize").choices);
    if (node.has("samples"))
      s.samples = oneOf(node["samples"], table.key("samples").choices) == "point" ? PsfSpec::Samples::Point
                                                                                  : PsfSpec::Samples::Area;
    for (const char* key : {"channel", "frame"})
      if (node.has(key)) {
        long long v = node[key].integer();
        if (!table.key(key).inRange(static_cast<double>(v)))
          node[key].expected("an integer " + table.key(key).integerRange());
        (std::string(key) == "channel" ? s.channel : s.frame) = static_cast<int>(v);
      }
  } else {
    const SchemaObject& table = sceneSchemaObject("psf.generated");
    requireObject(node, table);
    s.model = node.has("model") ? parsePsfModel(oneOf(node["model"], table.key("model").choices)) : PsfModel::Gaussian;
    checkModelKeys(node, table, s.model);
    parseOptics(node, s);
    parseDepthKeys(node, s);
    if (node.has("size")) {
      auto v = node["size"].numbers(3);
      for (int a = 0; a < 3; ++a) {
        if (v[a] < 1 || v[a] > 4096 || std::floor(v[a]) != v[a]) node["size"][a].expected("an integer from 1 to 4096");
        s.size[a] = static_cast<int>(v[a]);
      }
    }
    if (node.has("normalize")) s.normalize = oneOf(node["normalize"], table.key("normalize").choices);
    if (s.model == PsfModel::Confocal) {
      if (node.has("pinhole_au")) s.pinholeAu = node["pinhole_au"].nonNegative();
      s.excitationNm = node.positive("excitation_nm", s.excitationNm);
      if (node.has("emission"))
        s.emission = std::make_shared<PsfSpec>(parseSubModel(node["emission"], s, PsfModel::GibsonLanni));
      if (node.has("excitation")) {
        JsonNode ex = node["excitation"];
        if (ex.has("wavelength_nm") && node.has("excitation_nm"))
          ex["wavelength_nm"].fail("give the excitation wavelength once: excitation_nm or excitation.wavelength_nm");
        PsfSpec base = s;
        base.wavelengthNm = s.excitationNm;
        s.excitation =
            std::make_shared<PsfSpec>(parseSubModel(ex, base, s.emission ? s.emission->model : PsfModel::GibsonLanni));
      }
    }
    PsfProblem p = checkPsfSpec(s);
    if (!p.key.empty()) failProblem(node, p);
  }
  if (node.has("voxel_um")) {
    auto v = node["voxel_um"].numbers(3);
    for (int a = 0; a < 3; ++a)
      if (!(v[a] > 0)) node["voxel_um"][a].expected("a positive voxel size");
    s.voxelUm = {v[0], v[1], v[2]};
    s.voxelGiven = true;
  }
  return s;
}

void applyObjectivePreset(PsfSpec& s, const ObjectivePreset& o) {
  s.objective = o.id;
  s.na = o.na;
  s.ni = s.ni0 = s.ns = o.ni;
  s.ti0Um = o.workingDistanceUm;
}

void applyFluorophorePreset(PsfSpec& s, const FluorophorePreset& f) {
  s.fluorophore = f.id;
  s.wavelengthNm = f.emissionNm;
  s.excitationNm = f.excitationNm;
}

PsfSpec presetBaseSpec(const PsfSpec& spec) {
  PsfSpec s;
  s.model = spec.model;
  if (const FluorophorePreset* f = findFluorophorePreset(spec.fluorophore)) applyFluorophorePreset(s, *f);
  if (const ObjectivePreset* o = findObjectivePreset(spec.objective)) applyObjectivePreset(s, *o);
  return s;
}

PsfProblem checkPsfSpec(const PsfSpec& s) {
  if (!s.file.empty()) return {};
  auto bad = [](const char* key, const std::string& m) { return PsfProblem{key, m}; };
  if (s.model == PsfModel::Measured)  // without a file
    return bad("model", std::string("unknown PSF model '") + psfModelName(s.model) +
                            "' (gaussian, born-wolf, gibson-lanni, confocal, vectorial)");
  for (int a = 0; a < 3; ++a)
    if (s.size[a] < 1 || s.size[a] > 4096) return bad("size", "expected integers from 1 to 4096");
  for (int a = 0; a < 3; ++a)
    if (!(s.voxelUm[a] > 0) || !std::isfinite(s.voxelUm[a])) return bad("voxel_um", "voxel sizes must be positive");
  if (s.normalize != "slice" && s.normalize != "peak") return bad("normalize", "expected slice or peak");
  if (s.model == PsfModel::Confocal) {
    if (!(s.pinholeAu >= 0) || s.pinholeAu > 100)
      return bad("pinhole_au", "expected a pinhole from 0 to 100 Airy units");
    if (!(s.excitationNm > 0)) return bad("excitation_nm", "expected a positive wavelength");
    for (const char* part : {"emission", "excitation"}) {
      PsfSpec sub = std::string(part) == "emission" ? confocalEmissionSpec(s) : confocalExcitationSpec(s);
      if (sub.model == PsfModel::Confocal)
        return bad(part, "a confocal sub-model must be gaussian, born-wolf or gibson-lanni");
      PsfProblem p = checkPsfSpec(sub);
      if (!p.key.empty()) return {std::string(part) + "." + p.key, p.message};
    }
    return {};
  }
  if (!(s.na > 0) || !std::isfinite(s.na)) return bad("na", "expected a positive numerical aperture");
  if (!(s.wavelengthNm > 0) || !std::isfinite(s.wavelengthNm))
    return bad("wavelength_nm", "expected a positive wavelength");
  if (!(s.na < s.ni)) return bad("na", "the numerical aperture must be below the immersion index ni");
  if (s.model == PsfModel::Vectorial && !(s.na < s.ng))
    return bad("ng", "the vectorial model's coverslip transmission needs the numerical aperture below ng");
  if (hasStratifiedMedia(s.model)) {
    if (!(s.na < s.ni0)) return bad("na", "the numerical aperture must be below the design immersion index ni0");
    if (!(s.ns > 0)) return bad("ns", "expected a positive sample index");
    bool glassCancels = s.tgUm == s.tg0Um && s.ng == s.ng0;
    if (!glassCancels && !(s.na < s.ng && s.na < s.ng0))
      return bad("ng", "the numerical aperture must be below the coverslip indices ng and ng0");
    if (!(s.tgUm >= 0) || !(s.tg0Um >= 0) || !(s.ti0Um >= 0) || !(s.depthUm >= 0))
      return bad("depth_um", "thicknesses and the emitter depth must be >= 0");
    if (s.depthUm > 1000 || s.tgUm > 10000 || s.tg0Um > 10000 || s.ti0Um > 10000)
      return bad("depth_um", "thicknesses and depth above 10 mm are not supported");
  }
  return {};
}

double coverslipZ(const PsfSpec& s) { return s.coverslipGiven ? s.coverslipZUm : 0.0 - s.depthUm; }  // not -0

bool rowsVaryInDepth(const PsfSpec& s) { return s.depthVariant && std::isfinite(s.planeFocusUm); }

double depthAtOffset(const PsfSpec& s, double wUm) {
  if (!rowsVaryInDepth(s)) return s.depthUm;
  // Rows above the coverslip stand for no emitter. The few of a continuous field's interpolation margin (under
  // 0.15 um) continue the model analytically, so its interpolation stays smooth; a grid's slices farther up are
  // held at the depth -0.25 um (beyond it the evanescent terms of the continuation would grow without bound).
  return std::max(s.planeFocusUm - wUm - coverslipZ(s), -kDepthContinuationUm);
}

PsfSpec rowSpec(const PsfSpec& s, double wUm) {
  PsfSpec r = s;
  r.depthUm = depthAtOffset(s, wUm);
  r.planeFocusUm = NAN;
  return r;
}

PsfSpec normalisationSpec(const PsfSpec& s) {
  if (!s.depthVariant) return s;
  PsfSpec r = s;
  r.depthUm = 0;
  r.planeFocusUm = NAN;
  return r;
}

namespace {
// A sub-model sees the emitter where the whole confocal spec does.
void copyDepth(const PsfSpec& from, PsfSpec& to) {
  to.depthVariant = from.depthVariant;
  to.coverslipGiven = from.coverslipGiven;
  to.coverslipZUm = from.coverslipZUm;
  to.planeFocusUm = from.planeFocusUm;
  if (from.depthVariant) to.depthUm = from.depthUm;
}
}  // namespace

PsfSpec confocalEmissionSpec(const PsfSpec& s) {
  PsfSpec e = s.emission ? *s.emission : s;
  if (!s.emission) e.model = PsfModel::GibsonLanni;
  copyDepth(s, e);
  e.emission.reset();
  e.excitation.reset();
  e.size = s.size, e.voxelUm = s.voxelUm, e.normalize = s.normalize;
  return e;
}

PsfSpec confocalExcitationSpec(const PsfSpec& s) {
  PsfSpec e;
  if (s.excitation) {
    e = *s.excitation;
  } else {
    e = s;
    e.model = s.emission ? s.emission->model : PsfModel::GibsonLanni;
    e.wavelengthNm = s.excitationNm;
  }
  copyDepth(s, e);
  e.emission.reset();
  e.excitation.reset();
  e.size = s.size, e.voxelUm = s.voxelUm, e.normalize = s.normalize;
  return e;
}

void normalizePsf(Psf& psf, const std::string& mode) {
  const double scale = normalizationScale(psf, mode);
  if (scale == 0) return;
  for (float& v : psf.data) v = static_cast<float>(v * scale);
}

double normalizationScale(const Psf& psf, const std::string& mode) {
  if (mode == "none" || psf.data.empty()) return 0;
  double scale = 0;
  if (mode == "peak") {
    float m = 0;
    for (float v : psf.data) m = std::max(m, v);
    scale = m > 0 ? 1.0 / m : 0;
  } else {
    int k0;
    double w;
    double s;
    if (axisWeights(psf.cz, psf.nz, k0, w))
      s = (1 - w) * psf.sliceSum(k0) + (w > 0 ? w * psf.sliceSum(k0 + 1) : 0.0);
    else
      s = psf.sliceSum(std::clamp(static_cast<int>(std::lround(psf.cz)), 0, psf.nz - 1));
    scale = s > 0 ? 1.0 / s : 0;
  }
  return scale;
}

GaussianSigmas widefieldGaussianSigmas(double na, double wavelengthNm, double n) {
  const double k = 2 * kPi / (wavelengthNm * 1e-3);
  return {std::sqrt(2.0) / (k * na), 2 * std::sqrt(6.0) * n / (k * na * na)};
}

GaussianSigmas confocalGaussianSigmas(double na, double emissionNm, double excitationNm, double n, double pinholeAu) {
  const double kem = 2 * kPi / (emissionNm * 1e-3), kex = 2 * kPi / (excitationNm * 1e-3);
  const double r = 0.5 * pinholeAu * 1.22 * emissionNm * 1e-3 / na;  // pinhole radius in the object (µm)
  const double c1 = kex * r * na, c2 = kem * r * na;
  if (c2 < 0.05) {
    // The point-pinhole limit (the formulas below cancel catastrophically): a product of two Gaussians.
    return {std::sqrt(2.0) / (na * std::sqrt(kex * kex + kem * kem)),
            2 * std::sqrt(6.0) * n / (na * na * std::sqrt(kex * kex + kem * kem))};
  }
  const double j0 = ::j0(c2), j1 = ::j1(c2), q = j0 * j0 + j1 * j1 - 1;
  double lateral = std::sqrt(2.0) / std::sqrt(c1 * c1 / (r * r) + (4 * c2 * j0 * j1 - 8 * j1 * j1) / (r * r * q));
  double axial = 2 * std::sqrt(6.0) /
                 std::sqrt(c1 * c1 * na * na / (r * r * n * n) - (48 * c2 * c2 * (j0 * j0 + j1 * j1) - 192 * j1 * j1) /
                                                                     (n * n * kem * kem * r * r * r * r * q));
  return {lateral, axial};
}

Psf makeGaussianPsfWithSigmas(const PsfSpec& s, GaussianSigmas g) {
  Psf psf;
  psf.resize(s.size[0], s.size[1], s.size[2], s.voxelUm[0], s.voxelUm[1], s.voxelUm[2]);
  // Lateral voxel average of a Gaussian: difference of normal CDFs over the voxel.
  std::vector<double> wx, wy;
  lateralProfile(wx, psf.nx, psf.cx, psf.dxUm, g.lateralUm);
  lateralProfile(wy, psf.ny, psf.cy, psf.dyUm, g.lateralUm);
  for (int kz = 0; kz < psf.nz; ++kz) {
    double z = (kz - psf.cz) * psf.dzUm;
    double az = std::exp(-z * z / (2 * g.axialUm * g.axialUm));
    for (int j = 0; j < psf.ny; ++j)
      for (int i = 0; i < psf.nx; ++i) psf.at(i, j, kz) = static_cast<float>(az * wx[i] * wy[j]);
  }
  normalizePsf(psf, s.normalize);
  return psf;
}

Psf makeGaussianPsf(const PsfSpec& s) {
  return makeGaussianPsfWithSigmas(s, widefieldGaussianSigmas(s.na, s.wavelengthNm, s.ni));
}

Psf generatePsf(const PsfSpec& s) {
  PsfProblem p = checkPsfSpec(s);
  if (!p.key.empty()) throw Error("psf." + p.key + ": " + p.message);
  if (s.model == PsfModel::Gaussian) return makeGaussianPsf(s);
  if (s.model == PsfModel::Confocal) {
    PsfSpec em = confocalEmissionSpec(s), ex = confocalExcitationSpec(s);
    if (em.model == PsfModel::Gaussian && ex.model == PsfModel::Gaussian)
      return makeGaussianPsfWithSigmas(
          s, confocalGaussianSigmas(em.na, em.wavelengthNm, ex.wavelengthNm, em.ni, s.pinholeAu));
  }
  return makeScalarPsf(s);
}

Psf makePsf(const PsfSpec& s) {
  if (!s.file.empty()) return importMeasuredPsf(s);
  if (s.model == PsfModel::Gaussian) return generatePsf(s);  // cheaper than reading it back
  return cachedPsf(s, psfCacheDir());
}

}  // namespace fluorosim
