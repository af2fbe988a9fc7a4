#include "app/gui/views/image_view.h"

#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "app/gui/colormap.h"
#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panel_util.h"

namespace fluorosim::app {

namespace {
float niceLength(float x) {
  if (!(x > 0)) return 1;
  float p = std::pow(10.0f, std::floor(std::log10(x)));
  float m = x / p;
  return (m < 2 ? 1 : m < 5 ? 2 : 5) * p;
}

// Where an image of geometry g lies on screen in a layer at (x, y, w, h).
struct Placement {
  float x, y, w, h;  // the layer
  float ix, iy, s;   // the image's top-left and screen pixels per image pixel
  ImVec2 toScreen(const ImageGeometry& g, double xu, double yu) const {
    return ImVec2(ix + static_cast<float>((xu - g.originXUm) / g.pixelUm) * s,
                  iy + static_cast<float>((yu - g.originYUm) / g.pixelUm) * s);
  }
  std::array<double, 2> toUm(const ImageGeometry& g, ImVec2 m) const {
    return {g.originXUm + (m.x - ix) / s * g.pixelUm, g.originYUm + (m.y - iy) / s * g.pixelUm};
  }
};

void drawLayerImage(const char* id, GLuint tex, const Placement& pl, const ImageGeometry& g,
                    const ProfileState& profile) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float x = pl.x, y = pl.y, w = pl.w, h = pl.h;
  dl->PushClipRect(ImVec2(x, y), ImVec2(x + w, y + h), true);
  dl->AddImage(texId(tex), ImVec2(pl.ix, pl.iy), ImVec2(pl.ix + g.width * pl.s, pl.iy + g.height * pl.s));
  if (profile.has) {
    dl->AddLine(pl.toScreen(g, profile.p0[0], profile.p0[1]), pl.toScreen(g, profile.p1[0], profile.p1[1]),
                IM_COL32(0, 230, 255, 255), 2);
    dl->AddCircleFilled(pl.toScreen(g, profile.p0[0], profile.p0[1]), 3, IM_COL32(0, 230, 255, 255));
  }
  // Scale bar: about a fifth of the panel.
  float umPerPx = static_cast<float>(g.pixelUm) / pl.s;
  float len = niceLength(w * 0.2f * umPerPx);
  float barPx = len / umPerPx;
  ImVec2 b0(x + 14, y + h - 22);
  dl->AddRectFilled(b0, ImVec2(b0.x + barPx, b0.y + 5), IM_COL32(255, 255, 255, 255));
  std::string lab = fmt("%g µm", len);
  dl->AddText(ImVec2(b0.x, b0.y - ImGui::GetTextLineHeight() - 2), IM_COL32(255, 255, 255, 255), lab.c_str());
  dl->AddText(ImVec2(x + 6, y + 4), IM_COL32(200, 200, 200, 255), id);
  dl->PopClipRect();
}

std::string hoverText(const ImageViewInputs& in, const ExperimentState& e, int i, int j) {
  const PipelineResult& r = *in.result;
  const ImageGeometry& g = r.shown->geometry;
  const char* units = cameraUnitsName(in.noise ? in.camera->units : CameraUnits::Photons);
  std::string t = fmt("x %.3f µm", g.pixelCentreX(i)) + fmt("  y %.3f µm", g.pixelCentreY(j)) +
                  fmt("  value %.4g ", r.shown->at(i, j)) + units;
  if (r.expected && r.expected->geometry.width == g.width) {
    PixelSignalNoise sn = cameraSignalNoise(r.expected->at(i, j), *in.camera);
    t += sn.variance > 0 ? fmt("  SNR %.3g", sn.signal / std::sqrt(sn.variance)) : std::string("  SNR -");
  }
  if (!e.plane.pixels.empty() && e.compareMode > 0) t += fmt("  exp %.4g", e.plane.at(i, j));
  return t;
}

// Mouse on the interactive layer: readout, wheel zoom about the cursor, profile drag, pan.
void layerMouse(const char* id, const Placement& pl, DisplayState& d, ProfileState& profile, const ExperimentState& e,
                const ImageViewInputs& in) {
  const ImageGeometry& g = in.result->shown->geometry;
  const float x = pl.x, y = pl.y, w = pl.w, h = pl.h;
  ImGui::SetCursorScreenPos(ImVec2(x, y));
  ImGui::InvisibleButton(id, ImVec2(std::max(w, 1.0f), std::max(h, 1.0f)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemHovered()) {
    auto u = pl.toUm(g, io.MousePos);
    int i = static_cast<int>(std::floor((u[0] - g.originXUm) / g.pixelUm));
    int j = static_cast<int>(std::floor((u[1] - g.originYUm) / g.pixelUm));
    if (i >= 0 && j >= 0 && i < g.width && j < g.height)
      d.hover = hoverText(in, e, i, j);
    else
      d.hover.clear();
    if (io.MouseWheel != 0) {
      float old = d.zoom;
      d.zoom = std::clamp(d.zoom * std::pow(1.2f, io.MouseWheel), 0.25f, 64.0f);
      // Keep the point under the cursor fixed.
      float cxp = io.MousePos.x - (x + 0.5f * w), cyp = io.MousePos.y - (y + 0.5f * h);
      d.panX = cxp - (cxp - d.panX) * d.zoom / old;
      d.panY = cyp - (cyp - d.panY) * d.zoom / old;
    }
    if (profile.tool && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      auto a = pl.toUm(g, io.MousePos);
      profile.p0[0] = profile.p1[0] = a[0], profile.p0[1] = profile.p1[1] = a[1];
      profile.dragging = true;
      profile.has = true;
    }
  } else {
    d.hover.clear();
  }
  if (profile.dragging) {
    auto a = pl.toUm(g, io.MousePos);
    profile.p1[0] = a[0], profile.p1[1] = a[1];
    computeProfile(profile, in.result->shown.get(), e.shown() ? &e.plane : nullptr);
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) profile.dragging = false;
  } else if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                                       (!profile.tool && ImGui::IsMouseDragging(ImGuiMouseButton_Left)))) {
    d.panX += io.MouseDelta.x, d.panY += io.MouseDelta.y;
  }
}

