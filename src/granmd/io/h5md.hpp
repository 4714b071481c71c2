#pragma once
// H5MD 1.1 trajectories (https://www.nongnu.org/h5md/h5md.html): the writer used by a run for
// its frames. The reader (initial.file, analysis) is in h5md_reader.hpp, included here because
// most callers that write a trajectory also read it back. The layout is in docs/file-formats.md.
//
// Frames are always stored in id order: row k of particles/all/position/value is particle id k,
// whatever order the particles have in memory (spatial sorting reorders them).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "granmd/core/particle_state.hpp"
#include "granmd/io/h5md_reader.hpp"

namespace granmd {

// Provenance written into every trajectory.
struct H5mdMetadata {
  std::string config_toml;   // the resolved configuration -> parameters/config_toml
  std::string version;       // granmd version -> h5md/creator@version, parameters@version
  std::string git_revision;  // -> parameters@git_revision
  std::string author;        // -> h5md/author@name ("unknown" when empty; H5MD requires one)
  std::uint64_t seed = 0;    // -> parameters@seed
  double diameter = 1.0;     // -> particles/all/diameter (every disk): potential.r1, in R1
  int dimension = 2;         // 2 (square box, [N, 2] values) or 3 (cube, [N, 3])
  // 2D only, `granmd export --format h5md --h5md-box 3d`: a flat system stored in a 3D box, for
  // readers that know no 2D box (MDAnalysis: "only supports 3-dimensional simulation boxes").
  // > 0: box@dimension = 3, edges [L, L, flat_z_edge], boundary [periodic, periodic, none],
  // [N, 3] values with z = vz = 0 and z image 0, creator@name kFlatCreator (not "granmd": granmd
  // reads the file back by the rule for other writers' files, under which a flat system is a 2D
  // state; its own 3D trajectories, creator "granmd", are 3D states whatever their z).
  double flat_z_edge = 0.0;
};

inline constexpr const char* kFlatCreator = "granmd export --h5md-box 3d";

// Appends frames to an H5MD file during a run.
//
// Crash safety: frames go to "<path>.partial" and are flushed to the operating system after
// every append (H5Fflush); only close() renames the file to `path` (after fsync). So `path` exists
// only when complete, and a run that dies leaves "<path>.partial" holding every frame appended so
// far (readable by read_h5md_frame and h5py; while the writer holds it open, readers need
// HDF5_USE_FILE_LOCKING=FALSE). A crash in the middle of one append can leave that last frame
// inconsistent; the frames before it are intact.
//
// Write failures throw std::runtime_error naming the file; misuse (append before open, a state of
// another size or box, ids that are not a permutation of 0..N-1) throws std::logic_error /
// std::invalid_argument.
class H5mdTrajectoryWriter {
 public:
  H5mdTrajectoryWriter();
  // Closes the HDF5 file without publishing it: "<path>.partial" stays (see above).
  ~H5mdTrajectoryWriter();
  H5mdTrajectoryWriter(H5mdTrajectoryWriter&&) noexcept;
  H5mdTrajectoryWriter& operator=(H5mdTrajectoryWriter&&) noexcept;
  H5mdTrajectoryWriter(const H5mdTrajectoryWriter&) = delete;
  H5mdTrajectoryWriter& operator=(const H5mdTrajectoryWriter&) = delete;

  // Creates "<path>.partial" with the static part of the layout and `initial_frames` (the frames
  // an earlier leg of the run wrote, on a restart). It is built as "<path>.partial.tmp.<pid>" and
  // renamed, so a stale "<path>.partial" is replaced only by a file that holds its frames.
  void open(const std::filesystem::path& path, std::size_t n_particles, double box_length,
            const H5mdMetadata& metadata, std::span<const ParticleState> initial_frames = {});
  // One frame: step, time, positions, velocities (id order), dissipated energy W.
  void append(const ParticleState& state);
  // Flushes, closes and renames "<path>.partial" to `path`. Does nothing when not open.
  void close();

  bool is_open() const;
  std::size_t frames() const;  // frames appended so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granmd
