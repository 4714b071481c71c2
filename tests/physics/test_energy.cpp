// Energy: mu = 0 conserves KE + PE to the integrator's O(dt^2) level; with friction the
// dissipated power is never negative and KE + PE + W is constant to an error that shrinks
// with dt (W is the scheme's own friction work per half kick, docs/friction.md, so the error
// is the conservative integrator's).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine_fixtures.hpp"

namespace granmd {
namespace {

using testing::gas;
using testing::setup_with;
using testing::worst_budget_drift;

// Largest |E(t) - E(0)| per particle over `steps` steps (sampled every `every`), E = KE + PE + W.
double max_energy_error(Simulation& sim, std::int64_t steps, std::int64_t every = 1) {
  const double e0 = sim.thermo().total_energy;
  double worst = 0.0;
  for (std::int64_t k = 0; k < steps; ++k) {
    sim.step();
    if (k % every == 0) worst = std::max(worst, std::abs(sim.thermo().total_energy - e0));
  }
  return worst;
}

TEST(Energy, ElasticDriftAtIntegratorLevelOver1e4StepsAtN1e4) {
  Simulation sim(gas(10000, 0.3, 21), setup_with(0.0, 5e-4, "cap", 1000));
  const double ke0 = sim.thermo().kinetic_energy;
  const double drift = max_energy_error(sim, 10000, 10);
  // Velocity Verlet at dt = 5e-4 in this stiff shell: measured ~1e-5 of the kinetic energy.
  EXPECT_LT(drift / ke0, 1e-4);
  EXPECT_GT(sim.thermo().contacts, 0);
}

TEST(Energy, ElasticErrorScalesAsDtSquared) {
  // The rms fluctuation of KE + PE over many collisions is the integrator's error: O(dt^2)
  // for velocity Verlet (the shadow energy differs from the true one by O(dt^2)).
  double rms[3];
  int k = 0;
  for (double dt : {1e-3, 5e-4, 2.5e-4}) {
    Simulation sim(gas(3000, 0.3, 22), setup_with(0.0, dt));
    const std::int64_t steps = std::lround(3.0 / dt), every = std::lround(1e-2 / dt);
    double sum = 0.0, sum2 = 0.0;
    int samples = 0;
    for (std::int64_t s = 1; s <= steps; ++s) {
      sim.step();
      if (s % every) continue;
      const double e = sim.thermo().total_energy;
      sum += e;
      sum2 += e * e;
      ++samples;
    }
    const double mean = sum / samples;
    rms[k++] = std::sqrt(std::max(0.0, sum2 / samples - mean * mean));
  }
  for (int m = 0; m < 2; ++m) {
    const double ratio = rms[m] / rms[m + 1];
    EXPECT_GT(ratio, 3.2) << m << ": rms " << rms[0] << " " << rms[1] << " " << rms[2];
    EXPECT_LT(ratio, 4.8) << m << ": rms " << rms[0] << " " << rms[1] << " " << rms[2];
  }
}

TEST(Energy, DissipatedPowerNeverNegativeAndBudgetClosesBetterAtSmallerDt) {
  for (const char* law : {"cap", "none", "smooth"}) {
    double errors[3];
    int k = 0;
    for (double dt : {1e-3, 5e-4, 2.5e-4}) {
      Simulation sim(gas(2000, 0.3, 23, 1.0), setup_with(0.3, dt, law));
      errors[k++] = worst_budget_drift(sim, 2.0);
      ASSERT_FALSE(::testing::Test::HasFailure()) << law;
      EXPECT_GT(sim.state().dissipated / sim.state().size(), 1e-3)
          << "friction must actually dissipate";
    }
    EXPECT_LT(errors[1], 0.75 * errors[0]) << law;
    EXPECT_LT(errors[2], 0.75 * errors[1]) << law;
    EXPECT_LT(errors[1], 5e-3) << law;
  }
}

TEST(Relaxation, KurtosisGoesFromOneAndAHalfToThreeInTheElasticStage) {
  Simulation sim(gas(6000, 0.3, 24), setup_with(0.0, 5e-4, "cap", 2000));
  EXPECT_NEAR(sim.thermo().kurtosis_vx, 1.5, 0.05);
  for (int s = 0; s < 40000; ++s) sim.step();  // t = 20, many collision times
  EXPECT_NEAR(sim.thermo().kurtosis_vx, 3.0, 0.15);
}

}  // namespace
}  // namespace granmd

namespace granmd {
namespace {

// The regularisation of the friction law is a numerical device: the cooling it produces must
// not depend on it beyond the statistical scatter of T (~1/sqrt(N)).
TEST(FrictionLaw, CoolingDoesNotDependOnTheRegularisation) {
  double temperature[3];
  int k = 0;
  for (const char* law : {"cap", "none", "smooth"}) {
    Simulation sim(testing::gas(4000, 0.3, 41, 1.0), testing::setup_with(0.3, 5e-4, law, 2000));
    sim.advance(10000);  // t = 5: T has fallen to about a third
    temperature[k++] = sim.thermo().temperature;
  }
  EXPECT_LT(temperature[0], 0.6 * 0.5) << "the gas must have cooled";
  for (int m = 1; m < 3; ++m) { EXPECT_NEAR(temperature[m] / temperature[0], 1.0, 0.03) << m; }
}

}  // namespace
}  // namespace granmd
