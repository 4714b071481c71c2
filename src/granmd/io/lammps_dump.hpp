#pragma once
// LAMMPS text dumps (`dump custom`, e.g. `dump d all custom 100 run.dump id x y vx vy`) as an
// initial state and as a trajectory to analyse (docs/file-formats.md, "LAMMPS text dumps").
//
// A frame is a block of ITEM lines in any order (UNITS, TIME, TIMESTEP, NUMBER OF ATOMS, BOX
// BOUNDS) ending with "ITEM: ATOMS <columns>" and one line per atom:
//  - columns: id (required, 1..N in any order -> ids 0..N-1), x y (or xu yu unwrapped, xs ys /
//    xsu ysu scaled by the box), vx vy (required); z / zu / zs / zsu and vz optional; image flags
//    ix iy iz with wrapped columns; type (one type only) and mass (1) checked where present; other
//    columns ignored;
//  - two or three dimensions by foreign_frame.hpp's rule: a flat system (every z equal, vz = 0, or
//    no z column) is a 2D state, any other a 3D one (which needs the vz column; iz is kept where
//    written), whose box must be a cube periodic in z too ("pp pp pp");
//  - box: orthogonal ("ITEM: BOX BOUNDS pp pp pp": x and y periodic), square in x and y; a
//    triclinic box (xy xz yz, or abc origin) is refused; positions are moved by the box origin
//    (x - xlo, and z - zlo in 3D) and wrapped into [0, L);
//  - time: ITEM: TIME (`dump_modify ID time yes`) when written, else the frame has no time.
// Every problem -> InputError "<file>:<line>: <what was found>; <what was expected>".
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <ios>
#include <memory>
#include <optional>
#include <vector>

#include "granmd/core/particle_state.hpp"
#include "granmd/io/trajectory_format.hpp"

namespace granmd {

struct LammpsDumpFrame {
  std::int64_t step = 0;
  std::optional<double> time;  // ITEM: TIME, if the dump writes it
  std::size_t atoms = 0;
  std::streamoff offset = 0;  // where the frame's first line starts
  std::size_t line = 0;       // the number of the line before it
};

// Every frame of the dump, in file order, read once through (the atom lines are counted, not
// parsed). No frame at all -> InputError.
std::vector<LammpsDumpFrame> index_lammps_dump(const std::filesystem::path& path);

// One frame (from index_lammps_dump) as a state in id order; step from ITEM: TIMESTEP, time from
// ITEM: TIME or, without it, the step (so that frames stay ordered; say so where it matters).
ParticleState read_lammps_dump_frame(const std::filesystem::path& path,
                                     const LammpsDumpFrame& frame);

// The registry's row (trajectory_formats.hpp): read only.
struct LammpsDumpFormat {
  static constexpr TrajectoryFormatFacts facts{.name = "lammps-dump",
                                               .extension = ".dump",
                                               .title = "LAMMPS dump",
                                               .used_by = "LAMMPS dump custom",
                                               .reads = TrajectoryFormat::lammps_dump};
  static std::unique_ptr<TrajectoryReader> reader(const std::filesystem::path& path);
  static bool detect(const FileHead& head);  // a first line starting with "ITEM:"
};

}  // namespace granmd
