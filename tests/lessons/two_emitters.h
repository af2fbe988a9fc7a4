#pragma once
// The small lesson the lesson tests share: two emitters 300 nm apart (3.6 PSF sigmas: two peaks along the
// profile), one step measuring "peaks"; stepKeys are the step's further keys (its expect, task, answer...).
#include <string>

namespace fluorosim::test {

inline std::string twoEmittersLesson(const std::string& stepKeys) {
  std::string s = R"({
  "title": "t", "goal": "g",
  "scene": {
    "image": {"width": 31, "height": 15, "pixel_um": 0.065},
    "psf": {"model": "gaussian", "size": [25, 25, 3], "voxel_um": [0.065, 0.065, 0.1]},
    "specimens": [
      {"name": "left", "geometry": {"type": "sphere", "radius_um": 0.0005, "resolution": 0},
       "position_um": [-0.15, 0, 0], "labeling": {"count": 1}, "brightness": 100},
      {"name": "right", "geometry": {"type": "sphere", "radius_um": 0.0005, "resolution": 0},
       "position_um": [0.15, 0, 0], "labeling": {"count": 1}, "brightness": 100}]},
  "steps": [
    {"set": {"algorithm": "reference", "profile": {"from_um": [-0.975, 0], "to_um": [0.975, 0]}},
     "text": "{peaks} peaks",
     "measure": [{"name": "peaks", "type": "peaks"}],
     STEP}]
})";
  return s.replace(s.find("STEP"), 4, stepKeys);
}

}  // namespace fluorosim::test
