#include "app/gui/state/mesh_cache.h"

#include <algorithm>

#include "render/scene/scene_limits.h"

namespace fluorosim::app {

bool MeshCache::update(const SceneDocument& doc, const std::vector<int>& shownSpecimens) {
  const Scene& sc = doc.scene();
  std::vector<std::string> keys;
  std::map<std::string, Mesh> next;
  error_.clear();
  const Json& specs = doc.json().contains("specimens") ? doc.json()["specimens"] : Json::array();
  for (size_t s = 0; s < sc.specimens.size(); ++s) {
    Json k = specs.at(s);
    k.erase("labeling"), k.erase("brightness"), k.erase("name");
    std::string key = k.dump();
    keys.push_back(key);
    if (next.count(key)) continue;
    auto it = cache_.find(key);
    if (it != cache_.end()) {
      next[key] = std::move(it->second);
      continue;
    }
    try {
      next[key] = specimenMesh(sc, s);
    } catch (const std::exception& e) {
      next[key] = Mesh{};
      error_ = e.what();
    }
  }
  std::string shown;
  for (int s : shownSpecimens) shown += std::to_string(s) + ",";
  bool changed = keys != keys_ || shown != shown_;
  cache_ = std::move(next);
  keys_ = keys;
  shown_ = shown;
  return changed;
}

std::vector<const Mesh*> MeshCache::meshes(const std::vector<int>& shownSpecimens) {
  static const Mesh kHidden;
  std::vector<const Mesh*> ptrs;
  for (size_t s = 0; s < keys_.size(); ++s) {
    bool visible = shownSpecimens.empty() ||
                   std::find(shownSpecimens.begin(), shownSpecimens.end(), static_cast<int>(s)) != shownSpecimens.end();
    ptrs.push_back(visible ? &cache_[keys_[s]] : &kHidden);
  }
  return ptrs;
}

std::array<double, 2> MeshCache::focusRange(double zUm) const {
  double lo = 1e300, hi = -1e300;
  for (const auto& entry : cache_) {
    const Mesh& m = entry.second;
    if (m.vertices.empty()) continue;
    auto b = bounds(m);
    lo = std::min(lo, b[0][2]), hi = std::max(hi, b[1][2]);
  }
  if (lo > hi) lo = -2, hi = 2;
  return {std::min(lo - 2, zUm), std::max(hi + 2, zUm)};
}

void MeshCache::growBounds(std::array<double, 3>& lo, std::array<double, 3>& hi) const {
  for (const auto& k : keys_) {
    auto it = cache_.find(k);
    if (it == cache_.end() || it->second.vertices.empty()) continue;
    auto b = bounds(it->second);
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], b[0][a]), hi[a] = std::max(hi[a], b[1][a]);
  }
}

}  // namespace fluorosim::app
