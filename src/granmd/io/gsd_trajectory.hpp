#pragma once
// GSD trajectories in the HOOMD schema ("hoomd" 1.4), for HOOMD-blue, freud, OVITO and
// MDAnalysis: the writer a run uses beside its H5MD trajectory, and the reader of one frame
// (our own tests; later GSD initial states). The layout is documented in docs/file-formats.md.
//
// Each frame, in id order (row k is particle id k), as HOOMD expects a 2D system:
//   configuration/step        uint64  1x1  the step (>= 0: trajectory frames are at t >= 0)
//   configuration/dimensions  uint8   1x1  2
//   configuration/box         float32 6x1  [L, L, 0, 0, 0, 0]: Lz = 0 marks a 2D box (HOOMD >= 3,
//                                          freud); no tilts
//   particles/N               uint32  1x1  N
//   particles/position        float32 Nx3  (x - L/2, y - L/2, 0): centred in [-L/2, L/2)
//   particles/velocity        float32 Nx3  (vx, vy, 0)
//   log/granmd/time           float64 1x1  t in tau (HOOMD has no time, only steps)
//   log/granmd/dissipated_energy float64 1x1  W, total
// and in frame 0 only (HOOMD's readers take them from frame 0 for the later frames):
//   particles/types           int8    1xM  ["disk"]
//   particles/typeid          uint32  Nx1  0
//   particles/diameter        float32 Nx1  the hard-core diameter potential.r1 (the contact
//                                          distance of two disks; 1 in R1)
// Units: lengths R1, velocities R1/tau, time tau, energy eps (docs/analysis.md, "Units").
//   particles/image           int32   Nx3  (ix, iy, 0): the box crossings; position + image L is
//                                          the unwrapped position (relative to the centred box)
//
// Crash safety: trajectory_writer.hpp.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "granmd/core/particle_state.hpp"
#include "granmd/io/trajectory_format.hpp"
#include "granmd/io/trajectory_writer.hpp"

namespace granmd {

// The run's writer of trajectory.gsd, by the rules of trajectory_writer.hpp; the header's
// application is "granmd <metadata.version>". Beyond the shared refusals: N must fit particles/N
// (uint32), and a negative step (the elastic stage) is refused, which configuration/step (uint64)
// cannot hold.
class GsdTrajectoryWriter final : public TrajectoryWriter {
 public:
  GsdTrajectoryWriter();
  ~GsdTrajectoryWriter() override;

 private:
  void check_open(std::size_t n_particles, const TrajectoryMetadata& metadata) const override;
  void create(const std::filesystem::path& building, std::size_t n_particles, double box_length,
              const TrajectoryMetadata& metadata) override;
  void check_frame(const ParticleState& state) const override;
  void write_frame(const ParticleState& state, std::span<const std::size_t> slot) override;
  void finish() override;
  void abandon() override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The registry's row (trajectory_formats.hpp).
struct GsdFormat {
  static constexpr TrajectoryFormatFacts facts{.name = "gsd",
                                               .extension = ".gsd",
                                               .run_file = "trajectory.gsd",
                                               .title = "GSD",
                                               .used_by = "HOOMD-blue, freud, OVITO, MDAnalysis",
                                               .writes = {.two_d = true,
                                                          .three_d = true,
                                                          .velocities = true,
                                                          .images = true,
                                                          .many_frames = true},
                                               .reads = TrajectoryFormat::gsd};
  static std::unique_ptr<TrajectoryWriter> writer();
  static std::unique_ptr<TrajectoryReader> reader(const std::filesystem::path& path);
  static bool detect(const FileHead& head);  // GSD's magic number at offset 0
};

// One frame of a HOOMD-schema GSD file as a state in id order (memory order = id, forces zero).
// A chunk missing from the frame is taken from frame 0, as the schema says. Requirements:
// schema "hoomd" 1.x; a square box without tilts; particles/position N x 3, finite (wrapped into
// [0, L) after adding L/2); particles/velocity N x 3 finite (zero if absent);
// configuration/step, and log/granmd/time and log/granmd/dissipated_energy where present (else 0).
// configuration/dimensions 2 (or absent with Lz = 0): a 2D state, z = 0 and vz = 0 required;
// dimensions 3 (HOOMD-blue's 3D runs, granmd's 3D trajectory.gsd; the schema's default): a 2D
// state when the system is flat, else a 3D state (z + L/2 wrapped, vz, the z image) in a cube
// Lx = Ly = Lz (foreign_frame.hpp's rule).
// frame = -1 is the last frame; other negative values count from the end.
// Any problem -> InputError naming the file, the chunk and the frame.
ParticleState read_gsd_frame(const std::filesystem::path& path, int frame = -1);

// Number of frames of a GSD file (InputError if it is not one).
int gsd_frame_count(const std::filesystem::path& path);

// The frames' times: log/granmd/time where every frame has it (recorded = true), else each
// frame's step (HOOMD's own files record steps only).
struct GsdFrameTimes {
  std::vector<double> times;
  bool recorded = false;
};
GsdFrameTimes gsd_frame_times(const std::filesystem::path& path);

}  // namespace granmd