void imageLayer(const char* id, GLuint tex, float x, float y, float w, float h, bool interactive, DisplayState& d,
                ProfileState& profile, const ExperimentState& e, const ImageViewInputs& in, UiState& ui) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(ImVec2(x, y), ImVec2(x + w, y + h), IM_COL32(8, 8, 10, 255));
  if (!in.result || !in.result->shown || !tex) {
    dl->AddText(ImVec2(x + 10, y + 10), IM_COL32(200, 200, 200, 255), in.busy ? "rendering..." : "no image yet");
    return;
  }
  const ImageGeometry& g = in.result->shown->geometry;
  float s = std::min(w / g.width, h / g.height) * d.zoom;
  float iw = g.width * s, ih = g.height * s;
  Placement pl{x, y, w, h, x + 0.5f * (w - iw) + d.panX, y + 0.5f * (h - ih) + d.panY, s};
  if (interactive) {
    float cx0 = std::max(pl.ix, x), cy0 = std::max(pl.iy, y);
    float cx1 = std::min(pl.ix + iw, x + w), cy1 = std::min(pl.iy + ih, y + h);
    float f = static_cast<float>(ui.fbScale);
    ui.rects.imageDrawn = {cx0 * f, cy0 * f, std::max(0.0f, cx1 - cx0) * f, std::max(0.0f, cy1 - cy0) * f};
  }
  drawLayerImage(id, tex, pl, g, profile);
  if (interactive) layerMouse(id, pl, d, profile, e, in);
}

