// Checks File > Save figure's PNG (fluorosim --save-figure) against the CLI's rendering of the same scene: the
// figure is the width asked for, its image part is the image's aspect at the bottom (no profile set), every
// image pixel shows the viridis entry of its value under min-max contrast (matplotlib's table, entry
// floor(256 t), within 2 entries for the engines' rounding), and the scale bar is as long as its length says: the
// round length (1, 2 or 5 × 10^k µm) at or below a fifth of the field, times figure pixels per µm.
// usage: fluorosim_figure_check FIGURE.png REF.tif WIDTH PIXEL_UM
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "app/gui/colormap.h"
#include "render/io/tiff_io.h"

using namespace fluorosim;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: fluorosim_figure_check FIGURE.png REF.tif WIDTH PIXEL_UM\n");
    return 2;
  }
  try {
    int w = 0, h = 0, n = 0;
    unsigned char* px = stbi_load(argv[1], &w, &h, &n, 3);
    if (!px) throw std::runtime_error(std::string(argv[1]) + ": cannot read the PNG");
    std::vector<unsigned char> rgb(px, px + static_cast<size_t>(w) * h * 3);
    stbi_image_free(px);
    auto at = [&](int x, int y) { return &rgb[(static_cast<size_t>(y) * w + x) * 3]; };
    const int width = std::atoi(argv[3]);
    const double pixelUm = std::atof(argv[4]);
    TiffVolume ref = readTiff(argv[2]);
    int failures = 0;
    auto check = [&](bool ok, const std::string& what) {
      std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what.c_str());
      failures += ok ? 0 : 1;
    };
    check(w == width, "the figure is " + std::to_string(w) + " pixels wide (asked " + std::to_string(width) + ")");
    const double s = static_cast<double>(w) / ref.width;  // figure pixels per image pixel
    const int imageH = static_cast<int>(std::lround(ref.height * s)), imageY = h - imageH;
    check(imageY >= 0 && imageY < h / 4,
          "the image fills the width below a title strip of " + std::to_string(imageY) + " pixels");
    // Colours: each image pixel's centre against viridis at its min-max contrast.
    const float* v = ref.data.data();
    const size_t np = static_cast<size_t>(ref.width) * ref.height;
    const float lo = *std::min_element(v, v + np), hi = *std::max_element(v, v + np);
    int tested = 0, matched = 0;
    for (int j = 0; j < ref.height; ++j)
      for (int i = 0; i < ref.width; ++i) {
        if (j > ref.height * 0.75 && i < ref.width * 0.4) continue;  // the scale bar and its label
        const double t = (v[static_cast<size_t>(j) * ref.width + i] - lo) / (hi - lo);
        const int idx = std::min(255, static_cast<int>(std::floor(256 * t)));
        const unsigned char* p = at(static_cast<int>((i + 0.5) * s), imageY + static_cast<int>((j + 0.5) * s));
        bool ok = false;
        for (int d = -2; d <= 2 && !ok; ++d) {
          const uint8_t* e = app::colormapTableEntry(app::kColormapViridis, std::clamp(idx + d, 0, 255));
          ok = p[0] == e[0] && p[1] == e[1] && p[2] == e[2];
        }
        ++tested, matched += ok;
      }
    check(matched >= tested * 0.995,
          std::to_string(matched) + " of " + std::to_string(tested) + " image pixels show their viridis colour");
    // The scale bar: the longest run of pure white in the image's bottom quarter (viridis has no white).
    const double fieldUm = ref.width * pixelUm, fifth = fieldUm / 5;
    double barUm = 1e-6;
    for (double p10 = 1e-3; p10 <= 1e4; p10 *= 10)
      for (double m : {1.0, 2.0, 5.0})
        if (m * p10 <= fifth * (1 + 1e-9)) barUm = m * p10;
    const double expectPx = barUm / pixelUm * s;
    int best = 0;
    for (int y = imageY + imageH * 3 / 4; y < h; ++y)
      for (int x = 0, run = 0; x < w; ++x) {
        const unsigned char* p = at(x, y);
        run = p[0] == 255 && p[1] == 255 && p[2] == 255 ? run + 1 : 0;
        best = std::max(best, run);
      }
    check(std::fabs(best - expectPx) <= 1,
          "the scale bar is " + std::to_string(best) + " pixels: " + std::to_string(barUm) + " um at " +
              std::to_string(s / pixelUm) + " pixels per um is " + std::to_string(expectPx));
    return failures ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "figure check: %s\n", e.what());
    return 1;
  }
}
