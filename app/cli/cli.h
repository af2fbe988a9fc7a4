#pragma once
// fluorosim-cli: the headless verbs (render, sample, psf). Thin: parses
// arguments and calls the render/ and sampling/ pipeline.
namespace fluorosim {

// Returns the process exit code: 0 success, 1 runtime error, 2 usage error.
int runCli(int argc, char** argv);

}  // namespace fluorosim
