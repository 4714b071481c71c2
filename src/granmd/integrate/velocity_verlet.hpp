#pragma once
// Velocity Verlet (m = 1, so force = acceleration):
//   half kick:  v <- v + F dt/2
//   drift:      x <- wrap(x + v dt)
// One step is  half kick, drift, forces at the new positions (with the half-step velocities,
// which is where the velocity-dependent friction is evaluated), half kick
// (run/simulation.cpp). For conservative forces the scheme is symplectic and time-reversible:
// the energy error stays bounded and scales as dt^2.
//
// The closing half kick of one step and the opening half kick of the next use the same force,
// so when nobody looks at the full-step velocities in between, kick_drift applies both and
// the drift in one pass over memory. It applies them as two additions, (v + h F) + h F, so
// the bits are those of the separate sub-steps.
//
// Every function is a template on the dimension D (2 or 3): the z lines are compiled in for
// D = 3 only (if constexpr), so the 2D passes are the loops they always were.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "granmd/core/particle_state.hpp"
#include "granmd/core/reduce.hpp"

namespace granmd {

template <int D>
inline void half_kick(ParticleState& s, double dt) {
  const double h = 0.5 * dt;
  const std::size_t n = s.size();
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  const double* __restrict fx = s.fx.data();
  const double* __restrict fy = s.fy.data();
  [[maybe_unused]] double* __restrict vz = s.vz.data();
  [[maybe_unused]] const double* __restrict fz = s.fz.data();
#pragma omp parallel for simd schedule(static) if (n > kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += h * fx[i];
    vy[i] += h * fy[i];
    if constexpr (D == 3) vz[i] += h * fz[i];
  }
}

struct DriftStats {
  double max_speed2 = 0.0;  // largest |v|^2 used in the drift
  bool finite = true;       // every new position is finite

  void merge(const DriftStats& o) {
    max_speed2 = std::max(max_speed2, o.max_speed2);
    finite = finite && o.finite;
  }
};

namespace detail {
// v after one or two half kicks with the same F, as two additions (the bits of separate kicks).
template <bool kTwice>
inline double kicked(double v, double f, double h) {
  double u = v + h * f;
  if constexpr (kTwice) u = u + h * f;
  return u;
}

// The kicks, then the drift, of particles [begin, end). kDense: every particle is kicked with
// the state's F, in the drift's loop. Otherwise only the particles of `kick_list` (ascending,
// within the range) are kicked, with the forces the list holds, for a state where every other
// particle of the range has F = 0 exactly: their kick v + F dt/2 would return v (but for the
// sign of an exactly -0.0 velocity component, which stays -0.0 here), so the drift reads x
// and v, writes x, and never touches the state's F.
template <int D, bool kTwice, bool kDense>
DriftStats kick_drift_range(ParticleState& s, double dt, const SparseForce<D>* kick_list,
                            std::size_t n_kick, std::size_t begin, std::size_t end) {
  const double h = 0.5 * dt;
  double* __restrict x = s.x.data();
  double* __restrict y = s.y.data();
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  const double* __restrict fx = s.fx.data();
  const double* __restrict fy = s.fy.data();
  [[maybe_unused]] double* __restrict z = s.z.data();
  [[maybe_unused]] double* __restrict vz = s.vz.data();
  [[maybe_unused]] const double* __restrict fz = s.fz.data();
  if constexpr (!kDense) {
    for (std::size_t k = 0; k < n_kick; ++k) {
      const std::int32_t i = kick_list[k].i;
      vx[i] = kicked<kTwice>(vx[i], kick_list[k].f.x, h);
      vy[i] = kicked<kTwice>(vy[i], kick_list[k].f.y, h);
      if constexpr (D == 3) vz[i] = kicked<kTwice>(vz[i], kick_list[k].f.z, h);
    }
  }
  const Box box = s.box;
  double max_speed2 = 0.0;
  double poison = 0.0;  // sum of (p - p) over new positions: 0, or NaN if one is not finite
  // Vectorised: the reductions (max of non-negative numbers, a sum of zeros) do not depend on
  // the order, and each particle's arithmetic is the scalar one (no contraction:
  // -ffp-contract=off), so the bits are those of a plain loop.
#pragma omp simd reduction(max : max_speed2) reduction(+ : poison)
  for (std::size_t i = begin; i < end; ++i) {
    double ux = vx[i], uy = vy[i];
    [[maybe_unused]] double uz = 0.0;
    if constexpr (D == 3) uz = vz[i];
    if constexpr (kDense) {
      ux = kicked<kTwice>(ux, fx[i], h);
      uy = kicked<kTwice>(uy, fy[i], h);
      vx[i] = ux;
      vy[i] = uy;
      if constexpr (D == 3) {
        uz = kicked<kTwice>(uz, fz[i], h);
        vz[i] = uz;
      }
    }
    const double nx = x[i] + ux * dt;
    const double ny = y[i] + uy * dt;
    poison += (nx - nx) + (ny - ny);
    x[i] = box.wrap(nx);
    y[i] = box.wrap(ny);
    double u2 = ux * ux + uy * uy;
    if constexpr (D == 3) {
      const double nz = z[i] + uz * dt;
      poison += nz - nz;
      z[i] = box.wrap(nz);
      u2 += uz * uz;
    }
    max_speed2 = max_speed2 < u2 ? u2 : max_speed2;
  }
  return {max_speed2, poison == 0.0};
}
}  // namespace detail

