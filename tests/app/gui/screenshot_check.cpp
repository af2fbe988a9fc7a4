// Checks a screenshot of the app (and its OUT.png.json panel rectangles): the 3D view
// and the image view are drawn (not blank, not the background), and the image view
// shows the rendered image: the drawn image, resampled back to the image's pixels,
// correlates with the CLI's independent rendering of the same scene (NCC > 0.98; the
// display maps values to grey levels linearly, so the correlation is near 1 only when
// the right image is shown the right way up, and well below it when mirrored).
// usage: fluorosim_screenshot_check SHOT.png REF.tif
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "app/gui/analysis.h"
#include "render/base/json_util.h"
#include "render/io/tiff_io.h"

using namespace fluorosim;

namespace {
struct Shot {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[(static_cast<size_t>(y) * w + x) * 3]; }
};

// Standard deviation of grey levels in a rectangle, and the fraction of pixels that differ
// from the rectangle's most common colour (the background).
void regionStats(const Shot& s, const std::vector<double>& r, double& sd, double& nonBackground) {
  int x0 = static_cast<int>(r[0]), y0 = static_cast<int>(r[1]), x1 = x0 + static_cast<int>(r[2]), y1 = y0 + static_cast<int>(r[3]);
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, s.w), y1 = std::min(y1, s.h);
  std::vector<int> hist(1 << 15, 0);
  double sum = 0, sum2 = 0;
  long n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const unsigned char* p = s.at(x, y);
      double g = (p[0] + p[1] + p[2]) / 3.0;
      sum += g, sum2 += g * g, ++n;
      hist[((p[0] >> 3) << 10) | ((p[1] >> 3) << 5) | (p[2] >> 3)]++;
    }
  if (n == 0) {
    sd = 0, nonBackground = 0;
    return;
  }
  int mode = 0;
  for (int v : hist) mode = std::max(mode, v);
  sd = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
  nonBackground = 1.0 - static_cast<double>(mode) / n;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fluorosim_screenshot_check SHOT.png REF.tif\n");
    return 2;
  }
  try {
    Shot s;
    int comp = 0;
    unsigned char* data = stbi_load(argv[1], &s.w, &s.h, &comp, 3);
    if (!data) throw std::runtime_error(std::string(argv[1]) + ": cannot read the PNG");
    s.rgb.assign(data, data + static_cast<size_t>(s.w) * s.h * 3);
    stbi_image_free(data);
    Json meta = readJsonFile(std::string(argv[1]) + ".json");
    auto v3d = meta["view3d"].get<std::vector<double>>(), img = meta["image"].get<std::vector<double>>();
    auto drawn = meta["image_drawn"].get<std::vector<double>>();
    int failures = 0;
    auto check = [&](bool ok, const std::string& what) {
      std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what.c_str());
      failures += ok ? 0 : 1;
    };
    double sd, nb;
    regionStats(s, {0, 0, static_cast<double>(s.w), static_cast<double>(s.h)}, sd, nb);
    check(sd > 5, "the window is not blank (grey sd " + std::to_string(sd) + ")");
    regionStats(s, v3d, sd, nb);
    check(v3d[2] > 100 && v3d[3] > 100, "3D view is at least 100x100 px");
    check(sd > 3 && nb > 0.02, "3D view draws something besides its background (sd " + std::to_string(sd) +
                                   ", non-background " + std::to_string(nb) + ")");
    regionStats(s, img, sd, nb);
    check(sd > 3 && nb > 0.02, "image view draws something besides its background (sd " + std::to_string(sd) +
                                   ", non-background " + std::to_string(nb) + ")");
    TiffVolume ref = readTiff(argv[2]);
    check(drawn[2] >= ref.width && drawn[3] >= ref.height, "the image is drawn at least 1 screen px per pixel");
    // Sample the drawn image at each image pixel's centre.
    std::vector<float> shown(static_cast<size_t>(ref.width) * ref.height), refPlane(ref.data.begin(), ref.data.begin() + shown.size());
    std::vector<float> mirrored(shown.size());
    for (int j = 0; j < ref.height; ++j)
      for (int i = 0; i < ref.width; ++i) {
        int x = static_cast<int>(drawn[0] + (i + 0.5) * drawn[2] / ref.width);
        int y = static_cast<int>(drawn[1] + (j + 0.5) * drawn[3] / ref.height);
        const unsigned char* p = s.at(std::min(x, s.w - 1), std::min(y, s.h - 1));
        shown[static_cast<size_t>(j) * ref.width + i] = (p[0] + p[1] + p[2]) / 3.0f;
      }
    for (int j = 0; j < ref.height; ++j)
      for (int i = 0; i < ref.width; ++i)
        mirrored[static_cast<size_t>(j) * ref.width + i] = refPlane[static_cast<size_t>(ref.height - 1 - j) * ref.width + i];
    double ncc = app::normalizedCrossCorrelation(shown, refPlane);
    double nccFlip = app::normalizedCrossCorrelation(shown, mirrored);
    check(ncc > 0.98, "the image view shows the rendered image (NCC with the CLI rendering " + std::to_string(ncc) + ")");
    check(nccFlip < ncc - 0.05, "and the right way up (NCC with it mirrored in y " + std::to_string(nccFlip) + ")");
    return failures ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "screenshot check: %s\n", e.what());
    return 1;
  }
}
