// fluorosim-cli lesson: list, check and export the lessons of lessons/ (docs/lessons.md).
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "app/cli/args.h"
#include "app/cli/cli.h"
#include "lessons/lesson.h"
#include "render/base/error.h"
#include "render/io/atomic_file.h"
#include "render/io/png_io.h"
#include "render/io/tiff_io.h"
#include "render/scene/scene_write.h"

namespace fluorosim {

namespace {

const char* kLessonHelp =
    "usage: fluorosim-cli lesson --list\n"
    "       fluorosim-cli lesson NAME|FILE.json [--check] [--export DIR] [options]\n"
    "       fluorosim-cli lesson --all --check [--markdown]\n"
    "Runs a lesson headless: renders each step, prints its text with the measured values,\n"
    "and with --check evaluates its expectations (exit 0: all pass, 1: a check failed,\n"
    "3: the lesson needs a feature this build lacks, so it could not be verified).\n"
    "  --list              the lessons and their titles\n"
    "  --check             evaluate the expectations and print PASS/FAIL per check\n"
    "  --export DIR        write DIR/NAME/stepNN.tif (noise-free, photons), stepNN.png (as shown),\n"
    "                      stepNN_profile.csv and lesson.txt (the filled-in text)\n"
    "  --all               every lesson in the folder\n"
    "  --markdown          print the results as a markdown table (for docs/lessons.md)\n"
    "  --export-scenes DIR write each step's scene as DIR/NAME/stepNN.json (a normal scene file;\n"
    "                      the step's densities applied) without rendering\n"
    "  --algorithm NAME    override the lessons' algorithm (default: theirs, 'auto')\n"
    "  --image-model NAME  pixel-integrated|point-lookup over every step's scene (default: the scenes')\n"
    "  --threads N         CPU threads (default: all)\n"
    "  --lessons-dir DIR   where the lessons are (default: $FLUOROSIM_LESSONS_DIR or ./lessons)\n";

void makeDir(const std::string& d) {
  if (mkdir(d.c_str(), 0755) != 0 && errno != EEXIST) throw Error(d + ": cannot create the folder");
}

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

void exportRun(const LessonRun& run, const std::string& dir) {
  makeDir(dir);
  std::string base = dir + "/" + run.name;
  makeDir(base);
  std::string text = run.title + "\n\n" + run.goal + "\n";
  for (size_t k = 0; k < run.steps.size(); ++k) {
    const StepRun& s = run.steps[k];
    char stem[32];
    std::snprintf(stem, sizeof stem, "/step%02zu", k + 1);
    text += "\n## Step " + std::to_string(k + 1) + (s.title.empty() ? "" : ": " + s.title) + "\n" + s.text + "\n";
    if (!s.question.empty()) text += "Question: " + s.question + "\n";
    if (!s.reveal.empty()) text += "Answer: " + s.reveal + "\n";
    if (!s.skipped.empty()) text += "(" + s.skipped + ")\n";
    if (s.expected.planes.empty()) continue;
    double spacing = s.expected.zUm.size() > 1 ? s.expected.zUm[1] - s.expected.zUm[0] : 0;
    writeImageTiff(base + stem + ".tif", s.expected.planes, spacing, TiffFormat::Float32);
    for (size_t p = 0; p < s.shown.planes.size(); ++p) {
      char suffix[32];
      std::snprintf(suffix, sizeof suffix, s.shown.planes.size() > 1 ? "_z%03zu.png" : ".png", p);
      writePng(base + stem + suffix, s.shown.planes[p]);
    }
    if (s.profile) {
      std::string csv = "position_um,value\n";
      for (size_t i = 0; i < s.profile->value.size(); ++i)
        csv += fmt(s.profile->positionUm[i]) + "," + fmt(s.profile->value[i]) + "\n";
      writeFileAtomically(base + stem + "_profile.csv", csv);
    }
  }
  writeFileAtomically(base + "/lesson.txt", text);
  note("wrote %s/\n", base.c_str());
}

// Each step's scene as a scene file (for golden checks and for opening a step elsewhere).
void exportScenes(const Lesson& lesson, const std::string& dir) {
  makeDir(dir);
  std::string base = dir + "/" + lesson.name;
  makeDir(base);
  for (size_t k = 0; k < lesson.steps.size(); ++k) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "/step%02zu.json", k + 1);
    LessonState st = lessonStateAt(lesson, k);
    writeScene(base + stem, st.scene);
  }
  note("wrote %zu scene%s to %s/\n", lesson.steps.size(), lesson.steps.size() == 1 ? "" : "s",
               base.c_str());
}

