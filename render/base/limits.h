#pragma once
// Resource limits checked before allocating, so an oversized scene or file fails
// with a one-line Error that states the memory it would need instead of exhausting
// memory. The process-wide limits default to defaultResourceLimits(); a front end
// replaces them with setResourceLimits(), and a scene's own limits (its "limits"
// key, CLI flags) apply on one thread while a ScopedResourceLimits is alive.
#include <cstdint>
#include <string>
#include <vector>

#include "render/base/json_util.h"

namespace fluorosim {

struct ResourceLimits {
  uint64_t maxTriangles = 20000000;          // triangles in one loaded or built mesh
  uint64_t maxFluorophores = 200000000;      // fluorophores of one scene (all specimens)
  uint64_t maxImagePixels = 1ull << 26;      // width × height of one image plane
  uint64_t maxPsfVoxels = 1ull << 28;        // nx × ny × nz of one PSF
  uint64_t maxStackPlanes = 4096;            // focal planes of one stack
  uint64_t maxImageStackBytes = 8ull << 30;  // float32 bytes of all planes of one render
  bool operator==(const ResourceLimits& o) const {
    return maxTriangles == o.maxTriangles && maxFluorophores == o.maxFluorophores &&
           maxImagePixels == o.maxImagePixels && maxPsfVoxels == o.maxPsfVoxels && maxStackPlanes == o.maxStackPlanes &&
           maxImageStackBytes == o.maxImageStackBytes;
  }
  bool operator!=(const ResourceLimits& o) const { return !(*this == o); }
};

// The built-in defaults above.
ResourceLimits defaultResourceLimits();

// The limits in force on this thread: the innermost live ScopedResourceLimits, else the process-wide ones
// (defaults until setResourceLimits). Every loader and check below reads these by default.
ResourceLimits resourceLimits();
// Replaces the process-wide limits (all threads without a scope).
void setResourceLimits(const ResourceLimits& limits);

// Makes limits the ones in force on the calling thread until destroyed (scopes nest; the previous
// limits come back). sampleScene and runPipeline put a scene's limits in force this way. The scope is
// per thread: work handed to another thread (a thread pool, std::async) sees the process-wide limits,
// so capture resourceLimits() first and pass it (every check takes the limits as an argument).
class ScopedResourceLimits {
 public:
  explicit ScopedResourceLimits(const ResourceLimits& limits);
  ~ScopedResourceLimits();
  ScopedResourceLimits(const ScopedResourceLimits&) = delete;
  ScopedResourceLimits& operator=(const ScopedResourceLimits&) = delete;

 private:
  ResourceLimits limits_;
  const ResourceLimits* previous_;
};

// The JSON keys of the limits, in ResourceLimits order.
const std::vector<const char*>& resourceLimitKeys();
// The field of a key of resourceLimitKeys() (nullptr for another name).
uint64_t* resourceLimitField(ResourceLimits& limits, const std::string& key);

// Reads an object {"max_triangles": N, "max_fluorophores": N, "max_image_pixels": N, "max_psf_voxels": N,
// "max_stack_planes": N, "max_image_stack_bytes": N} (all optional, integers >= 1) over base; errors name the key path.
ResourceLimits parseResourceLimits(const JsonNode& node, const ResourceLimits& base);

// The keys of limits whose values differ from defaultResourceLimits(), as an object for a scene's "limits"
// (empty when all are the defaults); parseResourceLimits over the defaults reads it back.
Json resourceLimitsToJson(const ResourceLimits& limits);

// "12.0 MiB"-style size of a byte count (binary units).
std::string formatBytes(double bytes);

// Each check throws Error "file: place: <what> needs <memory> (limit <N> <unit>; raise <key>)" when over its limit.
void checkTriangles(uint64_t triangles, const std::string& file, const std::string& place,
                    const ResourceLimits& limits = resourceLimits());
void checkFluorophores(uint64_t fluorophores, const std::string& file, const std::string& place,
                       const ResourceLimits& limits = resourceLimits());
void checkImageSize(uint64_t width, uint64_t height, const std::string& file, const std::string& place,
                    const ResourceLimits& limits = resourceLimits());
void checkPsfSize(uint64_t nx, uint64_t ny, uint64_t nz, const std::string& file, const std::string& place,
                  const ResourceLimits& limits = resourceLimits());
void checkStackDepth(uint64_t planes, uint64_t width, uint64_t height, const std::string& file,
                     const std::string& place, const ResourceLimits& limits = resourceLimits());

}  // namespace fluorosim
