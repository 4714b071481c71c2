#pragma once
// Shared by the force-law tests (test_laws.cpp, test_law_collisions.cpp, test_law_forces.cpp): a
// setup with one normal law and one dissipation, and a head-on collision of two unit disks
// measured step by step (restitution, contact time, depth). Units: lengths in R1 (disk diameter
// D = 1), m = 1, times in tau.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "engine_fixtures.hpp"

namespace granmd::law_tests {

inline constexpr double kMeff = 0.5;  // reduced mass of two unit masses

inline SimulationSetup law_setup(const char* normal, const char* dissipation, double dt) {
  SimulationSetup s = testing::setup_with(0.0, dt);
  testing::select_single(s.forces, normal, dissipation);
  return s;
}

// Two disks of diameter 1 approaching head on along x at relative speed v, 0.002 apart.
inline ParticleState head_on(double v) {
  ParticleState s = testing::two_disks(v, 0.0);
  s.x = {10.0 - 0.501, 10.0 + 0.501};
  return s;
}

struct Contact {
  double restitution;  // normal relative speed after / before
  double duration;     // time with r < D (steps in contact x dt)
  double depth;        // largest overlap D - r seen at the end of a step
};

inline Contact collide(const SimulationSetup& setup, double v) {
  Simulation sim(head_on(v), setup);
  Contact c{0.0, 0.0, 0.0};
  bool touched = false;
  std::int64_t in_contact = 0;
  for (std::int64_t k = 0; k < 100000000; ++k) {
    sim.step();
    const bool contact = sim.pair_totals().contacts > 0;
    touched = touched || contact;
    if (contact) {
      ++in_contact;
      c.depth = std::max(c.depth, 1.0 - (sim.state().x[1] - sim.state().x[0]));
    }
    if (touched && !contact) break;
  }
  EXPECT_TRUE(touched);
  c.restitution = (sim.state().vx[1] - sim.state().vx[0]) / v;
  c.duration = static_cast<double>(in_contact) * setup.forces.dt;
  return c;
}

}  // namespace granmd::law_tests
