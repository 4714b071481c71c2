#include "granmd/neighbor/cell_list.hpp"

#include <algorithm>
#include <cmath>

#include "granmd/core/error.hpp"

namespace granmd {

void CellList::build(std::span<const double> x, std::span<const double> y,
                     std::span<const double> z, const Box& box, double min_side) {
  n_side_ = static_cast<int>(std::floor(box.length / min_side));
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
  start_.assign(n_cells + 1, 0);
  cell_.resize(n);
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    cell_[i] = three ? cell_of(x[i], y[i], z[i]) : cell_of(x[i], y[i]);
    ++start_[cell_[i] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) start_[c + 1] += start_[c];
  std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill[cell_[i]]++] = static_cast<std::int32_t>(i);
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
