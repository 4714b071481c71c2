// The engine in three dimensions (BasicSimulation<3>): the same kernels compiled for D = 3,
// each checked against an independent reference: the cell-list neighbour list against all
// pairs, the forces against a direct sum over all pairs and against the gradient of the energy,
// momentum and the energy budget KE + PE + W, a head-on collision of a spring-dashpot pair along
// an oblique axis against the configured restitution, and the homogeneous cooling of a
// spring-dashpot gas against the Enskog cooling rate of inelastic hard spheres.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <omp.h>

#include "engine_fixtures.hpp"
#include "granmd/force/force_field.hpp"
#include "granmd/neighbor/verlet_builder.hpp"

namespace granmd::testing {
namespace {

using Simulation3 = BasicSimulation<3>;

// N spheres at number density n (per R1^3), placed at r >= R2, equal speeds.
ParticleState gas3(std::int64_t N, double n, std::uint64_t seed, double speed = 1.0) {
  return random_initial_state(N, std::cbrt(static_cast<double>(N) / n), 1.1, speed, seed, 3);
}

SimulationSetup law_setup3(const char* normal, const char* dissipation, double dt) {
  SimulationSetup s = setup_with(0.0, dt);
  testing::select_single(s.forces, normal, dissipation);
  return s;
}

TEST(ThreeDimensions, InitialStateIsSeparatedWithZeroMomentumAndEqualSpeeds) {
  const ParticleState s = gas3(1001, 0.2, 5, 1.5);  // odd: one triple
  ASSERT_EQ(s.dimension, 3);
  ASSERT_EQ(s.z.size(), s.size());
  double px = 0, py = 0, pz = 0, zmin = 1e300, zmax = -1e300;
  for (std::size_t i = 0; i < s.size(); ++i) {
    px += s.vx[i];
    py += s.vy[i];
    pz += s.vz[i];
    EXPECT_NEAR(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i], 2.25, 1e-12);
    zmin = std::min(zmin, s.z[i]);
    zmax = std::max(zmax, s.z[i]);
  }
  EXPECT_NEAR(px, 0.0, 1e-12);
  EXPECT_NEAR(py, 0.0, 1e-12);
  EXPECT_NEAR(pz, 0.0, 1e-12);
  EXPECT_GE(zmin, 0.0);
  EXPECT_LT(zmax, s.box.length);
  EXPECT_GT(zmax - zmin, 0.8 * s.box.length);  // spread through the cube, not a plane
  double closest2 = 1e300;                     // brute force over all pairs
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const double dx = s.box.minimum_image(s.x[i] - s.x[j]);
      const double dy = s.box.minimum_image(s.y[i] - s.y[j]);
      const double dz = s.box.minimum_image(s.z[i] - s.z[j]);
      closest2 = std::min(closest2, dx * dx + dy * dy + dz * dz);
    }
  EXPECT_GE(std::sqrt(closest2), 1.1);
  // Isotropic directions: each component's mean square is a third of v^2 (1001 draws: ~5 %).
  double sz2 = 0;
  for (double v : s.vz) sz2 += v * v;
  EXPECT_NEAR(sz2 / static_cast<double>(s.size()), 0.75, 0.06);
}

TEST(ThreeDimensions, CellListMatchesAllPairs) {
  for (double n : {0.05, 0.3}) {  // a large box, and one of a few cells per side
    ParticleState s = gas3(3000, n, 9);
    NeighborList fast, slow;
    fast.cutoff = slow.cutoff = 1.1;
    fast.skin = slow.skin = 0.3;
    CellList cells;
    build_verlet_list(s, cells, fast);
    build_all_pairs_list(s, slow);
    EXPECT_EQ(fast.offset, slow.offset) << n;
    EXPECT_EQ(fast.neighbors, slow.neighbors) << n;
    EXPECT_GT(slow.neighbors.size(), 0u);
  }
}

