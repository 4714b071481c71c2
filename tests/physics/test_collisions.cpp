// Two-disk collisions against theory: the head-on restitution sqrt((1-mu)/(1+mu)) is exact for
// any repulsive potential and any speed (physics-notes); an oblique collision converges as dt -> 0.
#include <gtest/gtest.h>

#include <array>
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

// The relative motion of two disks of unit mass integrated on its own by RK4 (r = r0 - r1,
// g = v0 - v1: dg/dt = 2 |F_n| (r/|r| - mu g/|g|) inside the shell), from the same start as
// two_disks, until the pair leaves the shell; returns the fraction of the relative kinetic
// energy lost. An integration independent of the engine's integrator and pair loop.
double reference_loss(double relative_speed, double impact, double mu) {
  const double r1 = 1.0, r2 = 1.1, v0 = 10.0;
  auto accel = [&](const std::array<double, 4>& y) {
    const double d = std::hypot(y[0], y[1]);
    std::array<double, 4> out{y[2], y[3], 0.0, 0.0};
    if (d >= r2) return out;
    const double f = 2.0 * v0 * (r2 - r1) * (r2 - d) / std::pow(d - r1, 3);
    const double gn = std::hypot(y[2], y[3]);
    out[2] = 2.0 * f * (y[0] / d - mu * y[2] / gn);
    out[3] = 2.0 * f * (y[1] / d - mu * y[3] / gn);
    return out;
  };
  std::array<double, 4> y{-1.15, -impact, relative_speed, 0.0};
  const double h = 2e-6 / relative_speed;
  bool inside = false;
  for (long k = 0; k < 100000000; ++k) {
    auto add = [](const std::array<double, 4>& a, const std::array<double, 4>& b, double c) {
      return std::array<double, 4>{a[0] + c * b[0], a[1] + c * b[1], a[2] + c * b[2],
                                   a[3] + c * b[3]};
    };
    const auto k1 = accel(y), k2 = accel(add(y, k1, h / 2)), k3 = accel(add(y, k2, h / 2)),
               k4 = accel(add(y, k3, h));
    for (int i = 0; i < 4; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    const double d = std::hypot(y[0], y[1]);
    inside = inside || d < r2;
    if (inside && d >= r2 && y[0] * y[2] + y[1] * y[3] > 0) break;
  }
  return 1.0 - (y[2] * y[2] + y[3] * y[3]) / (relative_speed * relative_speed);
}

// The loss of an oblique collision, which the kinetic theory of the homogeneous stage rests on
// (docs/figures/paper/examination.md, "Haff's exponent"): the engine's equals the independent
// integration, and it is nearly the same at slow and fast impacts (the shell's collision is
// almost scale-free), so this collision rule by itself gives Haff's p = 2.
TEST(Collision, ObliqueLossMatchesAnIndependentIntegrationAndBarelyDependsOnSpeed) {
  const double mu = 0.1;
  for (double impact : {0.3, 0.7, 0.95}) {
    double loss_at[2];
    int k = 0;
    for (double speed : {0.3, 1.4}) {  // relative kinetic energies g^2/4 = 0.0225 and 0.49
      const ParticleState s = collide(speed, impact, mu, 1e-5 / speed);
      const double gx = s.vx[0] - s.vx[1], gy = s.vy[0] - s.vy[1];
      const double loss = 1.0 - (gx * gx + gy * gy) / (speed * speed);
      EXPECT_NEAR(loss, reference_loss(speed, impact, mu), 5e-4)
          << "b " << impact << " g " << speed;
      EXPECT_GT(loss, 0.12)
          << "b " << impact;  // friction along g: most of the head-on 0.18 even when grazing
      loss_at[k++] = loss;
    }
    // within 3 % (grazing impacts vary most; averaged over collisions the loss moves by 0.7 %
    // between T = 0.04 and 0.5, scripts/examine_hcs.py)
    EXPECT_LT(std::abs(loss_at[0] / loss_at[1] - 1.0), 0.03) << "b " << impact;
  }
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
