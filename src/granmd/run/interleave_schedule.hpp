#pragma once
// Which block's forces can be computed when, in a step that interleaves the drift and the
// force pass (run/interleaved_step.hpp).
//
// Why: the drift streams every particle's x, v, F through the cache; the force pass then
// touches only the particles in contact, scattered through arrays that no longer fit in it
// (N >~ 3e5), so each contact pays memory latency. Computing a block's forces right after
// the drift has passed the block and all its partners finds their data still in cache.
//
// Rule: the forces of contact block B read positions and velocities of particles
// j_min[B] .. j_max[B] (its own and its partners'), which must already have drifted. Each
// thread drifts a contiguous range of blocks, in order. A block whose partners all lie in its
// thread's range is computed by that thread right after the drift of the block holding
// max(j_max[B], B's last particle); a block with partners in another thread's range (the
// periodic wrap of the first and last rows, the seams between threads) is deferred until
// every thread has drifted (one barrier). Forces depend only on the state, not on when they
// are computed, so the bits are those of the separate passes.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granmd/neighbor/contact_list.hpp"

namespace granmd {

struct InterleaveSchedule {
  struct Ready {
    std::int32_t after_drift;  // drift block after which ...
    std::int32_t force;        // ... this block's forces can be computed
  };
  int threads = 0;
  std::size_t particles = 0;
  std::int64_t builds = -1;                         // the build of the list it was made for
  std::vector<std::int32_t> first_block;            // per thread, + 1: drift blocks [first, next)
  std::vector<std::vector<Ready>> local;            // per thread, ascending after_drift
  std::vector<std::vector<std::int32_t>> deferred;  // per thread, after the barrier

  bool matches(std::int64_t list_builds, std::size_t n, int t) const {
    return threads == t && particles == n && builds == list_builds;
  }
};

// Builds the schedule for blocks that read particles j_min[B] .. j_max[B] (over n particles)
// for `threads` threads; `list_builds` identifies the list the ranges come from.
void build_interleave_schedule(const std::vector<std::int32_t>& j_min,
                               const std::vector<std::int32_t>& j_max, std::int64_t list_builds,
                               std::size_t n, int threads, InterleaveSchedule& schedule);

// The schedule of the force pass over `contacts`.
inline void build_interleave_schedule(const ContactList& contacts, std::size_t n, int threads,
                                      InterleaveSchedule& schedule) {
  build_interleave_schedule(contacts.j_min, contacts.j_max, contacts.builds, n, threads, schedule);
}

}  // namespace granmd