void plotCurve(ImVec2 pp, ImVec2 plotSize, double lengthUm, float mn, float mx, const std::vector<double>& pos,
               const std::vector<double>& val, ImU32 col) {
  const ImGuiStyle& st = ImGui::GetStyle();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  double L = std::max(lengthUm, 1e-12);
  auto P = [&](size_t q) {
    return ImVec2(
        pp.x + st.FramePadding.x + static_cast<float>(pos[q] / L) * (plotSize.x - 2 * st.FramePadding.x),
        pp.y + plotSize.y - st.FramePadding.y -
            static_cast<float>((val[q] - mn) / std::max(mx - mn, 1e-30f)) * (plotSize.y - 2 * st.FramePadding.y));
  };
  for (size_t k = 1; k < val.size(); ++k) {
    if (!std::isfinite(val[k]) || !std::isfinite(val[k - 1])) continue;
    dl->AddLine(P(k - 1), P(k), col, 1.5f);
  }
}

// The profile plot with the experiment's profile and the Gaussian fit over the same axes.
void profilePlot(ProfileState& pr, UiState& ui, float width, float plotH) {
  const ImGuiStyle& st = ImGui::GetStyle();
  std::vector<float> v(pr.simulated.value.begin(), pr.simulated.value.end());
  float mn = *std::min_element(v.begin(), v.end()), mx = *std::max_element(v.begin(), v.end());
  const std::vector<double>& ve = pr.experiment.value;
  for (double q : ve)
    if (std::isfinite(static_cast<float>(q)))
      mn = std::min(mn, static_cast<float>(q)), mx = std::max(mx, static_cast<float>(q));
  float bw = ImGui::CalcTextSize("Export CSV").x + 2 * st.FramePadding.x;
  ImVec2 plotSize(width - bw - st.ItemSpacing.x, plotH - st.ItemSpacing.y);
  ImVec2 pp = ImGui::GetCursorScreenPos();
  const double lengthUm = pr.simulated.positionUm.back();
  std::string overlay = fmt("%.3g µm long", lengthUm);
  if (pr.fit.converged)
    overlay += fmt(", Gaussian sigma %.3f µm", pr.fit.sigma) + fmt(" (FWHM %.3f µm)", 2.3548 * pr.fit.sigma);
  if (!ve.empty() && pr.fitExperiment.converged) overlay += fmt("; experiment sigma %.3f µm", pr.fitExperiment.sigma);
  ImGui::PlotLines("##profile", v.data(), static_cast<int>(v.size()), 0, overlay.c_str(), mn, mx, plotSize);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(pp, ImVec2(pp.x + plotSize.x, pp.y + plotSize.y), true);
  if (!ve.empty()) plotCurve(pp, plotSize, lengthUm, mn, mx, pr.experiment.positionUm, ve, IM_COL32(255, 140, 60, 255));
  if (pr.fit.converged) {
    std::vector<double> fv;
    for (double sp : pr.simulated.positionUm) {
      double d = (sp - pr.fit.centre) / pr.fit.sigma;
      fv.push_back(pr.fit.offset + pr.fit.amplitude * std::exp(-0.5 * d * d));
    }
    plotCurve(pp, plotSize, lengthUm, mn, mx, pr.simulated.positionUm, fv, IM_COL32(255, 255, 0, 160));
  }
  dl->PopClipRect();
  ImGui::SameLine();
  ImGui::BeginGroup();
  if (ImGui::Button("Export CSV"))
    openFileDialog(ui.dialog, "Save profile", kSaveProfile, true, {"csv"}, "profile.csv");
  tooltip("save the profile's samples (position in µm, intensity) as CSV");
  if (ImGui::Button("Clear")) pr.has = false;
  tooltip("remove the line profile");
  ImGui::EndGroup();
}

