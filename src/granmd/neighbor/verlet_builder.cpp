#include "granmd/neighbor/verlet_builder.hpp"

#include <algorithm>
#include <limits>

#include "granmd/core/reduce.hpp"

namespace granmd {
namespace {

// Candidate filter shared by both builders: j is a neighbour of i if within the list range.
inline bool within(const ParticleState& s, std::size_t i, std::size_t j, double range2) {
  const double dx = s.box.minimum_image(s.x[j] - s.x[i]);
  const double dy = s.box.minimum_image(s.y[j] - s.y[i]);
  return dx * dx + dy * dy < range2;
}

void remember_reference(const ParticleState& s, NeighborList& list) {
  list.x_ref = s.x;
  list.y_ref = s.y;
  list.build_step = s.step;
  ++list.builds;
}

// Runs fill(i, out) -> number of neighbours written (possibly more than the stride, then only
// counted); grows the stride and refills until everything fits.
template <class Fill>
void fill_list(std::size_t n, NeighborList& list, Fill fill) {
  if (list.stride <= 0) list.stride = 8;
  list.count.assign(n, 0);
  for (;;) {
    list.neighbors.resize(n * static_cast<std::size_t>(list.stride));
    int needed = 0;
#pragma omp parallel for schedule(static) reduction(max : needed) if (n > kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      const int c = fill(i, list.neighbors.data() + i * list.stride, list.stride);
      list.count[i] = c;
      needed = std::max(needed, c);
    }
    if (needed <= list.stride) return;
    list.stride = needed + needed / 2 + 1;
  }
}

// Keeps the neighbours of one particle in ascending order (lists are short: insertion sort).
inline void sort_small(std::int32_t* a, int n) {
  for (int k = 1; k < n; ++k) {
    const std::int32_t v = a[k];
    int m = k - 1;
    while (m >= 0 && a[m] > v) { a[m + 1] = a[m]; --m; }
    a[m + 1] = v;
  }
}

}  // namespace

void build_verlet_list(const ParticleState& s, CellList& cells, NeighborList& list) {
  const double range = list.list_range();
  const double range2 = range * range;
  cells.build(s.x, s.y, s.box, range);
  fill_list(s.size(), list, [&](std::size_t i, std::int32_t* out, int cap) {
    int c = 0;
    const int cell = cells.cell_of(s.x[i], s.y[i]);
    const int cx = cell % cells.cells_per_side();
    const int cy = cell / cells.cells_per_side();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        for (const std::int32_t j : cells.particles_in(cx + dx, cy + dy)) {
          if (static_cast<std::size_t>(j) == i || !within(s, i, j, range2)) continue;
          if (c < cap) out[c] = j;
          ++c;
        }
      }
    }
    if (c <= cap) sort_small(out, c);
    return c;
  });
  remember_reference(s, list);
}

void build_all_pairs_list(const ParticleState& s, NeighborList& list) {
  const double range = list.list_range();
  const double range2 = range * range;
  const std::size_t n = s.size();
  fill_list(n, list, [&](std::size_t i, std::int32_t* out, int cap) {
    int c = 0;
    for (std::size_t j = 0; j < n; ++j) {  // ascending j by construction
      if (j == i || !within(s, i, j, range2)) continue;
      if (c < cap) out[c] = static_cast<std::int32_t>(j);
      ++c;
    }
    return c;
  });
  remember_reference(s, list);
}

double max_displacement2(const ParticleState& s, const NeighborList& list) {
  const std::size_t n = s.size();
  double worst = 0.0;
  bool broken = false;
#pragma omp parallel for schedule(static) reduction(max : worst) reduction(|| : broken) if (n > kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = s.box.minimum_image(s.x[i] - list.x_ref[i]);
    const double dy = s.box.minimum_image(s.y[i] - list.y_ref[i]);
    const double d2 = dx * dx + dy * dy;
    if (!(d2 == d2)) broken = true;  // NaN position: report it as an infinite displacement
    worst = std::max(worst, d2);
  }
  return broken ? std::numeric_limits<double>::quiet_NaN() : worst;
}

}  // namespace granmd
