#include <cmath>

#include <imgui.h>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panel_util.h"
#include "app/gui/panels/panels.h"
#include "render/scene/scene_schema.h"

namespace fluorosim::app {

namespace {
// Model SNR (render/camera.h), not from the noisy sample.
void snrReadouts(const SceneDocument& doc, DisplayState& display, SnrState& snr, const PipelineResult* result) {
  if (ImGui::RadioButton("show image", &display.imageView, 0)) display.imageStale = true;
  tooltip("the image view shows the simulated image");
  ImGui::SameLine();
  if (ImGui::RadioButton("show SNR map", &display.imageView, 1)) display.imageStale = true;
  tooltip("the image view shows each pixel's signal-to-noise ratio (the camera model's mean over its noise rms)");
  if (!result || !result->expected) return;
  // Recomputed only when the image, the camera or the radius changed (not for every UI frame).
  const std::string key =
      std::to_string(result->jobId) + "|" + std::to_string(doc.revisions().camera) + "|" + std::to_string(snr.radiusPx);
  if (key != snr.key) {
    snr.summary = snrSummary(*result->expected, doc.scene().camera, snr.radiusPx);
    snr.key = key;
  }
  const SnrSummary& s = snr.summary;
  if (s.pixels == 0) {
    ImGui::TextDisabled("SNR: no signal in the image");
    return;
  }
  auto text = [](double v) { return std::isinf(v) ? std::string("inf (no noise in this model)") : fmt("%.3g", v); };
  ImGui::Text("SNR of the brightest pixel: %s", text(s.peakPixel).c_str());
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.4f);
  ImGui::SliderInt("region radius (px)", &snr.radiusPx, 0, 20);
  tooltip("radius of the disc around the brightest pixel whose SNR is shown, in pixels");
  ImGui::Text("SNR of the %zu-pixel disc around it: %s", s.pixels, text(s.region).c_str());
}

void cameraModelCombo(SceneDocument& doc, UiState& ui, const std::string& model) {
  const bool open = ImGui::BeginCombo("camera", model.c_str());
  schemaTooltipOnHover(sceneSchemaObject("camera").key("model"));
  if (!open) return;
  for (CameraModel cm : allCameraModels()) {
    const std::string m = cameraModelName(cm);
    if (ImGui::Selectable(m.c_str(), m == model)) {
      applyEdit(doc, ui, "camera " + m, [&](Json& j) {
        Json c = j.contains("camera") ? j["camera"] : Json::object();
        c["model"] = m;
        j["camera"] = c;
      });
    }
  }
  ImGui::EndCombo();
}
}  // namespace

void cameraPanel(SceneDocument& doc, UiState& ui, RenderControls& rs, DisplayState& display, SnrState& snr,
                 const PipelineResult* result, AnalysisJobs& jobs) {
  if (!ImGui::CollapsingHeader("Camera and noise")) return;
  ImGui::Checkbox("noise on", &rs.noise);
  tooltip("draw the camera's noise (off: the expected, noise-free image)");
  ImGui::SameLine();
  ImGui::Checkbox("freeze", &rs.freezeNoise);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Off: a new noise draw every frame (live). On: keep this draw (frame %u).",
                      doc.scene().camera.frame + rs.noiseFrame);
  Json cam = doc.json().contains("camera") ? doc.json()["camera"] : Json::object();
  cameraModelCombo(doc, ui, cam.value("model", std::string("none")));
  bool active = false;
  if (editJsonObject("camera", cam, schemaView("camera", cam), {"model"}, &active))
    applyEdit(
        doc, ui, "edit camera", [&](Json& j) { j["camera"] = cam; }, active ? "camera" : "");
  if (!active) doc.endMerge();
  const CameraSpec& c = doc.scene().camera;
  ImGui::TextDisabled("preset: qe %.2f, read %.2g e-, EM %.3g, %.3g e-/ADU, offset %.3g, %d bit, %s", c.qe,
                      c.readNoiseE, c.emGain, c.gainEPerAdu, c.offsetAdu, c.bits, cameraUnitsName(c.units));
  snrReadouts(doc, display, snr, result);
  // "Density high enough?": split the sampling in halves and compare their images (render/sampling_noise.h).
  analysisButton(jobs.samplingNoise, "Density high enough?", "estimating...",
                 "split the fluorophores in two halves and compare their images: the sampling noise and the "
                 "density factor for 1 % error",
                 result, samplingNoiseReport);
}

}  // namespace fluorosim::app
