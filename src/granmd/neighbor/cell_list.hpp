#pragma once
// Square cell grid over the periodic box, built by a counting sort: particles of cell c are
// order[start[c] .. start[c+1]). Cells are at least `min_side` wide, so all partners within
// min_side of a particle lie in its own or the 8 adjacent cells.
#include <array>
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
  // The particles of a cell and its 8 periodic neighbours as runs of order(): in each of the
  // three rows the cells cx-1, cx, cx+1 are consecutive in memory, so a row is one run (two
  // at the periodic edge). Each run carries the shift (0 or +-L per axis) that brings its
  // particles next to the central cell: no integer division, no minimum-image rounding and
  // few unpredictable loop exits in the hot path.
  struct Run {
    std::int32_t begin, end;  // indices into order()
    double shift_x, shift_y;
  };
  int stencil(int cell, double box_length, Run* out) const {  // out: room for 6 runs
    const int cx = cell % n_side_, cy = cell / n_side_;
    const int last = n_side_ - 1;
    int runs = 0;
    for (int b = -1; b <= 1; ++b) {
      int row = cy + b;
      double sy = 0.0;
      if (row < 0) { row = last; sy = -box_length; }
      if (row > last) { row = 0; sy = box_length; }
      const int base = row * n_side_;
      auto add = [&](int c0, int c1, double sx) {  // cells c0..c1 of the row, inclusive
        out[runs++] = {start_[base + c0], start_[base + c1 + 1], sx, sy};
      };
      if (cx == 0) {
        add(last, last, -box_length);
        add(0, 1, 0.0);
      } else if (cx == last) {
        add(cx - 1, cx, 0.0);
        add(0, 0, box_length);
      } else {
        add(cx - 1, cx + 1, 0.0);
      }
    }
    return runs;
  }
  const std::vector<std::int32_t>& order() const { return order_; }  // particles sorted by cell

 private:
  int n_side_ = 0;
  double side_ = 0.0, inv_side_ = 0.0;
  std::vector<std::int32_t> start_;  // size n_side^2 + 1
  std::vector<std::int32_t> order_;
  std::vector<std::int32_t> cell_;   // cell of each particle (scratch)
};

}  // namespace granmd
