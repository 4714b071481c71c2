#pragma once
// A full neighbour list (every pair stored twice, once for each particle) in compressed rows:
// the neighbours of particle i are neighbors[offset[i] .. offset[i+1]), in ascending j.
//
// Why full and sorted: forces are accumulated per particle i, each by one thread, summing its
// neighbours in ascending j. The result is then independent of the thread count and of when
// the list was (re)built, because every list holds all pairs within the cutoff and pairs
// beyond it contribute nothing: a seed fixes a run bit for bit, and a restart continues it.
//
// Validity: the list holds all pairs within cutoff + skin at the build. It stays valid while
// no particle has moved more than skin/2 since; `moved_bound` is an upper bound on that
// displacement (the sum over steps of the largest speed times dt), so no reference positions
// need to be stored or compared.
#include <cstdint>
#include <vector>

namespace granmd {

struct NeighborList {
  double cutoff = 0.0;               // interaction cutoff (R2)
  double skin = 0.0;                 // extra range
  std::vector<std::int64_t> offset;  // size N + 1
  std::vector<std::int32_t> neighbors;
  double moved_bound = 0.0;  // bound on any particle's displacement since the build
  std::vector<std::vector<std::int32_t>> scratch;  // per-block build buffers, reused
  std::int64_t builds = 0;

  double list_range() const { return cutoff + skin; }
  std::size_t size() const { return offset.empty() ? 0 : offset.size() - 1; }
  int count(std::size_t i) const { return static_cast<int>(offset[i + 1] - offset[i]); }
  const std::int32_t* of(std::size_t i) const { return neighbors.data() + offset[i]; }
};

}  // namespace granmd
