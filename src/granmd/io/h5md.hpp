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

#include "granmd/core/particle_state.hpp"
#include "granmd/io/h5md_reader.hpp"
#include "granmd/io/run_layout.hpp"
#include "granmd/io/trajectory_format.hpp"
#include "granmd/io/trajectory_writer.hpp"

namespace granmd {

inline constexpr const char* kFlatCreator = "granmd export --h5md-box 3d";

// Appends frames to an H5MD file during a run, by the rules of trajectory_writer.hpp. The
// .partial of a running writer is readable by read_h5md_frame and h5py (while the writer holds it
// open, readers need HDF5_USE_FILE_LOCKING=FALSE). Each frame: step, time, positions, velocities
// and images (id order), dissipated energy W; metadata.flat_z_edge: see TrajectoryMetadata.
class H5mdTrajectoryWriter final : public TrajectoryWriter {
 public:
  H5mdTrajectoryWriter();
  ~H5mdTrajectoryWriter() override;

 private:
  void check_open(std::size_t n_particles, const TrajectoryMetadata& metadata) const override;
  void create(const std::filesystem::path& building, std::size_t n_particles, double box_length,
              const TrajectoryMetadata& metadata) override;
  void write_frame(const ParticleState& state, std::span<const std::size_t> slot) override;
  void flush_created() override;
  void finish() override;
  void abandon() override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The registry's row (trajectory_formats.hpp).
struct H5mdFormat {
  static constexpr TrajectoryFormatFacts facts{
      .name = "h5md",
      .extension = ".h5",
      .other_extension = ".h5md",
      .run_file = run_layout::kTrajectory,
      .title = "H5MD",
      .used_by = "granmd, MDAnalysis with --h5md-box 3d, h5py",
      .writes = {.two_d = true,
                 .three_d = true,
                 .velocities = true,
                 .images = true,
                 .many_frames = true,
                 .negative_steps = true},
      .reads = TrajectoryFormat::h5md};
  static std::unique_ptr<TrajectoryWriter> writer();
  static std::unique_ptr<TrajectoryReader> reader(const std::filesystem::path& path);
  static bool detect(const FileHead& head);  // the HDF5 signature at offset 0
};

}  // namespace granmd
