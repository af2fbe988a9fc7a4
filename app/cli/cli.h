#pragma once
// fluorosim-cli: one file per verb (render, sample, psf, lesson, batch), each a thin layer that
// parses its flags and calls the pipeline (render/pipeline/pipeline.h). A new verb is one file
// here with its run...Verb function and one row of the verb table in cli.cpp.
#include <string>
#include <vector>

#include "app/cli/args.h"

namespace fluorosim {

// Returns the process exit code: 0 success, 1 runtime error, 2 usage error. -q/--quiet and -v/--verbose may stand
// anywhere on the command line (they are taken out before the verb parses its flags).
int runCli(int argc, char** argv);

// How much the verbs say on standard error besides errors: -q nothing, default what was written and how it was
// made, -v also the inputs and per-plane details.
enum class Verbosity { Quiet, Normal, Verbose };
Verbosity verbosity();
// printf to standard error unless -q (note) / only with -v (detail).
void note(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void detail(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// A verb run through runVerb: its help, the flags that take a value and the switches, the flag
// groups its --help lists ("psf", "camera", "limits") and its body.
struct VerbSpec {
  const char* name;
  const char* help;
  std::vector<std::string> valued, switches;
  std::vector<std::string> flagGroups;
  int (*body)(const Args&);
};

// --help (the verb's help and its flag groups), parsing, and the exit codes: a UsageError prints
// the message and the help (2), any other error one line (1).
int runVerb(const VerbSpec& verb, int argc, char** argv);

// The -o OUT (or --output OUT) every writing verb needs; a UsageError when absent.
std::string outputPath(const Args& a);
// names plus the --max-* flags.
std::vector<std::string> withLimitFlags(std::vector<std::string> names);

struct Scene;
// --z Z | --stack FROM:TO:STEP over the scene's focal planes (render, plan).
void applyFocusFlags(const Args& a, Scene& scene);

int runRenderVerb(int argc, char** argv);
int runPlanVerb(int argc, char** argv);
int runFitVerb(int argc, char** argv);
int runSampleVerb(int argc, char** argv);
int runPsfVerb(int argc, char** argv);
int runSchemaVerb(int argc, char** argv);
// argv[1] is "lesson" / "batch"; these parse their own flags.
int runLessonVerb(int argc, char** argv);
int runBatchVerb(int argc, char** argv);

}  // namespace fluorosim
