#pragma once
// "Save figure" (File menu, `fluorosim --save-figure`): the image panel as shown, composed on the CPU
// (window-less): the image's RGBA as the view maps it (colormap, contrast, compare mode) scaled nearest-pixel to a
// chosen width, a scale bar with its length, the line profile on the image and its plot under it, and a title and
// annotation line above it. Also the PNG encoding shared with "Save window" and the screenshot mode.
#include <cstdint>
#include <string>
#include <vector>

namespace fluorosim::app {

// 8-bit RGB, row-major, top row first, 3 bytes a pixel.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  const uint8_t* at(int x, int y) const { return &rgb[(static_cast<size_t>(y) * width + x) * 3]; }
};

// What the figure holds (the user's choices in File > Save figure).
struct FigureOptions {
  int widthPx = 1200;       // the figure's width; the image fills it, keeping its aspect ratio
  double scaleBarUm = 0;    // the scale bar's length; 0: niceScaleBarUm of the field's width
  bool scaleBar = true;     // the bar and its "N µm" label, bottom left on the image
  bool profile = true;      // the line profile (when one is set): the line on the image and its plot under it
  bool annotations = true;  // the title and the annotation line above the image
  std::string title;        // "" : the content's title (the scene's name)
};

// What the image panel shows, in the panel's own terms.
struct FigureContent {
  int imageWidth = 0, imageHeight = 0;  // the shown image's pixels
  std::vector<uint8_t> rgba;            // its RGBA as the view shows it, top row first (ImageTextures::imageRgba)
  double pixelUm = 0.1, originXUm = 0, originYUm = 0;  // the image geometry (the corner of pixel 0, µm)
  std::string title, annotation;  // e.g. the scene's name; "focal plane z = 0.200 µm, NA 1.40, ..."
  bool hasProfile = false;
  double profileFromUm[2] = {0, 0}, profileToUm[2] = {0, 0};  // the line on the image plane, µm
  std::vector<double> profilePositionUm, profileValue;        // the sampled profile (lessons/lesson.h lineProfile)
  std::string valueUnits;                                     // the image's units ("photons", "ADU", ...)
};

// Where the parts went, in figure pixels (top-left origin).
struct FigureLayout {
  int imageX = 0, imageY = 0, imageW = 0, imageH = 0;
  double figurePxPerImagePx = 1;
  double scaleBarUm = 0;
  int barX = 0, barY = 0, barLengthPx = 0, barThicknessPx = 0;  // barY: the bar's top row
  int plotX = 0, plotY = 0, plotW = 0, plotH = 0;               // 0 size: no plot
};

// A round scale-bar length (1, 2 or 5 × 10^k µm) at or below a fifth of the field's width (µm).
double niceScaleBarUm(double fieldWidthUm);

// Composes the figure. Throws Error when there is no image or the width is outside 16 to 16384 pixels.
RgbImage composeFigure(const FigureContent& content, const FigureOptions& options, FigureLayout* layout = nullptr);

// Draws text (ASCII, and µ) at (x, y) (its top-left) with capital letters about heightPx tall.
void drawFigureText(RgbImage& im, int x, int y, const std::string& text, int heightPx, const uint8_t rgb[3]);
// The width in pixels drawFigureText takes for text at heightPx.
int figureTextWidth(const std::string& text, int heightPx);

// PNG bytes of the image (throws Error naming what when it cannot be encoded).
std::string encodePng(const RgbImage& image, const std::string& what);
// Writes the image as PNG atomically (render/io/atomic_file.h).
void writePngFile(const std::string& path, const RgbImage& image);

}  // namespace fluorosim::app
