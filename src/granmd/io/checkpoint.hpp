#pragma once
// Checkpoints: everything a run needs to continue bit for bit after a restart. Arrays are stored
// in MEMORY order (not id order), because the continuation must see the same memory layout to
// sum forces in the same order; every double goes through HDF5 as float64 untouched (denormals,
// -0.0, NaN payloads included). Layout in docs/file-formats.md.
//
// Writing is atomic (atomic_file.hpp): a checkpoint file is always the previous complete one or
// the new complete one. Write failures throw std::runtime_error / std::system_error; a bad or
// incomplete checkpoint on reading throws InputError naming the file and the dataset.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "granmd/core/particle_state.hpp"

namespace granmd {

// What a checkpoint carries besides the particle state.
struct CheckpointExtra {
  std::string config_toml;              // the resolved configuration of the run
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

Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace granmd
