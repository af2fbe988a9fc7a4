// fluorosim-cli schema: prints the JSON Schema of a scene file (render/scene/scene_schema.h), made from the key
// tables the scene parsers read. docs/scene.schema.json is its output, checked by a test.
#include <cstdio>

#include "app/cli/cli.h"
#include "render/io/atomic_file.h"
#include "render/scene/scene_schema.h"

namespace fluorosim {

namespace {
const char* kSchemaHelp =
    "usage: fluorosim-cli schema [-o OUT]\n"
    "Prints the JSON Schema (draft 2020-12) of a scene file: every key with its type, unit, description,\n"
    "default, range and choices, the geometry types and PSF models as variants (docs/scene.schema.json).\n"
    "  -o, --output OUT  write it to OUT instead of standard output\n";

int cmdSchema(const Args& a) {
  const std::string text = sceneJsonSchemaText();
  const std::string out = a.get("-o", a.get("--output"));
  if (out.empty()) {
    std::fputs(text.c_str(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 1;
  }
  writeFileAtomically(out, text);
  note("wrote %s\n", out.c_str());
  return 0;
}
}  // namespace

int runSchemaVerb(int argc, char** argv) {
  VerbSpec v{"schema", kSchemaHelp, {"-o", "--output"}, {}, {}, cmdSchema};
  return runVerb(v, argc, argv);
}

}  // namespace fluorosim
