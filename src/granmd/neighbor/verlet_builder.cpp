#include "granmd/neighbor/verlet_builder.hpp"

#include <algorithm>

#include "granmd/core/reduce.hpp"

namespace granmd {
namespace {

// Candidate filter shared by both builders: j is a neighbour of i if within the list range.
inline bool within(const ParticleState& s, std::size_t i, std::size_t j, double range2) {
  const double dx = s.box.minimum_image(s.x[j] - s.x[i]);
  const double dy = s.box.minimum_image(s.y[j] - s.y[i]);
  return dx * dx + dy * dy < range2;
}

// Keeps the neighbours of one particle in ascending order (lists are short: insertion sort).
inline void sort_small(std::int32_t* a, std::int64_t n) {
  for (std::int64_t k = 1; k < n; ++k) {
    const std::int32_t v = a[k];
    std::int64_t m = k - 1;
    while (m >= 0 && a[m] > v) { a[m + 1] = a[m]; --m; }
    a[m + 1] = v;
  }
}

// visit(i, emit) calls emit(j) for every neighbour j of i. Run twice: to count, then to fill.
template <class Visit>
void fill_list(const ParticleState& s, NeighborList& list, Visit visit) {
  const std::size_t n = s.size();
  list.offset.assign(n + 1, 0);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t c = 0;
    visit(i, [&](std::int32_t) { ++c; });
    list.offset[i + 1] = c;
  }
  for (std::size_t i = 0; i < n; ++i) list.offset[i + 1] += list.offset[i];
  list.neighbors.resize(static_cast<std::size_t>(list.offset[n]));
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t* out = list.neighbors.data() + list.offset[i];
    std::int64_t c = 0;
    visit(i, [&](std::int32_t j) { out[c++] = j; });
    sort_small(out, c);
  }
  list.build_step = s.step;
  list.moved_bound = 0.0;
  ++list.builds;
}

}  // namespace

void build_verlet_list(const ParticleState& s, CellList& cells, NeighborList& list) {
  const double range = list.list_range();
  const double range2 = range * range;
  cells.build(s.x, s.y, s.box, range);
  const int side = cells.cells_per_side();
  fill_list(s, list, [&](std::size_t i, auto&& emit) {
    const int cell = cells.cell_of(s.x[i], s.y[i]);
    const int cx = cell % side;
    const int cy = cell / side;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        for (const std::int32_t j : cells.particles_in(cx + dx, cy + dy)) {
          if (static_cast<std::size_t>(j) != i && within(s, i, j, range2)) emit(j);
        }
      }
    }
  });
}

void build_all_pairs_list(const ParticleState& s, NeighborList& list) {
  const double range = list.list_range();
  const double range2 = range * range;
  const std::size_t n = s.size();
  fill_list(s, list, [&](std::size_t i, auto&& emit) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i && within(s, i, j, range2)) emit(static_cast<std::int32_t>(j));
    }
  });
}

}  // namespace granmd
