#include "granmd/neighbor/verlet_builder.hpp"

#include <algorithm>
#include <vector>

#include "granmd/core/reduce.hpp"

namespace granmd {
namespace {

// Candidate filter shared by both builders: j is a neighbour of i if within the list range.
inline bool within(const ParticleState& s, std::size_t i, std::size_t j, double range2) {
  const double dx = s.box.minimum_image(s.x[j] - s.x[i]);
  const double dy = s.box.minimum_image(s.y[j] - s.y[i]);
  const double dz = s.dimension == 3 ? s.box.minimum_image(s.z[j] - s.z[i]) : 0.0;
  return dx * dx + dy * dy + dz * dz < range2;
}

// Keeps the neighbours of one particle in ascending order (lists are short: insertion sort).
inline void sort_small(std::int32_t* a, std::int64_t n) {
  for (std::int64_t k = 1; k < n; ++k) {
    const std::int32_t v = a[k];
    std::int64_t m = k - 1;
    while (m >= 0 && a[m] > v) {
      a[m + 1] = a[m];
      --m;
    }
    a[m + 1] = v;
  }
}

// visit(i, buf) appends every neighbour j of i to buf (in any order). One pass: each block of
// particles fills a buffer of its own (reused between builds), then the buffers are
// concatenated in block order after a prefix sum of the counts.
template <class Visit>
void fill_list(const ParticleState& s, NeighborList& list, Visit visit) {
  constexpr std::size_t kBlock = 2048;
  const std::size_t n = s.size();
  const std::size_t n_blocks = (n + kBlock - 1) / kBlock;
  list.offset.assign(n + 1, 0);
  list.scratch.resize(n_blocks);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    std::vector<std::int32_t>& buf = list.scratch[b];
    buf.clear();
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) {
      const std::size_t first = buf.size();
      visit(i, buf);
      sort_small(buf.data() + first, static_cast<std::int64_t>(buf.size() - first));
      list.offset[i + 1] = static_cast<std::int64_t>(buf.size() - first);
    }
  }
  for (std::size_t i = 0; i < n; ++i) list.offset[i + 1] += list.offset[i];
  list.neighbors.resize(static_cast<std::size_t>(list.offset[n]));
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    std::copy(list.scratch[b].begin(), list.scratch[b].end(),
              list.neighbors.begin() + list.offset[b * kBlock]);
  }
  list.moved_bound = 0.0;
  ++list.builds;
}

// The cell-list builder for dimension D: the candidates of a particle are the particles of the
// runs of its stencil (CellList::stencil, stencil3), each shifted next to it.
template <int D>
void build_from_cells(const ParticleState& s, CellList& cells, NeighborList& list) {
  const double range = list.list_range();
  const double range2 = range * range;
  if constexpr (D == 3)
    cells.build(s.x, s.y, s.z, s.box, range);
  else
    cells.build(s.x, s.y, s.box, range);
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  [[maybe_unused]] const double* __restrict z = s.z.data();
  const std::int32_t* order = cells.order().data();
  fill_list(s, list, [&](std::size_t i, std::vector<std::int32_t>& buf) {
    const double xi = x[i], yi = y[i];
    [[maybe_unused]] double zi = 0.0;
    CellList::Run runs[6];
    [[maybe_unused]] CellList::Run3 runs3[18];
    int n_runs = 0;
    if constexpr (D == 3) {
      zi = z[i];
      n_runs = cells.stencil3(cells.cell_of(xi, yi, zi), s.box.length, runs3);
    } else {
      n_runs = cells.stencil(cells.cell_of(xi, yi), s.box.length, runs);
    }
    auto run = [&](int r) -> const CellList::Run& {
      if constexpr (D == 3)
        return runs3[r].run;
      else
        return runs[r];
    };
    // Room for every candidate; each is written and kept only if within range (and not i):
    // a select, not a branch (about 1 candidate in 5 is kept, too irregular to predict).
    std::size_t candidates = 0;
    for (int r = 0; r < n_runs; ++r)
      candidates += static_cast<std::size_t>(run(r).end - run(r).begin);
    const std::size_t first = buf.size();
    buf.resize(first + candidates);
    std::int32_t* __restrict out = buf.data() + first;
    std::size_t kept = 0;
    for (int r = 0; r < n_runs; ++r) {
      const double ox = run(r).shift_x - xi, oy = run(r).shift_y - yi;
      [[maybe_unused]] double oz = 0.0;
      if constexpr (D == 3) oz = runs3[r].shift_z - zi;
      for (std::int32_t k = run(r).begin; k < run(r).end; ++k) {
        const std::int32_t j = order[k];
        const double dx = x[j] + ox, dy = y[j] + oy;
        double d2 = dx * dx + dy * dy;
        if constexpr (D == 3) {
          const double dz = z[j] + oz;
          d2 += dz * dz;
        }
        out[kept] = j;
        kept += ((d2 < range2) & (static_cast<std::size_t>(j) != i)) ? 1 : 0;
      }
    }
    buf.resize(first + kept);
  });
}

}  // namespace

void build_verlet_list(const ParticleState& s, CellList& cells, NeighborList& list) {
  if (s.dimension == 3)
    build_from_cells<3>(s, cells, list);
  else
    build_from_cells<2>(s, cells, list);
}

void build_all_pairs_list(const ParticleState& s, NeighborList& list) {
  const double range = list.list_range();
  const double range2 = range * range;
  const std::size_t n = s.size();
  fill_list(s, list, [&](std::size_t i, std::vector<std::int32_t>& buf) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i && within(s, i, j, range2)) buf.push_back(static_cast<std::int32_t>(j));
    }
  });
}

}  // namespace granmd
