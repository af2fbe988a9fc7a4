#include "render/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "render/base/error.h"
#include "render/io/atomic_file.h"
#include "render/psf/presets.h"
#include "render/scene/scene_schema.h"

namespace fluorosim {

namespace {
std::string dirOf(const std::string& path) {
  auto s = path.find_last_of('/');
  return s == std::string::npos ? "." : path.substr(0, s);
}

ImageGeometry parseImage(const JsonNode& n) {
  const SchemaObject& table = sceneSchemaObject("image");
  requireObject(n, table);
  ImageGeometry g;
  auto dim = [&](const char* key) {
    const SchemaKey& k = table.key(key);
    if (!n.has(key)) return k.defaultValue.get<int>();
    long long v = n[key].integer();
    if (!k.inRange(static_cast<double>(v))) n[key].expected("an image size " + k.integerRange() + " pixels");
    return static_cast<int>(v);
  };
  g.width = dim("width");
  g.height = dim("height");
  g.pixelUm = n.positive("pixel_um", 0.065);
  if (n.has("origin_um")) {
    auto o = n["origin_um"].numbers(2);
    g.originXUm = o[0];
    g.originYUm = o[1];
  } else {
    g.originXUm = -0.5 * g.width * g.pixelUm;
    g.originYUm = -0.5 * g.height * g.pixelUm;
  }
  return g;
}

// image.pixel_um from the objective's magnification and the camera's pixel pitch, when image.pixel_um is not given
// (the origin, when not given, centres the image at that pixel size).
void derivePixelSize(const JsonNode& root, Scene& sc) {
  const ObjectivePreset* o = findObjectivePreset(sc.psf.objective);
  if (!o || !(sc.camera.pixelPitchUm > 0)) return;
  const bool hasImage = root.has("image");
  if (hasImage && root["image"].has("pixel_um")) return;
  sc.image.pixelUm = sc.camera.pixelPitchUm / o->magnification;
  if (!hasImage || !root["image"].has("origin_um")) {
    sc.image.originXUm = -0.5 * sc.image.width * sc.image.pixelUm;
    sc.image.originYUm = -0.5 * sc.image.height * sc.image.pixelUm;
  }
}

SpecimenSpec parseSpecimen(const JsonNode& n, const std::string& baseDir) {
  requireObject(n, sceneSchemaObject("specimen"));
  SpecimenSpec s;
  s.name = n.string("name", "");
  s.geometry = parseGeometry(n["geometry"], baseDir);
  if (n.has("position_um")) s.transform.translationUm = n["position_um"].vec3();
  if (n.has("rotation_deg")) s.transform.rotationDeg = n["rotation_deg"].vec3();
  if (n.has("scale")) {
    JsonNode sc = n["scale"];
    if (sc.value().is_array()) {
      s.transform.scale = sc.vec3();
      for (int a = 0; a < 3; ++a)
        if (s.transform.scale[a] == 0) sc[a].expected("a non-zero scale");
    } else {
      double v = sc.positive();
      s.transform.scale = {v, v, v};
    }
  }
  if (n.has("labeling")) s.labeling = parseLabeling(n["labeling"]);
  if (n.has("brightness")) s.brightness = n["brightness"].nonNegative();
  return s;
}
}  // namespace

std::vector<double> stackPlanes(double from, double to, double step) {
  std::vector<double> z;
  long long n = static_cast<long long>(std::floor((to - from) / step + 1e-9)) + 1;
  for (long long k = 0; k < n; ++k) z.push_back(from + k * step);
  return z;
}

Scene parseScene(const Json& json, const std::string& file, const std::string& baseDir,
                 const ResourceLimits& base) {
  JsonNode root(json, file, "");
  requireObject(root, sceneSchemaObject("scene"));
  Scene sc;
  sc.limits = base;
  sc.file = file;
  sc.baseDir = baseDir;
  if (root.has("name")) root["name"].string();
  if (root.has("description")) root["description"].string();
  if (root.has("seed")) {
    long long s = root["seed"].integer();
    if (s < 0) root["seed"].expected("a seed >= 0");
    sc.seed = static_cast<uint64_t>(s);
  }
  if (root.has("image")) {
    sc.image = parseImage(root["image"]);
    if (root["image"].has("model"))
      sc.imageModel = parseImageModel(oneOf(root["image"]["model"], sceneSchemaObject("image").key("model").choices));
  }
  if (root.has("focus")) {
    JsonNode f = root["focus"];
    requireObject(f, sceneSchemaObject("focus"));
    if (f.has("z_um") == f.has("stack_um")) f.fail("give exactly one of z_um or stack_um");
    sc.focusOffsetUm = f.number("offset_um", 0.0);
    if (f.has("z_um")) {
      sc.focusZUm = {f["z_um"].number()};
    } else {
      auto s = f["stack_um"].numbers(3);
      if (!(s[2] > 0)) f["stack_um"][2].expected("a positive step");
      if (s[1] < s[0]) f["stack_um"].fail("the stack must go from a lower to a higher z (from <= to)");
      if ((s[1] - s[0]) / s[2] > 100000) f["stack_um"].fail("more than 100000 planes");
      sc.focusZUm = stackPlanes(s[0], s[1], s[2]);
      sc.isStack = true;
      sc.stackStepUm = s[2];
    }
    for (double& z : sc.focusZUm) z += sc.focusOffsetUm;
  }
  // The fluorophore preset sets the PSF's wavelengths (psf.wavelength_nm, psf.excitation_nm override it).
  const FluorophorePreset* fluorophore = root.has("fluorophore") ? &fluorophorePreset(root["fluorophore"]) : nullptr;
  if (root.has("psf")) {
    sc.psf = parsePsfSpec(root["psf"], baseDir, fluorophore);
  } else if (fluorophore) {
    applyFluorophorePreset(sc.psf, *fluorophore);
  }
  if (root.has("specimens")) {
    JsonNode sp = root["specimens"];
    sp.requireArray();
    for (size_t i = 0; i < sp.size(); ++i) sc.specimens.push_back(parseSpecimen(sp[i], baseDir));
  }
  if (root.has("camera")) sc.camera = parseCameraSpec(root["camera"]);
  derivePixelSize(root, sc);
  if (root.has("limits")) sc.limits = parseResourceLimits(root["limits"], sc.limits);
  return sc;
}

Scene loadScene(const std::string& path, const ResourceLimits& base) {
  return parseScene(readJsonFile(path), path, dirOf(path), base);
}

Mesh specimenMesh(const Scene& scene, size_t s) {
  ScopedResourceLimits scope(scene.limits);  // the mesh loaders and primitives check against these
  const auto& sp = scene.specimens.at(s);
  return transformed(buildGeometry(sp.geometry), sp.transform);
}

Fluorophores sampleSpecimen(const Scene& scene, size_t s) {
  ScopedResourceLimits scope(scene.limits);  // mesh loaders, primitives and labeling check against these
  const std::string file = scene.file.empty() ? std::string("scene") : scene.file;
  const std::string place = "specimens[" + std::to_string(s) + "]";
  Mesh m;
  try {
    m = specimenMesh(scene, s);
  } catch (const Error& e) {
    std::string msg = e.what();  // a mesh file's errors name it; a scene key's name the scene
    if (scene.specimens[s].geometry.type == "mesh" || (!scene.file.empty() && msg.rfind(scene.file, 0) == 0)) throw;
    throw Error(formatError(file, place + ".geometry", msg));
  }
  checkTriangles(m.triangles.size(), file, place + ".geometry", scene.limits);  // built shapes, e.g. icospheres
  try {
    const SpecimenSpec& sp = scene.specimens[s];
    return labelMesh(m, sp.labeling, static_cast<float>(sp.brightness), SampleKey{scene.seed, static_cast<uint32_t>(s)});
  } catch (const Error& e) {
    std::string msg = e.what();
    if (msg.rfind(file + ":", 0) == 0) throw;
    throw Error(formatError(file, place, msg));
  }
}

void appendSpecimen(Fluorophores& all, const Fluorophores& f, const Scene& scene) {
  checkFluorophores(all.size() + f.size(), scene.file.empty() ? std::string("scene") : scene.file, "specimens",
                    scene.limits);  // the scene's running total
  all.append(f);
}

Fluorophores sampleScene(const Scene& scene) {
  Fluorophores all;
  for (size_t s = 0; s < scene.specimens.size(); ++s) appendSpecimen(all, sampleSpecimen(scene, s), scene);
  return all;
}

void scaleDensity(Scene& scene, double factor) {
  for (auto& sp : scene.specimens) {
    sp.labeling.value *= factor;
    if (sp.labeling.amount == LabelingSpec::Amount::Count) sp.labeling.value = std::round(sp.labeling.value);
  }
}

Fluorophores selectSpecimens(const Fluorophores& all, const std::vector<int>& shown) {
  if (shown.empty()) return all;
  Fluorophores out;
  for (size_t n = 0; n < all.size(); ++n)
    if (std::find(shown.begin(), shown.end(), all.specimen[n]) != shown.end())
      out.push(all.x[n], all.y[n], all.z[n], all.brightness[n], all.specimen[n]);
  return out;
}

void writeFluorophoresCsv(const std::string& path, const Fluorophores& f) {
  std::string out = "x_um,y_um,z_um,brightness,specimen\n";
  char line[160];
  for (size_t n = 0; n < f.size(); ++n) {
    std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%d\n", f.x[n], f.y[n], f.z[n], f.brightness[n], f.specimen[n]);
    out += line;
  }
  writeFileAtomically(path, out);
}

Fluorophores readFluorophoresCsv(const std::string& path, const ResourceLimits& limits) {
  std::istringstream in(readFileBytes(path));
  std::string line;
  Fluorophores f;
  size_t lineNo = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!header) {
      header = true;
      if (line.rfind("x_um,y_um,z_um", 0) == 0) continue;
      if (!(std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '-' || line[0] == '+' || line[0] == '.'))
        fail(path, "line 1", "expected the header x_um,y_um,z_um[,brightness[,specimen]]");
    }
    double v[5] = {0, 0, 0, 1, -1};
    int count = 0;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) {
      if (count >= 5) fail(path, "line " + std::to_string(lineNo), "more than 5 columns");
      char* end = nullptr;
      v[count] = std::strtod(cell.c_str(), &end);
      while (end && (*end == ' ' || *end == '\t')) ++end;
      if (cell.empty() || !end || *end != '\0')
        fail(path, "line " + std::to_string(lineNo), "column " + std::to_string(count + 1) + ": '" + cell + "' is not a number");
      if (!std::isfinite(v[count]))
        fail(path, "line " + std::to_string(lineNo), "column " + std::to_string(count + 1) + ": non-finite value");
      if (std::fabs(v[count]) > std::numeric_limits<float>::max())
        fail(path, "line " + std::to_string(lineNo), "column " + std::to_string(count + 1) + ": '" + cell +
                                                         "' is out of range (a single-precision float)");
      if (count == 4 && !(v[4] >= -1 && v[4] <= 2147483647.0 && v[4] == std::floor(v[4])))
        fail(path, "line " + std::to_string(lineNo), "column 5: specimen '" + cell + "' is not an index (-1 or more)");
      ++count;
    }
    if (count < 3) fail(path, "line " + std::to_string(lineNo), "expected at least x_um,y_um,z_um");
    if (f.size() >= limits.maxFluorophores)
      checkFluorophores(f.size() + 1, path, "line " + std::to_string(lineNo), limits);
    f.push(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]), static_cast<float>(v[3]),
           static_cast<int32_t>(v[4]));
  }
  return f;
}

}  // namespace fluorosim
