#pragma once
// Small systems shared by the physics tests.
#include <cmath>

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
