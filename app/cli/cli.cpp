// fluorosim-cli's verb table and the parts every verb shares.
#include "app/cli/cli.h"

#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <vector>

#include "render/base/version.h"
#include "render/io/atomic_file.h"

namespace fluorosim {

namespace {

const char* kTopHelp =
    "usage: fluorosim-cli VERB [options]\n"
    "verbs:\n"
    "  render   render a scene (or emitters + PSF) to TIFF/PNG\n"
    "  sample   write a scene's fluorophores as CSV\n"
    "  psf      write a PSF as a TIFF stack\n"
    "  lesson   run, check or export a lesson (lessons/)\n"
    "  batch    render many scenes or samplings, resumable, shardable\n"
    "  plan     can the microscope tell scene A from scene B? photons needed; Cramér–Rao bounds\n"
    "  fit      fit a scene's parameters to an experimental stack, with error bars\n"
    "  schema   print the JSON Schema of a scene file (docs/scene.schema.json)\n"
    "Run 'fluorosim-cli VERB --help' for a verb's options; 'fluorosim-cli --version' prints the version.\n"
    "-q/--quiet (errors only) and -v/--verbose (also the inputs and per-plane details) go with any verb.\n";

struct VerbEntry {
  const char* name;
  int (*run)(int, char**);
};
const VerbEntry kVerbs[] = {{"render", runRenderVerb}, {"sample", runSampleVerb}, {"psf", runPsfVerb},
                            {"lesson", runLessonVerb}, {"batch", runBatchVerb},   {"plan", runPlanVerb},
                            {"fit", runFitVerb},       {"schema", runSchemaVerb}};

void listFlags(const char* what, const std::vector<std::string>& flags, const char* doc) {
  std::string line = std::string("  ") + what + " flags (docs/" + doc + "):";
  for (const auto& f : flags) line += " " + f;
  std::printf("%s\n", line.c_str());
}

}  // namespace

std::string outputPath(const Args& a) {
  std::string out = a.get("-o", a.get("--output"));
  if (out.empty()) throw UsageError("missing -o OUT");
  return out;
}

std::vector<std::string> withLimitFlags(std::vector<std::string> names) {
  for (const auto& v : limitFlagNames()) names.push_back(v);
  return names;
}

int runVerb(const VerbSpec& verb, int argc, char** argv) {
  try {
    for (int i = 2; i < argc; ++i)
      if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
        std::fputs(verb.help, stdout);
        for (const auto& g : verb.flagGroups) {
          if (g == "psf") listFlags("PSF", psfFlagNames(), "psf.md");
          if (g == "camera") listFlags("camera", cameraFlagNames(), "camera.md");
          if (g == "limits") std::fputs(limitFlagsHelp().c_str(), stdout);
        }
        return 0;
      }
    return verb.body(parseArgs(argc, argv, 2, verb.valued, verb.switches));
  } catch (const UsageError& e) {
    std::fprintf(stderr, "fluorosim-cli: %s\n%s", e.what(), verb.help);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fluorosim-cli: %s\n", e.what());
    return 1;
  }
}

namespace {
Verbosity gVerbosity = Verbosity::Normal;
}  // namespace

Verbosity verbosity() { return gVerbosity; }

void note(const char* fmt, ...) {
  if (gVerbosity == Verbosity::Quiet) return;
  va_list ap;
  va_start(ap, fmt);
  std::vfprintf(stderr, fmt, ap);
  va_end(ap);
}

void detail(const char* fmt, ...) {
  if (gVerbosity != Verbosity::Verbose) return;
  va_list ap;
  va_start(ap, fmt);
  std::vfprintf(stderr, fmt, ap);
  va_end(ap);
}

int runCli(int argc, char** argv) {
  installInterruptCleanup();
  // -q / -v anywhere: taken out, so no verb needs to know them.
  std::vector<char*> kept;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && (!std::strcmp(argv[i], "-q") || !std::strcmp(argv[i], "--quiet"))) {
      gVerbosity = Verbosity::Quiet;
    } else if (i > 0 && (!std::strcmp(argv[i], "-v") || !std::strcmp(argv[i], "--verbose"))) {
      gVerbosity = Verbosity::Verbose;
    } else {
      kept.push_back(argv[i]);
    }
  }
  argc = static_cast<int>(kept.size());
  kept.push_back(nullptr);
  argv = kept.data();
  std::string verb = argc > 1 ? argv[1] : "";
  if (verb == "--version") {
    std::printf("fluorosim-cli %s\n", kVersion);
    return 0;
  }
  if (verb.empty() || verb == "--help" || verb == "-h" || verb == "help") {
    std::fputs(kTopHelp, verb.empty() ? stderr : stdout);
    return verb.empty() ? 2 : 0;
  }
  for (const VerbEntry& v : kVerbs)
    if (verb == v.name) return v.run(argc, argv);
  std::fprintf(stderr, "fluorosim-cli: unknown verb '%s' (render, sample, psf, lesson, batch, plan, fit, schema)\n%s",
               verb.c_str(), kTopHelp);
  return 2;
}

}  // namespace fluorosim
