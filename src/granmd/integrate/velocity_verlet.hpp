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
#include <algorithm>
#include <cmath>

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

struct DriftStats {
  double max_speed2 = 0.0;  // largest |v|^2 used in the drift
  bool finite = true;       // every new position is finite
};

// `half_kicks` (1 or 2) half kicks, then the drift; returns what the neighbour list and the
// broken-state check need.
inline DriftStats kick_drift(ParticleState& s, double dt, int half_kicks) {
  const double h = 0.5 * dt;
  const std::size_t n = s.size();
  double* __restrict x = s.x.data();
  double* __restrict y = s.y.data();
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  const double* __restrict fx = s.fx.data();
  const double* __restrict fy = s.fy.data();
  const Box box = s.box;
  double max_speed2 = 0.0;
  bool finite = true;
  const bool twice = half_kicks == 2;
#pragma omp parallel for schedule(static) reduction(max : max_speed2) reduction(&& : finite) if (n > kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    double ux = vx[i] + h * fx[i];
    double uy = vy[i] + h * fy[i];
    if (twice) {
      ux = ux + h * fx[i];
      uy = uy + h * fy[i];
    }
    vx[i] = ux;
    vy[i] = uy;
    const double nx = x[i] + ux * dt;
    const double ny = y[i] + uy * dt;
    finite = finite && std::isfinite(nx) && std::isfinite(ny);
    x[i] = box.wrap(nx);
    y[i] = box.wrap(ny);
    max_speed2 = std::max(max_speed2, ux * ux + uy * uy);
  }
  return {max_speed2, finite};
}

}  // namespace granmd
