#include "app/gui/figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <stb/stb_easy_font.h>
#include <stb/stb_image_write.h>  // the implementation is render/io/png_io.cpp's

#include "render/base/error.h"
#include "render/io/atomic_file.h"

namespace fluorosim::app {

namespace {
constexpr double kCapUnits = 7;  // stb_easy_font's capital letters are 7 units tall
const uint8_t kWhite[3] = {255, 255, 255}, kGrey[3] = {170, 170, 175}, kCyan[3] = {0, 230, 255};
const uint8_t kStrip[3] = {20, 20, 22};

void fillRect(RgbImage& im, int x0, int y0, int x1, int y1, const uint8_t c[3]) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, im.width), y1 = std::min(y1, im.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      uint8_t* p = &im.rgb[(static_cast<size_t>(y) * im.width + x) * 3];
      p[0] = c[0], p[1] = c[1], p[2] = c[2];
    }
}

// A line of thickness t (a square brush stepped one pixel at a time).
void drawLine(RgbImage& im, double x0, double y0, double x1, double y1, int t, const uint8_t c[3]) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0)))));
  for (int k = 0; k <= n; ++k) {
    const double f = static_cast<double>(k) / n;
    const int x = static_cast<int>(std::lround(x0 + f * (x1 - x0))) - t / 2;
    const int y = static_cast<int>(std::lround(y0 + f * (y1 - y0))) - t / 2;
    fillRect(im, x, y, x + t, y + t, c);
  }
}

// The text as stb_easy_font draws it: printable ASCII, µ as u (with its tail drawn apart), the rest as '?'.
std::string asciiText(const std::string& text, std::vector<size_t>* micro) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == 0xC2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0xB5) {
      if (micro) micro->push_back(out.size());
      out += 'u', ++i;
    } else if (c >= 32 && c < 127) {
      out += static_cast<char>(c);
    } else if ((c & 0xC0) != 0x80) {
      out += '?';  // the first byte of another UTF-8 character; its continuation bytes are dropped
    }
  }
  return out;
}

std::string fmtG(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// The profile's plot: a frame, the curve, the axis ends and what it shows.
void drawProfilePlot(RgbImage& im, const FigureContent& c, const FigureLayout& L, int textH, int m) {
  const uint8_t frame[3] = {90, 90, 96};
  fillRect(im, L.plotX, L.plotY, L.plotX + L.plotW, L.plotY + L.plotH, kStrip);
  double lo = 1e300, hi = -1e300;
  for (double v : c.profileValue)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi > lo)) hi = lo + 1;
  const std::string top = fmtG("%.4g", hi), bottom = fmtG("%.4g", lo);
  const int labelW = std::max(figureTextWidth(top, textH), figureTextWidth(bottom, textH));
  const int x0 = L.plotX + m * 3 + labelW, x1 = L.plotX + L.plotW - m * 2;
  const int y0 = L.plotY + m * 2 + textH, y1 = L.plotY + L.plotH - m * 2 - textH;
  for (int t = 0; t < 2; ++t) {
    fillRect(im, x0, y0 + t * (y1 - y0), x1, y0 + t * (y1 - y0) + 1, frame);
    fillRect(im, x0 + t * (x1 - x0), y0, x0 + t * (x1 - x0) + 1, y1, frame);
  }
  const double len = std::max(c.profilePositionUm.back(), 1e-12);
  auto px = [&](size_t q) { return x0 + c.profilePositionUm[q] / len * (x1 - x0); };
  auto py = [&](size_t q) { return y1 - (c.profileValue[q] - lo) / (hi - lo) * (y1 - y0); };
  const int t = std::max(2, im.width / 500);
  for (size_t q = 1; q < c.profileValue.size(); ++q)
    if (std::isfinite(c.profileValue[q]) && std::isfinite(c.profileValue[q - 1]))
      drawLine(im, px(q - 1), py(q - 1), px(q), py(q), t, kCyan);
  drawFigureText(im, x0, L.plotY + m, "intensity along the line (" + c.valueUnits + ")", textH, kGrey);
  const std::string right = fmtG("%.3g µm", len);
  drawFigureText(im, x0 - m - figureTextWidth(top, textH), y0, top, textH, kGrey);
  drawFigureText(im, x0 - m - figureTextWidth(bottom, textH), y1 - textH, bottom, textH, kGrey);
  drawFigureText(im, x0, y1 + m, "0", textH, kGrey);
  drawFigureText(im, x1 - figureTextWidth(right, textH), y1 + m, right, textH, kGrey);
}

