// The two dissipation slots at once (normal damping + the friction force, docs/laws.md "Slots"):
// an oblique two-disk collision of a spring + dashpot + solid friction pair against the contact
// ODE integrated here by RK4 (independent of the engine: no evaluator, no pair loop), the
// energy budget KE + PE + W of a gas with both slots active, and the summed evaluator equal to
// the sum of its two parts. Units: lengths in R1 (D = 1), m = 1, times in tau.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "granmd/force/force_field.hpp"
#include "granmd/model/law_registry.hpp"

#include "engine_fixtures.hpp"

namespace granmd {
namespace {

constexpr double kMeff = 0.5;  // reduced mass of two unit masses

// The relative motion d = r_i - r_j, g = d' of two unit disks in contact (|d| < 1): the force
// on i is F = k_n delta n - gamma_n (g.n) n - mu k_n delta g/|g| (the spring, the dashpot and
// the paper's friction, whose |F_n| is the spring's force), and m_eff d'' = F.
struct Pair {
  double dx, dy, gx, gy;
};

Pair rate(const Pair& p, double k_n, double gamma_n, double mu) {
  const double r = std::hypot(p.dx, p.dy);
  if (r >= 1.0) return {p.gx, p.gy, 0.0, 0.0};
  const double nx = p.dx / r, ny = p.dy / r;
  const double fn = k_n * (1.0 - r);
  const double gn = p.gx * nx + p.gy * ny;
  const double g = std::hypot(p.gx, p.gy);
  const double s = g > 0.0 ? mu * fn / g : 0.0;
  const double fx = (fn - gamma_n * gn) * nx - s * p.gx;
  const double fy = (fn - gamma_n * gn) * ny - s * p.gy;
  return {p.gx, p.gy, fx / kMeff, fy / kMeff};
}

// RK4 from first contact until the disks separate; the outgoing relative velocity.
std::array<double, 2> reference_collision(double v, double b, double k_n, double gamma_n,
                                          double mu) {
  // At contact |d| = 1 with impact parameter b (the offset across g).
  Pair p{-std::sqrt(1.0 - b * b), -b, v, 0.0};  // d = r_i - r_j: i on the left, moving right
  const double h = 2e-6;
  for (int k = 0; k < 10000000; ++k) {
    auto add = [](const Pair& a, const Pair& da, double t) {
      return Pair{a.dx + t * da.dx, a.dy + t * da.dy, a.gx + t * da.gx, a.gy + t * da.gy};
    };
    const Pair k1 = rate(p, k_n, gamma_n, mu);
    const Pair k2 = rate(add(p, k1, h / 2), k_n, gamma_n, mu);
    const Pair k3 = rate(add(p, k2, h / 2), k_n, gamma_n, mu);
    const Pair k4 = rate(add(p, k3, h), k_n, gamma_n, mu);
    p.dx += h / 6 * (k1.dx + 2 * k2.dx + 2 * k3.dx + k4.dx);
    p.dy += h / 6 * (k1.dy + 2 * k2.dy + 2 * k3.dy + k4.dy);
    p.gx += h / 6 * (k1.gx + 2 * k2.gx + 2 * k3.gx + k4.gx);
    p.gy += h / 6 * (k1.gy + 2 * k2.gy + 2 * k3.gy + k4.gy);
    if (k > 10 && std::hypot(p.dx, p.dy) >= 1.0) break;
  }
  return {p.gx, p.gy};
}

SimulationSetup spring_dashpot_friction(double restitution, double mu, double dt) {
  SimulationSetup setup = testing::setup_with(mu, dt, "none");  // the paper's law exactly
  setup.forces.select_laws("spring", "dashpot", "friction");
  setup.forces.parameters.set("dissipation.restitution", restitution);
  return setup;
}

// Oblique impacts (b = 0.3, 0.6 of a diameter) at two speeds: the engine's outgoing relative
// velocity equals the RK4 integration of the contact ODE above to the integrator's O(dt) error
// (the dashpot and the friction read the half-step velocities). Measured at dt = 1e-5: within
// 4.6e-5 v in both components (asserted: 2e-4 v); both slots act (each alone ends 0.13-0.24 v
// away from the combined reference).
TEST(LawCombinations, ObliqueSpringDashpotFrictionCollisionMatchesTheContactOde) {
  const double k_n = 2000.0, e = 0.8, mu = 0.2, dt = 1e-5;
  const double gamma_n = dashpot_damping(e, k_n);
  for (const double v : {0.5, 2.0}) {
    for (const double b : {0.3, 0.6}) {
      ParticleState s = testing::two_disks(v, b);
      s.x = {10.0 - 0.5 * std::sqrt(1.0 - b * b) - 0.001,
             10.0 + 0.5 * std::sqrt(1.0 - b * b) + 0.001};
      Simulation sim(s, spring_dashpot_friction(e, mu, dt));
      bool touched = false;
      for (int k = 0; k < 2000000; ++k) {
        sim.step();
        const bool contact = sim.pair_totals().contacts > 0;
        if (touched && !contact) break;
        touched = touched || contact;
      }
      ASSERT_TRUE(touched);
      const double gx = sim.state().vx[0] - sim.state().vx[1];
      const double gy = sim.state().vy[0] - sim.state().vy[1];
      const auto want = reference_collision(v, b, k_n, gamma_n, mu);
      EXPECT_NEAR(gx, want[0], 2e-4 * v) << "v " << v << " b " << b;
      EXPECT_NEAR(gy, want[1], 2e-4 * v) << "v " << v << " b " << b;
      // Each slot on its own is far from the combined reference: both acted.
      const auto damping_only = reference_collision(v, b, k_n, gamma_n, 0.0);
      const auto friction_only = reference_collision(v, b, k_n, 0.0, mu);
      EXPECT_GT(std::hypot(want[0] - damping_only[0], want[1] - damping_only[1]), 0.1 * v);
      EXPECT_GT(std::hypot(want[0] - friction_only[0], want[1] - friction_only[1]), 0.1 * v);
    }
  }
}

// W sums the work of both slots' forces in each half kick (force/pair_force.hpp), so KE + PE + W
// is conserved to the conservative integrator's O(dt^2) error with both slots on.
TEST(LawCombinations, DampingPlusFrictionGasClosesTheEnergyBudget) {
  double errors[2];
  int k = 0;
  for (const double dt : {5e-4, 2.5e-4}) {
    SimulationSetup setup = spring_dashpot_friction(0.7, 0.2, dt);
    setup.forces.parameters.set("friction.regularization", "cap");
    Simulation sim(testing::gas(2000, 0.3, 61), setup);
    const double e0 = sim.thermo().total_energy;
    errors[k++] = testing::worst_budget_drift(sim, 2.0);
    ASSERT_FALSE(::testing::Test::HasFailure());
    EXPECT_GT(sim.thermo().dissipated_energy, 0.1 * e0) << "the gas must cool";
  }
  EXPECT_LT(errors[0], 2e-4);
  EXPECT_GT(errors[0] / errors[1], 3.0) << errors[0] << " " << errors[1];
}

// The summed evaluator is the sum of its parts, and an inactive slot leaves the other
// evaluator itself (the paper's friction alone is CappedFriction, the loop it always had).
TEST(LawCombinations, TheSumOfTwoSlotsIsTheSumOfTheirForcesAndPowers) {
  PairGeometry<2> p;
  p.d = {0.8, 0.3};
  p.r = std::hypot(0.8, 0.3);
  p.g = {-1.2, 0.5};
  const SpringContact spring{{1.0, 2000.0}};
  const NormalForce<2> n = spring.force(p);
  const LinearDashpot dashpot{3.0};
  const PaperFriction friction{0.2};
  with_sum(dashpot, friction, [&](const auto& both) {
    const DissipativeForce<2> sum = both.force(p, n);
    const DissipativeForce<2> a = dashpot.force(p, n), b = friction.force(p, n);
    EXPECT_EQ(sum.f.x, a.f.x + b.f.x);
    EXPECT_EQ(sum.f.y, a.f.y + b.f.y);
    EXPECT_EQ(sum.power, a.power + b.power);
    EXPECT_GT(a.power, 0.0);
    EXPECT_GT(b.power, 0.0);
  });
  with_sum(NoDissipation{}, CappedFriction{0.1, 1000.0}, [](const auto& alone) {
    EXPECT_TRUE((std::is_same_v<std::decay_t<decltype(alone)>, CappedFriction>));
  });
  with_sum(LinearDashpot{1.0}, NoDissipation{}, [](const auto& alone) {
    EXPECT_TRUE((std::is_same_v<std::decay_t<decltype(alone)>, LinearDashpot>));
  });
}

}  // namespace
}  // namespace granmd