void printRun(const LessonRun& run, bool check) {
  std::printf("lesson %s: %s\n", run.name.c_str(), run.title.c_str());
  for (const auto& f : run.missingFeatures)
    std::printf("  NOT VERIFIED: needs %s, which this build lacks\n", f.c_str());
  for (size_t k = 0; k < run.steps.size(); ++k) {
    const StepRun& s = run.steps[k];
    std::printf("step %zu/%zu%s%s\n", k + 1, run.steps.size(), s.title.empty() ? "" : ": ", s.title.c_str());
    if (!s.engine.empty()) std::printf("  engine: %s\n", s.engine.c_str());
    if (!s.skipped.empty()) std::printf("  skipped: %s\n", s.skipped.c_str());
    for (const auto& [name, v] : s.values) std::printf("  %s = %s\n", name.c_str(), fmt(v).c_str());
    std::printf("  text: %s\n", s.text.c_str());
    if (!s.task.empty()) std::printf("  task: %s\n", s.task.c_str());
    if (!s.question.empty()) std::printf("  question: %s\n  answer: %s\n", s.question.c_str(), s.reveal.c_str());
    if (check)
      for (const auto& c : s.checks)
        std::printf("  %s %s%s%s\n", c.passed ? "PASS" : "FAIL", c.description.c_str(), c.why.empty() ? "" : " -- ",
                    c.why.c_str());
  }
  if (check) {
    int failed = 0;
    for (const auto& s : run.steps)
      for (const auto& c : s.checks) failed += !c.passed;
    std::printf("result %s: %s (%d checks, %d failed%s)\n", run.name.c_str(),
                failed             ? "FAIL"
                : run.incomplete() ? "NOT VERIFIED"
                                   : "PASS",
                run.checksRun(), failed, run.incomplete() ? ", some steps need features this build lacks" : "");
  }
}

std::string mdEscape(std::string s) {
  for (size_t p = s.find('|'); p != std::string::npos; p = s.find('|', p + 2)) s.replace(p, 1, "\\|");
  return s;
}

void printMarkdown(const std::vector<LessonRun>& runs) {
  std::printf("| lesson | step | measured | checks |\n|---|---|---|---|\n");
  for (const auto& run : runs) {
    if (!run.missingFeatures.empty()) {
      std::string f;
      for (const auto& m : run.missingFeatures) f += (f.empty() ? "" : ", ") + m;
      std::printf("| `%s` | all | not verified: needs %s | |\n", run.name.c_str(), f.c_str());
      continue;
    }
    for (size_t k = 0; k < run.steps.size(); ++k) {
      const StepRun& s = run.steps[k];
      std::string vals, checks;
      for (const auto& [n, v] : s.values) vals += (vals.empty() ? "" : ", ") + ("`" + n + "` = " + fmt(v));
      for (const auto& c : s.checks)
        checks += (checks.empty() ? "" : "; ") + std::string(c.passed ? "pass: " : "FAIL: ") + c.description;
      if (!s.skipped.empty()) vals += (vals.empty() ? "" : "; ") + s.skipped;
      if (vals.empty() && checks.empty()) continue;
      std::printf("| `%s` | %zu %s | %s | %s |\n", run.name.c_str(), k + 1, mdEscape(s.title).c_str(),
                  mdEscape(vals).c_str(), mdEscape(checks).c_str());
    }
  }
}

}  // namespace

int runLessonVerb(int argc, char** argv) {
  try {
    for (int i = 2; i < argc; ++i)
      if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
        std::fputs(kLessonHelp, stdout);
        return 0;
      }
    Args a = parseArgs(argc, argv, 2, {"--export", "--export-scenes", "--algorithm", "--image-model", "--threads", "--lessons-dir"},
                       {"--list", "--check", "--all", "--markdown"});
    std::string dir = a.has("--lessons-dir") ? a.get("--lessons-dir") : findLessonsDir();
    if (a.has("--list")) {
      if (!a.positional.empty() || a.has("--all")) throw UsageError("--list takes no lesson name");
      if (dir.empty()) throw Error("no lessons folder found (set FLUOROSIM_LESSONS_DIR or pass --lessons-dir)");
      for (const auto& name : listLessons(dir)) {
        Lesson l = loadLesson(name, dir);
        std::printf("%-22s %s\n", name.c_str(), l.title.c_str());
      }
      return 0;
    }
    std::vector<std::string> names = a.positional;
    if (a.has("--all")) {
      if (!names.empty()) throw UsageError("--all takes no lesson name");
      if (dir.empty()) throw Error("no lessons folder found (set FLUOROSIM_LESSONS_DIR or pass --lessons-dir)");
      names = listLessons(dir);
    }
    if (names.empty()) throw UsageError("give a lesson name, --all or --list");
    if (names.size() > 1 && !a.has("--all")) throw UsageError("give one lesson name (or --all)");
    if (a.has("--export-scenes")) {
      for (const auto& name : names) exportScenes(loadLesson(name, dir), a.get("--export-scenes"));
      return 0;
    }
    LessonRunOptions opt;
    opt.algorithm = a.get("--algorithm");
    if (a.has("--image-model")) {
      try {
        opt.imageModel = parseImageModel(a.get("--image-model"));
      } catch (const Error& e) {
        throw UsageError(std::string("--image-model: ") + e.what());
      }
    }
    opt.threads = static_cast<int>(toInteger("--threads", a.get("--threads", "0"), 0, 1024));
    opt.keepImages = a.has("--export");
    bool check = a.has("--check");
    int code = 0;
    std::vector<LessonRun> runs;
    for (const auto& name : names) {
      Lesson lesson = loadLesson(name, dir);
      LessonRun run = runLesson(lesson, opt);
      if (!a.has("--markdown")) printRun(run, check);
      if (a.has("--export")) exportRun(run, a.get("--export"));
      if (check) {
        bool failed = false;
        for (const auto& s : run.steps)
          for (const auto& c : s.checks) failed = failed || !c.passed;
        if (failed)
          code = 1;
        else if (run.incomplete() && code == 0)
          code = 3;
      }
      runs.push_back(std::move(run));
    }
    if (a.has("--markdown")) printMarkdown(runs);
    return code;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "fluorosim-cli: %s\n%s", e.what(), kLessonHelp);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fluorosim-cli: %s\n", e.what());
    return 1;
  }
}

}  // namespace fluorosim
