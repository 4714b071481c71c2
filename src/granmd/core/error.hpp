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

}  // namespace granmd
