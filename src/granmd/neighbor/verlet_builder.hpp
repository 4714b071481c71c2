#pragma once
// Builders of the full, j-sorted neighbour list (neighbor_list.hpp):
//  build_verlet_list      cell list, O(N), OpenMP over particles (the fast path);
//  build_all_pairs_list   every pair, O(N^2) (the slow reference the fast path is tested against).
// Both fill the same NeighborList and grow its stride when a particle has more neighbours.
// The list must be rebuilt once some particle moved more than skin/2 since the last build:
// from then on a pair outside the list may have come within the cutoff.
#include "granmd/core/particle_state.hpp"
#include "granmd/neighbor/cell_list.hpp"
#include "granmd/neighbor/neighbor_list.hpp"

namespace granmd {

void build_verlet_list(const ParticleState& s, CellList& cells, NeighborList& list);
void build_all_pairs_list(const ParticleState& s, NeighborList& list);

// Largest squared displacement since the last build (minimum image); NaN if a position is.
double max_displacement2(const ParticleState& s, const NeighborList& list);

}  // namespace granmd
