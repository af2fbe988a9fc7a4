#pragma once
// Batch rendering (docs/batch.md): many scenes, or many random samplings of one
// scene (seeds, densities, noise frames), one TIFF per item and a CSV index.
// Deterministic sharding (--shard I/N) lets a scheduler's job array split it.
#include <cstdint>
#include <string>
#include <vector>

#include "render/scene/scene.h"

namespace fluorosim {

struct BatchItem {
  size_t index = 0;       // position in the manifest's full item list
  std::string name;       // output file stem
  std::string sceneFile;  // the scene file the item renders
  Json sceneJson;         // that scene, as parsed JSON
  std::string sceneBaseDir;
  bool haveSeed = false;
  uint64_t seed = 0;
  double densityScale = 1.0;  // multiplies every specimen's density or count
  bool haveFrame = false;
  uint32_t frame = 0;
};

struct BatchManifest {
  std::string file;
  std::string algorithm = "auto", backend = "auto", format = "tiff";
  bool noise = true;
  std::vector<BatchItem> items;
};

// Reads a manifest: {"scene": FILE or {...}, "items": [...], "sweep": {"seeds": [...],
// "density_scale": [...], "frames": [...]}, "algorithm", "backend", "format", "noise"}.
// Errors name the manifest and the key path.
// base: the limits each scene's "limits" key is read over (the --max-* flags over the defaults).
BatchManifest loadBatchManifest(const std::string& path, const ResourceLimits& base = resourceLimits());

// The scene an item renders (seed, density scale and frame applied).
Scene batchItemScene(const BatchItem& item, const std::string& manifestFile,
                     const ResourceLimits& base = resourceLimits());

// Items of shard i of n (index mod n == i), in manifest order.
std::vector<BatchItem> shardItems(const std::vector<BatchItem>& items, size_t shardIndex, size_t shardCount);

}  // namespace fluorosim
