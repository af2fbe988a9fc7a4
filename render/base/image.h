#pragma once
// Images and their geometry (docs/conventions.md): pixel (column i, row j) has its
// centre at origin + ((i + 0.5)·pixel, (j + 0.5)·pixel); row 0 is stored first.
#include <cstddef>
#include <vector>

namespace fluorosim {

struct ImageGeometry {
  int width = 256, height = 256;
  double pixelUm = 0.065;
  double originXUm = -8.32, originYUm = -8.32;  // the image's corner

  double pixelCentreX(int i) const { return originXUm + (i + 0.5) * pixelUm; }
  double pixelCentreY(int j) const { return originYUm + (j + 0.5) * pixelUm; }
  size_t pixelCount() const { return static_cast<size_t>(width) * height; }
  // A geometry of the given size centred on x = y = 0.
  static ImageGeometry centred(int width, int height, double pixelUm) {
    return ImageGeometry{width, height, pixelUm, -0.5 * width * pixelUm, -0.5 * height * pixelUm};
  }
};

// A float image; pixels[j * width + i].
struct Image {
  ImageGeometry geometry;
  std::vector<float> pixels;
  Image() = default;
  explicit Image(const ImageGeometry& g) : geometry(g), pixels(g.pixelCount(), 0.0f) {}
  float& at(int i, int j) { return pixels[static_cast<size_t>(j) * geometry.width + i]; }
  float at(int i, int j) const { return pixels[static_cast<size_t>(j) * geometry.width + i]; }
};

// One image per focal plane, with the planes' z (µm).
struct ImageStack {
  std::vector<Image> planes;
  std::vector<double> zUm;
};

}  // namespace fluorosim
