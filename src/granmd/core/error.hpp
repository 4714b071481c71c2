#pragma once
// Error types. Each carries a message a physicist can act on; the CLI prints it and exits non-zero.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace granmd {

// Bad input: a config key, a command-line value, a file. The message names the key or file.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A physically broken state during a run (core overlap, NaN, lost particle). A core overlap
// also carries the pair (granmd's ids) and its distance, so that a caller can name them in its
// own terms (an initial file's ids, a hint that fits before the first step).
struct PhysicsError : std::runtime_error {
  using std::runtime_error::runtime_error;
  PhysicsError(const std::string& message, std::int64_t a, std::int64_t b, double r)
      : std::runtime_error(message), id_a(a), id_b(b), distance(r) {}
  std::int64_t id_a = -1, id_b = -1;  // the overlapping pair, -1 when not an overlap
  double distance = 0.0;
};

// A run stopped on request (SIGINT, SIGTERM, SIGHUP) after writing a checkpoint. The CLI exits
// with 128 + signal, the shell's convention for "ended by that signal".
struct Interrupted : std::runtime_error {
  Interrupted(const std::string& message, int signal_number)
      : std::runtime_error(message), signal(signal_number) {}
  int signal;
};

}  // namespace granmd
