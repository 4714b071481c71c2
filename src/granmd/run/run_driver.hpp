#pragma once
// `granmd run`: from a configuration (or a run directory to restart) to a finished run
// directory. The time loop is in RunDriver::loop(); everything else is setting up observers
// (thermo log, trajectory frames, in-situ analysis, checkpoints, progress) and the output files.
//
// Run directory (docs/running.md):
//   config.toml     the full resolved configuration (every key)
//   run.json        version, git revision, seed, threads, command line, start time
//   thermo.csv      the thermo log (energies per particle), rows from the elastic stage (t < 0) on
//   trajectory.h5   H5MD frames at output.trajectory_times
//   analysis/       in-situ analysis, one file per analysis time
//   checkpoint.h5   float64 full state for --restart (bit-for-bit continuation)
//   timing.json     the timing breakdown and particle-steps per second
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace granmd {

struct RunRequest {
  std::filesystem::path config_file;   // ignored with restart (the run's config.toml is used)
  std::vector<std::string> overrides;  // --set section.key=value, in order
  std::filesystem::path out_dir;
  bool restart = false;
  bool force = false;  // overwrite an existing run directory
  std::string command_line;
};

struct RunSummary {
  std::filesystem::path out_dir;
  std::int64_t steps = 0;
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;
};

RunSummary run_simulation(const RunRequest& request);

}  // namespace granmd
