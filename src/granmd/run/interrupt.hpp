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

}  // namespace granmd
