#include "render/io/png_io.h"

#include <algorithm>
#include <cmath>
#include <vector>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb/stb_image_write.h>

#include "render/base/error.h"
#include "render/io/atomic_file.h"

namespace fluorosim {

namespace {
void appendBytes(void* ctx, void* data, int size) {
  static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size);
}
}  // namespace

void writePng(const std::string& path, const Image& image) {
  const auto& g = image.geometry;
  if (image.pixels.empty()) fail(path, "", "nothing to write (empty image)");
  float lo = image.pixels[0], hi = image.pixels[0];
  for (float v : image.pixels) {
    if (std::isfinite(v)) { lo = std::min(lo, v); hi = std::max(hi, v); }
  }
  double scale = hi > lo ? 255.0 / (hi - lo) : 0.0;
  std::vector<unsigned char> bytes(image.pixels.size());
  for (size_t n = 0; n < bytes.size(); ++n)
    bytes[n] = static_cast<unsigned char>(std::clamp(std::lround((image.pixels[n] - lo) * scale), 0L, 255L));
  std::string out;
  if (!stbi_write_png_to_func(appendBytes, &out, g.width, g.height, 1, bytes.data(), g.width))
    fail(path, "", "PNG encoding failed");
  writeFileAtomically(path, out);
}

}  // namespace fluorosim
