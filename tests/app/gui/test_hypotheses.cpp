// The app's Compare hypotheses panel, window-less (app/gui/state/hypothesis_state.h): B as a variant of the open
// scene, the plan at the focal plane shown, and errors as text.
#include <catch2/catch.hpp>

#include <cmath>

#include "app/gui/state/hypothesis_state.h"
#include "render/pipeline/pipeline.h"

using namespace fluorosim;
using namespace fluorosim::app;

namespace {
Json twoBeads() {
  return Json::parse(R"({"seed": 2, "image": {"width": 20, "height": 20, "pixel_um": 0.08}, "focus": {"z_um": 0},
    "psf": {"model": "gaussian", "na": 1.3, "wavelength_nm": 550, "size": [21, 21, 7], "voxel_um": [0.08, 0.08, 0.2]},
    "camera": {"model": "ideal", "photons_per_fluorophore": 0.5, "background_photons": 3},
    "specimens": [{"name": "left", "geometry": {"type": "sphere", "radius_um": 0.05}, "position_um": [-0.2, 0, 0],
                   "labeling": {"mode": "surface", "density_per_um2": 400}},
                  {"name": "right", "geometry": {"type": "sphere", "radius_um": 0.05}, "position_um": [0.2, 0, 0],
                   "labeling": {"mode": "surface", "density_per_um2": 400}}]})");
}
}  // namespace

TEST_CASE("Compare hypotheses: B is the open scene with one specimen moved or hidden", "[appstate][plan]") {
  Json a = twoBeads();
  HypothesisVariant v;
  v.specimen = 1;
  v.shiftUm = {0.05f, -0.02f, 0.1f};
  Json b = variantSceneJson(a, v);
  CHECK(b["specimens"][1]["position_um"][0].get<double>() == Approx(0.25));
  CHECK(b["specimens"][1]["position_um"][1].get<double>() == Approx(-0.02));
  CHECK(b["specimens"][1]["position_um"][2].get<double>() == Approx(0.1));
  CHECK(b["specimens"][0] == a["specimens"][0]);
  v.mode = HypothesisVariant::Hide;
  CHECK(variantSceneJson(a, v)["specimens"].size() == 1);
  v.specimen = 7;
  CHECK_THROWS_WITH(variantSceneJson(a, v), Catch::Contains("specimens[7]"));
  v.mode = HypothesisVariant::File;
  CHECK_THROWS_WITH(variantSceneJson(a, v), Catch::Contains("choose a scene file"));
}

TEST_CASE("Compare hypotheses: a larger shift is easier to tell, and the plan runs at the plane shown", "[appstate][plan]") {
  Pipeline p;
  RenderSettings render{Algorithm::Fourier, Backend::Cpu};
  HypothesisVariant small, large;
  small.shiftUm = {0.02f, 0, 0};
  large.shiftUm = {0.08f, 0, 0};
  HypothesisSummary s = compareHypotheses(p, twoBeads(), "beads.json", ".", small, 0.0, render);
  HypothesisSummary l = compareHypotheses(p, twoBeads(), "beads.json", ".", large, 0.0, render);
  REQUIRE(s.error.empty());
  REQUIRE(l.error.empty());
  CHECK(l.report["kl_a_b"].get<double>() > 4 * s.report["kl_a_b"].get<double>());  // ∝ shift² for small shifts
  CHECK(l.report["error_probability"]["image"].get<double>() < s.report["error_probability"]["image"].get<double>());
  CHECK(s.report["image_z_um"].get<double>() == 0.0);
  CHECK(s.expectedA.geometry.width == 20);
  CHECK(s.klMap.pixels.size() == 400);
  // Hiding a bright specimen (250 photons on 3 per pixel): told apart almost surely.
  HypothesisVariant hide;
  hide.mode = HypothesisVariant::Hide;
  Json bright = twoBeads();
  bright["camera"]["photons_per_fluorophore"] = 20;
  HypothesisSummary h = compareHypotheses(p, bright, "beads.json", ".", hide, 0.0, render);
  CHECK(h.report["error_probability"]["image"].get<double>() < 1e-6);
  // Errors come back as text (a B that differs in camera).
  HypothesisVariant file;
  file.mode = HypothesisVariant::File;
  file.file = "/nonexistent/b.json";
  CHECK(compareHypotheses(p, twoBeads(), "beads.json", ".", file, 0.0, render).error.find("/nonexistent/b.json") !=
        std::string::npos);
}
