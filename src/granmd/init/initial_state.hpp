#pragma once
// The paper's initial state before the elastic stage:
//  - positions: random sequential addition, no pair closer than `min_distance` (R2: pairs inside
//    the shell would carry potential energies ~100x the kinetic energy, physics-notes);
//  - velocities: the same speed for every disk, in random directions, with the total momentum
//    exactly zero (directions come in opposite pairs, one 120-degree triple if N is odd).
#include <cstddef>
#include <cstdint>

#include "granmd/core/particle_state.hpp"
#include "granmd/core/rng.hpp"

namespace granmd {

// The cell grid of place_randomly: side^d cells of side `cell` >= min_distance, at most
// ~2 n of them (side <= ceil((2 n)^(1/d)); O(N) memory at any density; run/memory_estimate.cpp).
struct PlacementGrid {
  std::int64_t side = 1;
  double cell = 0.0;  // R1
};
PlacementGrid placement_grid(double box_length, double min_distance, std::size_t n,
                             int dimension = 2);

// Throws InputError if the disks cannot be placed (density too high for random addition).
void place_randomly(ParticleState& s, double min_distance, Rng& rng);
void assign_equal_speeds(ParticleState& s, double speed, Rng& rng);

// Both, with ids 0..N-1, step 0, time 0, forces zero.
// dimension 3: the cube [0, L)^3, directions uniform on the sphere.
ParticleState random_initial_state(std::int64_t n, double box_length, double min_distance,
                                   double speed, std::uint64_t seed, int dimension = 2);

}  // namespace granmd
