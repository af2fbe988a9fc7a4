#include "render/scene/scene_schema.h"

#include <stdexcept>

#include "render/base/limits.h"
#include "render/camera/camera.h"
#include "render/psf/presets.h"
#include "sampling/sampling_schema.h"

namespace fluorosim {

namespace {
constexpr SchemaType kNum = SchemaType::Number, kInt = SchemaType::Integer, kBool = SchemaType::Boolean,
                     kStr = SchemaType::String, kObj = SchemaType::Object;

SchemaObject table(std::string id, std::string title, std::string description, std::vector<SchemaKey> keys) {
  SchemaObject o;
  o.id = std::move(id);
  o.title = std::move(title);
  o.description = std::move(description);
  o.keys = std::move(keys);
  return o;
}

SchemaObject sceneTable() {
  return table(
      "scene", "FluoroSim scene file",
      "A fluorescence-microscope scene: the image, focal planes, PSF, specimens, camera and seed "
      "(docs/scene-format.md). Paths inside it are relative to the file.",
      {schemaKey("name", kStr, "", "free text").eg("my scene"),
       schemaKey("description", kStr, "", "free text").eg("a bead"),
       schemaKey("seed", kInt, "", "seed of every random draw (sampling, noise)").def(0).nonNegative(),
       schemaKey("image", kObj, "", "the image geometry").holds({"image"}),
       schemaKey("focus", kObj, "", "one focal plane or a stack (absent: the plane z = 0)").holds({"focus"}),
       schemaKey("psf", kObj, "", "a generated PSF model or a measured PSF file (absent: the Gaussian model)")
           .holds({"psf.generated", "psf.measured"}),
       schemaKey("specimens", SchemaType::ObjectArray, "", "the specimens").holds({"specimen"}).def(Json::array()),
       schemaKey("camera", kObj, "", "camera and noise (absent: model none)").holds({"camera"}),
       schemaKey("limits", kObj, "", "resource limits of this scene (absent: the limits in force)").holds({"limits"}),
       schemaKey("fluorophore", kStr, "",
                 "a fluorophore preset: sets psf.wavelength_nm to its emission peak and psf.excitation_nm (confocal) "
                 "to its excitation peak; explicit keys override it")
           .oneOf(fluorophorePresetNames())});
}

SchemaObject imageTable() {
  return table(
      "image", "image", "the image geometry: size, pixel size (in the sample) and corner",
      {schemaKey("width", kInt, "pixels", "image width").def(256).min(1).max(16384),
       schemaKey("height", kInt, "pixels", "image height").def(256).min(1).max(16384),
       schemaKey("pixel_um", kNum, "um",
                 "pixel size in the sample (with psf.objective and camera.pixel_pitch_um the default is pitch / "
                 "magnification)")
           .def(0.065)
           .positive(),
       schemaKey("origin_um", SchemaType::Vec2, "um", "the image's corner [x, y] (default: centred on 0)")
           .eg({-8.32, -8.32}),
       schemaKey("model", kStr, "",
                 "the image model: the continuous PSF integrated over each pixel, or the paper's lookup of the PSF "
                 "grid at the pixel centre")
           .oneOf({"pixel-integrated", "point-lookup"})
           .def("pixel-integrated")});
}

SchemaObject focusTable() {
  SchemaObject t = table(
      "focus", "focus", "exactly one of z_um (one focal plane) or stack_um (a stack, written as one multi-page TIFF)",
      {schemaKey("z_um", kNum, "um", "the focal plane's z").eg(0.0),
       schemaKey("stack_um", SchemaType::Vec3, "um",
                 "[from, to, step]: the planes from, from + step, ... up to to inclusive (from <= to, step > 0)")
           .eg({-1.0, 1.0, 0.5}),
       schemaKey("offset_um", kNum, "um", "shifts every focal plane (the unknown focal offset a fit can free)")
           .def(0.0)});
  t.exactlyOne = {{"z_um", "stack_um"}};
  return t;
}

SchemaObject specimenTable() {
  return table(
      "specimen", "specimen", "one specimen: its shape, placement, labeling and brightness",
      {schemaKey("name", kStr, "", "label (lessons and the app name specimens by it)").eg("bead"),
       schemaKey("geometry", kObj, "", "the shape").holds({"geometry"}).req(),
       schemaKey("position_um", SchemaType::Vec3, "um", "translation").def({0.0, 0.0, 0.0}),
       schemaKey("rotation_deg", SchemaType::Vec3, "deg", "rotation about x, y, z: R = Rz Ry Rx").def({0.0, 0.0, 0.0}),
       schemaKey("scale", SchemaType::NumberOrVec3, "",
                 "scale in the specimen's frame: one positive factor or [sx, sy, sz] (non-zero)")
           .def(1.0)
           .positive(),
       schemaKey("labeling", kObj, "", "where the fluorophores go (absent: surface, 1000 per um^2)")
           .holds({"labeling"}),
       schemaKey("brightness", kNum, "photons", "photons per fluorophore (with a slice-normalised PSF)")
           .def(1.0)
           .nonNegative()});
}

// The optical keys of a generated PSF and of a confocal sub-model (sub: their defaults are the confocal PSF's keys).
std::vector<SchemaKey> opticalKeys(bool sub, const std::vector<std::string>& stratified) {
  auto d = [&](double v) { return sub ? Json() : Json(v); };
  const std::string flat = sub ? "; default: the confocal PSF's key" : "";
  std::vector<SchemaKey> keys{
      schemaKey("na", kNum, "", "numerical aperture (below ni and ni0)" + flat).positive().def(d(1.4)).eg(1.4),
      schemaKey("wavelength_nm", kNum, "nm", "emission wavelength" + flat).positive().def(d(520)).eg(520.0),
      schemaKey("ni", kNum, "", "immersion refractive index (actual; above na)" + flat)
          .positive()
          .def(d(1.515))
          .eg(1.515),
      schemaKey("ni0", kNum, "", "immersion index the objective is designed for (above na); default: ni")
          .positive()
          .eg(1.515),
      schemaKey("ns", kNum, "", "sample refractive index; default: ni").positive().eg(1.515),
      schemaKey("ng", kNum, "",
                "coverslip refractive index (actual; above na unless ng = ng0 and tg_um = tg0_um)" + flat)
          .positive()
          .def(d(1.515))
          .eg(1.515),
      schemaKey("ng0", kNum, "", "coverslip refractive index (design; as ng)" + flat)
          .positive()
          .def(d(1.515))
          .eg(1.515),
      schemaKey("tg_um", kNum, "um", "coverslip thickness (actual)" + flat)
          .nonNegative()
          .max(10000)
          .def(d(170))
          .eg(170.0),
      schemaKey("tg0_um", kNum, "um", "coverslip thickness (design)" + flat)
          .nonNegative()
          .max(10000)
          .def(d(170))
          .eg(170.0),
      schemaKey("ti0_um", kNum, "um", "design working distance (immersion thickness)" + flat)
          .nonNegative()
          .max(10000)
          .def(d(150))
          .eg(150.0),
      schemaKey("depth_um", kNum, "um",
                "emitter depth below the coverslip (with depth_variant: the coverslip at z = -depth_um)" + flat)
          .nonNegative()
          .max(1000)
          .def(d(0))
          .eg(0.0),
  };
  for (SchemaKey& k : keys)
    if (k.name != "na" && k.name != "wavelength_nm" && k.name != "ni") k.only(stratified);
  return keys;
}

SchemaKey objectiveKey() {
  return schemaKey("objective", kStr, "",
                   "an objective preset: sets na, ni, ni0, ns and ti0_um (its working distance); explicit keys "
                   "override it")
      .oneOf(objectivePresetNames());
}

SchemaKey coverslipKey() {
  return schemaKey("coverslip_z_um", kNum, "um",
                   "the scene z of the coverslip surface (z grows into the sample; default: -depth_um); changes the "
                   "PSF only with depth_variant")
      .min(-1e6)
      .max(1e6)
      .eg(0.0);
}

SchemaKey depthVariantKey() {
  return schemaKey("depth_variant", kBool, "", "each emitter sees the PSF of its own depth z - coverslip_z_um")
      .def(false);
}

SchemaObject psfGeneratedTable() {
  const std::vector<std::string> stratified{"gibson-lanni", "vectorial", "confocal"}, confocal{"confocal"};
  SchemaObject t = table("psf.generated", "psf (generated)", "a generated PSF model (docs/psf.md)",
                         {schemaKey("model", kStr, "", "the PSF model")
                              .oneOf({"gaussian", "born-wolf", "gibson-lanni", "confocal", "vectorial"})
                              .def("gaussian")});
  for (SchemaKey& k : opticalKeys(false, stratified)) t.keys.push_back(k);
  std::vector<SchemaKey> rest{
      schemaKey("size", SchemaType::IntVec3, "voxels", "grid size [nx, ny, nz]").min(1).max(4096).def({150, 150, 41}),
      schemaKey("voxel_um", SchemaType::Vec3, "um", "voxel size [dx, dy, dz]").positive().def({0.065, 0.065, 0.1}),
      schemaKey("normalize", kStr, "", "slice: the slice at axial offset 0 sums to 1; peak: the peak is 1")
          .oneOf({"slice", "peak"})
          .def("slice"),
      schemaKey("pinhole_au", kNum, "Airy units", "pinhole diameter in Airy units (1.22 wavelength / NA)")
          .nonNegative()
          .max(100)
          .def(1.0)
          .only(confocal),
      schemaKey("excitation_nm", kNum, "nm", "excitation wavelength").positive().def(488.0).only(confocal),
      schemaKey("emission", kObj, "", "the emission sub-model (default: gibson-lanni with the flat keys)")
          .holds({"psf.submodel"})
          .only(confocal),
      schemaKey("excitation", kObj, "", "the excitation sub-model (default: the emission's model at excitation_nm)")
          .holds({"psf.submodel"})
          .follows("emission")
          .only(confocal),
      depthVariantKey(),
      coverslipKey(),
      objectiveKey()};
  for (SchemaKey& k : rest) t.keys.push_back(k);
  t.discriminator = "model";
  return t;
}

SchemaObject psfMeasuredTable() {
  auto index = [](const char* name, const char* what) {
    return schemaKey(name, kInt, "", std::string(what) + " (0-based; unset: a file of several is refused)")
        .min(0)
        .max(65535)
        .eg(0);
  };
  return table(
      "psf.measured", "psf (measured)", "a measured PSF: a TIFF stack (docs/psf.md)",
      {schemaKey("file", kStr, "", "the PSF TIFF, relative to the scene file").eg("psf.tif").req(),
       schemaKey("voxel_um", SchemaType::Vec3, "um", "voxel size [dx, dy, dz] (overrides the TIFF's metadata)")
           .positive()
           .eg({0.065, 0.065, 0.1}),
       schemaKey("normalize", kStr, "", "slice: the centre slice sums to 1; peak: the peak is 1; none: as read")
           .oneOf({"slice", "peak", "none"})
           .def("slice"),
       schemaKey("background", SchemaType::NumberOrString, "",
                 "subtracted background: none, edge (the median of the stack's outer faces) or a number")
           .oneOf({"none", "edge"})
           .nonNegative()
           .def("none"),
       schemaKey("center", kStr, "", "the PSF's centre: none ((n - 1) / 2), peak (the brightest voxel) or centroid")
           .oneOf({"none", "peak", "centroid"})
           .def("none"),
       index("channel", "the channel of a multi-channel file"), index("frame", "the frame of a multi-frame file"),
       schemaKey("samples", kStr, "",
                 "area: each voxel holds the PSF integrated over its area; point: its value at the voxel's centre")
           .oneOf({"area", "point"})
           .def("area"),
       coverslipKey(),
       schemaKey("depth_variant", kBool, "", "must be false: a measured PSF is one PSF for every depth").def(false),
       objectiveKey()});
}

SchemaObject psfSubModelTable() {
  SchemaObject t = table("psf.submodel", "confocal sub-model",
                         "a confocal PSF's emission or excitation model; its optical keys default to the flat keys",
                         {schemaKey("model", kStr, "", "the sub-model (the excitation's default: the emission's)")
                              .oneOf({"gaussian", "born-wolf", "gibson-lanni", "vectorial"})
                              .def("gibson-lanni")});
  for (SchemaKey& k : opticalKeys(true, {"gibson-lanni", "vectorial"})) t.keys.push_back(k);
  t.discriminator = "model";
  return t;
}

SchemaObject cameraTable() {
  SchemaObject t = table(
      "camera", "camera", "noise and digitisation of the expected-photon image; model sets the preset keys first",
      {schemaKey("model", kStr, "",
                 "none: no noise; gaussian: the paper's additive noise; ideal: Poisson only; scmos, emccd, ccd: "
                 "camera presets")
           .oneOf({"none", "gaussian", "ideal", "scmos", "emccd", "ccd"})
           .def("none"),
       schemaKey("photons_per_fluorophore", kNum, "photons",
                 "photon budget: expected photons = this x image value + background")
           .nonNegative()
           .def(1.0),
       schemaKey("background_photons", kNum, "photons", "background photons per pixel").nonNegative().def(0.0),
       schemaKey("gaussian_sigma", kNum, "", "the paper's noise: standard deviation, in output units")
           .nonNegative()
           .def(0.0),
       schemaKey("gaussian_mean", kNum, "", "the paper's noise: mean, in output units").def(0.0),
       schemaKey("qe", kNum, "", "quantum efficiency (preset)").min(0).max(1),
       schemaKey("read_noise_e", kNum, "e-", "Gaussian read noise, rms at the ADC (preset)").nonNegative(),
       schemaKey("em_gain", kNum, "", "mean EM gain (1: no EM register; preset)").min(1),
       schemaKey("gain_e_per_adu", kNum, "e-/ADU", "conversion gain (preset)").positive(),
       schemaKey("offset_adu", kNum, "ADU", "offset (bias) (preset)"),
       schemaKey("bits", kInt, "bits", "ADC bit depth: round and clip to [0, 2^bits - 1] (0: no ADC; preset)")
           .min(0)
           .max(32),
       schemaKey("units", kStr, "", "output: noise-free photons, electrons at the ADC, or digital numbers (preset)")
           .oneOf({"photons", "electrons", "adu"}),
       schemaKey("frame", kInt, "", "noise frame number (a new draw per frame; a stack adds the plane index)")
           .min(0)
           .max(4294967295.0)
           .def(0),
       schemaKey("pixel_pitch_um", kNum, "um",
                 "the sensor's pixel pitch: with psf.objective and no image.pixel_um, image.pixel_um = pitch / "
                 "magnification")
           .positive()
           .max(1000)
           .eg(6.5)});
  t.discriminator = "model";
  // The preset keys' defaults, per model (applyCameraPreset is the one place their values live).
  for (CameraModel m : allCameraModels()) {
    CameraSpec c;
    applyCameraPreset(c, m);
    Json d{{"qe", c.qe},
           {"read_noise_e", c.readNoiseE},
           {"em_gain", c.emGain},
           {"gain_e_per_adu", c.gainEPerAdu},
           {"offset_adu", c.offsetAdu},
           {"bits", c.bits},
           {"units", cameraUnitsName(c.units)}};
    t.variantDefaults.push_back({cameraModelName(m), d});
  }
  for (SchemaKey& k : t.keys)  // the default model's values are the keys' defaults
    if (t.variantDefaults.front().second.contains(k.name)) k.def(t.variantDefaults.front().second[k.name]);
  return t;
}

std::vector<SchemaObject> buildAll() {
  std::vector<SchemaObject> all{sceneTable(),       imageTable(),       focusTable(),   psfGeneratedTable(),
                                psfMeasuredTable(), psfSubModelTable(), specimenTable()};
  for (const SchemaObject& g : geometrySchemas()) all.push_back(g);
  all.push_back(labelingSchema());
  all.push_back(cameraTable());
  all.push_back(limitsSchema());
  return all;
}

// The value of obj's discriminator key when it is one of the key's choices, else the key's default.
std::string variantOf(const SchemaObject& t, const Json& obj) {
  const SchemaKey& k = t.key(t.discriminator);
  if (obj.is_object() && obj.contains(k.name) && obj[k.name].is_string())
    for (const std::string& c : k.choices)
      if (obj[k.name] == c) return c;
  return k.defaultValue.is_string() ? k.defaultValue.get<std::string>() : k.choices.front();
}
}  // namespace

const std::vector<SchemaObject>& sceneSchemaObjects() {
  static const std::vector<SchemaObject> all = buildAll();
  return all;
}

const SchemaObject& sceneSchemaObject(const std::string& id) {
  for (const SchemaObject& o : sceneSchemaObjects())
    if (o.id == id) return o;
  throw std::logic_error("no scene schema table " + id);
}

SchemaObject schemaView(const std::string& id, const Json& obj) {
  if (id == "psf") return schemaView(obj.is_object() && obj.contains("file") ? "psf.measured" : "psf.generated", obj);
  SchemaObject t = sceneSchemaObject(id);
  if (t.discriminator.empty()) return t;
  const std::string v = variantOf(t, obj);
  for (const auto& [value, variantId] : t.variants)
    if (value == v) return sceneSchemaObject(variantId);
  for (const auto& [value, defaults] : t.variantDefaults)
    if (value == v)
      for (SchemaKey& k : t.keys)
        if (defaults.contains(k.name)) k.def(defaults[k.name]);
  std::vector<SchemaKey> keys;
  for (SchemaKey& k : t.keys)
    if (k.appliesTo(v)) keys.push_back(k);
  t.keys = keys;
  return t;
}

}  // namespace fluorosim
