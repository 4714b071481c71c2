#pragma once
// The trajectory files of a `granmd run` (run_driver.cpp): trajectory.h5 and one file per other
// format of output.formats, each written by its format's writer from the registry
// (io/trajectory_formats.hpp), so a new format needs no change here. On a restart every file is
// rebuilt from the frames earlier legs kept in trajectory.h5, so no format gains or loses a frame
// against the others.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "granmd/config/config.hpp"
#include "granmd/core/particle_state.hpp"
#include "granmd/io/trajectory_writer.hpp"

namespace granmd {

class RunTrajectories {
 public:
  // Opens the files of config.output.formats in `dir` (the registry's run_file names), each
  // holding `kept_frames`.
  void open(const std::filesystem::path& dir, const Config& config,
            std::span<const ParticleState> kept_frames);
  bool is_open() const { return !writers_.empty() && writers_.front()->is_open(); }
  void append(const ParticleState& state);
  // Publishes every file (renames its .partial).
  void close();

 private:
  std::vector<std::unique_ptr<TrajectoryWriter>> writers_;  // in the registry's order
};

// The frames earlier legs of the run in `dir` wrote with step <= `step` (later ones are redone),
// from trajectory.h5 and trajectory.h5.partial together (read_frames_of_legs). A file that cannot
// be read (killed inside an HDF5 write) costs only the frames found nowhere else, and the user is
// told on stderr which, and which of `frame_steps` (the trajectory's steps) no file has.
std::vector<ParticleState> frames_of_earlier_legs(const std::filesystem::path& dir,
                                                  std::int64_t step,
                                                  std::span<const std::int64_t> frame_steps);

}  // namespace granmd
