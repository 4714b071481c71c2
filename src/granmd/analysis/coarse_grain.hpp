#pragma once
// Coarse graining of particles onto the lattice (paper Sec. II; physics-notes "Analysis
// conventions"), in D = 2 or 3 dimensions.
//
// Box (ix, iy[, iz]) = [ix a, (ix+1) a) x [iy a, (iy+1) a) [x [iz a, (iz+1) a)], a = L/M (R1),
// ix = floor(x/a) (clamped to M-1 against rounding for x just below L; the same for y, z). For
// each box b with n_b particles:
//   count  n_b
//   V_b    = (1/n_b) sum_{i in b} v_i              mean velocity (R1/tau), 0 in empty boxes
//   psi_b  = +1 if n_b > N/M^D (the mean count), else -1   (hardened density, strict ">")
//   u_b    = V_b / |V_b|,  u_b = 0 if n_b = 0 or |V_b| = 0   (hardened velocity direction, D
//            components, |V_b| = hypot of the D components)
// Fields are row-major, x fastest: f[iy * M + ix] in 2D, f[(iz * M + iy) * M + ix] in 3D.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "granmd/analysis/lattice.hpp"

namespace granmd::analysis {

// The fields of the lattice, components indexed d = 0 (x), 1 (y), 2 (z).
template <int D>
struct CoarseGrid {
  Lattice<D> lattice;
  std::size_t particles = 0;             // N
  double mean_count = 0.0;               // N / M^D
  std::size_t empty_boxes = 0;           // boxes with n_b = 0 (u = 0 there)
  std::size_t zero_velocity_boxes = 0;   // occupied boxes with |V_b| = 0 exactly (u = 0 there)
  std::vector<std::int32_t> count;       // n_b
  std::array<std::vector<double>, D> v;  // V_b, component d in v[d] (R1/tau)
  std::vector<double> psi;               // +-1
  std::array<std::vector<double>, D> u;  // unit vector or 0
};

// Throws InputError naming the array (x, y, z, vx, vy, vz): mismatched lengths, positions
// outside [0, L) or not finite, velocities not finite. L is taken from `lattice`.
template <int D>
CoarseGrid<D> coarse_grain(const std::array<std::span<const double>, D>& positions,
                           const std::array<std::span<const double>, D>& velocities,
                           const Lattice<D>& lattice);

}  // namespace granmd::analysis
