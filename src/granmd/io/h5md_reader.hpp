#pragma once
// Reading H5MD 1.1 files (https://www.nongnu.org/h5md/h5md.html): granmd's own trajectories
// (h5md.hpp writes them) and foreign ones, for an initial state (initial.file) and for analysis.
// What is accepted is documented in docs/file-formats.md.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "granmd/core/particle_state.hpp"

namespace granmd {

// Reads one frame of an H5MD file as a state in id order (memory order = id, forces zero).
//
//  - the particles group: particles/all, else the one group under particles/ (LAMMPS's dump h5md
//    names it after its atom group);
//  - <group>/position/value and <group>/velocity/value: [N, d] (fixed in time) or [frames, N, d]
//    (time-dependent), d = 2 or 3, float32 or float64; both required, same N and d. [.., N, 3] is
//    read as a 2D state when every z is equal and vz = 0, else as a 3D state (z folded into
//    [0, L), vz, the z image), which needs a cube box [L, L, L] periodic in z too
//    (foreign_frame.hpp); granmd's own 3D trajectory is always a 3D state;
//  - the velocity of the position's frame: the velocity frame of the same step where both record
//    steps (LAMMPS samples each element on its own interval), else the same index;
//  - <group>/box/edges: a dataset [L, L] (or [L, L, Lz] in 3D: Lz = L for a 3D state), or a
//    time-dependent element edges/{value [frames, d], step, time} (LAMMPS) whose frame of the same
//    step is used; square in x and y; box@dimension equal to d and box@boundary periodic in x and
//    y (and z for a 3D state) where present;
//  - step/time of the position element if present (datasets [frames], or H5MD's scalar interval
//    with an optional `offset` attribute), else 0; observables/dissipated_energy/value if present,
//    else 0;
//  - positions must be finite and are wrapped into [0, L) (a LAMMPS box [-L/2, L/2) included: H5MD
//    records no box origin); velocities must be finite.
// frame = -1 is the last frame; other negative values count from the end as in Python.
// Any problem -> InputError naming the file and the dataset.
ParticleState read_h5md_frame(const std::filesystem::path& path, int frame = -1);

// Every complete frame of a trajectory written by H5mdTrajectoryWriter with step <= max_step, in
// file order. Tolerates what a kill in the middle of an append leaves (one more value frame than
// step entries): such a frame is not complete and is not returned. Problems -> InputError.
std::vector<ParticleState> read_h5md_written_frames(const std::filesystem::path& path,
                                                    std::int64_t max_step);

// The frames with step <= max_step that the legs of one run wrote, from several of its trajectory
// files (the trajectory.h5 of a leg that finished, the .partial of one that was killed, which for
// an extended run holds more frames than trajectory.h5): the union by step, sorted by step (a
// frame of a given step is the same bits in every file). A file that cannot be read (killed
// inside an HDF5 write) is skipped and described in `unreadable` ("<file>: <why>").
std::vector<ParticleState> read_frames_of_legs(std::span<const std::filesystem::path> files,
                                               std::int64_t max_step,
                                               std::vector<std::string>* unreadable);

// Number of frames of particles/all/position (1 for a fixed-in-time element).
int h5md_frame_count(const std::filesystem::path& path);

// Time of each frame (0 where the file records no time).
std::vector<double> h5md_frame_times(const std::filesystem::path& path);

// Whether the position element records the frames' times (a fixed-in-time element counts: its
// one frame is at t = 0).
bool h5md_records_times(const std::filesystem::path& path);

}  // namespace granmd
