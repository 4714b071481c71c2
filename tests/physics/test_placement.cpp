// Random placement (init/initial_state.cpp) keeps O(N) memory at any density, and places every
// disk exactly where an exhaustive search would: the cell grid only speeds up the search for a
// clash, it never changes a decision, so the random sequence and the positions are the same.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "granmd/core/error.hpp"
#include "granmd/init/initial_state.hpp"

namespace granmd {
namespace {

// The slow reference: the same trial positions, each tested against every disk placed so far.
ParticleState place_all_pairs(std::int64_t n, double box_length, double min_distance,
                              std::uint64_t seed) {
  ParticleState s;
  s.box = Box(box_length);
  s.resize(static_cast<std::size_t>(n));
  Rng rng(seed);
  const double min2 = min_distance * min_distance;
  for (std::int64_t i = 0; i < n; ++i) {
    for (;;) {
      const double x = box_length * rng.uniform();
      const double y = box_length * rng.uniform();
      bool clash = false;
      for (std::int64_t j = 0; j < i && !clash; ++j) {
        const double dx = s.box.minimum_image(x - s.x[j]);
        const double dy = s.box.minimum_image(y - s.y[j]);
        clash = dx * dx + dy * dy < min2;
      }
      if (clash) continue;
      s.x[i] = x;
      s.y[i] = y;
      break;
    }
  }
  return s;
}

struct PlacementCase {
  std::int64_t n;
  double density;
  std::uint64_t seed;
};

class Placement : public ::testing::TestWithParam<PlacementCase> {};

TEST_P(Placement, EqualsTheAllPairsReferenceBitForBit) {
  const PlacementCase& p = GetParam();
  const double L = std::sqrt(static_cast<double>(p.n) / p.density);
  const ParticleState fast = random_initial_state(p.n, L, 1.1, 1.0, p.seed);
  const ParticleState slow = place_all_pairs(p.n, L, 1.1, p.seed);
  ASSERT_EQ(fast.size(), slow.size());
  for (std::size_t i = 0; i < fast.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(fast.x[i]), std::bit_cast<std::uint64_t>(slow.x[i]))
        << "disk " << i;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(fast.y[i]), std::bit_cast<std::uint64_t>(slow.y[i]))
        << "disk " << i;
  }
}

// Dense (area fraction 0.43 at r2, near the validated limit 0.45), the paper's 0.3, dilute
// (1e-5: the grid was 1e10 cells of side r2 before), and a grid narrower than 3 cells.
INSTANTIATE_TEST_SUITE_P(Densities, Placement,
                         ::testing::Values(PlacementCase{400, 0.45, 2}, PlacementCase{2000, 0.3, 7},
                                           PlacementCase{1000, 1e-5, 3}, PlacementCase{3, 0.01, 5},
                                           PlacementCase{5, 0.3, 9}));

TEST(PlacementGrid, HasOrderNCellsAtLeastMinDistanceWide) {
  for (const double density : {1e-5, 1e-2, 0.1, 0.3, 0.47}) {
    for (const std::size_t n : {2u, 10u, 1000u, 1000000u}) {
      const double L = std::sqrt(static_cast<double>(n) / density);
      const PlacementGrid g = placement_grid(L, 1.1, n);
      SCOPED_TRACE(testing::Message() << "density " << density << ", n " << n);
      EXPECT_GE(g.side, 1);
      // Every disk closer than min_distance is in the 3 x 3 block of cells around a trial.
      EXPECT_GE(g.cell, 1.1);
      EXPECT_NEAR(g.cell * static_cast<double>(g.side), L, 1e-9 * L);
      // O(N) cells: ~2 N at most (1e10 at density 1e-5 with cells of side r2).
      EXPECT_LE(static_cast<double>(g.side) * static_cast<double>(g.side),
                2.0 * static_cast<double>(n) + 3.0 * std::sqrt(2.0 * n) + 1.0);
    }
  }
  // Dense enough, the cells are the old ones, min_distance wide (rounded to fit L).
  const PlacementGrid dense = placement_grid(100.0, 1.1, 100000);
  EXPECT_EQ(dense.side, 90);
}

TEST(PlacementGrid, TooDenseIsRefusedNamingTheKey) {
  // 50 disks of diameter 1.1 in a 5 x 5 box: area fraction 1.9, impossible.
  try {
    (void)random_initial_state(50, 5.0, 1.1, 1.0, 1);
    FAIL() << "placed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("system.number_density"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace granmd
