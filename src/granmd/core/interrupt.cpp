#include "granmd/core/interrupt.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>

namespace granmd {
namespace {

constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
volatile std::sig_atomic_t g_received = 0;
// When the first request arrived (CLOCK_MONOTONIC seconds). Ctrl-C reaches every process of the
// terminal's group, so a driver (granmd reproduce, a batch script) that forwards it as SIGTERM
// makes a second signal within moments of the first: that is the same request, not "stop now".
volatile double g_first_at = 0.0;
constexpr double kSameRequestSeconds = 2.0;

double monotonic_seconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe (POSIX)
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void on_signal(int sig) {
  if (g_received != 0) {
    if (monotonic_seconds() - g_first_at < kSameRequestSeconds) return;
    // A second request: stop now.
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_first_at = monotonic_seconds();
  g_received = sig;
  // Only async-signal-safe calls here: write(2) of a constant message.
  static const char msg[] =
      "\ngranmd: stop requested: finishing the current steps and writing a checkpoint "
      "(send the signal again to stop at once)\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_received = 0;
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (int k = 0; k < 3; ++k) sigaction(kSignals[k], &action, &previous_[k]);
}

InterruptGuard::~InterruptGuard() {
  for (int k = 0; k < 3; ++k) sigaction(kSignals[k], &previous_[k], nullptr);
}

int interrupt_signal() { return g_received; }

FaultInjection::FaultInjection()
    : step_(std::numeric_limits<std::int64_t>::max()), signal_(SIGKILL) {
  const char* spec = std::getenv("GRANMD_FAULT_AT_STEP");
  if (!spec || !*spec) return;
  long long at = 0;
  int sig = SIGKILL;
  if (std::sscanf(spec, "%lld:%d", &at, &sig) >= 1) {
    step_ = at;
    signal_ = sig;
  }
}

void FaultInjection::maybe_raise(std::int64_t step) {
  if (step < step_) return;
  step_ = std::numeric_limits<std::int64_t>::max();
  std::raise(signal_);
}

const char* signal_name(int signal_number) {
  switch (signal_number) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
  }
}

}  // namespace granmd
