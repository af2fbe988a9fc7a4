#include "app/cli/cli.h"

int main(int argc, char** argv) { return fluorosim::runCli(argc, argv); }
