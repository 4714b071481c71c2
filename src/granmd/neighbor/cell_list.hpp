#pragma once
// Square cell grid over the periodic box, built by a counting sort: particles of cell c are
// order[start[c] .. start[c+1]). Cells are at least `min_side` wide, so all partners within
// min_side of a particle lie in its own or the 8 adjacent cells.
#include <cstdint>
#include <span>
#include <vector>

#include "granmd/core/box.hpp"

namespace granmd {

class CellList {
 public:
  void build(std::span<const double> x, std::span<const double> y, const Box& box,
             double min_side);

  int cells_per_side() const { return n_side_; }
  double cell_side() const { return side_; }
  int cell_of(double x, double y) const;
  std::span<const std::int32_t> particles_in(int cx, int cy) const;  // periodic indices
  const std::vector<std::int32_t>& order() const { return order_; }  // particles sorted by cell

 private:
  int n_side_ = 0;
  double side_ = 0.0, inv_side_ = 0.0;
  std::vector<std::int32_t> start_;  // size n_side^2 + 1
  std::vector<std::int32_t> order_;
  std::vector<std::int32_t> cell_;   // cell of each particle (scratch)
};

}  // namespace granmd
