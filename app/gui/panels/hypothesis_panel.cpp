// Compare hypotheses (docs/app.md, docs/planning.md): the open scene is A; B is a variant of it or another scene
// file. The planner runs on the render worker whenever the scene, the plane or the variant change (live) or on
// request, and the panel shows A's and B's expected images, the evidence map and the numbers.
#include <imgui.h>

#include <cmath>
#include <string>

#include "app/gui/gui_widgets.h"
#include "app/gui/panels/panel_util.h"
#include "app/gui/panels/panels.h"
#include "app/gui/views/image_textures.h"
#include "render/engine/engine_types.h"

namespace fluorosim::app {

namespace {

void variantControls(const SceneDocument& doc, HypothesisVariant& v) {
  ImGui::RadioButton("move a specimen", &v.mode, HypothesisVariant::Move);
  tooltip("B: the open scene with one specimen shifted");
  ImGui::SameLine();
  ImGui::RadioButton("hide one", &v.mode, HypothesisVariant::Hide);
  tooltip("B: the open scene without one specimen");
  ImGui::SameLine();
  ImGui::RadioButton("scene file", &v.mode, HypothesisVariant::File);
  tooltip("B: another scene file");
  const auto& specimens = doc.scene().specimens;
  if (v.mode != HypothesisVariant::File) {
    v.specimen = std::min(v.specimen, static_cast<int>(specimens.size()) - 1);
    std::string label = specimens.empty() ? "-" : specimens[std::max(0, v.specimen)].name;
    if (label.empty()) label = "specimen " + std::to_string(v.specimen);
    const bool open = ImGui::BeginCombo("specimen in B", label.c_str());
    tooltip(v.mode == HypothesisVariant::Move ? "the specimen B moves" : "the specimen B leaves out");
    if (open) {
      for (int i = 0; i < static_cast<int>(specimens.size()); ++i) {
        std::string n = specimens[i].name.empty() ? "specimen " + std::to_string(i) : specimens[i].name;
        if (ImGui::Selectable(n.c_str(), i == v.specimen)) v.specimen = i;
      }
      ImGui::EndCombo();
    }
    if (v.mode == HypothesisVariant::Move) {
      ImGui::DragFloat3("shift (um)", v.shiftUm.data(), 0.005f, -5, 5, "%.3f");
      tooltip("how far B moves the specimen in x, y, z, in µm (-5 to 5)");
    }
  } else {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s", v.file.c_str());
    if (ImGui::InputText("B scene file", buf, sizeof buf)) v.file = buf;
    tooltip("the path of B's scene file (.json)");
  }
}

void summaryView(const HypothesisSummary& s, GLuint (&tex)[3], bool fresh) {
  if (!s.error.empty()) {
    ImGui::TextWrapped("%s", s.error.c_str());
    return;
  }
  const Json& r = s.report;
  auto photons = [](const Json& j) { return j.is_null() ? std::string("unreachable") : fmt("%.3g", j.get<double>()); };
  ImGui::Text("KL(A||B) %.3g, KL(B||A) %.3g nats per image", r["kl_a_b"].get<double>(), r["kl_b_a"].get<double>());
  ImGui::Text("wrong call from one image: %.3g (labelling noise: %.3g)",
              r["error_probability"]["image"].get<double>(),
              r["with_labeling_noise"]["error_probability"]["image"].get<double>());
  const Json& lab = r["with_labeling_noise"];
  ImGui::Text("photons/fluorophore for %.0f%%: %s (labelling noise: %s)", 100 * r["target"].get<double>(),
              photons(r["photons_per_fluorophore_for_target"]).c_str(),
              photons(lab["photons_per_fluorophore_for_target"]).c_str());
  if (lab.contains("limited_by") && lab["limited_by"] == "labeling")
    ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "limited by the labelling: label more densely");
  ImGui::TextDisabled("%s", r["camera"].get<std::string>().c_str());
  if (fresh) {
    uploadImageTexture(tex[0], s.expectedA, 0);
    uploadImageTexture(tex[1], s.expectedB, 0);
    uploadImageTexture(tex[2], s.klMap, 1);
  }
  float w = (ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().ItemSpacing.x) / 3;
  const char* names[3] = {"A", "B", "evidence"};
  for (int i = 0; i < 3; ++i) {
    if (i) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::Image(texId(tex[i]), ImVec2(w, w));
    ImGui::TextDisabled("%s", names[i]);
    ImGui::EndGroup();
  }
}

}  // namespace

void hypothesisPanel(const SceneDocument& doc, HypothesisPanelState& st, AnalysisJobs& jobs, double focusZUm,
                     const RenderControls& rs, GLuint (&tex)[3]) {
  bool fresh = jobs.hypotheses.poll();
  if (st.open) ImGui::SetNextItemOpen(true, ImGuiCond_Once);
  if (!ImGui::CollapsingHeader("Compare hypotheses")) return;
  ImGui::TextWrapped("A is the open scene; B the variant below. How often would the best test call the wrong one?");
  variantControls(doc, st.variant);
  ImGui::Checkbox("live", &st.live);
  tooltip("plan again whenever the scene, the focal plane or B change");
  ImGui::SameLine();
  const std::string key = hypothesisKey(doc.json(), st.variant, focusZUm);
  bool ask = ImGui::Button("Plan");
  tooltip("compare A and B now: their expected images, the evidence map and the error probability");
  if ((ask || (st.live && key != st.planned)) && !jobs.hypotheses.running()) {
    Json scene = doc.json();
    HypothesisVariant v = st.variant;
    std::string file = doc.path(), dir = doc.baseDir();
    RenderSettings render;
    render.algorithm = parseAlgorithm(rs.algorithm);
    render.backend = parseBackend(rs.backend);
    jobs.hypotheses.start([=](fluorosim::Pipeline& p) {
      return compareHypotheses(p, scene, file, dir, v, focusZUm, render);
    });
    st.planned = key;
  }
  if (jobs.hypotheses.running()) {
    ImGui::SameLine();
    ImGui::TextDisabled("planning...");
  }
  if (jobs.hypotheses.value()) summaryView(*jobs.hypotheses.value(), tex, fresh);
}

}  // namespace fluorosim::app