// The engine's 3D forces against a direct sum over all pairs of the shell law (the same pairs in
// the same ascending-j order, so equal to the last bit), after the gas has moved for a while.
TEST(ThreeDimensions, ForcesEqualADirectSumOverAllPairs) {
  Simulation3 sim(gas3(1500, 0.4, 3, 1.0), setup_with(0.1, 5e-4, "cap", 500));
  sim.advance(3000);
  const ParticleState& s = sim.state();
  const ShellPotential shell;
  std::size_t forced = 0;
  // Elastic forces at the final state: the engine (friction off) against the direct sum.
  Simulation3 elastic(s, setup_with(0.0, 5e-4, "cap", 0));
  const ParticleState& e = elastic.state();
  for (std::size_t i = 0; i < e.size(); ++i) {
    Vec<3> f;
    for (std::size_t j = 0; j < e.size(); ++j) {
      if (j == i) continue;
      PairGeometry<3> p;
      p.d = {e.box.minimum_image(e.x[i] - e.x[j]), e.box.minimum_image(e.y[i] - e.y[j]),
             e.box.minimum_image(e.z[i] - e.z[j])};
      const double r2 = dot(p.d, p.d);
      if (!(r2 < shell.cutoff2())) continue;
      p.r = std::sqrt(r2);
      f += shell.force(p).f;
    }
    ASSERT_EQ(e.fx[i], f.x) << i;
    ASSERT_EQ(e.fy[i], f.y) << i;
    ASSERT_EQ(e.fz[i], f.z) << i;
    forced += nonzero(f) ? 1 : 0;
  }
  EXPECT_GT(forced, 20u) << "contacts must exist for the test to mean anything";
}

