#pragma once
// Small systems shared by the physics tests.
#include <algorithm>
#include <cmath>
#include <string_view>

#include <gtest/gtest.h>

#include "granmd/init/initial_state.hpp"
#include "granmd/run/simulation.hpp"

namespace granmd::testing {

inline SimulationSetup setup_with(double mu, double dt, const char* law = "cap",
                                  std::int64_t sort_every = 0) {
  SimulationSetup setup;
  setup.forces.parameters.set("friction.mu", mu);
  setup.forces.dt = dt;
  setup.forces.parameters.set("friction.regularization", law);
  setup.skin = 0.3;
  setup.sort_every = sort_every;
  return setup;
}

// Selects laws by the single dissipation name of the tests written before the two slots:
// "friction" is the tangential slot alone, "dashpot" and "kuwabara-kono" the normal one alone
// (the mapping of dissipation.law, config/dissipation_slots.hpp).
inline void select_single(ForceField& ff, const char* normal, const char* dissipation) {
  const bool friction = std::string_view(dissipation) == "friction";
  ff.select_laws(normal, friction ? "none" : dissipation, friction ? "friction" : "none");
}

// N disks at number density sigma, placed at r >= R2, equal speeds.
inline ParticleState gas(std::int64_t n, double sigma, std::uint64_t seed, double speed = 1.0) {
  return random_initial_state(n, std::sqrt(n / sigma), 1.1, speed, seed);
}

// Steps `sim` for `duration`, checking at every step that the dissipated power is >= 0 and
// that W never decreases (the first failure ends the run); returns the largest relative drift
// of the budget KE + PE + W, max_t |E(t) - E(0)| / E(0).
template <class Sim>
double worst_budget_drift(Sim& sim, double duration) {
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

// Haff's law, measured: the least-squares slope of T^(-1/2) against t over [0, 0.3 tau_H],
// sampled every 0.03 tau_H, with tau_H = 1 / (slope_theory sqrt(T0)) from the expected slope.
// T(end) / T0 goes to `final_ratio`.
template <class Sim>
double haff_slope(Sim& sim, double slope_theory, double& final_ratio) {
  const double dt = sim.dt();
  const double T0 = sim.thermo().temperature;
  const double tau = 1.0 / (slope_theory * std::sqrt(T0));
  double st = 0, sy = 0, stt = 0, sty = 0;
  int m = 0;
  const std::int64_t every = std::lround(0.03 * tau / dt);
  for (int k = 0; k <= 10; ++k) {
    if (k > 0) sim.advance(every);
    const double t = static_cast<double>(k * every) * dt;
    const double y = 1.0 / std::sqrt(sim.thermo().temperature);
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
    ++m;
  }
  final_ratio = sim.thermo().temperature / T0;
  return (m * sty - st * sy) / (m * stt - st * st);
}

// The first Sonine coefficient a2 of the homogeneous cooling state of inelastic hard d-spheres
// (van Noije and Ernst, Granular Matter 1, 57 (1998); tests/physics/test_laws.cpp).
inline double sonine_a2(double e, double d) {
  return 16.0 * (1.0 - e) * (1.0 - 2.0 * e * e) /
         (9.0 + 24.0 * d - e * (41.0 - 8.0 * d) + 30.0 * e * e * (1.0 - e));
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
