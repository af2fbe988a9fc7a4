#include "render/base/limits.h"

#include <cstdio>
#include <mutex>

#include "render/base/error.h"
#include "render/base/schema.h"

namespace fluorosim {

namespace {
std::mutex gMutex;
ResourceLimits gLimits;
thread_local const ResourceLimits* tScoped = nullptr;

// Bytes of one element of each kind, as the pipeline stores them.
constexpr double kTriangleBytes = 3 * 4 + 3 * 8;     // indices + (about) one vertex of 3 doubles
constexpr double kFluorophoreBytes = 3 * 4 + 4 + 4;  // x, y, z, brightness, specimen (float/int32)
constexpr double kFloatBytes = 4;

// Saturating product (a huge header must not wrap around to a small number).
uint64_t mul(uint64_t a, uint64_t b) {
  if (a != 0 && b > UINT64_MAX / a) return UINT64_MAX;
  return a * b;
}

[[noreturn]] void over(const std::string& file, const std::string& place, const std::string& what, double bytes,
                       uint64_t limit, const char* unit, const char* key) {
  fail(
      file, place,
      what + " needs " + formatBytes(bytes) + " (limit " + std::to_string(limit) + " " + unit + "; raise " + key + ")");
}
}  // namespace

ResourceLimits defaultResourceLimits() { return ResourceLimits{}; }

ResourceLimits resourceLimits() {
  if (tScoped) return *tScoped;
  std::lock_guard<std::mutex> lock(gMutex);
  return gLimits;
}

void setResourceLimits(const ResourceLimits& limits) {
  std::lock_guard<std::mutex> lock(gMutex);
  gLimits = limits;
}

ScopedResourceLimits::ScopedResourceLimits(const ResourceLimits& limits) : limits_(limits), previous_(tScoped) {
  tScoped = &limits_;
}

ScopedResourceLimits::~ScopedResourceLimits() { tScoped = previous_; }

const std::vector<const char*>& resourceLimitKeys() {
  static const std::vector<const char*> keys{"max_triangles",  "max_fluorophores", "max_image_pixels",
                                             "max_psf_voxels", "max_stack_planes", "max_image_stack_bytes"};
  return keys;
}

uint64_t* resourceLimitField(ResourceLimits& l, const std::string& key) {
  uint64_t* fields[] = {&l.maxTriangles, &l.maxFluorophores, &l.maxImagePixels,
                        &l.maxPsfVoxels, &l.maxStackPlanes,  &l.maxImageStackBytes};
  const auto& keys = resourceLimitKeys();
  for (size_t k = 0; k < keys.size(); ++k)
    if (key == keys[k]) return fields[k];
  return nullptr;
}

const SchemaObject& limitsSchema() {
  static const SchemaObject table = [] {
    const char* what[] = {"triangles of one mesh (mesh files as they are read, built shapes before building)",
                          "fluorophores of the scene (each specimen's expected and drawn count, the running total)",
                          "width x height of one image plane",
                          "nx x ny x nz voxels of one PSF (a model's size, a PSF TIFF's header)",
                          "focal planes of one render",
                          "float32 bytes of all planes of one render"};
    SchemaObject t;
    t.id = "limits";
    t.title = "Resource limits";
    t.description =
        "Checked before anything is allocated; a key left out keeps the limit in force when the scene is "
        "read (the CLI's --max-* flags override the scene's key).";
    ResourceLimits d = defaultResourceLimits();
    for (const char* key : resourceLimitKeys()) {
      const size_t i = t.keys.size();
      t.keys.push_back(schemaKey(key, SchemaType::Integer, i == 5 ? "bytes" : "", std::string("the most ") + what[i])
                           .def(*resourceLimitField(d, key))
                           .min(1));
    }
    return t;
  }();
  return table;
}

ResourceLimits parseResourceLimits(const JsonNode& node, const ResourceLimits& base) {
  const SchemaObject& table = limitsSchema();
  requireObject(node, table);
  ResourceLimits out = base;
  for (const char* key : resourceLimitKeys()) {
    if (!node.has(key)) continue;
    long long n = node[key].integer();
    if (!table.key(key).inRange(static_cast<double>(n)))
      node[key].fail("expected an integer >= 1, got " + std::to_string(n));
    *resourceLimitField(out, key) = static_cast<uint64_t>(n);
  }
  return out;
}

Json resourceLimitsToJson(const ResourceLimits& limits) {
  Json j = Json::object();
  ResourceLimits given = limits, defaults = defaultResourceLimits();
  for (const char* key : resourceLimitKeys())
    if (*resourceLimitField(given, key) != *resourceLimitField(defaults, key)) j[key] = *resourceLimitField(given, key);
  return j;
}

std::string formatBytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

void checkTriangles(uint64_t triangles, const std::string& file, const std::string& place,
                    const ResourceLimits& limits) {
  if (triangles > limits.maxTriangles)
    over(file, place, "mesh of " + std::to_string(triangles) + " triangles", triangles * kTriangleBytes,
         limits.maxTriangles, "triangles", "max_triangles");
}

void checkFluorophores(uint64_t fluorophores, const std::string& file, const std::string& place,
                       const ResourceLimits& limits) {
  if (fluorophores > limits.maxFluorophores)
    over(file, place, std::to_string(fluorophores) + " fluorophores", fluorophores * kFluorophoreBytes,
         limits.maxFluorophores, "fluorophores", "max_fluorophores");
}

void checkImageSize(uint64_t width, uint64_t height, const std::string& file, const std::string& place,
                    const ResourceLimits& limits) {
  uint64_t n = mul(width, height);
  if (n > limits.maxImagePixels)
    over(file, place, "image of " + std::to_string(width) + " x " + std::to_string(height) + " pixels",
         static_cast<double>(width) * static_cast<double>(height) * kFloatBytes, limits.maxImagePixels, "pixels",
         "max_image_pixels");
}

void checkPsfSize(uint64_t nx, uint64_t ny, uint64_t nz, const std::string& file, const std::string& place,
                  const ResourceLimits& limits) {
  uint64_t n = mul(mul(nx, ny), nz);
  if (n > limits.maxPsfVoxels)
    over(file, place,
         "PSF of " + std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz) + " voxels",
         static_cast<double>(nx) * static_cast<double>(ny) * static_cast<double>(nz) * kFloatBytes, limits.maxPsfVoxels,
         "voxels", "max_psf_voxels");
}

void checkStackDepth(uint64_t planes, uint64_t width, uint64_t height, const std::string& file,
                     const std::string& place, const ResourceLimits& limits) {
  double bytes = static_cast<double>(planes) * static_cast<double>(width) * static_cast<double>(height) * kFloatBytes;
  if (planes > limits.maxStackPlanes)
    over(file, place, "stack of " + std::to_string(planes) + " planes", bytes, limits.maxStackPlanes, "planes",
         "max_stack_planes");
  if (bytes > static_cast<double>(limits.maxImageStackBytes))
    over(file, place,
         "stack of " + std::to_string(planes) + " planes of " + std::to_string(width) + " x " + std::to_string(height) +
             " pixels",
         bytes, limits.maxImageStackBytes, "bytes", "max_image_stack_bytes");
}

}  // namespace fluorosim
