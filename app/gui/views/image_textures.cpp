#include "app/gui/views/image_textures.h"

#include <algorithm>
#include <cmath>

#include "app/gui/analysis.h"
#include "app/gui/colormap.h"

namespace fluorosim::app {

namespace {
void uploadRgba(GLuint& tex, int w, int h, const std::vector<uint8_t>& rgba) {
  if (!tex) glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
}
}  // namespace

void uploadImageTexture(GLuint& tex, const Image& im, int colormap) {
  float lo = 0, hi = 1;
  autoContrast(im.pixels, 0.5, 99.5, lo, hi);
  if (!(hi > lo)) hi = lo + 1;
  uploadRgba(tex, im.geometry.width, im.geometry.height, mapToRgba(im.pixels, lo, hi, colormap));
}

ImageTextures::~ImageTextures() {
  for (GLuint t : {image, experiment, psfXy, psfXz, hypotheses[0], hypotheses[1], hypotheses[2]})
    if (t) glDeleteTextures(1, &t);
}

void ImageTextures::updateImage(const PipelineResult& result, const CameraSpec& camera, DisplayState& display,
                                ExperimentState& e) {
  if (!result.shown) return;
  const Image& im = *result.shown;
  Image sim = display.imageView == 1 && result.expected ? cameraSnrMap(*result.expected, camera) : im;
  for (float& v : sim.pixels)
    if (std::isinf(v)) v = 0;  // no noise in the model: shown as 0, said in the panel
  bool haveExp = e.shown();
  if (haveExp) {
    updateExperimentPlane(e, result.jobId, result.focusZUm, im.geometry, sim.pixels);
    if (e.rescale) rescaleToRange(sim.pixels, e.plane.pixels);
  }
  if (display.autoContrast) {
    std::vector<float> all = sim.pixels;
    if (haveExp) all.insert(all.end(), e.plane.pixels.begin(), e.plane.pixels.end());
    autoContrast(all, static_cast<AutoContrastMode>(display.autoMode), display.lo, display.hi);
  }
  const int w = im.geometry.width, h = im.geometry.height;
  const float lo = display.lo, hi = display.hi;
  const int cmap = display.colormap;
  // The image panel's pixels are kept for Save figure (figure.h), as shown.
  auto keepAndUpload = [&](std::vector<uint8_t> rgba) {
    uploadRgba(image, w, h, rgba);
    imageRgba = std::move(rgba), imageWidth = w, imageHeight = h;
  };
  if (haveExp && e.compareMode == 2) {
    auto a = mapToRgba(sim.pixels, lo, hi, cmap), b = mapToRgba(e.plane.pixels, lo, hi, cmap);
    for (size_t k = 0; k < a.size(); ++k) a[k] = static_cast<uint8_t>((1 - e.blend) * a[k] + e.blend * b[k] + 0.5f);
    keepAndUpload(a);
  } else if (haveExp && e.compareMode == 3) {
    std::vector<float> d(sim.pixels.size());
    float m = 0;
    for (size_t k = 0; k < d.size(); ++k) {
      d[k] = sim.pixels[k] - e.plane.pixels[k];
      if (std::isfinite(d[k])) m = std::max(m, std::fabs(d[k]));
    }
    keepAndUpload(mapToRgba(d, -std::max(m, 1e-12f), std::max(m, 1e-12f), kColormapDiverging));
  } else {
    keepAndUpload(mapToRgba(sim.pixels, lo, hi, cmap));
    if (haveExp) uploadRgba(experiment, w, h, mapToRgba(e.plane.pixels, lo, hi, cmap));
  }
}

void ImageTextures::updatePsf(const Psf& p, bool logScale) {
  int kc = std::clamp(static_cast<int>(std::lround(p.cz)), 0, p.nz - 1);
  int jc = std::clamp(static_cast<int>(std::lround(p.cy)), 0, p.ny - 1);
  std::vector<float> xy(static_cast<size_t>(p.nx) * p.ny), xz(static_cast<size_t>(p.nx) * p.nz);
  for (int j = 0; j < p.ny; ++j)
    for (int i = 0; i < p.nx; ++i) xy[static_cast<size_t>(j) * p.nx + i] = p.at(i, j, kc);
  // xz view: z up (row 0 = the largest k).
  for (int k = 0; k < p.nz; ++k)
    for (int i = 0; i < p.nx; ++i) xz[static_cast<size_t>(p.nz - 1 - k) * p.nx + i] = p.at(i, jc, k);
  auto show = [&](std::vector<float>& v, GLuint& tex, int w, int h) {
    float m = 0;
    for (float x : v) m = std::max(m, x);
    for (float& x : v) x = logScale ? (x > m * 1e-4f ? std::log10(x / m) + 4 : 0) : x;
    float lo, hi;
    autoContrast(v, 0, 100, lo, hi);
    uploadRgba(tex, w, h, mapToRgba(v, lo, hi, kColormapMagma));
  };
  show(xy, psfXy, p.nx, p.ny);
  show(xz, psfXz, p.nx, p.nz);
}

}  // namespace fluorosim::app
