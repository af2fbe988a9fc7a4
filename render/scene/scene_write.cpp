#include "render/scene/scene_write.h"

#include "render/io/atomic_file.h"

namespace fluorosim {

namespace {
Json vec3(const Vec3& v) { return Json::array({v[0], v[1], v[2]}); }
}  // namespace

namespace {
// The optics keys of a generated model (and of a confocal sub-model).
void opticsToJson(const PsfSpec& p, Json& j, bool withWavelength) {
  j["model"] = psfModelName(p.model);
  j["na"] = p.na;
  if (withWavelength) j["wavelength_nm"] = p.wavelengthNm;
  j["ni"] = p.ni;
  if (hasStratifiedMedia(p.model) || p.model == PsfModel::Confocal) {
    j["ni0"] = p.ni0, j["ns"] = p.ns, j["ng"] = p.ng, j["ng0"] = p.ng0;
    j["tg_um"] = p.tgUm, j["tg0_um"] = p.tg0Um, j["ti0_um"] = p.ti0Um;
    // Under depth variance the depth is each emitter's: depth_um then only places the coverslip (top level).
    if (!p.depthVariant) j["depth_um"] = p.depthUm;
  }
}

// psf.depth_variant and psf.coverslip_z_um, written when set (so scenes without them write as before).
void depthToJson(const PsfSpec& p, Json& j) {
  if (p.coverslipGiven) j["coverslip_z_um"] = p.coverslipZUm;
  if (p.depthVariant) {
    j["depth_variant"] = true;
    if (!p.coverslipGiven && (hasStratifiedMedia(p.model) || p.model == PsfModel::Confocal))
      j["depth_um"] = p.depthUm;
  }
}
}  // namespace

Json psfSpecToJson(const PsfSpec& p, const std::string& baseDir) {
  Json j = Json::object();
  if (!p.file.empty()) {
    std::string f = p.file;
    // parsePsfSpec joined baseDir + "/" + file: undo that so a re-parse joins it again.
    if (!baseDir.empty() && f.rfind(baseDir + "/", 0) == 0) f = f.substr(baseDir.size() + 1);
    j["file"] = f;
    if (p.voxelGiven) j["voxel_um"] = Json::array({p.voxelUm[0], p.voxelUm[1], p.voxelUm[2]});
    j["normalize"] = p.normalize;
    if (p.background == "value")
      j["background"] = p.backgroundValue;
    else
      j["background"] = p.background;
    j["center"] = p.center;
    j["samples"] = p.samples == PsfSpec::Samples::Point ? "point" : "area";
    if (p.channel >= 0) j["channel"] = p.channel;
    if (p.frame >= 0) j["frame"] = p.frame;
    if (p.coverslipGiven) j["coverslip_z_um"] = p.coverslipZUm;
    return j;
  }
  opticsToJson(p, j, true);
  depthToJson(p, j);
  j["size"] = Json::array({p.size[0], p.size[1], p.size[2]});
  j["voxel_um"] = Json::array({p.voxelUm[0], p.voxelUm[1], p.voxelUm[2]});
  j["normalize"] = p.normalize;
  if (p.model == PsfModel::Confocal) {
    j["pinhole_au"] = p.pinholeAu;
    if (p.emission) {
      Json e = Json::object();
      opticsToJson(*p.emission, e, true);
      j["emission"] = e;
    }
    if (p.excitation) {
      // The excitation wavelength is given once: inside the sub-model.
      Json e = Json::object();
      opticsToJson(*p.excitation, e, true);
      j["excitation"] = e;
    } else {
      j["excitation_nm"] = p.excitationNm;
    }
  }
  return j;
}

Json cameraSpecToJson(const CameraSpec& c) {
  // Every key explicitly: they override the model's preset on reading.
  return Json{{"model", cameraModelName(c.model)},
              {"photons_per_fluorophore", c.photonsPerFluorophore},
              {"background_photons", c.backgroundPhotons},
              {"gaussian_sigma", c.gaussianSigma},
              {"gaussian_mean", c.gaussianMean},
              {"qe", c.qe},
              {"read_noise_e", c.readNoiseE},
              {"em_gain", c.emGain},
              {"gain_e_per_adu", c.gainEPerAdu},
              {"offset_adu", c.offsetAdu},
              {"bits", c.bits},
              {"units", cameraUnitsName(c.units)},
              {"frame", c.frame}};
}

Json labelingToJson(const LabelingSpec& l) {
  Json j{{"mode", l.mode == LabelingSpec::Mode::Surface ? "surface" : "volume"}};
  switch (l.amount) {
    case LabelingSpec::Amount::DensityPerUm2:
      j["density_per_um2"] = l.value;
      break;
    case LabelingSpec::Amount::DensityPerUm3:
      j["density_per_um3"] = l.value;
      break;
    case LabelingSpec::Amount::Count:
      j["count"] = static_cast<long long>(l.value);
      break;
  }
  j["exact_count"] = l.exactCount;
  if (l.expectation) {
    j["expectation"] = true;
    j["spacing_um"] = l.spacingUm;
  }
  return j;
}

Json specimenToJson(const SpecimenSpec& s) {
  Json j = Json::object();
  if (!s.name.empty()) j["name"] = s.name;
  j["geometry"] = s.geometry.params;
  j["position_um"] = vec3(s.transform.translationUm);
  j["rotation_deg"] = vec3(s.transform.rotationDeg);
  j["scale"] = vec3(s.transform.scale);
  j["labeling"] = labelingToJson(s.labeling);
  j["brightness"] = s.brightness;
  return j;
}

Json sceneToJson(const Scene& sc) {
  Json j = Json::object();
  j["seed"] = sc.seed;
  j["image"] = Json{{"width", sc.image.width},
                    {"height", sc.image.height},
                    {"pixel_um", sc.image.pixelUm},
                    {"origin_um", Json::array({sc.image.originXUm, sc.image.originYUm})},
                    {"model", imageModelName(sc.imageModel)}};
  const double off = sc.focusOffsetUm;  // the planes are written without it, and it beside them
  if (sc.isStack && !sc.focusZUm.empty())
    j["focus"] = Json{{"stack_um", Json::array({sc.focusZUm.front() - off, sc.focusZUm.back() - off, sc.stackStepUm})}};
  else
    j["focus"] = Json{{"z_um", sc.focusZUm.empty() ? 0.0 : sc.focusZUm.front() - off}};
  if (off != 0) j["focus"]["offset_um"] = off;
  j["psf"] = psfSpecToJson(sc.psf, sc.baseDir);
  Json sp = Json::array();
  for (const auto& s : sc.specimens) sp.push_back(specimenToJson(s));
  j["specimens"] = sp;
  j["camera"] = cameraSpecToJson(sc.camera);
  Json limits = resourceLimitsToJson(sc.limits);  // only the keys that differ from the defaults
  if (!limits.empty()) j["limits"] = limits;
  return j;
}

void writeScene(const std::string& path, const Scene& scene) {
  writeFileAtomically(path, sceneToJson(scene).dump(2) + "\n");
}

}  // namespace fluorosim