// F = -grad PE, by central differences in z (the component 2D never had), for a few spheres.
TEST(ThreeDimensions, ForcesAreMinusTheGradientOfTheEnergy) {
  ParticleState s = gas3(800, 0.5, 21, 1.0);
  Simulation3 moved(s, setup_with(0.0, 5e-4, "cap", 0));
  moved.advance(2000);  // shells overlapping somewhere
  const ParticleState base = moved.state();
  auto energy = [&](const ParticleState& st) {
    Simulation3 sim(st, setup_with(0.0, 5e-4, "cap", 0));
    return sim.pair_totals().potential_energy;
  };
  int checked = 0;
  for (std::size_t i = 0; i < base.size() && checked < 6; ++i) {
    if (base.fz[i] == 0.0) continue;
    const double h = 1e-6;
    ParticleState plus = base, minus = base;
    plus.z[i] = base.box.wrap(base.z[i] + h);
    minus.z[i] = base.box.wrap(base.z[i] - h);
    const double gradient = (energy(plus) - energy(minus)) / (2 * h);
    EXPECT_NEAR(base.fz[i], -gradient, 1e-5 * std::max(1.0, std::abs(base.fz[i]))) << i;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(ThreeDimensions, MomentumAndEnergyBudgetAreConservedWithFriction) {
  Simulation3 sim(gas3(2000, 0.3, 8, 1.0), setup_with(0.2, 5e-4, "cap", 700));
  const double drift = worst_budget_drift(sim, 6.0);
  EXPECT_LT(drift, 2e-4) << "KE + PE + W";
  const ParticleState& s = sim.state();
  double px = 0, py = 0, pz = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    px += s.vx[i];
    py += s.vy[i];
    pz += s.vz[i];
  }
  EXPECT_NEAR(px, 0.0, 1e-10);
  EXPECT_NEAR(py, 0.0, 1e-10);
  EXPECT_NEAR(pz, 0.0, 1e-10);
  EXPECT_GT(s.dissipated, 0.0);
  // Thread count does not change a bit (the 2D guarantee, in 3D).
  Simulation3 one(gas3(2000, 0.3, 8, 1.0), setup_with(0.2, 5e-4, "cap", 700));
  {
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    one.advance(std::lround(6.0 / 5e-4));
    omp_set_num_threads(threads);
  }
  EXPECT_EQ(one.state().x, s.x);
  EXPECT_EQ(one.state().vz, s.vz);
}

// Two spheres of diameter 1 approaching head on along the unit axis a = (1, 2, 2)/3, 0.002
// apart at first contact distance + 0.002, at relative speed v: the normal relative speed after
// the contact over that before is the configured restitution (model/linear_dashpot.hpp).
double oblique_restitution(double e, double v) {
  SimulationSetup setup = law_setup3("spring", "dashpot", 1e-5);
  setup.forces.parameters.set("potential.k_n", 2000.0);
  setup.forces.parameters.set("dissipation.restitution", e);
  ParticleState s;
  s.dimension = 3;
  s.box = Box(20.0);
  s.resize(2);
  s.id = {0, 1};
  const double a[3] = {1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0}, half = 0.501;
  s.x = {10.0 - half * a[0], 10.0 + half * a[0]};
  s.y = {10.0 - half * a[1], 10.0 + half * a[1]};
  s.z = {10.0 - half * a[2], 10.0 + half * a[2]};
  s.vx = {0.5 * v * a[0], -0.5 * v * a[0]};
  s.vy = {0.5 * v * a[1], -0.5 * v * a[1]};
  s.vz = {0.5 * v * a[2], -0.5 * v * a[2]};
  Simulation3 sim(s, setup);
  bool touched = false;
  for (int k = 0; k < 10000000; ++k) {
    sim.step();
    const bool contact = sim.pair_totals().contacts > 0;
    touched = touched || contact;
    if (touched && !contact) break;
  }
  EXPECT_TRUE(touched);
  const ParticleState& f = sim.state();
  const double gn = (f.vx[1] - f.vx[0]) * a[0] + (f.vy[1] - f.vy[0]) * a[1] +
                    (f.vz[1] - f.vz[0]) * a[2];  // > 0: separating
  return gn / v;
}

TEST(ThreeDimensions, ObliqueHeadOnRestitutionIsTheConfiguredOne) {
  for (double e : {0.5, 0.9})
    for (double v : {0.2, 2.0}) EXPECT_NEAR(oblique_restitution(e, v), e, 3e-4) << e << " " << v;
}

// Homogeneous cooling in 3D: the Enskog cooling rate of inelastic hard spheres (the formula and
// its sources: tests/physics/test_laws.cpp, "Haff's law"), for d = 3:
//   zeta = (4 sqrt(pi) / 3) n sigma^2 chi (1 - e^2) sqrt(T) (1 + 3 a2 / 16)
// (the d-dimensional rate 2 pi^((d-1)/2) / (d Gamma(d/2)) n sigma^(d-1) chi (1 - e^2) sqrt(T)),
// a2 = 16 (1 - e)(1 - 2 e^2) / (81 - 17 e + 30 e^2 (1 - e)) (-0.0146 at e = 0.9), chi the
// Carnahan-Starling contact value (1 - phi/2) / (1 - phi)^3, phi = n pi sigma^3 / 6. T^(-1/2)
// grows linearly with slope zeta / (2 sqrt(T)). The gas: N = 10 000 spheres at n = 0.1
// (phi = 0.052, chi = 1.082), k_n = 2e4, e = 0.9, relaxed elastically for 15 tau (~6.5
// collisions per sphere), then cooled for 0.3 tau_H.
TEST(ThreeDimensions, SpringDashpotGasCoolsByHaffsLawWithTheEnskogRate) {
  const double n = 0.1, sigma = 1.0, e = 0.9, dt = 3e-4;
  SimulationSetup setup = law_setup3("spring", "dashpot", dt);
  setup.forces.parameters.set("potential.k_n", 2e4);
  setup.forces.parameters.set("dissipation.restitution", e);
  setup.sort_every = 2000;
  Simulation3 sim(gas3(10000, n, 61), setup);
  sim.set_dissipation(false);
  sim.advance(std::lround(15.0 / dt));
  EXPECT_NEAR(sim.thermo().kurtosis_vx, 3.0, 0.15) << "relaxed to a Maxwellian";
  sim.set_dissipation(true);
  sim.recompute_forces();

  const double phi = n * std::numbers::pi * sigma * sigma * sigma / 6.0;
  const double chi = (1.0 - 0.5 * phi) / std::pow(1.0 - phi, 3);
  const double slope_theory = 2.0 * std::sqrt(std::numbers::pi) / 3.0 * n * sigma * sigma * chi *
                              (1.0 - e * e) * (1.0 + 3.0 * sonine_a2(e, 3.0) / 16.0);
  double cooled = 0.0;
  const double slope = haff_slope(sim, slope_theory, cooled);
  EXPECT_LT(cooled, 0.65) << "T must have fallen (Haff: 0.59 T0)";
  EXPECT_NEAR(slope / slope_theory, 1.0, 0.03)
      << "measured " << slope << " Enskog " << slope_theory;
}

TEST(ThreeDimensions, AStateOfTheOtherDimensionIsRefused) {
  EXPECT_THROW(Simulation3(gas(100, 0.1, 1), setup_with(0.0, 5e-4)), std::invalid_argument);
  EXPECT_THROW(Simulation(gas3(100, 0.1, 1), setup_with(0.0, 5e-4)), std::invalid_argument);
}

}  // namespace
}  // namespace granmd::testing
