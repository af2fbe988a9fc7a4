#include "render/analysis/accuracy_metric.h"

#include "render/base/error.h"

namespace fluorosim {

namespace {
void addImage(ErrorAccumulator& acc, const Image& a, const Image& ref) {
  if (a.pixels.size() != ref.pixels.size()) throw Error("relative difference: the images differ in size");
  for (size_t i = 0; i < a.pixels.size(); ++i) acc.add(a.pixels[i], ref.pixels[i]);
}
}  // namespace

ImageError imageError(const Image& a, const Image& ref) {
  ErrorAccumulator acc;
  addImage(acc, a, ref);
  return acc.result();
}

ImageError stackError(const ImageStack& a, const ImageStack& ref) {
  if (a.planes.size() != ref.planes.size()) throw Error("relative difference: the stacks differ in plane count");
  ErrorAccumulator acc;
  for (size_t p = 0; p < a.planes.size(); ++p) addImage(acc, a.planes[p], ref.planes[p]);
  return acc.result();
}

}  // namespace fluorosim
