#pragma once
// The inner level of a two-level Verlet list: the pairs of the (outer) neighbour list that are
// within cutoff + contact_skin, grouped by fixed blocks of particles, and within a block by i
// then ascending j. The pair loop runs over these only: in this dilute gas most listed pairs
// are far from contact, and the inner list is rebuilt from the outer one (not from cells) every
// few steps, when `moved_bound` exceeds contact_skin/2.
//
// Validity: built when every pair within cutoff + contact_skin is in the outer list (the
// outer list must have moved at most (skin - contact_skin)/2 since its build), it holds every
// pair within the cutoff while no particle moved more than contact_skin/2 since.
// Sums over it are in the same order as over the outer list (i, then ascending j), and pairs
// beyond the cutoff add nothing, so forces do not depend on when either list was built.
#include <cstdint>
#include <vector>

#include "granmd/core/particle_state.hpp"
#include "granmd/neighbor/neighbor_list.hpp"

namespace granmd {

struct ContactList {
  static constexpr std::size_t kBlock = 2048;  // particles per block
  double range = 0.0;                          // cutoff + contact_skin
  double contact_skin = 0.0;
  std::vector<std::vector<std::int32_t>> i, j;  // per block: pairs (i, j)
  // Per block: the lowest and highest particle index the block's force reads (its own
  // particles and its partners): what must have drifted before the block's forces can be
  // computed in the interleaved step (run/interleave_schedule.hpp).
  std::vector<std::int32_t> j_min, j_max;
  double moved_bound = 0.0;
  std::int64_t builds = 0;

  std::size_t blocks() const { return i.size(); }
  bool valid() const { return moved_bound <= 0.5 * contact_skin; }
};

// The whole list, in parallel: prepare_contact_blocks, build_contact_block for every block,
// mark_contacts_built.
void build_contact_list(const ParticleState& s, const NeighborList& outer, ContactList& inner);

// The same in parts, for a caller that builds blocks at its own times (the interleaved
// rebuild step, run/interleaved_step.hpp): sizes the per-block arrays for n particles ...
void prepare_contact_blocks(std::size_t n, ContactList& inner);
// ... builds block b (its pairs, j_min, j_max) from the outer list at the current positions
// of the block's particles and of their outer-list partners; blocks are independent ...
void build_contact_block(std::size_t b, const ParticleState& s, const NeighborList& outer,
                         ContactList& inner);
// ... and, once every block is built, records the build.
void mark_contacts_built(ContactList& inner);

// Per contact block, the lowest and highest particle index that a contact-block build reads
// (the block's own particles and their outer-list partners).
void outer_block_ranges(const NeighborList& outer, std::size_t n, std::vector<std::int32_t>& j_min,
                        std::vector<std::int32_t>& j_max);

}  // namespace granmd
