#pragma once
// Checkpoints: everything a run needs to continue bit for bit after a restart. Arrays are stored
// in MEMORY order (not id order), because the continuation must see the same memory layout to
// sum forces in the same order; every double goes through HDF5 as float64 untouched (denormals,
// -0.0 included; NaN payloads in the extra arrays). Layout in docs/file-formats.md.
//
// Writing is atomic (atomic_file.hpp): a checkpoint file is always the previous complete one or
// the new complete one. Write failures throw std::runtime_error / std::system_error; a bad or
// incomplete checkpoint on reading throws InputError naming the file and the dataset.
//
// Every value read back is checked before the engine sees it (a NaN position would index the
// cell list out of range): read_checkpoint checks the state on its own, check_checkpoint_for_run
// checks it against the run it is to continue.
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "granmd/config/config.hpp"
#include "granmd/core/particle_state.hpp"

namespace granmd {

// What a checkpoint carries besides the particle state.
struct CheckpointExtra {
  std::string config_toml;  // the resolved configuration of the run
  // Observer state, e.g. "thermo.next_time" -> 12.5. Keys: non-empty, no '/', not "." or "..".
  std::map<std::string, double> scalars;
  std::map<std::string, std::vector<double>> arrays;
};

struct Checkpoint {
  ParticleState state;
  CheckpointExtra extra;
};

// Inconsistent input (arrays of different lengths, a bad key) throws std::invalid_argument.
void write_checkpoint(const std::filesystem::path& path, const ParticleState& state,
                      const CheckpointExtra& extra);

// Also checks the state: step, time and dissipated finite; positions finite and inside the
// box, [0, L] up to kPositionSlack * L below 0 (what Box::wrap and the placement can leave:
// wrap's floor may round up by an ulp, the placement's L * u may round to L); velocities and
// forces finite. Failures: InputError "<file>: dataset 'state/x': particle <i> ...; ... expected".
Checkpoint read_checkpoint(const std::filesystem::path& path);

// How far below 0, relative to L, a wrapped position may lie (a few ulps of L).
inline constexpr double kPositionSlack = 0x1p-48;

// Checks that checkpoint `c`, read from `path`, can continue the run configured by `config`:
// N == system.n_particles; state/box_length == config.box_length() (relative 1e-12);
// state/time == state/step * integrator.dt (relative 1e-9, absolute 1e-9 dt near t = 0); every
// key of `scalar_keys` in c.extra.scalars and finite ('scalars/<key>'); for every column of
// `thermo_columns` an array "thermo_<column>" in c.extra.arrays, all of one length, and if a
// "step" column is among them, its rows non-decreasing and finite. Throws InputError
// "<path>: dataset '<name>' ...; <what> is expected".
void check_checkpoint_for_run(const Checkpoint& c, const Config& config,
                              std::span<const std::string> thermo_columns,
                              std::span<const std::string> scalar_keys,
                              const std::filesystem::path& path);

}  // namespace granmd
