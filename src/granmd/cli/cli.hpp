#pragma once
// The `granmd` command line: run, analyze, plot, reproduce, version (docs/cli.md).
namespace granmd {
int cli_main(int argc, char** argv);
}