// `half_kicks` (1 or 2) half kicks, then the drift, for particles [begin, end); returns what
// the neighbour list and the broken-state check need.
template <int D>
inline DriftStats kick_drift_range(ParticleState& s, double dt, int half_kicks, std::size_t begin,
                                   std::size_t end) {
  return half_kicks == 2 ? detail::kick_drift_range<D, true, true>(s, dt, nullptr, 0, begin, end)
                         : detail::kick_drift_range<D, false, true>(s, dt, nullptr, 0, begin, end);
}

// The same, kicking only `kicked` (see detail::kick_drift_range).
template <int D>
inline DriftStats sparse_kick_drift_range(ParticleState& s, double dt, int half_kicks,
                                          const std::vector<SparseForce<D>>& kicked,
                                          std::size_t begin, std::size_t end) {
  return half_kicks == 2 ? detail::kick_drift_range<D, true, false>(s, dt, kicked.data(),
                                                                    kicked.size(), begin, end)
                         : detail::kick_drift_range<D, false, false>(s, dt, kicked.data(),
                                                                     kicked.size(), begin, end);
}

// The same over all particles, in parallel (max and && do not depend on the order).
template <int D>
inline DriftStats kick_drift(ParticleState& s, double dt, int half_kicks) {
  const std::size_t n = s.size();
  const std::size_t n_chunks = (n + kSumBlock - 1) / kSumBlock;
  double max_speed2 = 0.0;
  bool finite = true;
#pragma omp parallel for schedule(static) reduction(max : max_speed2) reduction(&& : finite) if (n > kParallelMin)
  for (std::size_t c = 0; c < n_chunks; ++c) {
    const DriftStats d =
        kick_drift_range<D>(s, dt, half_kicks, c * kSumBlock, std::min(n, (c + 1) * kSumBlock));
    max_speed2 = std::max(max_speed2, d.max_speed2);
    finite = finite && d.finite;
  }
  return {max_speed2, finite};
}

// Largest |v + F dt/2|^2: the speed of the drift that follows one half kick from a
// synchronized state (full-step velocities), by the kick's own expression.
template <int D>
inline double next_drift_speed2_from_full_step(const ParticleState& s, double dt) {
  const double h = 0.5 * dt;
  const std::size_t n = s.size();
  const double* __restrict vx = s.vx.data();
  const double* __restrict vy = s.vy.data();
  const double* __restrict fx = s.fx.data();
  const double* __restrict fy = s.fy.data();
  [[maybe_unused]] const double* __restrict vz = s.vz.data();
  [[maybe_unused]] const double* __restrict fz = s.fz.data();
  double m = 0.0;
#pragma omp parallel for schedule(static) reduction(max : m) if (n > kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const double ux = detail::kicked<false>(vx[i], fx[i], h);
    const double uy = detail::kicked<false>(vy[i], fy[i], h);
    double u2 = ux * ux + uy * uy;
    if constexpr (D == 3) {
      const double uz = detail::kicked<false>(vz[i], fz[i], h);
      u2 += uz * uz;
    }
    m = std::max(m, u2);
  }
  return m;
}

}  // namespace granmd
