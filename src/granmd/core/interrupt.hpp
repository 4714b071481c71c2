#pragma once
// Polite stops. Batch schedulers send SIGTERM some time before the wall-clock limit, terminals
// send SIGINT (Ctrl-C) and SIGHUP (the session closed). While an InterruptGuard lives, the first
// of these signals only records itself; the run loop polls interrupt_signal() between chunks of
// steps, writes a checkpoint and throws Interrupted. A second signal more than 2 s after the
// first ends the process at once (the default action), for a user who does not want to wait for
// the checkpoint; the atomic writes leave the previous checkpoint intact and the next start
// removes the temporary. (Within 2 s it is taken as the same request: Ctrl-C reaches a whole
// process group, and a driver may forward it as SIGTERM.)
#include <csignal>
#include <cstdint>

namespace granmd {

class InterruptGuard {
 public:
  InterruptGuard();   // installs the handlers (SA_RESTART, so I/O is not cut short)
  ~InterruptGuard();  // restores the previous dispositions
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction previous_[3];
};

// The signal received since the guard was installed, 0 if none.
int interrupt_signal();

// "SIGTERM", "SIGINT", "SIGHUP" or "signal N".
const char* signal_name(int signal_number);

// Fault injection for the fault suite (tests/cli/test_faults.cpp): GRANMD_FAULT_AT_STEP="N" or
// "N:SIG" raises signal SIG (default 9, SIGKILL) once, at the end of the first chunk of steps
// that reaches step N, after that chunk's outputs. It lets the tests kill or signal a run at
// exact points instead of racing a real one; unset, it costs one comparison per chunk.
class FaultInjection {
 public:
  FaultInjection();  // reads GRANMD_FAULT_AT_STEP
  void maybe_raise(std::int64_t step);

 private:
  std::int64_t step_;
  int signal_;
};

}  // namespace granmd
