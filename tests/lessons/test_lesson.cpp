// Lessons: every lesson in lessons/ parses, runs headless and reproduces its
// phenomenon; a wrong expectation fails; lesson files get key-path errors; the
// profile, peak and Gaussian-fit helpers match analytic values; the CLI verb.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "lessons/lesson.h"
#include "render/base/error.h"
#include "tests/lessons/two_emitters.h"
#include "tests/support/temp_dir.h"

using namespace fluorosim;

namespace {

const std::string kLessonsDir = FLUOROSIM_SOURCE_DIR "/lessons";

// fourier is within 1e-5 of the reference under the lessons' pixel-integrated model (docs/accuracy.md)
// and needs no cost-model calibration, which keeps the suite fast (also under sanitizers).
LessonRun runNamed(const std::string& name) {
  Lesson l = loadLesson(name, kLessonsDir);
  LessonRunOptions opt;
  opt.algorithm = "fourier";
  opt.keepImages = false;
  return runLesson(l, opt);
}

// Every check that ran must pass; a lesson whose features are missing from this
// build is reported (WARN) but cannot fail, since nothing could be rendered.
void requireReproduced(const std::string& name) {
  LessonRun run = runNamed(name);
  for (const auto& f : run.missingFeatures) WARN(name << ": not verified, needs " << f);
  for (size_t k = 0; k < run.steps.size(); ++k) {
    const StepRun& s = run.steps[k];
    if (!s.skipped.empty()) WARN(name << " step " << k + 1 << ": " << s.skipped);
    for (const auto& c : s.checks) {
      INFO(name << " step " << k + 1 << ": " << c.description << " -- " << c.why);
      CHECK(c.passed);
    }
    // The text quotes measured values, never a placeholder.
    if (s.skipped.empty()) CHECK(s.text.find('{') == std::string::npos);
  }
  if (run.missingFeatures.empty()) CHECK(run.checksRun() > 0);
}

Lesson inlineLesson(const std::string& text) { return parseLesson(parseJsonText(text, "t.json"), "t.json", "."); }

std::string withExpected(int peaks) {
  return test::twoEmittersLesson(R"("expect": [{"value": "peaks", "equals": )" + std::to_string(peaks) + "}]");
}

std::string parseError(const std::string& text) {
  try {
    inlineLesson(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("all twelve lessons exist by name and parse", "[lessons]") {
  auto names = listLessons(kLessonsDir);
  std::set<std::string> have(names.begin(), names.end());
  for (const char* n : {"tube-ambiguity", "bead-top", "fiber-branching", "abbe-limit", "enough-fluorophores",
                        "widefield-vs-confocal", "depth-mismatch", "photons-and-noise", "pixel-size", "thick-sample",
                        "plan-before-imaging", "measure-by-fitting"}) {
    INFO(n);
    CHECK(have.count(n) == 1);
    Lesson l = loadLesson(n, kLessonsDir);
    CHECK(l.name == n);
    CHECK(!l.title.empty());
    CHECK(!l.steps.empty());
  }
}

TEST_CASE("tube-ambiguity: the pair reads as one tube, the thick tube as two", "[lessons]") {
  requireReproduced("tube-ambiguity");
}
TEST_CASE("bead-top: the bead stays visible above its true top", "[lessons]") { requireReproduced("bead-top"); }
TEST_CASE(
    "fiber-branching: two alike Ys, the thick branch brighter at the junction, the ranking flips with its thickness",
    "[lessons]") {
  requireReproduced("fiber-branching");
}
TEST_CASE("abbe-limit: sigma changes noise-free, not through noise", "[lessons]") { requireReproduced("abbe-limit"); }
TEST_CASE("plan-before-imaging: photons for 95%, NA, sparse labels, where the evidence is", "[lessons]") {
  requireReproduced("plan-before-imaging");
}
// About a minute in a release build (four fits of an 11-plane stack): left out under the sanitizers.
TEST_CASE("measure-by-fitting: the fit finds the radius the top reading overstates, error bars grow with fewer photons",
          "[lessons][slow]") {
  requireReproduced("measure-by-fitting");
}
TEST_CASE("enough-fluorophores: sampling noise falls with density", "[lessons]") {
  requireReproduced("enough-fluorophores");
}
TEST_CASE("widefield-vs-confocal: the pinhole rejects out-of-focus light", "[lessons]") {
  requireReproduced("widefield-vs-confocal");
}
TEST_CASE("depth-mismatch: a bead in water under oil is shifted and stretched in z", "[lessons]") {
  requireReproduced("depth-mismatch");
}
TEST_CASE("thick-sample: a cell in water under oil looks taller, its top bead dimmer and longer", "[lessons]") {
  requireReproduced("thick-sample");
}
TEST_CASE("photons-and-noise: the bead is lost at low photon budgets", "[lessons]") {
  requireReproduced("photons-and-noise");
}

TEST_CASE("pixel-size: coarse pixels widen the bead and merge the tubes, point-lookup sits 13% off", "[lessons]") {
  requireReproduced("pixel-size");
}

TEST_CASE("a lesson whose phenomenon does not reproduce fails its check", "[lessons]") {
  // Two emitters 300 nm apart (3.6 PSF sigmas) give two peaks: expecting 2 passes, 1 fails.
  LessonRun good = runLesson(inlineLesson(withExpected(2)));
  REQUIRE(good.steps.size() == 1);
  CHECK(good.passed());
  CHECK(good.steps[0].text == "2 peaks");
  LessonRun bad = runLesson(inlineLesson(withExpected(1)));
  CHECK_FALSE(bad.passed());
  REQUIRE(bad.steps[0].checks.size() == 1);
  CHECK_FALSE(bad.steps[0].checks[0].passed);
  CHECK_THAT(bad.steps[0].checks[0].description, Catch::Contains("peaks = 2") && Catch::Contains("expected = 1"));

  // The real abbe-limit lesson with one expectation turned around fails too.
  Json j = readJsonFile(kLessonsDir + "/abbe-limit.json");
  j["steps"][0]["expect"][0]["equals"] = 1;
  Lesson l = parseLesson(j, "abbe-limit.json", kLessonsDir);
  LessonRunOptions opt;
  opt.algorithm = "fourier";
  opt.keepImages = false;
  CHECK_FALSE(runLesson(l, opt).passed());
}

TEST_CASE("lesson files: unknown keys and bad references name the key path", "[lessons]") {
  std::string s = withExpected(2);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = s;
    REQUIRE(t.find(from) != std::string::npos);
    return t.replace(t.find(from), from.size(), to);
  };
  CHECK_THAT(parseError(with("\"set\":", "\"sett\":")), Catch::Contains("t.json: steps[0].sett: unknown key"));
  CHECK_THAT(parseError(with("\"algorithm\": \"reference\"", "\"algorithm\": \"reference\", \"zoom\": 2")),
             Catch::Contains("steps[0].set.zoom: unknown key"));
  CHECK_THAT(parseError(with("\"type\": \"peaks\"", "\"type\": \"peakz\"")),
             Catch::Contains("steps[0].measure[0].type: unknown measure type \"peakz\""));
  CHECK_THAT(parseError(with("\"type\": \"peaks\"", "\"type\": \"peaks\", \"width\": 3")),
             Catch::Contains("steps[0].measure[0].width: unknown key"));
  CHECK_THAT(parseError(with("{peaks} peaks", "{sigma} nm")),
             Catch::Contains("steps[0].text: \"sigma\" is not measured by this or an earlier step"));
  CHECK_THAT(parseError(with("\"value\": \"peaks\"", "\"value\": \"nothing\"")),
             Catch::Contains("steps[0].expect[0].value: \"nothing\" is not measured"));
  CHECK_THAT(parseError(with("\"algorithm\": \"reference\"", "\"show\": [\"middle\"]")),
             Catch::Contains("steps[0].set.show[0]: no specimen named \"middle\""));
  CHECK_THAT(parseError(with("\"goal\": \"g\",", "")), Catch::Contains("t.json: goal: missing required key"));
  // A scene change the scene parser rejects fails at load time, naming the step.
  CHECK_THAT(parseError(with("\"algorithm\": \"reference\"", "\"camera\": {\"modle\": \"none\"}")),
             Catch::Contains("scene at steps[0]") && Catch::Contains("camera.modle: unknown key"));
  CHECK_THROWS_AS(lessonFeatureAvailable("warp:drive"), Error);
  CHECK(lessonFeatureAvailable("geometry:sphere"));
  CHECK_FALSE(lessonFeatureAvailable("geometry:klein_bottle"));
  CHECK_FALSE(lessonFeatureAvailable("psf:no-such-model"));
}

TEST_CASE("lesson state: steps accumulate and hidden specimens keep their samples", "[lessons]") {
  std::string s = withExpected(2);
  s.replace(s.find("\"steps\": ["), 10,
            "\"steps\": [{\"text\": \"a\", \"set\": {\"show\": [\"right\"], \"density_scale\": 2, \"noise\": true,"
            " \"specimens\": {\"left\": {\"position_um\": [-0.5, 0, 0]}}}},");
  Lesson l = inlineLesson(s);
  LessonState a = lessonStateAt(l, 0), b = lessonStateAt(l, 1);
  CHECK(a.shownSpecimens == std::vector<int>{1});
  CHECK(a.noise);
  CHECK(a.scene.specimens[0].transform.translationUm[0] == Approx(-0.5));
  CHECK(a.scene.specimens[0].labeling.value == Approx(2));  // count 1 × density_scale 2
  CHECK(b.algorithm == "reference");
  CHECK(b.densityScale == 2);  // carried over from step 0
  REQUIRE(b.profile);
  CHECK(b.profile->toUm[0] == Approx(0.975));
}

TEST_CASE("text templates format measured values", "[lessons]") {
  std::map<std::string, double> v{{"a", 3.14159}, {"b", 1200}};
  CHECK(fillLessonText("{a} and {a:2} and {b:0}, {b}", v) == "3.14 and 3.14 and 1200, 1200");
  CHECK(fillLessonText("{a}", {{"a", 0.07212}}) == "0.0721");
  CHECK_THROWS_WITH(fillLessonText("{c}", v), Catch::Contains("{c}"));
  CHECK(lessonTextPlaceholders("x {a:1} y {b}") == std::vector<std::string>{"a", "b"});
}

TEST_CASE("profile, peak and Gaussian-fit helpers match analytic values", "[lessons]") {
  // A linear ramp: bilinear sampling between pixel centres is exact.
  Image img(ImageGeometry::centred(9, 5, 0.5));
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 9; ++i) img.at(i, j) = static_cast<float>(2.0 * img.geometry.pixelCentreX(i) + 1.0);
  Profile p = lineProfile(img, LineSpec{{-1.0, 0.0}, {1.0, 0.0}}, 0.25);
  REQUIRE(p.value.size() == 9);
  for (size_t s = 0; s < p.value.size(); ++s) CHECK(p.value[s] == Approx(2.0 * (-1.0 + 0.25 * s) + 1.0));

  // Peaks by prominence: a dip of 0.1 between two peaks of 1 and 0.9.
  std::vector<double> v{0, 0.5, 1.0, 0.8, 0.9, 0.3, 0};
  CHECK(findPeaks(v, 0.05).size() == 2);
  CHECK(findPeaks(v, 0.15).size() == 1);
  CHECK(findPeaks({0, 1, 1, 1, 0}, 0.5) == std::vector<size_t>{2});  // a plateau counts once
  CHECK(findPeaks({0, 1, 2, 3}, 0.1).empty());                       // a rising edge is no peak

  // A sampled Gaussian plus offset is recovered to rounding.
  std::vector<double> x, y;
  for (int i = 0; i < 41; ++i) {
    x.push_back(-1.0 + 0.05 * i);
    y.push_back(7.0 * std::exp(-std::pow(x.back() - 0.13, 2) / (2 * 0.21 * 0.21)) + 2.0);
  }
  GaussianFit g = fitGaussian(x, y);
  CHECK(g.converged);
  CHECK(g.sigma == Approx(0.21).epsilon(1e-6));
  CHECK(g.centre == Approx(0.13).epsilon(1e-6));
  CHECK(g.amplitude == Approx(7.0).epsilon(1e-6));
  CHECK(g.offset == Approx(2.0).epsilon(1e-6));
}

TEST_CASE("fluorosim-cli lesson: --list, --check and --export", "[lessons]") {
  test::TempDir dir;
  std::string env = "FLUOROSIM_LESSONS_DIR='" + kLessonsDir + "'";
  auto list = test::runCli("lesson --list", dir, env);
  REQUIRE(list.exitCode == 0);
  CHECK_THAT(list.out, Catch::Contains("abbe-limit") && Catch::Contains("tube-ambiguity") &&
                           Catch::Contains("photons-and-noise"));
  auto check = test::runCli("lesson abbe-limit --check --algorithm fourier --export '" + dir.path + "'", dir, env);
  INFO(check.out << check.err);
  CHECK(check.exitCode == 0);
  CHECK_THAT(check.out, Catch::Contains("PASS peaks_300 = 2") && Catch::Contains("result abbe-limit: PASS"));
  CHECK(test::fileExists(dir.file("abbe-limit/step01.tif")));
  CHECK(test::fileExists(dir.file("abbe-limit/step07.png")));
  CHECK(test::fileExists(dir.file("abbe-limit/step01_profile.csv")));
  CHECK_THAT(test::readText(dir.file("abbe-limit/lesson.txt")), Catch::Contains("Step 7"));
  auto unknown = test::runCli("lesson no-such-lesson --check", dir, env);
  CHECK(unknown.exitCode == 1);
  CHECK_THAT(unknown.err, Catch::Contains("unknown lesson 'no-such-lesson'"));
  CHECK(test::runCli("lesson", dir, env).exitCode == 2);
}
