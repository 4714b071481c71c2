// Forces and energies of the soft laws (docs/laws.md), against references that do not use the
// code under test: forces are minus finite-difference gradients of the energy, damping conserves
// momentum and dissipates, elastic gases conserve energy to the integrator's order and damped
// ones close the energy budget. Units: lengths in R1 (disk diameter D = 1), m = 1, times in tau.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/force/force_field.hpp"
#include "granmd/init/initial_state.hpp"
#include "granmd/neighbor/contact_list.hpp"
#include "granmd/neighbor/verlet_builder.hpp"

#include "engine_fixtures.hpp"

#include "laws_support.hpp"

namespace granmd {
namespace {

using namespace law_tests;  // law_setup, head_on, collide, from laws_support.hpp

// ---- Forces ----------------------------------------------------------------------------------

// Disks placed no closer than 0.96: many overlapping pairs (r < 1), random velocities.
ParticleState overlapping_state(std::int64_t n, double density, std::uint64_t seed) {
  ParticleState s = random_initial_state(n, std::sqrt(n / density), 0.96, 1.0, seed);
  Rng rng(seed + 3);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.vx[i] = 2.0 * rng.uniform() - 1.0;
    s.vy[i] = 2.0 * rng.uniform() - 1.0;
  }
  return s;
}

PairTotals forces_of(ParticleState& s, const ForceField& ff) {
  NeighborList outer;
  outer.cutoff = ff.cutoff();
  outer.skin = 0.3;
  CellList cells;
  build_verlet_list(s, cells, outer);
  ContactList contacts;
  contacts.contact_skin = 0.05;
  contacts.range = outer.cutoff + contacts.contact_skin;
  build_contact_list(s, outer, contacts);
  PairWorkspace<2> ws;
  return ff.compute(s, contacts, ws);
}

TEST(SoftLaws, ForcesAreMinusTheFiniteDifferenceGradientOfTheEnergy) {
  for (const char* normal : {"spring", "hertz"}) {
    const ParticleState s = overlapping_state(600, 0.6, 5);
    ForceField ff;
    ff.select_laws(normal, "none", "friction");
    ff.parameters.set("friction.mu", 0.0);  // conservative
    ParticleState with_forces = s;
    const PairTotals t = forces_of(with_forces, ff);
    ASSERT_GT(t.contacts, 50) << normal;
    const double h = 1e-6;
    int checked = 0;
    for (std::size_t i = 0; i < s.size() && checked < 40; ++i) {
      if (with_forces.fx[i] == 0.0 && with_forces.fy[i] == 0.0) continue;
      for (int axis = 0; axis < 2; ++axis) {
        ParticleState plus = s, minus = s;
        (axis == 0 ? plus.x : plus.y)[i] += h;
        (axis == 0 ? minus.x : minus.y)[i] -= h;
        const double grad =
            (forces_of(plus, ff).potential_energy - forces_of(minus, ff).potential_energy) /
            (2 * h);
        const double f = axis == 0 ? with_forces.fx[i] : with_forces.fy[i];
        EXPECT_NEAR(f, -grad, 1e-5 * std::max(1.0, std::abs(f))) << normal << " particle " << i;
      }
      ++checked;
    }
    EXPECT_EQ(checked, 40) << normal;
  }
}

TEST(SoftLaws, DampingConservesMomentumAndDissipates) {
  for (const auto& [normal, dissipation] :
       {std::pair{"spring", "dashpot"}, std::pair{"hertz", "kuwabara-kono"}}) {
    ParticleState s = overlapping_state(2000, 0.6, 7);
    ForceField ff;
    testing::select_single(ff, normal, dissipation);
    ff.parameters.set("dissipation.restitution", 0.5);
    ff.parameters.set("dissipation.damping", 20.0);
    const PairTotals t = forces_of(s, ff);
    ASSERT_GT(t.contacts, 100);
    EXPECT_GT(t.dissipated_power, 0.0) << normal;
    double sx = 0, sy = 0, scale = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      sx += s.fx[i];
      sy += s.fy[i];
      scale += std::abs(s.fx[i]) + std::abs(s.fy[i]);
    }
    EXPECT_LT(std::abs(sx), 1e-13 * scale) << normal;
    EXPECT_LT(std::abs(sy), 1e-13 * scale) << normal;
  }
}

// ---- Energy budgets
// ------------------------------------------------------------------------------

// The rms fluctuation of E = KE + PE + W about its mean over `time`, sampled every 0.01, over
// E(0): for a conservative velocity Verlet the integrator's O(dt^2) error (the shadow energy
// differs from the true one by O(dt^2)).
double energy_fluctuation(Simulation& sim, double time) {
  const double e0 = sim.thermo().total_energy;
  const std::int64_t every = std::lround(0.01 / sim.dt());
  double sum = 0.0, sum2 = 0.0;
  const std::int64_t samples = std::lround(time / 0.01);
  for (std::int64_t k = 0; k < samples; ++k) {
    sim.advance(every);
    const double e = sim.thermo().total_energy - e0;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / samples;
  return std::sqrt(std::max(0.0, sum2 / samples - mean * mean)) / e0;
}

TEST(SoftLaws, ElasticGasesConserveEnergyToTheIntegratorsOrder) {
  for (const char* normal : {"spring", "hertz"}) {
    double errors[2];
    int k = 0;
    for (double dt : {5e-4, 2.5e-4}) {
      Simulation sim(testing::gas(2000, 0.3, 51), law_setup(normal, "friction", dt));
      errors[k++] = energy_fluctuation(sim, 3.0);
      EXPECT_GT(sim.thermo().contacts, 0) << normal;
    }
    EXPECT_LT(errors[0], 1e-4) << normal;
    // velocity Verlet: O(dt^2), a ratio of 4
    EXPECT_GT(errors[0] / errors[1], 3.2) << normal << " " << errors[0] << " " << errors[1];
    EXPECT_LT(errors[0] / errors[1], 4.8) << normal << " " << errors[0] << " " << errors[1];
  }
}

// W is the damping's work in each half kick (force/pair_force.hpp), so KE + PE + W is conserved
// to the conservative integrator's error while the gas loses a good part of its energy.
TEST(SoftLaws, DampedGasesCloseTheEnergyBudget) {
  for (const auto& [normal, dissipation] :
       {std::pair{"spring", "dashpot"}, std::pair{"hertz", "kuwabara-kono"}}) {
    double errors[2];
    int k = 0;
    for (double dt : {5e-4, 2.5e-4}) {
      SimulationSetup setup = law_setup(normal, dissipation, dt);
      setup.forces.parameters.set("dissipation.restitution", 0.7);
      setup.forces.parameters.set("dissipation.damping", 15.0);
      Simulation sim(testing::gas(2000, 0.3, 52), setup);
      const double e0 = sim.thermo().total_energy;
      errors[k++] = testing::worst_budget_drift(sim, 2.0);
      ASSERT_FALSE(::testing::Test::HasFailure()) << normal;
      EXPECT_GT(sim.thermo().dissipated_energy, 0.1 * e0) << normal << ": the gas must cool";
    }
    // measured: 5.9e-5 -> 1.5e-5 (spring + dashpot), 1.1e-5 -> 2.8e-6 (Hertz + Kuwabara-Kono)
    EXPECT_LT(errors[0], 2e-4) << normal;
    EXPECT_GT(errors[0] / errors[1], 3.0) << normal << " " << errors[0] << " " << errors[1];
  }
}

}  // namespace
}  // namespace granmd
