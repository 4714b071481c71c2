#include <unistd.h>

#include <cstdlib>

#include "granmd/cli/cli.hpp"

// OpenMP threads that wait at a barrier spin by default (libgomp: ~300000 iterations before they
// sleep). On cores shared with other processes -- the normal case on a workstation or a
// cluster node shared between jobs -- a spinning thread burns the time slice of the thread it
// waits for: 2-thread steps measured 3x to 25x slower than 1 thread (docs/benchmarks.md, "OpenMP
// wait policy: the A/B"), while passive waiting costs a few per cent on idle cores. libgomp
// reads OMP_WAIT_POLICY once, when it is loaded, before main: so granmd, when the variable is
// unset, sets it to "passive" and runs itself again (one exec, ~1 ms). A value the user sets
// (OMP_WAIT_POLICY=active on a dedicated node) is kept; timing.json records the policy in force.
int main(int argc, char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") == nullptr && argc > 0) {
    ::setenv("OMP_WAIT_POLICY", "passive", 1);
    ::execv("/proc/self/exe", argv);  // returns only on failure: then go on with the default
    ::unsetenv("OMP_WAIT_POLICY");
  }
  return granmd::cli_main(argc, argv);
}
