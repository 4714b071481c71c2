#pragma once
// What every fuzz target shares: libFuzzer hands bytes, granmd's readers take a path. The bytes
// are written to one file per process (under $TMPDIR, /tmp by default), rewritten for each input,
// and removed at exit.
//
// The readers' contract (docs/faults.md) is that a file they cannot take ends in an exception a
// user sees as one line naming the file: InputError, or std::runtime_error / std::system_error for
// an I/O failure. Those are the expected ends of a fuzzed input and are swallowed here. Anything
// else is a finding and reaches libFuzzer, which stops and saves the input:
//   - a crash, or a read or write out of bounds, a leak, undefined behaviour (ASan + UBSan);
//   - std::bad_alloc / std::length_error (a count or shape from the file allocated before it was
//     bounded), std::logic_error and its children (a reader's internal check failed);
//   - more than -malloc_limit_mb in one allocation or -rss_limit_mb in all (over-allocation),
//     more than -timeout seconds on one input (a hang); scripts/sanitize_and_fuzz.sh sets both.
#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "granmd/core/error.hpp"

namespace granmd::fuzz {

// The file this process writes each input to, with the suffix a reader may look at.
inline const std::filesystem::path& input_path(const char* suffix) {
  static const std::filesystem::path path = [&] {
    const char* dir = std::getenv("TMPDIR");
    std::filesystem::path p = std::filesystem::path(dir && *dir ? dir : "/tmp") /
                              ("granmd-fuzz-" + std::to_string(::getpid()) + suffix);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove(input_path(""), ec);
    });
    return p;
  }();
  return path;
}

inline const std::filesystem::path& write_input(const std::uint8_t* data, std::size_t size,
                                                const char* suffix) {
  const auto& path = input_path(suffix);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();  // the fuzzer's own disk is full: no input can be judged
  return path;
}

// Runs `read` and swallows the exceptions a reader may end a bad file with (see above).
template <class Read>
void expect_clean_refusal(Read&& read) {
  try {
    read();
  } catch (const InputError&) {
  } catch (const PhysicsError&) {  // e.g. overlapping cores in a foreign file's frame
  } catch (const std::logic_error&) {
    throw;  // length_error, invalid_argument, out_of_range: a reader's own bound or check failed
  } catch (const std::runtime_error&) {  // I/O (system_error), HDF5's refusal of a corrupt file
  }
}

}  // namespace granmd::fuzz
