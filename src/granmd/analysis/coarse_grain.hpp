#pragma once
// Coarse graining of particles onto the M x M lattice (paper Sec. II; physics-notes "Analysis
// conventions").
//
// Box (ix, iy) = [ix a, (ix+1) a) x [iy a, (iy+1) a), a = L/M, ix = floor(x/a) (clamped to M-1
// against rounding for x just below L). For each box b with n_b particles:
//   count  n_b
//   V_b    = (1/n_b) sum_{i in b} v_i              mean velocity, 0 in empty boxes
//   psi_b  = +1 if n_b > N/M^2 (the mean count), else -1   (hardened density, strict ">")
//   u_b    = V_b / |V_b|,  u_b = 0 if n_b = 0 or |V_b| = 0   (hardened velocity direction)
// Fields are row-major f[iy * M + ix].
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "granmd/analysis/lattice.hpp"

namespace granmd::analysis {

struct CoarseGrid {
  Lattice lattice;
  std::size_t particles = 0;       // N
  double mean_count = 0.0;         // N / M^2
  std::size_t empty_boxes = 0;     // boxes with n_b = 0 (u = 0 there)
  std::size_t zero_velocity_boxes = 0;  // occupied boxes with |V_b| = 0 exactly (u = 0 there)
  std::vector<std::int32_t> count;  // n_b
  std::vector<double> vx, vy;       // V_b
  std::vector<double> psi;          // +-1
  std::vector<double> ux, uy;       // unit vector or 0
};

// Throws InputError naming the array: mismatched lengths, positions outside [0, L) or not
// finite, velocities not finite. L is taken from `lattice`.
CoarseGrid coarse_grain(std::span<const double> x, std::span<const double> y,
                        std::span<const double> vx, std::span<const double> vy,
                        const Lattice& lattice);

}  // namespace granmd::analysis
