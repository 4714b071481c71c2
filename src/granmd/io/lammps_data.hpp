#pragma once
// LAMMPS data files (what `write_data` writes, or a file made for `read_data`) as an initial
// state: initial.file = "x.data" (docs/file-formats.md, "LAMMPS data files").
//
//  - header: "<N> atoms" (required), "<lo> <hi> xlo xhi" and "ylo yhi" (required; equal sides: the
//    box is square), "zlo zhi" (optional; a 3D system needs it, equal to the others: a cube),
//    "xy xz yz" tilt factors (refused unless all zero),
//    other counts ("atom types", "bonds", ...) read and ignored;
//  - "Atoms" section, atom_style atomic (id type x y z), sphere (id type diameter density x y z) or
//    full (id molecule type q x y z), each optionally followed by the image flags ix iy iz; the
//    style from the section's comment ("Atoms # atomic", as write_data writes it), else from the
//    column count (5 or 8 columns: atomic; 7 or 10 is sphere or full and needs the comment);
//  - "Velocities" section (required: id vx vy vz, sphere adds wx wy wz, ignored);
//  - "Masses" (optional): the model has unit mass, so the atoms' one type must have mass 1
//    (sphere: density * pi d^3 / 6 = 1, LAMMPS's rule, or density * pi d^2 / 4 = 1, the area
//    rule of 2D codes), and every disk the same diameter;
//  - other sections (Pair Coeffs, Bonds, ...) are skipped.
// Ids 1..N in any order become 0..N-1 (id k -> k - 1); positions are moved by the box origin
// (x - xlo) and wrapped into [0, L) (the image flags ix iy are kept as image counts, plus any
// fold). A flat system (every z equal, vz = 0: LAMMPS's `dimension 2`) is read as a 2D state, any
// other as a 3D one (z - zlo wrapped, iz kept, vz), whose box must be a cube; the rule is
// foreign_frame.hpp's (the file records no boundaries: periodic is assumed). Step and time are 0.
// Every problem -> InputError "<file>:<line>: <what was found>; <what was expected>".
#include <filesystem>
#include <memory>
#include <string_view>

#include "granmd/core/particle_state.hpp"
#include "granmd/io/trajectory_format.hpp"
#include "granmd/io/trajectory_writer.hpp"

namespace granmd {

ParticleState read_lammps_data(const std::filesystem::path& path);

// The registry's row (trajectory_formats.hpp): one state a file; written by
// lammps_data_writer.hpp (`granmd export --format lammps-data`). Detection's last resort: a text
// file that no other format claims is read as a data file, whose reader then names the line that
// is not a data file's.
struct LammpsDataFormat {
  static constexpr TrajectoryFormatFacts facts{.name = "lammps-data",
                                               .extension = ".data",
                                               .title = "LAMMPS data",
                                               .used_by = "LAMMPS read_data, OVITO, MDAnalysis",
                                               .writes = {.two_d = true,
                                                          .three_d = true,
                                                          .velocities = true,
                                                          .images = true,
                                                          .many_frames = false,
                                                          .negative_steps = true},
                                               .reads = TrajectoryFormat::lammps_data,
                                               .reads_any_text = true};
  static void write_state(const std::filesystem::path& path, const ParticleState& state,
                          const TrajectoryMetadata& metadata, std::string_view source);
  static std::unique_ptr<TrajectoryReader> reader(const std::filesystem::path& path);
};

}  // namespace granmd
