#pragma once
// The interface of a trajectory writer, and the one statement of the rules every writer follows
// (H5MD h5md.hpp, GSD gsd_trajectory.hpp, extended XYZ xyz_trajectory.hpp); a format implements
// only its create / write_frame / finish.
//
// Crash safety: frames go to "<path>.partial", each handed to the operating system as it is
// appended; only close() renames the file to `path` (after fsync). So `path` exists only when
// complete, and a run that dies leaves "<path>.partial" holding every frame appended so far. A
// crash in the middle of one append can leave that last frame inconsistent; the frames before it
// are intact. open() builds the file as "<path>.partial.tmp.<pid>", writes the frames an earlier
// leg of the run wrote (on a restart) and only then renames it to "<path>.partial": a stale
// .partial is replaced only by a file that holds its frames, never truncated first.
//
// Misuse (append before open, a state of another size, dimension or box, ids that are not a
// permutation of 0..N-1) throws std::logic_error / std::invalid_argument; write failures throw
// std::runtime_error (std::system_error for the C library's) naming the file.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "granmd/core/particle_state.hpp"

namespace granmd {

// The run's provenance, given to every writer at open; each format keeps what it can hold.
struct TrajectoryMetadata {
  std::string config_toml = {};  // the resolved configuration (H5MD parameters/config_toml)
  std::string version = {};  // granmd version (H5MD creator@version; GSD application "granmd V")
  std::string git_revision = {};  // H5MD parameters@git_revision
  std::string author = {};        // H5MD h5md/author@name ("unknown" when empty; H5MD requires one)
  std::uint64_t seed = 0;         // H5MD parameters@seed
  double diameter = 1.0;  // every disk's: potential.r1, in R1 (H5MD, GSD particles/diameter)
  int dimension = 2;      // of the states appended: 2 (square box) or 3 (cube)
  // H5MD only, 2D only, `granmd export --format h5md --h5md-box 3d`: a flat system stored in a 3D
  // box, for readers that know no 2D box (MDAnalysis: "only supports 3-dimensional simulation
  // boxes"). > 0: box@dimension = 3, edges [L, L, flat_z_edge], boundary [periodic, periodic,
  // none], [N, 3] values with z = vz = 0 and z image 0, creator@name kFlatCreator (not "granmd":
  // granmd reads the file back by the rule for other writers' files, under which a flat system is
  // a 2D state; its own 3D trajectories, creator "granmd", are 3D states whatever their z).
  double flat_z_edge = 0.0;
};

class TrajectoryWriter {
 public:
  virtual ~TrajectoryWriter();  // closes the file without publishing it: "<path>.partial" stays
  // Not copied or moved: a writer is its open file (hold it by unique_ptr to pass it on).
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  // Creates "<path>.partial" holding `initial_frames` (see above).
  void open(const std::filesystem::path& path, std::size_t n_particles, double box_length,
            const TrajectoryMetadata& metadata, std::span<const ParticleState> initial_frames = {});
  // One frame, in id order whatever the state's memory order.
  void append(const ParticleState& state);
  // Flushes, closes and renames "<path>.partial" to `path`. Does nothing when not open.
  void close();

  bool is_open() const { return open_; }
  std::size_t frames() const { return frames_; }  // appended so far

 protected:
  // `name`: the class, the prefix of the misuse messages.
  explicit TrajectoryWriter(const char* name) : name_(name) {}

  // The format's refusals at open beyond the shared ones (N > 0, L > 0 finite, dimension 2 or 3).
  virtual void check_open(std::size_t /*n_particles*/,
                          const TrajectoryMetadata& /*metadata*/) const {}
  // Creates `file` with the static part of the format (the header, the layout).
  virtual void create(const std::filesystem::path& file, std::size_t n_particles, double box_length,
                      const TrajectoryMetadata& metadata) = 0;
  // The format's refusals of a frame beyond the shared ones.
  virtual void check_frame(const ParticleState& /*state*/) const {}
  // Writes one frame and hands it to the operating system; slot[k] is the memory index of id k.
  virtual void write_frame(const ParticleState& state, std::span<const std::size_t> slot) = 0;
  // Hands what open() wrote to the operating system, before the file is renamed to .partial.
  virtual void flush_created() {}
  // Flushes and closes the file, checked (a failure throws).
  virtual void finish() = 0;
  // Closes the file after a failure in open(), unchecked.
  virtual void abandon() = 0;

  // The name the file has now ("<path>.partial.tmp.<pid>" inside open(), then "<path>.partial").
  const std::filesystem::path& file_name() const { return writing_; }
  const char* name() const { return name_; }

 private:
  const char* name_;
  std::filesystem::path path_, writing_;
  bool open_ = false;
  std::size_t n_ = 0, frames_ = 0;
  double box_length_ = 0.0;
  int dimension_ = 2;
  std::vector<std::size_t> slot_;  // id -> memory index of the frame being written
};

}  // namespace granmd
