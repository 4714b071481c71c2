#pragma once
// Velocity Verlet, split into its two kinds of sub-step (m = 1, so force = acceleration):
//   half_kick:  v <- v + F dt/2
//   drift:      x <- wrap(x + v dt)
// One step is  half_kick, drift, forces at the new positions (with the half-step velocities,
// which is where the velocity-dependent friction is evaluated), half_kick  (run/simulation.cpp).
// For conservative forces the scheme is symplectic and time-reversible: the energy error
// stays bounded and scales as dt^2.
#include "granmd/core/particle_state.hpp"
#include "granmd/core/reduce.hpp"

namespace granmd {

inline void half_kick(ParticleState& s, double dt) {
  const double h = 0.5 * dt;
  const std::size_t n = s.size();
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  const double* __restrict fx = s.fx.data();
  const double* __restrict fy = s.fy.data();
#pragma omp parallel for simd schedule(static) if (n > kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += h * fx[i];
    vy[i] += h * fy[i];
  }
}

inline void drift(ParticleState& s, double dt) {
  const std::size_t n = s.size();
  double* __restrict x = s.x.data();
  double* __restrict y = s.y.data();
  const double* __restrict vx = s.vx.data();
  const double* __restrict vy = s.vy.data();
  const Box box = s.box;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = box.wrap(x[i] + vx[i] * dt);
    y[i] = box.wrap(y[i] + vy[i] * dt);
  }
}

}  // namespace granmd
