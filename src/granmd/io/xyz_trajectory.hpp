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
// Crash safety as for H5MD (h5md.hpp): frames go to "<path>.partial", flushed to the operating
// system after each frame; close() fsyncs and renames it to `path`.
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "granmd/core/particle_state.hpp"

namespace granmd {

// Misuse (append before open, a state of another size or box, ids that are not a permutation)
// throws std::logic_error / std::invalid_argument; write failures throw std::system_error
// naming the file.
class XyzTrajectoryWriter {
 public:
  XyzTrajectoryWriter();
  // Closes the file without publishing it: "<path>.partial" stays.
  ~XyzTrajectoryWriter();
  XyzTrajectoryWriter(XyzTrajectoryWriter&&) noexcept;
  XyzTrajectoryWriter& operator=(XyzTrajectoryWriter&&) noexcept;
  XyzTrajectoryWriter(const XyzTrajectoryWriter&) = delete;
  XyzTrajectoryWriter& operator=(const XyzTrajectoryWriter&) = delete;

  // Creates "<path>.partial" holding `initial_frames` (an earlier leg's frames, on a restart),
  // built as "<path>.partial.tmp.<pid>" and renamed, so a stale .partial is only ever replaced
  // by a file that holds its frames.
  void open(const std::filesystem::path& path, std::size_t n_particles, double box_length,
            std::span<const ParticleState> initial_frames = {});
  void append(const ParticleState& state);
  // fsyncs and renames "<path>.partial" to `path`. Does nothing when not open.
  void close();

  bool is_open() const { return file_ != nullptr; }
  std::size_t frames() const { return frames_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::filesystem::path path_, partial_, writing_;  // writing_: the name the file has now
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::size_t n_ = 0, frames_ = 0;
  double box_length_ = 0.0;
  std::vector<std::size_t> slot_;  // id -> memory slot of the frame being written
};

}  // namespace granmd
