#pragma once
// How much memory a run will need, estimated from the configuration before anything is
// allocated, so that a run too large for the machine is refused with a message naming the key to
// change instead of being killed by the kernel hours later (or swapping the machine to a halt).
//
// The estimate is the peak resident memory: the program itself (kProgramBytes) and the heap: the
// particle state, the engine's neighbour structures (cell list, outer Verlet list, contact list,
// force workspace), the initial placement grid, the in-situ analysis of one frame (copies in id
// order, the M^d coarse-graining lattice, FFT buffers, clusters) and the thermo log kept for the
// checkpoint, in 2D or 3D. Each term is derived from the
// arrays the code allocates (memory_estimate.cpp); the list lengths assume a gas at the
// configured density. tests/physics/test_memory_estimate.cpp compares it with a real engine,
// tests/cli/test_memory_preflight.cpp with the peak resident memory of `granmd run`.
#include <cstdint>
#include <string>
#include <vector>

#include "granmd/config/config.hpp"
#include "granmd/core/available_memory.hpp"  // available_memory_bytes()

namespace granmd {

// The resident memory of the program at any size: code and data of granmd and its libraries
// (HDF5, FFTW, the C++ runtime), the OpenMP threads' stacks and the allocator's arenas, bytes.
// Measured: the peak RSS of `granmd run` for 100 disks with analysis is 14 to 17 MB
// (docs/benchmarks.md, memory preflight).
inline constexpr double kProgramBytes = 20e6;

struct MemoryTerm {
  std::string name;  // "particle state", "neighbour cells", ...
  std::uint64_t bytes = 0;
  std::string key;  // the configuration key that sets its size ("system.n_particles", ...)
};

struct MemoryEstimate {
  std::vector<MemoryTerm> terms;  // largest first
  std::uint64_t total = 0;        // the peak, bytes (not simply the sum: see .cpp)
};

// The estimate for `n_particles` disks or spheres (the configuration's, or a start file's) in the
// box of `c` (c.box_length(), side L in c.system.dimension = 2 or 3 dimensions; c validated).
MemoryEstimate estimate_run_memory(const Config& c, std::int64_t n_particles);
std::uint64_t estimate_run_bytes(const Config& c, std::int64_t n_particles);

// Largest fraction of the available memory a run may plan to use: the rest is for the
// program, the libraries (HDF5, FFTW), the page cache of the files it writes and the estimate's
// error.
inline constexpr double kMaxMemoryFraction = 0.9;

// Throws InputError when the estimate exceeds kMaxMemoryFraction of available_memory_bytes():
// the message gives both in GB, the main terms and the key to change (system.n_particles, or
// analysis.cell_side / analysis.lattice when the lattice dominates, ...).
void check_memory(const Config& c, std::int64_t n_particles);

}  // namespace granmd
