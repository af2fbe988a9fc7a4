// Save figure (issue 23): the figure composed on the CPU has the asked width and the image's aspect, the image's
// pixels as the view mapped them, a scale bar whose length in pixels follows from the pixel size, the profile
// plot when asked, and it round-trips through PNG.
#include <catch2/catch.hpp>

#include <cmath>

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "app/gui/colormap.h"
#include "app/gui/figure.h"
#include "render/base/error.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;
using namespace fluorosim::app;

namespace {
// An 8 x 4 image whose value is its column (0 to 7), through gray with contrast [0, 7].
FigureContent rampContent() {
  FigureContent c;
  c.imageWidth = 8, c.imageHeight = 4;
  std::vector<float> v;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 8; ++i) v.push_back(static_cast<float>(i));
  c.rgba = mapToRgba(v, 0, 7, kColormapGray);
  c.pixelUm = 0.5;
  c.title = "ramp";
  c.annotation = "focal plane z = 0.000 µm";
  return c;
}

bool white(const uint8_t* p) { return p[0] == 255 && p[1] == 255 && p[2] == 255; }

// The longest run of pure white pixels in one row within [y0, y1).
int longestWhiteRun(const RgbImage& im, int y0, int y1, int* row = nullptr) {
  int best = 0;
  for (int y = y0; y < y1; ++y) {
    int run = 0;
    for (int x = 0; x < im.width; ++x) {
      run = white(im.at(x, y)) ? run + 1 : 0;
      if (run > best) best = run, row ? * row = y : 0;
    }
  }
  return best;
}
}  // namespace

TEST_CASE("figure: size, image pixels through the colormap, and the scale bar's length", "[appstate]") {
  FigureContent c = rampContent();
  FigureOptions o;
  o.widthPx = 400;  // 50 figure pixels per image pixel
  o.annotations = false, o.profile = false;
  o.scaleBarUm = 1;  // 2 image pixels of 0.5 µm: 100 figure pixels
  FigureLayout L;
  RgbImage im = composeFigure(c, o, &L);
  CHECK(im.width == 400);
  CHECK(im.height == 200);  // 4 pixels at 50 each, nothing above or below
  // The centre of image pixel (i, 1) shows gray level 255 i / 7 (rounded either way).
  for (int i = 0; i < 8; ++i) {
    const uint8_t* p = im.at(i * 50 + 25, 75);
    CHECK(std::abs(p[0] - 255.0 * i / 7) <= 1);
    CHECK((p[0] == p[1] && p[1] == p[2]));
  }
  // The bar: white, in the image's bottom half, 100 pixels long (the ramp's white is column 7, 50 pixels wide).
  CHECK(longestWhiteRun(im, 100, 200) == 100);
  // Auto length: a fifth of the 4 µm field is 0.8 µm, the round length at or below it 0.5 µm: 50 pixels.
  o.scaleBarUm = 0;
  im = composeFigure(c, o, &L);
  CHECK(L.scaleBarUm == Approx(0.5));
  CHECK(L.barLengthPx == 50);
  // A bar longer than the field is refused.
  o.scaleBarUm = 5;
  CHECK_THROWS_WITH(composeFigure(c, o), Catch::Contains("longer than the image"));
}

TEST_CASE("figure: the title strip, the profile plot and its line, and bad requests", "[appstate]") {
  FigureContent c = rampContent();
  c.hasProfile = true;
  c.profileFromUm[0] = 0.25, c.profileFromUm[1] = 1.0, c.profileToUm[0] = 3.75, c.profileToUm[1] = 1.0;
  for (int k = 0; k <= 7; ++k) c.profilePositionUm.push_back(0.5 * k), c.profileValue.push_back(k);
  c.valueUnits = "photons";
  FigureOptions o;
  o.widthPx = 800;
  FigureLayout L;
  RgbImage im = composeFigure(c, o, &L);
  CHECK(im.width == 800);
  CHECK(L.imageY > 0);     // the title strip above
  CHECK(L.imageH == 400);  // the image keeps its 2:1 aspect
  CHECK(L.plotH > 0);      // the plot under it
  CHECK(im.height == L.imageY + L.imageH + L.plotH);
  auto cyan = [&](int x, int y) {
    const uint8_t* p = im.at(x, y);
    return p[0] == 0 && p[1] == 230 && p[2] == 255;
  };
  // The line at y = 1 µm (image row 2, figure row imageY + 200) from x 0.25 µm to 3.75 µm (figure x 50 to 750).
  CHECK(cyan(400, L.imageY + 200));
  CHECK_FALSE(cyan(400, L.imageY + 100));
  int inPlot = 0;
  for (int y = L.plotY; y < L.plotY + L.plotH; ++y)
    for (int x = 0; x < im.width; ++x) inPlot += cyan(x, y);
  CHECK(inPlot > 500);  // the rising curve
  // Something was written in the title strip (text in white or grey on the dark strip).
  int bright = 0;
  for (int y = 0; y < L.imageY; ++y)
    for (int x = 0; x < im.width; ++x) bright += im.at(x, y)[0] > 150;
  CHECK(bright > 50);
  // No profile, no plot; no image, or a silly width: errors.
  o.profile = false;
  CHECK(composeFigure(c, o, &L).height == L.imageY + 400);
  CHECK(L.plotH == 0);
  o.widthPx = 8;
  CHECK_THROWS_WITH(composeFigure(c, o), Catch::Contains("16 to 16384"));
  CHECK_THROWS_WITH(composeFigure(FigureContent{}, FigureOptions{}), Catch::Contains("no image"));
}

TEST_CASE("figure: round scale-bar lengths and the text", "[appstate]") {
  // 1, 2 or 5 × 10^k at or below a fifth of the field.
  CHECK(niceScaleBarUm(9.6) == Approx(1));
  CHECK(niceScaleBarUm(10) == Approx(2));
  CHECK(niceScaleBarUm(24.9) == Approx(2));
  CHECK(niceScaleBarUm(25) == Approx(5));
  CHECK(niceScaleBarUm(0.3) == Approx(0.05));
  CHECK(niceScaleBarUm(500) == Approx(100));
  // Text: wider for more characters, about heightPx tall; µ draws its tail below the line, u does not.
  CHECK(figureTextWidth("10 µm", 14) == figureTextWidth("10 um", 14));
  CHECK(figureTextWidth("100 um", 14) > figureTextWidth("10 um", 14));
  const uint8_t w[3] = {255, 255, 255};
  auto lowestRow = [&](const std::string& text) {
    RgbImage im;
    im.width = 200, im.height = 60;
    im.rgb.assign(200 * 60 * 3, 0);
    drawFigureText(im, 10, 10, text, 14, w);
    int low = -1;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        if (white(im.at(x, y))) low = y;
    return low;
  };
  CHECK(lowestRow("u") >= 10 + 12);  // capitals 14 pixels from row 10; the baseline near row 24
  CHECK(lowestRow("µ") > lowestRow("u") + 3);
}

TEST_CASE("figure: PNG bytes decode to the same pixels", "[appstate]") {
  FigureOptions o;
  o.widthPx = 123;
  RgbImage im = composeFigure(rampContent(), o);
  test::TempDir dir;
  writePngFile(dir.file("f.png"), im);
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(dir.file("f.png").c_str(), &w, &h, &n, 3);
  REQUIRE(px);
  CHECK(w == im.width);
  CHECK(h == im.height);
  CHECK(std::equal(im.rgb.begin(), im.rgb.end(), px));
  stbi_image_free(px);
}
