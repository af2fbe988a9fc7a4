// The primer's numbers (docs/primer.md, issue 23) against the simulator: the formulas' values computed here, and
// the measured ones from running the lessons the primer links. A change to the optics, the camera model or the
// lessons that moves a quoted number fails here until the primer is brought up to date.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "app/gui/state/help.h"
#include "lessons/lesson.h"

using namespace fluorosim;
using namespace fluorosim::app;

namespace {
std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::map<std::string, double> lessonValues(const std::string& name) {
  const std::string dir = std::string(FLUOROSIM_SOURCE_DIR) + "/lessons";
  LessonRunOptions o;
  o.keepImages = false;
  LessonRun r = runLesson(loadLesson(name, dir), o);
  return r.values;
}
}  // namespace

TEST_CASE("primer: the formulas' numbers for NA 1.4, n 1.515, 520 nm", "[appstate]") {
  const std::string& p = primerMarkdown();
  const double lambda = 520, na = 1.4, n = 1.515;
  CHECK_THAT(p, Catch::Contains(fmt("d = λ / (2 NA) = %.0f nm", lambda / (2 * na))));
  CHECK_THAT(p, Catch::Contains(fmt("r = 0.61 λ / NA = %.0f nm", 0.61 * lambda / na)));
  CHECK_THAT(p, Catch::Contains(fmt("0.51 λ / NA = %.0f nm", 0.51 * lambda / na)));
  CHECK_THAT(p, Catch::Contains(fmt("p ≤ λ / (4 NA) = %.0f nm", lambda / (4 * na))));
  CHECK_THAT(p, Catch::Contains(fmt("0.88 λ / (n − √(n² − NA²)) = %.3f µm",
                                    0.88 * lambda / 1000 / (n - std::sqrt(n * n - na * na)))));
  CHECK_THAT(p, Catch::Contains(fmt("10 photons give %.1f", std::sqrt(10.0))));
  CHECK_THAT(p, Catch::Contains("6.5 µm / 100 = 65 nm"));
}

TEST_CASE("primer: the measured numbers are the lessons' own", "[appstate][slow]") {
  const std::string& p = primerMarkdown();
  auto abbe = lessonValues("abbe-limit");
  CHECK(abbe.at("peaks_300") == 2);
  CHECK(abbe.at("peaks_150") == 1);
  auto px = lessonValues("pixel-size");
  CHECK(px.at("tubes_65") == 2);
  CHECK(px.at("tubes_108") == 1);
  CHECK(px.at("tubes_160") == 1);
  CHECK_THAT(p, Catch::Contains(fmt("σ = %.0f nm", px.at("bead_65"))));
  CHECK_THAT(p, Catch::Contains(fmt("grows to %.0f", px.at("bead_108")) + fmt(" and %.0f nm", px.at("bead_160"))));
  auto snr = lessonValues("photons-and-noise");
  CHECK_THAT(p, Catch::Contains(fmt("measured %.3g", snr.at("snr_100")) + fmt(", %.3g", snr.at("snr_10")) +
                                fmt(" and %.2g at 100, 10 and", snr.at("snr_1"))));
  auto wc = lessonValues("widefield-vs-confocal");
  CHECK_THAT(p, Catch::Contains(fmt("still holds %.2f of the in-focus", wc.at("wf_ratio"))));
  CHECK_THAT(p, Catch::Contains(fmt("falls to %.3f)", wc.at("wf_peak_ratio"))));
  CHECK_THAT(p, Catch::Contains(fmt("keeps %.3f of the light", wc.at("cf_ratio"))));
  CHECK_THAT(p, Catch::Contains(fmt("%.0f times less than widefield", wc.at("rejection"))));
}
