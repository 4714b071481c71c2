#pragma once
// Extended XYZ trajectories, for OVITO and ASE (and any XYZ reader: MDAnalysis, VMD read the
// first four columns). Text; each frame, in id order (line k + 2 of a frame is particle id k):
//
//   N
//   Lattice="L 0 0 0 L 0 0 0 1" Properties=species:S:1:pos:R:3:velo:R:3:momenta:R:3:id:I:1 Time=t
//   Step=s dissipated_energy=W pbc="T T F" X x y 0 vx vy 0 vx vy 0 id              (N lines;
//   momenta = m v with m = 1, for ASE)
//
// 2D convention: the disks lie in the plane z = 0 of a cell whose third vector is (0, 0, 1) and
// not periodic (pbc "T T F"): extended XYZ has no 2D cell, and a zero third vector would make
// the cell singular for OVITO. Positions are granmd's, wrapped into [0, L) (the cell's origin is
// 0). Species "X": ASE needs an element symbol, and X is its dummy element (atomic number 0).
// Numbers are printed in the shortest form that reads back to the same double (fmt "{}"), so the
// file holds the simulation's values exactly. Units: lengths R1, velocities R1/tau, Time in tau,
// dissipated_energy (W, total) in eps (docs/analysis.md, "Units").
//
// Crash safety: trajectory_writer.hpp (each frame is flushed to the operating system).
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>

#include "granmd/core/particle_state.hpp"
#include "granmd/io/trajectory_format.hpp"
#include "granmd/io/trajectory_writer.hpp"

namespace granmd {

// The run's writer of trajectory.xyz, by the rules of trajectory_writer.hpp; failures of the C
// library's writes throw std::system_error naming the file.
class XyzTrajectoryWriter final : public TrajectoryWriter {
 public:
  XyzTrajectoryWriter();
  ~XyzTrajectoryWriter() override;

 private:
  void create(const std::filesystem::path& file, std::size_t n_particles, double box_length,
              const TrajectoryMetadata& metadata) override;
  void write_frame(const ParticleState& state, std::span<const std::size_t> slot) override;
  void finish() override;
  void abandon() override { file_.reset(); }

  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, FileCloser> file_;
  double box_length_ = 0.0;
};

// The registry's row (trajectory_formats.hpp). granmd does not read it back: detect() tells it
// only to refuse it with a message that says what to give instead.
struct XyzFormat {
  static constexpr TrajectoryFormatFacts facts{.name = "xyz",
                                               .extension = ".xyz",
                                               .run_file = "trajectory.xyz",
                                               .title = "extended XYZ",
                                               .used_by = "OVITO, ASE",
                                               .writes = {.two_d = true,
                                                          .three_d = true,
                                                          .velocities = true,
                                                          .images = false,
                                                          .many_frames = true,
                                                          .negative_steps = true}};
  static std::unique_ptr<TrajectoryWriter> writer();
  // A count line, then a line with Lattice= or Properties=.
  static bool detect(const FileHead& head);
};

}  // namespace granmd
