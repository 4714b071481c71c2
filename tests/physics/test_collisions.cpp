// Two-disk collisions against theory: the head-on restitution sqrt((1-mu)/(1+mu)) is exact for
// any repulsive potential and any speed (physics-notes); an oblique collision converges as dt -> 0.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "granmd/core/error.hpp"

#include "engine_fixtures.hpp"

namespace granmd {
namespace {

using testing::setup_with;
using testing::two_disks;

// Runs until the disks separate beyond R2 again; returns the final state.
ParticleState collide(double relative_speed, double impact, double mu, double dt,
                      const char* law = "cap") {
  Simulation sim(two_disks(relative_speed, impact), setup_with(mu, dt, law));
  bool touched = false;
  for (std::int64_t k = 0; k < 100000000; ++k) {
    sim.step();
    const bool contact = sim.pair_totals().contacts > 0;
    touched = touched || contact;
    if (touched && !contact) break;
  }
  EXPECT_TRUE(touched);
  return sim.state();
}

TEST(Collision, HeadOnRestitutionMatchesTheoryAtSeveralSpeedsAndMu) {
  for (const char* law : {"cap", "none"}) {
    for (double mu : {0.05, 0.1, 0.3}) {
      for (double speed : {0.3, 1.0, 2.5}) {
        const ParticleState s = collide(speed, 0.0, mu, 2e-5 / speed, law);
        const double after = s.vx[1] - s.vx[0];  // separating: positive
        const double e = after / speed;
        const double theory = std::sqrt((1.0 - mu) / (1.0 + mu));
        EXPECT_NEAR(e, theory, 2e-4) << law << " mu " << mu << " speed " << speed;
        EXPECT_NEAR(s.vy[0], 0.0, 1e-12);  // head-on stays on the line of centres
      }
    }
  }
}

TEST(Collision, ElasticHeadOnIsElastic) {
  const ParticleState s = collide(1.0, 0.0, 0.0, 1e-5);
  EXPECT_NEAR(s.vx[1] - s.vx[0], 1.0, 1e-6);  // only the O(dt^2) error of crossing R2
}

TEST(Collision, ObliqueCollisionConvergesAsDtShrinks) {
  const double impact = 0.6, mu = 0.1, speed = 1.0;
  const ParticleState ref = collide(speed, impact, mu, 2.5e-6);
  double previous_error = 1e9;
  for (double dt : {8e-4, 4e-4, 2e-4, 1e-4}) {
    const ParticleState s = collide(speed, impact, mu, dt);
    const double error = std::hypot(s.vx[0] - ref.vx[0], s.vy[0] - ref.vy[0]);
    EXPECT_LT(error, 0.7 * previous_error) << "dt " << dt;  // roughly halves with dt
    previous_error = error;
  }
  EXPECT_LT(previous_error, 1e-3);
  // Momentum is conserved exactly by the pair (third law).
  EXPECT_NEAR(ref.vx[0] + ref.vx[1], 0.0, 1e-14);
  EXPECT_NEAR(ref.vy[0] + ref.vy[1], 0.0, 1e-14);
}

}  // namespace
}  // namespace granmd

namespace granmd {
namespace {

TEST(BrokenState, CoreOverlapStopsWithStepIdsAndHint) {
  // At relative speed 40 and dt = 5e-3 the step is far too coarse: the disks cross R1.
  Simulation sim(testing::two_disks(40.0, 0.0), testing::setup_with(0.1, 5e-3));
  try {
    for (int k = 0; k < 1000; ++k) sim.step();
    FAIL() << "no error raised";
  } catch (const PhysicsError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("core overlap at step"), std::string::npos) << m;
    EXPECT_NE(m.find("particles 0 and 1"), std::string::npos) << m;
    EXPECT_NE(m.find("reduce integrator.dt"), std::string::npos) << m;
  }
}

TEST(BrokenState, NonFiniteVelocityStopsWithTheParticle) {
  ParticleState s = testing::gas(500, 0.3, 3);
  s.vx[17] = std::numeric_limits<double>::quiet_NaN();
  const std::int64_t id = s.id[17];
  Simulation sim(s, testing::setup_with(0.1, 5e-4));
  try {
    for (int k = 0; k < 10; ++k) sim.step();
    FAIL() << "no error raised";
  } catch (const PhysicsError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("particle " + std::to_string(id) + " was lost"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace granmd
