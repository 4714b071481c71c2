#pragma once
// Friends-of-friends clusters of particles (the density clusters of the paper, counted
// particle by particle): i and j are friends if their minimum-image distance is < cut (default
// R2 = 1.1, the range of the shell potential: friends are particles in contact); a cluster is a
// connected component of the friendship graph. Periodic box [0, L)^D, D = 2 (disks, the paper's)
// or 3 (spheres); the distance is |r_i - r_j| with each of the D components taken by minimum
// image (lengths in R1).
// Fast path: cell list of nc^D cells of side L/nc >= cut, so every friend of a particle lies in
// its own cell or one of the 3^D - 1 around it (9 cells in 2D, 27 in 3D); each pair of cells is
// visited once from the half stencil ((3^D - 1)/2 = 4 or 13 neighbours). nc = floor(L/cut),
// lowered until nc^D <= 8N + 1024 so that the cells cost O(N) memory for a dilute 3D gas (larger
// cells stay complete, they only hold more candidates); union-find with union by size and path
// halving: O(N + nc^D). If nc < 3 (neighbour cells would repeat around the torus) it falls back
// to all pairs. The partition is independent of the particle order and of nc.
//   size_count[s]    = number of clusters with s particles (s = 1..largest; [0] = 0)
//   mean_size        = N / clusters                       (number average)
//   weight_mean_size = sum_s s^2 size_count[s] / N        (size of the cluster of a random
//   particle)
#include <array>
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

// The positions pos (x, y[, z]) in a periodic box of side L, linked at distances below p.cut.
// Throws InputError: mismatched lengths, positions outside [0, L), L or cut not finite and > 0,
// cut >= L/2, more than 2^31 - 1 particles (arrays named x, y, z).
template <int D>
ClusterResult find_clusters(const std::array<std::span<const double>, D>& pos, double L,
                            ClusterParams p = {});
ClusterResult find_clusters(std::span<const double> x, std::span<const double> y, double L,
                            ClusterParams p = {});

// O(N^2) reference: every pair, same predicate; for tests.
template <int D>
ClusterResult find_clusters_brute_force(const std::array<std::span<const double>, D>& pos, double L,
                                        ClusterParams p = {});
ClusterResult find_clusters_brute_force(std::span<const double> x, std::span<const double> y,
                                        double L, ClusterParams p = {});

extern template ClusterResult find_clusters<2>(const std::array<std::span<const double>, 2>&,
                                               double, ClusterParams);
extern template ClusterResult find_clusters<3>(const std::array<std::span<const double>, 3>&,
                                               double, ClusterParams);
extern template ClusterResult find_clusters_brute_force<2>(
    const std::array<std::span<const double>, 2>&, double, ClusterParams);
extern template ClusterResult find_clusters_brute_force<3>(
    const std::array<std::span<const double>, 3>&, double, ClusterParams);

}  // namespace granmd::analysis