// Contrast limits, colormap and the profile tool.
void toolbar(DisplayState& d, ProfileState& profile, float w) {
  ImGui::Checkbox("auto", &d.autoContrast);
  tooltip("set the contrast limits from each new image (off: keep the limits on the right)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(w * 0.2f);
  const auto& modes = autoContrastModeNames();
  const bool modeOpen = ImGui::BeginCombo("##automode", modes[d.autoMode].c_str());
  tooltip("auto-contrast: the minimum to the maximum, or Fiji's 0.35% saturated (the 0.175 and 99.825 percentiles)");
  if (modeOpen) {
    for (int m = 0; m < static_cast<int>(modes.size()); ++m)
      if (ImGui::Selectable(modes[m].c_str(), m == d.autoMode)) d.autoMode = m, d.autoContrast = true, d.imageStale = true;
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(w * 0.3f);
  float range[2] = {d.lo, d.hi};
  if (ImGui::DragFloat2("##contrast", range, std::max((d.hi - d.lo) * 0.005f, 1e-6f), 0, 0, "%.4g")) {
    d.lo = range[0], d.hi = std::max(range[1], range[0] + 1e-9f);
    d.autoContrast = false;
    d.imageStale = true;
  }
  tooltip("contrast limits: the values shown as the colormap's ends (the image's units: photons, e- or ADU)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(w * 0.16f);
  const bool cmapOpen = ImGui::BeginCombo("##cmap", colormapNames()[d.colormap].c_str());
  tooltip("the colormap of the image view (and of saved figures)");
  if (cmapOpen) {
    for (int c : imageColormaps())
      if (ImGui::Selectable(colormapNames()[c].c_str(), c == d.colormap)) d.colormap = c, d.imageStale = true;
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  if (ImGui::Checkbox("profile", &profile.tool) && !profile.tool) profile.dragging = false;
  tooltip("drag a line on the image to plot its intensity profile");
  if (d.autoContrast && !d.wasAuto) d.imageStale = true;
  d.wasAuto = d.autoContrast;
}
}  // namespace

void imageViewPanel(DisplayState& d, ProfileState& profile, const ExperimentState& e, const ImageViewInputs& in,
                    UiState& ui, float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Simulated image", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGuiStyle& st = ImGui::GetStyle();
  toolbar(d, profile, w);
  ImVec2 pos = ImGui::GetCursorScreenPos(), avail = ImGui::GetContentRegionAvail();
  float plotH = profile.has ? std::min(avail.y * 0.3f, 190.0f) : 0;
  float footer = ImGui::GetTextLineHeightWithSpacing() * 2 + st.ItemSpacing.y;
  float imgH = std::max(avail.y - plotH - footer, 40.0f);
  const float fb = static_cast<float>(ui.fbScale);
  ui.rects.image = {pos.x * fb, pos.y * fb, avail.x * fb, imgH * fb};
  if (e.loaded() && e.compareMode == 1) {
    float half = avail.x * 0.5f - 2;
    imageLayer("simulated", in.imageTex, pos.x, pos.y, half, imgH, true, d, profile, e, in, ui);
    imageLayer(("experiment, plane " + std::to_string(e.planeIndex)).c_str(), in.experimentTex, pos.x + half + 4, pos.y,
               half, imgH, false, d, profile, e, in, ui);
  } else {
    const char* id = e.loaded() && e.compareMode == 2   ? "blend"
                     : e.loaded() && e.compareMode == 3 ? "simulated - experiment"
                                                        : "simulated";
    imageLayer(id, in.imageTex, pos.x, pos.y, avail.x, imgH, true, d, profile, e, in, ui);
  }
  ImGui::SetCursorScreenPos(ImVec2(pos.x, pos.y + imgH + st.ItemSpacing.y));
  if (profile.has && !profile.simulated.value.empty()) profilePlot(profile, ui, avail.x, plotH);
  if (!d.hover.empty())
    ImGui::TextUnformatted(d.hover.c_str());
  else
    ImGui::TextDisabled("hover the image for x, y (µm) and value; wheel: zoom, drag: pan");
  std::string line;
  if (in.result) {
    line = in.result->engineName + fmt("  %.1f ms", in.result->report.ms);
    if (e.shown()) line += fmt("   NCC %.4f", e.ncc);
  }
  if (in.busy) line += "   rendering...";
  ImGui::TextUnformatted(line.c_str());
  ImGui::End();
}

}  // namespace fluorosim::app
