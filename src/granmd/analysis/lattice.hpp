#pragma once
// The coarse-graining lattice: M x M square boxes of side a = L/M tiling the periodic box
// [0, L)^2. Every lattice field in the analysis library is stored row-major,
// f[iy * M + ix], box (ix, iy) covering [ix a, (ix+1) a) x [iy a, (iy+1) a).
#include <cstddef>

namespace granmd::analysis {

// Box side used by the paper: 912.87 / 128 = 7.13 at sigma = 0.30 (paper: "boxes of size 7.125^2").
inline constexpr double kPaperCellSide = 7.125;

// Smallest box side accepted: one particle diameter R1 = 1. Boxes smaller than a particle hold
// 0 or 1 particle and the coarse-grained fields lose their meaning.
inline constexpr double kMinCellSide = 1.0;

// Largest M accepted (M^2 indices stay far inside int range).
inline constexpr int kMaxLatticeSize = 16384;

// M = round(L / cell_side), the physics-notes rule for boxes other than the paper's 912.87.
// Throws InputError naming `box_length` or `cell_side` if they are not finite and positive, or if
// the rule gives M < 2.
int default_lattice(double box_length, double cell_side = kPaperCellSide);

// A validated lattice (M, L). Construction throws InputError naming the parameter:
//   M < 2, M > kMaxLatticeSize, L not finite or <= 0, or L/M < kMinCellSide ("M does not fit").
// A default-constructed Lattice (M = 0) is only a placeholder in result structs.
class Lattice {
 public:
  Lattice() = default;
  Lattice(double box_length, int boxes_per_side);

  int size() const { return m_; }                 // M
  double box_length() const { return l_; }        // L
  double cell_side() const { return l_ / m_; }    // a = L/M
  std::size_t sites() const { return static_cast<std::size_t>(m_) * static_cast<std::size_t>(m_); }
  // Largest radial shell reported by C(r) and S(k): n_max = floor((M-1)/2), the largest n whose
  // shell n - 1/2 <= |n| < n + 1/2 lies entirely inside the periodic cell / Brillouin zone.
  int max_shell() const { return (m_ - 1) / 2; }
  // k-shell width 2 pi / L (inverse length units).
  double dk() const;

 private:
  int m_ = 0;
  double l_ = 0.0;
};

}  // namespace granmd::analysis
