#pragma once
// A full neighbour list (every pair stored twice, once for each particle) with a fixed stride:
// the neighbours of particle i are neighbors[i * stride + k], k < count[i], in ascending j.
//
// Why full and sorted: forces are accumulated per particle i, each by one thread, summing its
// neighbours in ascending j. The result is then independent of the thread count and of when
// the list was (re)built, because every list holds all pairs within the cutoff and pairs
// beyond it contribute nothing: a seed fixes a run bit for bit, and a restart continues it.
#include <cstdint>
#include <vector>

namespace granmd {

struct NeighborList {
  double cutoff = 0.0;  // interaction cutoff (R2)
  double skin = 0.0;    // extra range; the list stays valid while no particle moved > skin/2
  int stride = 0;       // capacity per particle
  std::vector<std::int32_t> count;
  std::vector<std::int32_t> neighbors;
  std::vector<double> x_ref, y_ref;  // positions at the last build (for the displacement check)
  std::int64_t build_step = 0;
  std::int64_t builds = 0;

  double list_range() const { return cutoff + skin; }
  std::size_t size() const { return count.size(); }
  const std::int32_t* of(std::size_t i) const { return neighbors.data() + i * stride; }
};

}  // namespace granmd