// The image nearest-pixel over its rectangle.
void drawImage(RgbImage& im, const FigureContent& c, const FigureLayout& L) {
  for (int y = 0; y < L.imageH; ++y) {
    const int j = std::min(c.imageHeight - 1, static_cast<int>(y / L.figurePxPerImagePx));
    for (int x = 0; x < L.imageW; ++x) {
      const int i = std::min(c.imageWidth - 1, static_cast<int>(x / L.figurePxPerImagePx));
      const uint8_t* s = &c.rgba[(static_cast<size_t>(j) * c.imageWidth + i) * 4];
      uint8_t* d = &im.rgb[(static_cast<size_t>(L.imageY + y) * im.width + L.imageX + x) * 3];
      d[0] = s[0], d[1] = s[1], d[2] = s[2];
    }
  }
}
}  // namespace

double niceScaleBarUm(double fieldWidthUm) {
  const double x = fieldWidthUm / 5;
  if (!(x > 0) || !std::isfinite(x)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(x) + 1e-9));
  const double r = x / p;
  return (r < 2 - 1e-9 ? 1 : r < 5 - 1e-9 ? 2 : 5) * p;
}

int figureTextWidth(const std::string& text, int heightPx) {
  std::string a = asciiText(text, nullptr);
  return static_cast<int>(std::lround(stb_easy_font_width(a.data()) * heightPx / kCapUnits));
}

void drawFigureText(RgbImage& im, int x, int y, const std::string& text, int heightPx, const uint8_t rgb[3]) {
  std::vector<size_t> micro;
  std::string a = asciiText(text, &micro);
  if (a.empty()) return;
  std::vector<char> buf(a.size() * 300 + 64);
  const int quads = stb_easy_font_print(0, 0, a.data(), nullptr, buf.data(), static_cast<int>(buf.size()));
  const double k = heightPx / kCapUnits;
  auto X = [&](float u) { return x + static_cast<int>(std::lround(u * k)); };
  auto Y = [&](float u) { return y + static_cast<int>(std::lround(u * k)); };
  for (int q = 0; q < quads; ++q) {
    const float* v0 = reinterpret_cast<const float*>(&buf[static_cast<size_t>(q) * 64]);
    const float* v2 = reinterpret_cast<const float*>(&buf[static_cast<size_t>(q) * 64 + 32]);
    fillRect(im, X(v0[0]), Y(v0[1]), std::max(X(v2[0]), X(v0[0]) + 1), std::max(Y(v2[1]), Y(v0[1]) + 1), rgb);
  }
  // µ: the u's left stem continued below the baseline.
  for (size_t at : micro) {
    const float u = static_cast<float>(stb_easy_font_width(a.substr(0, at).data()));
    fillRect(im, X(u), Y(3), std::max(X(u + 1), X(u) + 1), Y(9), rgb);
  }
}

