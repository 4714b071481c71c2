#include <cmath>

#include <gtest/gtest.h>

#include "granmd/analysis/clusters.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;

void expect_same_partition(const ClusterResult& fast, const ClusterResult& ref) {
  EXPECT_EQ(fast.clusters, ref.clusters);
  EXPECT_EQ(fast.largest, ref.largest);
  EXPECT_EQ(fast.size_count, ref.size_count);
  EXPECT_EQ(fast.labels, ref.labels);  // canonical labels: equal partitions
  EXPECT_DOUBLE_EQ(fast.mean_size, ref.mean_size);
  EXPECT_DOUBLE_EQ(fast.weight_mean_size, ref.weight_mean_size);
}

TEST(Clusters, CellListMatchesBruteForce) {
  struct Case {
    std::size_t n;
    double L;
    double cut;
  };
  for (const Case c : {Case{3000, 100.0, 1.1}, Case{3000, 60.0, 1.1}, Case{2000, 40.0, 1.1},
                       Case{10, 4.0, 1.1}, Case{7, 3.0, 1.1}, Case{3000, 100.0, 2.5}}) {
    const auto g = testing::random_gas(c.n, c.L, 1000 + c.n);
    const ClusterParams p{c.cut, true};
    const ClusterResult fast = find_clusters(g.x, g.y, c.L, p);
    const ClusterResult ref = find_clusters_brute_force(g.x, g.y, c.L, p);
    expect_same_partition(fast, ref);
    std::size_t total = 0;
    for (std::size_t s = 0; s < fast.size_count.size(); ++s) total += s * fast.size_count[s];
    EXPECT_EQ(total, c.n);
    EXPECT_DOUBLE_EQ(fast.mean_size, static_cast<double>(c.n) / fast.clusters);
    if (c.n >= 1000) { EXPECT_GT(fast.clusters, 1u); }
  }
}

TEST(Clusters, PeriodicChainAndOrderIndependence) {
  const double L = 20.0;
  // a chain across the x seam, a pair across the corner, one singleton
  const std::vector<double> x = {19.6, 0.3, 1.2, 19.9, 0.4, 10.0};
  const std::vector<double> y = {5.0, 5.0, 5.0, 19.9, 0.3, 10.0};
  const ClusterResult r = find_clusters(x, y, L, {1.1, true});
  EXPECT_EQ(r.clusters, 3u);
  EXPECT_EQ(r.largest, 3u);
  EXPECT_EQ(r.labels, (std::vector<std::int32_t>{0, 0, 0, 1, 1, 2}));
  EXPECT_EQ(r.size_count, (std::vector<std::size_t>{0, 1, 1, 1}));
  EXPECT_DOUBLE_EQ(r.weight_mean_size, (9.0 + 4.0 + 1.0) / 6.0);
  // reversed order: same sizes
  const std::vector<double> rx(x.rbegin(), x.rend()), ry(y.rbegin(), y.rend());
  const ClusterResult rr = find_clusters(rx, ry, L);
  EXPECT_EQ(rr.size_count, r.size_count);
  // strict "<": two particles exactly cut apart are not friends
  const std::vector<double> px = {1.0, 2.0}, py = {1.0, 1.0};
  EXPECT_EQ(find_clusters(px, py, L, {1.0}).clusters, 2u);
  EXPECT_EQ(find_clusters(px, py, L, {1.0000001}).clusters, 1u);
}

TEST(Clusters, EmptyConfiguration) {
  const std::vector<double> e;
  const ClusterResult r = find_clusters(e, e, 10.0);
  EXPECT_EQ(r.particles, 0u);
  EXPECT_EQ(r.clusters, 0u);
}

TEST(Clusters, RejectsBadInput) {
  const std::vector<double> x = {1.0, 2.0}, y = {1.0}, out = {1.0, 10.0};
  expect_input_error([&] { find_clusters(x, y, 10.0); }, {"y has 1"});
  expect_input_error([&] { find_clusters(x, out, 10.0); }, {"y[1] = 10", "[0, L)"});
  expect_input_error([&] { find_clusters(x, x, 10.0, {5.0}); }, {"cut = 5", "L/2"});
  expect_input_error([&] { find_clusters(x, x, 10.0, {0.0}); }, {"cut = 0"});
  expect_input_error([&] { find_clusters(x, x, -1.0); }, {"box_length"});
}

}  // namespace
}  // namespace granmd::analysis
