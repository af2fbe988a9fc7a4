#pragma once
// The specimens' meshes for the 3D view, built on the UI thread once per geometry and
// cached by the specimen's JSON (without labeling, brightness and name). Window-less.
#include <array>
#include <map>
#include <string>
#include <vector>

#include "app/gui/scene_document.h"
#include "sampling/mesh.h"

namespace fluorosim::app {

class MeshCache {
 public:
  // Builds the meshes of new geometries; returns true when the meshes or the shown set changed.
  bool update(const SceneDocument& doc, const std::vector<int>& shownSpecimens);
  // One mesh per specimen (an empty one for those hidden by shownSpecimens; empty: all shown).
  std::vector<const Mesh*> meshes(const std::vector<int>& shownSpecimens);
  // z range (µm) the sweep covers: the meshes' z extent plus 2 µm, and z itself.
  std::array<double, 2> focusRange(double zUm) const;
  // Grows lo/hi (µm) to hold every specimen's mesh.
  void growBounds(std::array<double, 3>& lo, std::array<double, 3>& hi) const;
  // The last mesh error ("" when every mesh built).
  const std::string& error() const { return error_; }

 private:
  std::map<std::string, Mesh> cache_;
  std::vector<std::string> keys_;  // per specimen
  std::string shown_;
  std::string error_;
};

}  // namespace fluorosim::app