RgbImage composeFigure(const FigureContent& c, const FigureOptions& o, FigureLayout* layoutOut) {
  if (c.imageWidth <= 0 || c.imageHeight <= 0 || c.rgba.size() != static_cast<size_t>(c.imageWidth) * c.imageHeight * 4)
    throw Error("save figure: there is no image to save yet");
  if (o.widthPx < 16 || o.widthPx > 16384)
    throw Error("save figure: the width must be 16 to 16384 pixels, not " + std::to_string(o.widthPx));
  FigureLayout L;
  const int W = o.widthPx;
  const int m = std::max(3, W / 100), textH = std::max(7, W / 70);
  const std::string title = o.title.empty() ? c.title : o.title;
  const bool top = o.annotations && (!title.empty() || !c.annotation.empty());
  const int annH = std::max(7, textH * 4 / 5);
  const int stripH = top ? m + (title.empty() ? 0 : textH + m) + (c.annotation.empty() ? 0 : annH + m) : 0;
  L.figurePxPerImagePx = static_cast<double>(W) / c.imageWidth;
  L.imageX = 0, L.imageY = stripH, L.imageW = W;
  L.imageH = std::max(1, static_cast<int>(std::lround(c.imageHeight * L.figurePxPerImagePx)));
  const bool plot =
      o.profile && c.hasProfile && c.profileValue.size() >= 2 && c.profilePositionUm.size() == c.profileValue.size();
  L.plotX = 0, L.plotY = stripH + L.imageH, L.plotW = plot ? W : 0, L.plotH = plot ? std::max(60, W / 4) : 0;
  const int H = stripH + L.imageH + L.plotH;
  if (H > 16384) throw Error("save figure: the figure would be " + std::to_string(H) + " pixels tall (at most 16384)");
  RgbImage im;
  im.width = W, im.height = H;
  im.rgb.assign(static_cast<size_t>(W) * H * 3, 0);
  fillRect(im, 0, 0, W, stripH, kStrip);
  int ty = m;
  if (top && !title.empty()) drawFigureText(im, m, ty, title, textH, kWhite), ty += textH + m;
  if (top && !c.annotation.empty()) drawFigureText(im, m, ty, c.annotation, annH, kGrey);
  drawImage(im, c, L);
  const double s = L.figurePxPerImagePx / c.pixelUm;  // figure pixels per µm
  if (plot) {
    auto fx = [&](double xu) { return L.imageX + (xu - c.originXUm) * s; };
    auto fy = [&](double yu) { return L.imageY + (yu - c.originYUm) * s; };
    const int t = std::max(2, W / 400);
    drawLine(im, fx(c.profileFromUm[0]), fy(c.profileFromUm[1]), fx(c.profileToUm[0]), fy(c.profileToUm[1]), t, kCyan);
    fillRect(im, static_cast<int>(fx(c.profileFromUm[0])) - 2 * t, static_cast<int>(fy(c.profileFromUm[1])) - 2 * t,
             static_cast<int>(fx(c.profileFromUm[0])) + 2 * t, static_cast<int>(fy(c.profileFromUm[1])) + 2 * t, kCyan);
    drawProfilePlot(im, c, L, textH, m);
  }
  if (o.scaleBar) {
    L.scaleBarUm = o.scaleBarUm > 0 ? o.scaleBarUm : niceScaleBarUm(c.imageWidth * c.pixelUm);
    L.barLengthPx = static_cast<int>(std::lround(L.scaleBarUm * s));
    if (L.barLengthPx > W - 4 * m)
      throw Error("save figure: a " + fmtG("%g", L.scaleBarUm) + " µm scale bar is longer than the image" +
                  fmtG(" (%g µm wide)", c.imageWidth * c.pixelUm));
    L.barThicknessPx = std::max(3, W / 200);
    L.barX = 2 * m, L.barY = L.imageY + L.imageH - 2 * m - L.barThicknessPx;
    fillRect(im, L.barX, L.barY, L.barX + L.barLengthPx, L.barY + L.barThicknessPx, kWhite);
    drawFigureText(im, L.barX, L.barY - m - textH, fmtG("%g µm", L.scaleBarUm), textH, kWhite);
  }
  if (layoutOut) *layoutOut = L;
  return im;
}

std::string encodePng(const RgbImage& im, const std::string& what) {
  std::string bytes;
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) { static_cast<std::string*>(ctx)->append(static_cast<char*>(data), size); },
      &bytes, im.width, im.height, 3, im.rgb.data(), im.width * 3);
  if (bytes.empty()) throw Error(what + ": could not encode the PNG");
  return bytes;
}

void writePngFile(const std::string& path, const RgbImage& im) { writeFileAtomically(path, encodePng(im, path)); }

}  // namespace fluorosim::app
