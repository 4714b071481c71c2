#pragma once
// Error types. Each carries a message a physicist can act on; the CLI prints it and exits non-zero.
#include <stdexcept>
#include <string>

namespace granmd {

// Bad input: a config key, a command-line value, a file. The message names the key or file.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A physically broken state during a run (core overlap, NaN, lost particle).
struct PhysicsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A run stopped on request (SIGINT, SIGTERM, SIGHUP) after writing a checkpoint. The CLI exits
// with 128 + signal, the shell's convention for "ended by that signal".
struct Interrupted : std::runtime_error {
  Interrupted(const std::string& message, int signal_number)
      : std::runtime_error(message), signal(signal_number) {}
  int signal;
};

}  // namespace granmd
