#pragma once
// The coarse-graining lattice: M^D boxes of side a = L/M tiling the periodic box [0, L)^D, in
// D = 2 (the paper's disks) or D = 3 dimensions. Every lattice field in the analysis library is
// stored row-major, x fastest:
//   D = 2: f[iy * M + ix],           box (ix, iy)     covering [ix a, (ix+1) a) x [iy a, (iy+1) a)
//   D = 3: f[(iz * M + iy) * M + ix], box (ix, iy, iz) covering the same intervals times
//          [iz a, (iz+1) a)
// (lengths L and a in R1).
#include <array>
#include <cstddef>

namespace granmd::analysis {

// Box side used by the paper: 912.87 / 128 = 7.13 at sigma = 0.30 (paper: "boxes of size 7.125^2").
inline constexpr double kPaperCellSide = 7.125;

// Smallest box side accepted: one particle diameter R1 = 1. Boxes smaller than a particle hold
// 0 or 1 particle and the coarse-grained fields lose their meaning.
inline constexpr double kMinCellSide = 1.0;

// Largest M accepted in D dimensions: M^D indices stay inside int range (2D: 16384^2 = 2.7e8;
// 3D: 1024^3 = 1.07e9 < 2^31 = 2.1e9, and already 8 GB per double field).
template <int D>
inline constexpr int kMaxLatticeSizeIn = D == 2 ? 16384 : 1024;
inline constexpr int kMaxLatticeSize = kMaxLatticeSizeIn<2>;

// M = round(L / cell_side), the physics-notes rule for boxes other than the paper's 912.87.
// Throws InputError naming `box_length` or `cell_side` if they are not finite and positive, or if
// the rule gives M < 2. (The rule is the same in 3D; a 3D caller checks the result against
// kMaxLatticeSizeIn<3> by constructing the Lattice<3>.)
int default_lattice(double box_length, double cell_side = kPaperCellSide);

// A validated D-dimensional lattice (M, L), D = 2 or 3. Construction throws InputError naming the
// parameter: M < 2, M > kMaxLatticeSizeIn<D>, L not finite or <= 0, or L/M < kMinCellSide ("M
// does not fit"). A default-constructed lattice (M = 0) is only a placeholder in result structs.
template <int D>
class Lattice {
  static_assert(D == 2 || D == 3, "the analysis lattices are two- or three-dimensional");

 public:
  static constexpr int dimension = D;

  Lattice() = default;
  Lattice(double box_length, int boxes_per_side);

  int size() const { return m_; }               // M
  double box_length() const { return l_; }      // L
  double cell_side() const { return l_ / m_; }  // a = L/M
  std::size_t sites() const {                   // M^D
    std::size_t n = 1;
    for (int d = 0; d < D; ++d) n *= static_cast<std::size_t>(m_);
    return n;
  }
  // Largest radial shell reported by C(r) and S(k): n_max = floor((M-1)/2), the largest n whose
  // shell n - 1/2 <= |n| < n + 1/2 lies entirely inside the periodic cell / Brillouin zone (the
  // cube's inscribed sphere has radius M/2 in any D, so the rule is dimension-free).
  int max_shell() const { return (m_ - 1) / 2; }
  // k-shell width 2 pi / L (inverse length units, 1/R1).
  double dk() const;

  // The integer coordinates (ix, iy[, iz]) of site i, and back (row-major, x fastest).
  std::array<int, D> coords(std::size_t i) const {
    std::array<int, D> c{};
    for (int d = 0; d < D; ++d) {
      c[d] = static_cast<int>(i % static_cast<std::size_t>(m_));
      i /= static_cast<std::size_t>(m_);
    }
    return c;
  }
  std::size_t index(const std::array<int, D>& c) const {
    std::size_t i = 0;
    for (int d = D - 1; d >= 0; --d)
      i = i * static_cast<std::size_t>(m_) + static_cast<std::size_t>(c[d]);
    return i;
  }

 private:
  int m_ = 0;
  double l_ = 0.0;
};

extern template class Lattice<2>;
extern template class Lattice<3>;

}  // namespace granmd::analysis
