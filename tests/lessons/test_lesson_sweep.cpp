// The lesson measures image_difference and sweep (lessons/lesson_measures.cpp) on scenes whose answers are
// known without the code under test: an image and the same image twice as bright differ by exactly their
// own norm; a swept brightness scales the profile's peak linearly, so the interpolated crossing is exact.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "lessons/lesson.h"
#include "render/base/error.h"

using namespace fluorosim;

namespace {

// Two point-like emitters 2 µm apart, far beyond the Gaussian PSF grid's reach (±0.8 µm) of each other; "dim"
// (brightness 100) and "bright" (200) at the same place as "left".
const char* kScene = R"(
    "image": {"width": 61, "height": 15, "pixel_um": 0.065},
    "psf": {"model": "gaussian", "size": [25, 25, 3], "voxel_um": [0.065, 0.065, 0.1]},
    "specimens": [
      {"name": "left", "geometry": {"type": "sphere", "radius_um": 0.0005, "resolution": 0},
       "position_um": [-1.0, 0, 0], "labeling": {"count": 1, "expectation": true}, "brightness": 100},
      {"name": "right", "geometry": {"type": "sphere", "radius_um": 0.0005, "resolution": 0},
       "position_um": [1.0, 0, 0], "labeling": {"count": 1, "expectation": true}, "brightness": 100},
      {"name": "bright", "geometry": {"type": "sphere", "radius_um": 0.0005, "resolution": 0},
       "position_um": [-1.0, 0, 0], "labeling": {"count": 1, "expectation": true}, "brightness": 200}])";

Lesson lessonWith(const std::string& steps) {
  std::string text =
      std::string(R"({"title": "t", "goal": "g", "scene": {)") + kScene + "}, \"steps\": [" + steps + "]}";
  return parseLesson(parseJsonText(text, "t.json"), "t.json", ".");
}

LessonRun run(const Lesson& l) {
  LessonRunOptions opt;
  opt.algorithm = "reference";
  opt.keepImages = false;
  return runLesson(l, opt);
}

const char* kBase = R"({"set": {"show": ["left", "right"], "profile": {"from_um": [-1.5, 0], "to_um": [-0.5, 0]}},
   "text": "t", "measure": [
     {"name": "peak", "type": "profile_max", "image": "expected"},
     {"name": "ref", "type": "value_at", "image": "expected", "point_um": [1.0, 0]},
     {"name": "base", "type": "ratio", "of": "peak", "to": "ref"}]})";

}  // namespace

TEST_CASE("image_difference: twice the brightness differs by the image itself", "[lessons]") {
  LessonRun r = run(lessonWith(R"({"text": "{d} {d_peak}", "measure": [
      {"name": "d", "type": "image_difference", "a": ["bright"], "b": ["left"]},
      {"name": "same", "type": "image_difference", "a": ["left", "right"], "b": ["right", "left"]}]})"));
  // ||2B - B|| / ||B|| = 1 and max|2B - B| / max B = 1 (expectation points: the same places).
  CHECK(r.values.at("d") == Approx(1.0).epsilon(1e-6));
  CHECK(r.values.at("d_peak") == Approx(1.0).epsilon(1e-6));
  CHECK(r.values.at("same") == Approx(0.0).margin(1e-12));
}

TEST_CASE("sweep: the crossing of a linear response is found exactly, with its first and last values", "[lessons]") {
  LessonRun r = run(lessonWith(std::string(kBase) + R"(,
    {"text": "{cross} {cross_first} {cross_last}", "measure": [
      {"name": "cross", "type": "sweep", "key": "specimens[0].brightness", "values": [50, 125, 250],
       "reference_um": [1.0, 0], "level": "base"},
      {"name": "never", "type": "sweep", "key": "specimens[0].brightness", "values": [50, 250],
       "reference_um": [1.0, 0], "level": 1000}]})"));
  const double base = r.values.at("base");
  REQUIRE(base > 0.5);
  // The peak scales with the brightness (100 in the base step): the relative peak reaches base at 100.
  CHECK(r.values.at("cross") == Approx(100.0).epsilon(1e-6));
  CHECK(r.values.at("cross_first") == Approx(0.5 * base).epsilon(1e-6));
  CHECK(r.values.at("cross_last") == Approx(2.5 * base).epsilon(1e-6));
  CHECK(std::isnan(r.values.at("never")));
  CHECK(r.values.at("never_last") == Approx(2.5 * base).epsilon(1e-6));
}

TEST_CASE("sweep and image_difference errors name the measure's key", "[lessons]") {
  auto error = [](const std::string& steps) {
    try {
      run(lessonWith(steps));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error(std::string(kBase) + R"(, {"text": "t", "measure": [{"name": "s", "type": "sweep",
      "key": "specimens[0].brightness", "values": [1, 2], "reference_um": [1, 0], "level": "nothing"}]})"),
             Catch::Contains("steps[1].measure[0].level") && Catch::Contains("nothing"));
  CHECK_THAT(error(std::string(kBase) + R"(, {"text": "t", "measure": [{"name": "s", "type": "sweep",
      "key": "specimens[0].no_such_key", "values": [1, 2], "reference_um": [1, 0], "level": 1}]})"),
             Catch::Contains("no_such_key"));
  CHECK_THAT(error(std::string(kBase) + R"(, {"text": "t", "measure": [{"name": "s", "type": "sweep",
      "key": "specimens[0].brightness", "values": [1], "reference_um": [1, 0], "level": 1}]})"),
             Catch::Contains("steps[1].measure[0].values"));
  CHECK_THAT(
      error(R"({"text": "t", "measure": [{"name": "d", "type": "image_difference", "a": ["left"], "b": ["nobody"]}]})"),
      Catch::Contains("steps[0].measure[0].b") && Catch::Contains("nobody"));
  // Unknown keys are refused on loading, by the registry's key list.
  CHECK_THAT(error(R"({"text": "t", "measure": [{"name": "d", "type": "image_difference", "a": ["left"], "b": ["right"],
      "c": 1}]})"),
             Catch::Contains("steps[0].measure[0].c"));
}

TEST_CASE("sweep: a level naming no earlier value is refused when the lesson is read", "[lessons]") {
  auto parseError = [](const std::string& level) {
    try {
      lessonWith(std::string(kBase) + R"(, {"text": "t", "measure": [{"name": "s", "type": "sweep",
          "key": "specimens[0].brightness", "values": [1, 2], "reference_um": [1, 0], "level": )" +
                 level + "}]}");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(parseError("\"nothing\"") ==
        "t.json: steps[1].measure[0].level: \"nothing\" is not measured by this or an earlier step");
  CHECK(parseError("true") ==
        "t.json: steps[1].measure[0].level: expected a number or the name of an earlier value, got true");
  CHECK(parseError("\"base\"") == "no error");
  CHECK(parseError("1.5") == "no error");
}
