#include "granmd/cli/cli.hpp"

int main(int argc, char** argv) { return granmd::cli_main(argc, argv); }
