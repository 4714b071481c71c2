#pragma once
// One state as a LAMMPS data file (`granmd export RUN --format lammps-data`), so that a state of a
// granmd run continues in LAMMPS (`read_data`) or opens in OVITO and MDAnalysis. The layout is the
// one read_lammps_data (lammps_data.hpp) reads, and what LAMMPS's own write_data writes for
// atom_style atomic in lj units:
//
//   LAMMPS data file from granmd <version>: <source>, step <s>, t = <t> tau (units lj, ...)
//   <N> atoms
//   1 atom types
//   0 L xlo xhi
//   0 L ylo yhi
//   -0.5 0.5 zlo zhi            (2D: LAMMPS's `dimension 2` box, z = 0 in its middle; 3D: 0 L)
//   Masses
//   1 1                         (granmd's unit mass m = 1)
//   Atoms # atomic
//   <id + 1> 1 x y z ix iy iz   (LAMMPS ids are 1..N: granmd's id k is atom k + 1; image flags)
//   Velocities
//   <id + 1> vx vy vz
//
// Numbers are printed in the shortest form that reads back to the same double (fmt "{}"), and
// the box starts at 0, so read_lammps_data gives back the state's positions and velocities bit
// for bit (x - xlo = x - 0 = x). Units: granmd's reduced units are LAMMPS's lj units with
// sigma = R1, epsilon = eps, m = 1 (docs/analysis.md, "Units"). The file is written atomically
// (write_text_atomically): an existing file is replaced whole or not at all.
#include <filesystem>
#include <string>
#include <string_view>

#include "granmd/core/particle_state.hpp"

namespace granmd {

// The file's text. `source` goes into the title line (where the state comes from, e.g.
// "run/trajectory.h5 frame 3"). A state whose ids are not a permutation of 0..N-1 throws
// std::invalid_argument.
std::string lammps_data_text(const ParticleState& state, std::string_view version,
                             std::string_view source);

// lammps_data_text written atomically to `path`; failures throw std::system_error naming it.
void write_lammps_data(const std::filesystem::path& path, const ParticleState& state,
                       std::string_view version, std::string_view source);

}  // namespace granmd
