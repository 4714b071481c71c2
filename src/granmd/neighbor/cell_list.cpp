#include "granmd/neighbor/cell_list.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "granmd/core/error.hpp"
#include "granmd/core/reduce.hpp"

namespace granmd {

int CellList::cells_per_side_for(double box_length, double min_side, std::size_t n, int dimension) {
  const double by_side = std::floor(box_length / min_side);
  const double cap = std::max(kMaxCellsPerParticle * static_cast<double>(n), kMinCellCap);
  // The largest side whose side^d cells fit under the cap (pow rounding corrected both ways).
  double by_count = std::floor(std::pow(cap, 1.0 / dimension));
  while (std::pow(by_count + 1.0, dimension) <= cap) by_count += 1.0;
  while (by_count > 1.0 && std::pow(by_count, dimension) > cap) by_count -= 1.0;
  // Below 2^31 (start_ is int32): the cap is far smaller for any N that fits in memory.
  return static_cast<int>(std::min({by_side, by_count, 2147483647.0}));
}

void CellList::build(std::span<const double> x, std::span<const double> y,
                     std::span<const double> z, const Box& box, double min_side) {
  n_side_ = cells_per_side_for(box.length, min_side, x.size(), z.empty() ? 2 : 3);
  if (n_side_ < 3) {
    throw InputError("box side " + std::to_string(box.length) +
                     " is smaller than 3 neighbour cells of side " + std::to_string(min_side));
  }
  side_ = box.length / n_side_;
  inv_side_ = 1.0 / side_;
  const std::size_t n = x.size();
  const bool three = !z.empty();
  const std::size_t n_cells =
      static_cast<std::size_t>(n_side_) * n_side_ * (three ? static_cast<std::size_t>(n_side_) : 1);
  cell_.resize(n);
  order_.resize(n);
  const int threads = n > kParallelMin ? std::max(1, omp_get_max_threads()) : 1;
  if (threads == 1) {
    build_serial(x, y, z, n_cells);
  } else {
    build_parallel(x, y, z, n_cells, threads);
  }
}

// The reference: one pass to count, a prefix sum, one pass to scatter. Within a cell the
// particles keep their index order (a stable sort).
void CellList::build_serial(std::span<const double> x, std::span<const double> y,
                            std::span<const double> z, std::size_t n_cells) {
  start_.assign(n_cells + 1, 0);
  const std::size_t n = x.size();
  const bool three = !z.empty();
  for (std::size_t i = 0; i < n; ++i) {
    cell_[i] = three ? cell_of(x[i], y[i], z[i]) : cell_of(x[i], y[i]);
    ++start_[cell_[i] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) start_[c + 1] += start_[c];
  std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill[cell_[i]]++] = static_cast<std::int32_t>(i);
}

// The same stable order from T threads (the serial build is a serial part of every rebuild
// that Amdahl's law charges at every thread count: ~1 % of the paper's instructions, a cap near
// 60 on the speed-up at 128 threads). In two stable passes, each in parallel: by row of cells
// (c / n_side; in 3D a row is a (cz, cy) pair), then by column within each row. Pass 1: thread u
// owns particles [n u/T, n (u+1)/T), counts them per row, and scatters them into `scratch_` at
// offsets from a prefix sum over (row, thread): each row holds its particles in index order.
// Pass 2: each row, on one thread, is counting-sorted by column, which keeps that order. So
// every cell lists its particles in index order, as the serial build does. Memory: one n-array
// and T x rows counters (a histogram per thread and cell would be T x cells, more than the
// particles: there is less than one disk per cell).
void CellList::build_parallel(std::span<const double> x, std::span<const double> y,
                              std::span<const double> z, std::size_t n_cells, int threads) {
  const std::size_t n = x.size();
  const bool three = !z.empty();
  const auto T = static_cast<std::size_t>(threads);
  const auto side = static_cast<std::size_t>(n_side_);
  const std::size_t rows = n_cells / side;
  counts_.assign(T * rows, 0);  // counts_[u * rows + r]; then the scatter offsets, in place
  scratch_.resize(n);
  start_.assign(n_cells + 1, 0);
  std::vector<std::int32_t> row_start(rows + 1, 0);
#pragma omp parallel num_threads(threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    // With fewer threads than asked, thread 0 does every share in order (same result); the
    // others get the empty range [T, T).
    const std::size_t first_share = nt == T ? t : (t == 0 ? 0 : T);
    const std::size_t last_share = nt == T ? t + 1 : T;
    for (std::size_t u = first_share; u < last_share; ++u) {
      std::int32_t* count = counts_.data() + u * rows;
      for (std::size_t i = n * u / T; i < n * (u + 1) / T; ++i) {
        const int c = three ? cell_of(x[i], y[i], z[i]) : cell_of(x[i], y[i]);
        cell_[i] = c;
        ++count[static_cast<std::size_t>(c) / side];
      }
    }
#pragma omp barrier
#pragma omp single
    {
      std::int32_t at = 0;
      for (std::size_t r = 0; r < rows; ++r) {
        row_start[r] = at;
        for (std::size_t u = 0; u < T; ++u) {
          const std::int32_t k = counts_[u * rows + r];
          counts_[u * rows + r] = at;
          at += k;
        }
      }
      row_start[rows] = at;
    }  // (single ends in a barrier)
    for (std::size_t u = first_share; u < last_share; ++u) {
      std::int32_t* fill = counts_.data() + u * rows;
      for (std::size_t i = n * u / T; i < n * (u + 1) / T; ++i)
        scratch_[fill[static_cast<std::size_t>(cell_[i]) / side]++] = static_cast<std::int32_t>(i);
    }
#pragma omp barrier
    std::vector<std::int32_t> col(side + 1);
#pragma omp for schedule(static)
    for (std::size_t r = 0; r < rows; ++r) {
      std::fill(col.begin(), col.end(), 0);
      const std::int32_t b = row_start[r], e = row_start[r + 1];
      for (std::int32_t k = b; k < e; ++k)
        ++col[static_cast<std::size_t>(cell_[scratch_[k]]) % side + 1];
      for (std::size_t c = 0; c < side; ++c) {
        start_[r * side + c] = b + col[c];
        col[c + 1] += col[c];
      }
      for (std::int32_t k = b; k < e; ++k) {
        const std::int32_t i = scratch_[k];
        order_[b + col[static_cast<std::size_t>(cell_[i]) % side]++] = i;
      }
    }
  }
  start_[n_cells] = static_cast<std::int32_t>(n);
}

int CellList::cell_of(double x, double y) const {
  // Positions are wrapped into [0, L); min() guards x * inv_side rounding up to n_side.
  const int cx = std::min(static_cast<int>(x * inv_side_), n_side_ - 1);
  const int cy = std::min(static_cast<int>(y * inv_side_), n_side_ - 1);
  return cy * n_side_ + cx;
}

int CellList::cell_of(double x, double y, double z) const {
  const int cz = std::min(static_cast<int>(z * inv_side_), n_side_ - 1);
  return cz * n_side_ * n_side_ + cell_of(x, y);
}

}  // namespace granmd
