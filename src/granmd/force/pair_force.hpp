#pragma once
// The one pair loop: normal shell force + a friction law, accumulated per particle over a
// full, j-sorted neighbour list (deterministic for any thread count; neighbor_list.hpp).
//
// For each contact (R1 < r < R2) of particle i with j, with n = (r_i - r_j)/r and
// g = v_i - v_j (the velocities held in the state: the half-step velocities inside a
// velocity-Verlet step):
//   F_i += |F_n| n  -  s g,     s = Friction::scale(|F_n|, |g|^2)   (model/solid_friction.hpp)
// and per pair (counted half from each side):
//   potential energy V(r), dissipated power s |g|^2, virial r |F_n| (normal force only), contacts.
// Totals are reduced over fixed blocks of particles in a fixed order, so they are bit-for-bit
// independent of the thread count too.
//
// A pair at r <= R1 (core overlap) or a non-finite distance is a broken state: the loop
// records the first such pair (lowest i) and the caller stops the run with it.
#include <cmath>
#include <cstdint>
#include <vector>

#include "granmd/core/particle_state.hpp"
#include "granmd/core/reduce.hpp"
#include "granmd/model/shell_potential.hpp"
#include "granmd/model/solid_friction.hpp"
#include "granmd/neighbor/neighbor_list.hpp"

namespace granmd {

struct PairTotals {
  double potential_energy = 0.0;  // sum over pairs of V(r)
  double dissipated_power = 0.0;  // sum over pairs of the friction power, >= 0
  double virial = 0.0;            // sum over pairs of r |F_n| (for the pressure)
  std::int64_t contacts = 0;      // pairs with r < R2
  // First broken pair, if any (bad_i < 0: none).
  std::int64_t bad_i = -1, bad_j = -1;
  double bad_r = 0.0;
};

namespace detail {
inline constexpr std::size_t kReductionBlock = 2048;
}

template <class Friction>
PairTotals compute_pair_forces(ParticleState& s, const NeighborList& list,
                               const ShellPotential& pot, const Friction& friction) {
  const std::size_t n = s.size();
  const std::size_t n_blocks = (n + detail::kReductionBlock - 1) / detail::kReductionBlock;
  std::vector<PairTotals> blocks(n_blocks);
  const double r1 = pot.r1;
  const double cut2 = pot.r2 * pot.r2;
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict vx = s.vx.data();
  const double* __restrict vy = s.vy.data();
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  const Box box = s.box;

#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    PairTotals t;
    const std::size_t end = std::min(n, (b + 1) * detail::kReductionBlock);
    for (std::size_t i = b * detail::kReductionBlock; i < end; ++i) {
      double fxi = 0.0, fyi = 0.0;
      const std::int32_t* nb = list.of(i);
      const int count = list.count[i];
      for (int k = 0; k < count; ++k) {
        const std::int32_t j = nb[k];
        const double dx = box.minimum_image(x[i] - x[j]);
        const double dy = box.minimum_image(y[i] - y[j]);
        const double r2 = dx * dx + dy * dy;
        if (!(r2 < cut2)) {
          if (r2 != r2 && t.bad_i < 0) { t.bad_i = i; t.bad_j = j; t.bad_r = r2; }
          continue;
        }
        const double r = std::sqrt(r2);
        if (!(r > r1)) {
          if (t.bad_i < 0) { t.bad_i = i; t.bad_j = j; t.bad_r = r; }
          continue;
        }
        const ShellPotential::Result e = pot.evaluate(r);
        const double fn_over_r = e.force / r;
        fxi += fn_over_r * dx;
        fyi += fn_over_r * dy;
        t.potential_energy += 0.5 * e.energy;
        t.virial += 0.5 * e.force * r;
        ++t.contacts;
        if constexpr (Friction::active) {
          const double gx = vx[i] - vx[j];
          const double gy = vy[i] - vy[j];
          const double g2 = gx * gx + gy * gy;
          const double sc = friction.scale(e.force, g2);
          fxi -= sc * gx;
          fyi -= sc * gy;
          t.dissipated_power += 0.5 * sc * g2;
        }
      }
      fx[i] = fxi;
      fy[i] = fyi;
    }
    blocks[b] = t;
  }

  PairTotals total;
  for (const PairTotals& t : blocks) {
    total.potential_energy += t.potential_energy;
    total.dissipated_power += t.dissipated_power;
    total.virial += t.virial;
    total.contacts += t.contacts;
    if (total.bad_i < 0 && t.bad_i >= 0) {
      total.bad_i = t.bad_i; total.bad_j = t.bad_j; total.bad_r = t.bad_r;
    }
  }
  total.contacts /= 2;  // each pair was seen from both sides
  return total;
}

}  // namespace granmd
