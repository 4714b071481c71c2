#pragma once
// Builders of the full, j-sorted neighbour list (neighbor_list.hpp):
//  build_verlet_list      cell list, O(N), OpenMP over particles (the fast path);
//  build_all_pairs_list   every pair, O(N^2) (the slow reference the fast path is tested against).
// Both fill the same NeighborList (per-block buffers, then one concatenation).
#include "granmd/core/particle_state.hpp"
#include "granmd/neighbor/cell_list.hpp"
#include "granmd/neighbor/neighbor_list.hpp"

namespace granmd {

void build_verlet_list(const ParticleState& s, CellList& cells, NeighborList& list);
void build_all_pairs_list(const ParticleState& s, NeighborList& list);

}  // namespace granmd
