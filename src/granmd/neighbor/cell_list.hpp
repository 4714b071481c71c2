#pragma once
// Square (2D) or cubic (3D) cell grid over the periodic box, built by a counting sort:
// particles of cell c are order[start[c] .. start[c+1]). Cells are at least `min_side` wide,
// so all partners within min_side of a particle lie in its own or the 8 (3D: 26) adjacent
// cells. Cells are numbered row-major, c = cy n + cx (3D: (cz n + cy) n + cx).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "granmd/core/box.hpp"

namespace granmd {

class CellList {
 public:
  // Cells per side of the grid for n particles in a box of side L (dimension 2 or 3): L/min_side,
  // but no more than max(kMaxCellsPerParticle n, kMinCellCap) cells in all. Wider cells still
  // hold every partner within min_side in the 3^d stencil. Without the cap a dilute gas gets a
  // grid that grows with the volume, not with N: 5000 spheres at number density 1e-6 (L = 1710,
  // min_side 1.4) would have 1.8e9 cells, 14.6 GB of int32 rebuilt at every list build. The cap
  // does not bind in a gas denser than ~1 / (64 min_side^d) (the paper's: ~1.7 cells a disk), so
  // the grid there, and the particle order that follows it, is unchanged.
  static constexpr double kMaxCellsPerParticle = 64.0;
  static constexpr double kMinCellCap = 1048576.0;  // 2^20 cells, 8 MB: small boxes unchanged
  static int cells_per_side_for(double box_length, double min_side, std::size_t n, int dimension);

  // z empty: a 2D grid; else a 3D one.
  void build(std::span<const double> x, std::span<const double> y, std::span<const double> z,
             const Box& box, double min_side);
  void build(std::span<const double> x, std::span<const double> y, const Box& box,
             double min_side) {
    build(x, y, {}, box, min_side);
  }

  int cells_per_side() const { return n_side_; }
  double cell_side() const { return side_; }
  int cell_of(double x, double y) const;
  int cell_of(double x, double y, double z) const;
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
    return plane_runs(cell % n_side_, cell / n_side_, 0, box_length, out);
  }
  // 3D: the same in each of the three planes cz-1, cz, cz+1 (each with its z shift).
  struct Run3 {
    Run run;
    double shift_z;
  };
  int stencil3(int cell, double box_length, Run3* out) const {  // out: room for 18 runs
    const int plane_cells = n_side_ * n_side_;
    const int cz = cell / plane_cells, in_plane = cell % plane_cells;
    const int last = n_side_ - 1;
    int runs = 0;
    for (int c = -1; c <= 1; ++c) {
      double sz = 0.0;
      const int plane = periodic(cz + c, last, box_length, sz);
      Run rows[6];
      const int k =
          plane_runs(in_plane % n_side_, in_plane / n_side_, plane * plane_cells, box_length, rows);
      for (int r = 0; r < k; ++r) out[runs++] = {rows[r], sz};
    }
    return runs;
  }
  const std::vector<std::int32_t>& order() const { return order_; }  // particles sorted by cell
  // order()[starts()[c] .. starts()[c + 1]) are the particles of cell c.
  const std::vector<std::int32_t>& starts() const { return start_; }

  // The counting sort's two ways, the same order (tests/physics/test_cell_list.cpp): the serial
  // reference, and T threads (build() takes it above kParallelMin particles with T > 1).
  void build_serial(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                    std::size_t n_cells);
  void build_parallel(std::span<const double> x, std::span<const double> y,
                      std::span<const double> z, std::size_t n_cells, int threads);

 private:
  // Cell index c in -1..last+1 folded into 0..last, with the shift that brings the folded
  // cell's particles next to the unfolded one (-L below, +L above, 0 inside).
  static int periodic(int c, int last, double box_length, double& shift) {
    if (c < 0) {
      shift = -box_length;
      return last;
    }
    if (c > last) {
      shift = box_length;
      return 0;
    }
    return c;
  }
  // The runs of the cells around (cx, cy) in the plane of cells starting at `plane_base`.
  int plane_runs(int cx, int cy, int plane_base, double box_length, Run* out) const {
    const int last = n_side_ - 1;
    int runs = 0;
    for (int b = -1; b <= 1; ++b) {
      double sy = 0.0;
      const int row = periodic(cy + b, last, box_length, sy);
      const int base = plane_base + row * n_side_;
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

  int n_side_ = 0;
  double side_ = 0.0, inv_side_ = 0.0;
  std::vector<std::int32_t> start_;  // size n_side^D + 1
  std::vector<std::int32_t> order_;
  std::vector<std::int32_t> cell_;              // cell of each particle (scratch)
  std::vector<std::int32_t> counts_, scratch_;  // the parallel build's row counters and buffer
};

}  // namespace granmd
