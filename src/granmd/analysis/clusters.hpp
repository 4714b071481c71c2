#pragma once
// Friends-of-friends clusters of particles (the density clusters of the paper, counted
// particle by particle): i and j are friends if their minimum-image distance is < cut (default
// R2 = 1.1, the range of the shell potential: friends are particles in contact); a cluster is a
// connected component of the friendship graph. Periodic box [0, L)^2.
// Fast path: cell list with cells of side >= cut (nc = floor(L/cut) per side, each pair tested
// once from the half stencil), union-find with union by size and path halving: O(N + nc^2).
// If nc < 3 it falls back to all pairs. The partition is independent of the particle order.
//   size_count[s]    = number of clusters with s particles (s = 1..largest; [0] = 0)
//   mean_size        = N / clusters                       (number average)
//   weight_mean_size = sum_s s^2 size_count[s] / N        (size of the cluster of a random particle)
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace granmd::analysis {

inline constexpr double kContactDistance = 1.1;  // R2

struct ClusterParams {
  double cut = kContactDistance;  // friends if distance < cut; 0 < cut < L/2
  bool keep_labels = false;
};

struct ClusterResult {
  double cut = kContactDistance;
  std::size_t particles = 0;
  std::size_t clusters = 0;
  std::size_t largest = 0;
  double mean_size = std::numeric_limits<double>::quiet_NaN();
  double weight_mean_size = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::size_t> size_count;
  // keep_labels: cluster index per particle, clusters numbered 0, 1, ... in the order of their
  // lowest-index member (a canonical labelling: equal partitions give equal labels).
  std::vector<std::int32_t> labels;
};

// Throws InputError: mismatched lengths, positions outside [0, L), L or cut not finite and > 0,
// cut >= L/2, more than 2^31 - 1 particles.
ClusterResult find_clusters(std::span<const double> x, std::span<const double> y,
                            double box_length, ClusterParams params = {});

// O(N^2) reference: every pair, same predicate; for tests.
ClusterResult find_clusters_brute_force(std::span<const double> x, std::span<const double> y,
                                        double box_length, ClusterParams params = {});

}  // namespace granmd::analysis
