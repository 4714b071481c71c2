#pragma once
// Small systems shared by the physics tests.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "granmd/init/initial_state.hpp"
#include "granmd/run/simulation.hpp"

namespace granmd::testing {

inline SimulationSetup setup_with(double mu, double dt, const char* law = "cap",
                                  std::int64_t sort_every = 0) {
  SimulationSetup setup;
  setup.forces.mu = mu;
  setup.forces.dt = dt;
  setup.forces.law = parse_friction_law(law);
  setup.skin = 0.3;
  setup.sort_every = sort_every;
  return setup;
}

// N disks at number density sigma, placed at r >= R2, equal speeds.
inline ParticleState gas(std::int64_t n, double sigma, std::uint64_t seed, double speed = 1.0) {
  return random_initial_state(n, std::sqrt(n / sigma), 1.1, speed, seed);
}

// Steps `sim` for `duration`, checking at every step that the dissipated power is >= 0 and
// that W never decreases (the first failure ends the run); returns the largest relative drift
// of the budget KE + PE + W, max_t |E(t) - E(0)| / E(0).
inline double worst_budget_drift(Simulation& sim, double duration) {
  const double e0 = sim.thermo().total_energy;
  double worst = 0.0, w_prev = sim.state().dissipated;
  const std::int64_t steps = std::lround(duration / sim.dt());
  for (std::int64_t s = 0; s < steps; ++s) {
    sim.step();
    EXPECT_GE(sim.pair_totals().dissipated_power, 0.0) << "step " << s;
    EXPECT_GE(sim.state().dissipated, w_prev) << "step " << s;
    if (::testing::Test::HasFailure()) break;
    w_prev = sim.state().dissipated;
    worst = std::max(worst, std::abs(sim.thermo().total_energy - e0));
  }
  return worst / e0;
}

// Two disks in a box of side 20 approaching each other along a line offset by `impact`.
inline ParticleState two_disks(double relative_speed, double impact) {
  ParticleState s;
  s.box = Box(20.0);
  s.resize(2);
  s.id = {0, 1};
  s.x = {10.0 - 0.575, 10.0 + 0.575};  // 1.15 apart: just outside the shell
  s.y = {10.0 - 0.5 * impact, 10.0 + 0.5 * impact};
  s.vx = {0.5 * relative_speed, -0.5 * relative_speed};
  s.vy = {0.0, 0.0};
  s.fx = {0.0, 0.0};
  s.fy = {0.0, 0.0};
  return s;
}

}  // namespace granmd::testing
