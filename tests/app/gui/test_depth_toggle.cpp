// The app's depth-variant toggle (app/gui/scene_document.h, psfWithDepthVariance): a scene that places no
// coverslip gets it under its lowest fluorophore, so turning depth variance on renders instead of failing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "app/gui/scene_document.h"
#include "render/pipeline/pipeline.h"

using namespace fluorosim;
using namespace fluorosim::app;

TEST_CASE("the app's depth-variant toggle places the coverslip under the specimen when the scene does not",
          "[appstate][depth-variant]") {
  Json scene = Json::parse(R"({"image": {"width": 16, "height": 16, "pixel_um": 0.1}, "focus": {"z_um": 0},
    "psf": {"model": "gibson-lanni", "ns": 1.33, "size": [15, 15, 9]},
    "specimens": [{"geometry": {"type": "sphere", "radius_um": 0.43}, "labeling": {"mode": "surface", "count": 300}}]})");
  Scene parsed = parseScene(scene, "t.json", "");
  Pipeline p;
  auto f = p.fluorophores(parsed);
  const float lowest = *std::min_element(f->z.begin(), f->z.end());
  REQUIRE(lowest < -0.4f);
  // Turned on: the coverslip goes under the lowest fluorophore, rounded down to 0.1 um, and the scene renders.
  Json on = psfWithDepthVariance(scene["psf"], true, f.get());
  CHECK(on["depth_variant"] == true);
  CHECK(on["coverslip_z_um"].get<double>() == Approx(std::floor(lowest * 10.0) / 10.0));
  CHECK(on["coverslip_z_um"].get<double>() <= lowest);
  Json withDv = scene;
  withDv["psf"] = on;
  CHECK(p.expected(parseScene(withDv, "t.json", ""), RenderSettings{}).stack->planes.size() == 1);
  // Without the default the same scene is an error (the coverslip at z = 0 is above half the sphere).
  Json bare = scene;
  bare["psf"]["depth_variant"] = true;
  CHECK_THROWS_WITH(p.expected(parseScene(bare, "t.json", ""), RenderSettings{}), Catch::Contains("above the coverslip"));
  // A scene that places the coverslip (or gives depth_um) keeps it; turning off adds nothing.
  Json placed = scene["psf"];
  placed["depth_um"] = 2;
  CHECK(!psfWithDepthVariance(placed, true, f.get()).contains("coverslip_z_um"));
  Json off = psfWithDepthVariance(scene["psf"], false, f.get());
  CHECK(off["depth_variant"] == false);
  CHECK(!off.contains("coverslip_z_um"));
}
