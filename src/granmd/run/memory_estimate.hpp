#pragma once
// How much memory a run will need, estimated from the configuration before anything is
// allocated, so that a run too large for the machine is refused with a message naming the key to
// change instead of being killed by the kernel hours later (or swapping the machine to a halt).
//
// The estimate is the peak of the heap: the particle state, the engine's neighbour structures
// (cell list, outer Verlet list, contact list, force workspace), the initial placement grid, the
// in-situ analysis of one frame (copies in id order, the M x M coarse-graining lattice, FFT
// buffers, clusters) and the thermo log kept for the checkpoint. Each term is derived from the
// arrays the code allocates (memory_estimate.cpp); the list lengths assume a gas at the
// configured density. tests/physics/test_memory_estimate.cpp compares it with a real engine.
#include <cstdint>
#include <string>
#include <vector>

#include "granmd/config/config.hpp"

namespace granmd {

struct MemoryTerm {
  std::string name;    // "particle state", "neighbour cells", ...
  std::uint64_t bytes = 0;
  std::string key;     // the configuration key that sets its size ("system.n_particles", ...)
};

struct MemoryEstimate {
  std::vector<MemoryTerm> terms;  // largest first
  std::uint64_t total = 0;        // the peak, bytes (not simply the sum: see .cpp)
};

// The estimate for `n_particles` disks (the configuration's, or a start file's) in the box of
// `c` (c.box_length(); c must be validated).
MemoryEstimate estimate_run_memory(const Config& c, std::int64_t n_particles);
std::uint64_t estimate_run_bytes(const Config& c, std::int64_t n_particles);

// The memory this process may use, bytes: the smaller of /proc/meminfo's MemAvailable and the
// cgroup limit (v2 /sys/fs/cgroup/memory.max, v1 memory/memory.limit_in_bytes; "max" or absent
// is no limit). The environment variable GRANMD_MEMORY_LIMIT_BYTES, when set, replaces it (a
// number of bytes, such as 8e9 or 8000000000). Returns UINT64_MAX when nothing can be read.
std::uint64_t available_memory_bytes();

// Largest fraction of the available memory a run may plan to use: the rest is for the
// program, the libraries (HDF5, FFTW), the page cache of the files it writes and the estimate's
// error.
inline constexpr double kMaxMemoryFraction = 0.9;

// Throws InputError when the estimate exceeds kMaxMemoryFraction of available_memory_bytes():
// the message gives both in GB, the main terms and the key to change (system.n_particles, or
// analysis.cell_side / analysis.lattice when the lattice dominates, ...).
void check_memory(const Config& c, std::int64_t n_particles);

}  // namespace granmd
