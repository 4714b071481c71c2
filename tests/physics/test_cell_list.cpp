// The cell list's counting sort on several threads gives the serial build's order exactly: the
// particles of each cell in index order (a stable sort by cell), checked against std::stable_sort.
// The neighbour lists and the sort that follow it depend on that order, and so do the bits.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "granmd/core/box.hpp"
#include "granmd/neighbor/cell_list.hpp"

namespace granmd {
namespace {

struct Points {
  std::vector<double> x, y, z;
};

// n points in [0, L)^D; `clustered`: most of them in a few cells, many cells and rows empty.
Points points(std::size_t n, double length, bool three, bool clustered, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, length);
  std::normal_distribution<double> blob(0.0, 1.5);
  Points p;
  for (std::size_t i = 0; i < n; ++i) {
    auto coord = [&](double centre) {
      if (!clustered || i % 10 == 0) return u(rng);
      double v = std::fmod(centre + blob(rng) + length, length);
      return v < 0 ? v + length : (v >= length ? 0.0 : v);
    };
    p.x.push_back(coord(0.3 * length));
    p.y.push_back(coord(0.7 * length));
    if (three) p.z.push_back(coord(0.5 * length));
  }
  return p;
}

CellList built(const Points& p, const Box& box, double side, int threads) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  CellList cells;
  cells.build(p.x, p.y, p.z, box, side);
  omp_set_num_threads(before);
  return cells;
}

void expect_stable_sort_by_cell(const Points& p, const CellList& cells) {
  const bool three = !p.z.empty();
  std::vector<std::int32_t> ref(p.x.size());
  std::iota(ref.begin(), ref.end(), 0);
  auto cell = [&](std::int32_t i) {
    return three ? cells.cell_of(p.x[i], p.y[i], p.z[i]) : cells.cell_of(p.x[i], p.y[i]);
  };
  std::stable_sort(ref.begin(), ref.end(),
                   [&](std::int32_t a, std::int32_t b) { return cell(a) < cell(b); });
  ASSERT_EQ(cells.order(), ref);
  const std::vector<std::int32_t>& start = cells.starts();
  for (std::size_t c = 0; c + 1 < start.size(); ++c)
    for (std::int32_t k = start[c]; k < start[c + 1]; ++k)
      ASSERT_EQ(cell(cells.order()[k]), static_cast<int>(c));
  ASSERT_EQ(start.back(), static_cast<std::int32_t>(p.x.size()));
}

TEST(CellList, ParallelBuildIsTheSerialStableOrder) {
  for (const bool three : {false, true}) {
    for (const bool clustered : {false, true}) {
      const double length = three ? 40.0 : 300.0;
      const Box box(length);
      const Points p =
          points(three ? 20000 : 30000, length, three, clustered, three * 2 + clustered);
      const CellList one = built(p, box, 1.4, 1);
      expect_stable_sort_by_cell(p, one);
      for (const int threads : {2, 3, 5, 8}) {
        const CellList many = built(p, box, 1.4, threads);
        EXPECT_EQ(many.order(), one.order()) << "threads " << threads << " 3D " << three;
        EXPECT_EQ(many.starts(), one.starts()) << "threads " << threads << " 3D " << three;
      }
    }
  }
}

}  // namespace
}  // namespace granmd
