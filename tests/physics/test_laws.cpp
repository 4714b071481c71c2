// The force laws beyond the paper's (docs/laws.md), each against a reference that does not use
// the code under test: the exact restitution and contact time of the linear spring-dashpot, an
// RK4 integration (written here) of the Hertz + Kuwabara-Kono contact ODE, Hertz's contact time,
// the friction restitution sqrt((1-mu)/(1+mu)) of any repulsive law, finite-difference
// gradients of the energies, energy budgets, and Haff's law with the Enskog cooling rate of
// inelastic hard disks. Units: lengths in R1 (disk diameter D = 1), m = 1, times in tau.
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

namespace granmd {
namespace {

constexpr double kMeff = 0.5;  // reduced mass of two unit masses

SimulationSetup law_setup(const char* normal, const char* dissipation, double dt) {
  SimulationSetup s = testing::setup_with(0.0, dt);
  testing::select_single(s.forces, normal, dissipation);
  return s;
}

// Two disks of diameter 1 approaching head on along x at relative speed v, 0.002 apart.
ParticleState head_on(double v) {
  ParticleState s = testing::two_disks(v, 0.0);
  s.x = {10.0 - 0.501, 10.0 + 0.501};
  return s;
}

struct Contact {
  double restitution;  // normal relative speed after / before
  double duration;     // time with r < D (steps in contact x dt)
  double depth;        // largest overlap D - r seen at the end of a step
};

Contact collide(const SimulationSetup& setup, double v) {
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

// ---- The registry and the config name the same laws and pairs --------------------------------

TEST(LawRegistry, ValidateAcceptsExactlyTheCombinationsTheEngineDefines) {
  int accepted = 0;
  for (const std::string_view normal : NormalLaws::names) {
    for (const std::string_view damping : DampingLaws::names) {
      for (const std::string_view tangential : TangentialLaws::names) {
        const std::vector<std::string> set = {"potential.law=" + std::string(normal),
                                              "dissipation.normal=" + std::string(damping),
                                              "dissipation.tangential=" + std::string(tangential)};
        bool valid = true;
        try {
          (void)parse_config("", "laws.toml", set);
        } catch (const InputError&) { valid = false; }
        ForceField ff;
        bool defined = true;
        try {
          ff.select_laws(normal, damping, tangential);
        } catch (const InputError&) { defined = false; }
        EXPECT_EQ(valid, defined) << normal << " + " << damping << " + " << tangential;
        accepted += valid ? 1 : 0;
      }
    }
  }
  // tangential none | friction with: shell (no damping), spring (none | dashpot), hertz (none |
  // kuwabara-kono).
  EXPECT_EQ(accepted, 2 + 4 + 4);
  ForceField ff;
  EXPECT_THROW(ff.select_laws("lj", "none", "friction"), InputError);
  EXPECT_THROW(ff.select_laws("shell", "dashpot", "none"), InputError);
  EXPECT_THROW(ff.select_laws("shell", "none", "coulomb"), InputError);
}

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

// ---- Head-on collisions ------------------------------------------------------------------------

// Linear spring: a contact is half a period of m_eff x'' = -k x, so t_c = pi sqrt(m_eff / k)
// and the depth is v sqrt(m_eff / k), at any speed.
TEST(SpringContact, ElasticHeadOnIsAHalfPeriodOfTheOscillator) {
  const double k = 2000.0;
  for (double v : {0.2, 1.0, 3.0}) {
    SimulationSetup setup = law_setup("spring", "friction", 1e-5);
    setup.forces.parameters.set("potential.k_n", k);
    const Contact c = collide(setup, v);
    EXPECT_NEAR(c.restitution, 1.0, 1e-6) << v;
    EXPECT_NEAR(c.duration, std::numbers::pi * std::sqrt(kMeff / k), 2e-5) << v;
    EXPECT_NEAR(c.depth / (v * std::sqrt(kMeff / k)), 1.0, 1e-4) << v;
  }
}

// The dashpot's restitution is exp(-pi zeta / sqrt(1 - zeta^2)) (model/linear_dashpot.hpp);
// gamma_n is set from the configured e, so the measured e must be the configured one, at every
// impact speed. The integrator's error is O(dt): the half-step velocity in the damping force
// and the force's jump at first contact (gamma_n v) both cost ~gamma_n dt / m_eff.
TEST(SpringDashpot, HeadOnRestitutionIsTheConfiguredOneAtEverySpeed) {
  for (double e : {0.3, 0.6, 0.9}) {
    double lowest = 1.0, highest = 0.0;
    for (double v : {0.1, 1.0, 4.0}) {
      SimulationSetup setup = law_setup("spring", "dashpot", 1e-5);
      setup.forces.parameters.set("potential.k_n", 2000.0);
      setup.forces.parameters.set("dissipation.restitution", e);
      const double measured = collide(setup, v).restitution;
      EXPECT_NEAR(measured, e, 3e-4) << "e " << e << " v " << v;  // measured: within 1.8e-4
      lowest = std::min(lowest, measured);
      highest = std::max(highest, measured);
    }
    // Kuwabara-Kono varies by 0.08 over such a range of speeds (below); the dashpot must not.
    EXPECT_LT(highest - lowest, 3e-4) << "e must not depend on the impact speed: " << e;
  }
}

// The error is O(dt) with a sign and size that depend on where the first contact falls within
// a step (the phase of the impact), so it is measured as the largest error over impacts at
// several speeds (several phases): shrinking dt 10x must shrink it at least 5x.
TEST(SpringDashpot, RestitutionErrorShrinksWithDt) {
  const double e = 0.8;
  auto largest_error = [&](double dt) {
    double worst = 0.0;
    for (double v : {0.3, 0.7, 1.0, 2.0, 3.7}) {
      SimulationSetup setup = law_setup("spring", "dashpot", dt);
      setup.forces.parameters.set("dissipation.restitution", e);
      worst = std::max(worst, std::abs(collide(setup, v).restitution - e));
    }
    return worst;
  };
  const double coarse = largest_error(5e-4), fine = largest_error(5e-5);
  EXPECT_GT(coarse, 0.0);
  EXPECT_LT(fine, coarse / 5.0) << coarse << " " << fine;
  EXPECT_LT(coarse, 4e-3);  // ~2 gamma_n dt / m_eff... with gamma_n = 4.5
}

// The same largest error at the default dt and below, for a strongly and a weakly damped dashpot
// (docs/laws.md, "The time step", quotes these numbers): the error grows with gamma_n, i.e. as e
// falls, so a small e needs a smaller dt for the same accuracy.
TEST(SpringDashpot, RestitutionErrorGrowsAsEFalls) {
  auto largest_error = [&](double e, double dt) {
    double worst = 0.0;
    for (double v : {0.3, 0.7, 1.0, 2.0, 3.7}) {
      SimulationSetup setup = law_setup("spring", "dashpot", dt);
      setup.forces.parameters.set("dissipation.restitution", e);
      worst = std::max(worst, std::abs(collide(setup, v).restitution - e) / e);
    }
    return worst;
  };
  double previous = 0.0;
  for (double e : {0.8, 0.5}) {
    const double coarse = largest_error(e, 5e-4), fine = largest_error(e, 5e-5),
                 finest = largest_error(e, 1e-5);
    std::printf(
        "dashpot e = %.1f: largest relative error of e %.3g at dt = 5e-4, %.3g at 5e-5, %.3g at "
        "1e-5\n",
        e, coarse, fine, finest);
    EXPECT_LT(fine, coarse / 5.0) << e;
    EXPECT_LT(finest, fine) << e;
    EXPECT_GT(coarse, previous) << "the error grows as e falls";
    previous = coarse;
  }
}

// Hertz, elastic: the contact lasts t_c = 2 I x_max / v with x_max = (5 m_eff v^2 / (4 k))^(2/5)
// and I = int_0^1 dx / sqrt(1 - x^(5/2)) = sqrt(pi) Gamma(7/5) / Gamma(9/10): from energy
// conservation, (1/2) m_eff x'^2 + (2/5) k x^(5/2) = (1/2) m_eff v^2.
TEST(HertzContact, ElasticHeadOnHasHertzsDepthAndDuration) {
  const double k = 2000.0;
  const double I = std::sqrt(std::numbers::pi) * std::tgamma(1.4) / std::tgamma(0.9);
  for (double v : {0.2, 1.0, 3.0}) {
    SimulationSetup setup = law_setup("hertz", "friction", 1e-5);
    setup.forces.parameters.set("potential.k_n", k);
    const Contact c = collide(setup, v);
    const double depth = std::pow(5.0 * kMeff * v * v / (4.0 * k), 0.4);
    EXPECT_NEAR(c.restitution, 1.0, 1e-6) << v;
    EXPECT_NEAR(c.depth / depth, 1.0, 1e-4) << v;
    EXPECT_NEAR(c.duration, 2.0 * I * depth / v, 2e-5) << v;
  }
}

// The head-on Hertz + Kuwabara-Kono contact, m_eff x'' = -k x^(3/2) - gamma sqrt(x) x' with
// x(0) = 0, x'(0) = v, by classical RK4 at 1e-5 of the elastic contact time, until x < 0 again
// (the exit speed interpolated linearly in the last step); returns -x'(end) / v.
double kuwabara_kono_restitution(double v, double k, double gamma) {
  const double tc = 3.2181 * std::pow(kMeff * kMeff / (k * k * v), 0.2);
  const double h = 1e-5 * tc;
  auto acc = [&](double x, double u) {
    const double s = std::sqrt(std::max(x, 0.0));
    return (-k * x * s - gamma * s * u) / kMeff;
  };
  double x = 0.0, u = v, t = 0.0;
  for (;;) {
    const double k1x = u, k1u = acc(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = acc(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = acc(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = acc(x + h * k3x, u + h * k3u);
    const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double un = u + h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
    t += h;
    if (xn < 0.0 && t > 0.5 * tc) return -(u + x / (x - xn) * (un - u)) / v;
    x = xn;
    u = un;
  }
}

TEST(HertzKuwabaraKono, HeadOnRestitutionMatchesTheContactOdeAndFallsWithSpeed) {
  const double k = 2000.0, gamma = 10.0;
  double previous = 1.0;
  for (double v : {0.1, 0.3, 1.0, 3.0}) {
    SimulationSetup setup = law_setup("hertz", "kuwabara-kono", 1e-5);
    setup.forces.parameters.set("potential.k_n", k);
    setup.forces.parameters.set("dissipation.damping", gamma);
    const double measured = collide(setup, v).restitution;
    const double reference = kuwabara_kono_restitution(v, k, gamma);
    EXPECT_NEAR(measured, reference, 1e-5) << "v " << v;  // measured: within 1e-6
    EXPECT_LT(measured, previous - 0.01) << "e must fall with the impact speed, v " << v;
    previous = measured;
  }
}

// Solid friction along g with any repulsive normal law: head on, friction adds mu F_n while the
// disks approach and subtracts it while they separate, so (1/2) m_eff v^2 = (1 + mu) V_max and
// (1/2) m_eff v'^2 = (1 - mu) V_max: e = sqrt((1 - mu) / (1 + mu)), whatever V.
TEST(SoftLaws, FrictionHeadOnRestitutionIsTheCoulombOne) {
  const double mu = 0.3;
  for (const char* normal : {"spring", "hertz"}) {
    SimulationSetup setup = law_setup(normal, "friction", 1e-5);
    setup.forces.parameters.set("friction.mu", mu);
    EXPECT_NEAR(collide(setup, 1.0).restitution, std::sqrt((1.0 - mu) / (1.0 + mu)), 5e-4)
        << normal;
  }
}

TEST(SoftLaws, OverlapBeyondARadiusStopsTheRun) {
  SimulationSetup setup = law_setup("spring", "friction", 1e-3);
  setup.forces.parameters.set("potential.k_n", 10.0);  // too soft for a relative speed of 10
  Simulation sim(head_on(10.0), setup);
  try {
    for (int k = 0; k < 2000; ++k) sim.step();
    FAIL() << "no error raised";
  } catch (const PhysicsError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("core overlap at step"), std::string::npos) << m;
    EXPECT_NE(m.find("potential.r1 / 2 = 0.5"), std::string::npos) << m;
    EXPECT_NE(m.find("raise potential.k_n"), std::string::npos) << m;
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

// ---- Homogeneous cooling: Haff's law -----------------------------------------------------------

// Enskog theory of inelastic hard disks (d = 2, diameter sigma, unit mass, number density n,
// constant normal restitution e, pair correlation at contact chi). A collision with normal
// relative velocity g.n loses (m/4)(1 - e^2)(g.n)^2. Collisions per unit area and time with
// normal n in d(theta): (n^2/2) chi sigma |g.n| over approaching pairs. For a Maxwellian at T
// (each velocity component of variance T; g's of 2T): int cos^3 over the half circle = 4/3 and
// <|g|^3> = (2T)^(3/2) 3 sqrt(pi/2) = 6 sqrt(pi) T^(3/2), so the energy density nT falls as
//   d(nT)/dt = -(n^2/2) chi sigma (1/4)(1 - e^2)(4/3) 6 sqrt(pi) T^(3/2),
//   dT/dt = -sqrt(pi) n sigma chi (1 - e^2) T^(3/2),
// the d = 2 case of the Enskog cooling rate zeta = (2 pi^((d-1)/2) / (d Gamma(d/2)))
// n sigma^(d-1) chi (1 - e^2) sqrt(T/m) (van Noije and Ernst, Granular Matter 1, 57 (1998);
// Garzo and Dufty, Phys. Rev. E 59, 5895 (1999); Garzo, arXiv:1204.5114 for d dimensions). The
// homogeneous cooling state is not quite Maxwellian: to first Sonine order zeta carries the
// factor 1 + 3 a2/16 with a2 = 16 (1 - e)(1 - 2e^2) / (9 + 24d - e(41 - 8d) + 30 e^2 (1 - e))
// (van Noije and Ernst; -0.027 at e = 0.9, d = 2: a 0.5 % slower cooling). Integrated: Haff's law
// T(t) = T0 / (1 + t/tau)^2 with tau = 2 / (zeta(T0)/sqrt(T0) sqrt(T0)), i.e. T^(-1/2) grows
// linearly in t with slope zeta(T) / (2 T^(1/2)) = sqrt(pi) n sigma chi (1 - e^2)(1 + 3a2/16)/2.
// chi(phi) = (1 - 7 phi / 16) / (1 - phi)^2 is Henderson's for hard disks (Mol. Phys. 30, 971
// (1975)), phi = n pi sigma^2 / 4.
//
// The gas: N = 10000 spring-dashpot disks, k_n = 2e4 (contact time 0.016 tau, 50 steps of
// dt = 3e-4; overlaps ~0.5 % of sigma, so nearly hard), e = 0.9, at n = 0.1 (phi = 0.079,
// chi = 1.141), relaxed elastically for 25 tau (~7 collisions per disk: equal speeds ->
// Maxwellian), then cooled for 0.3 tau_H (22 tau, ~2 collisions per disk: T falls to 0.59 T0,
// before the clustering instability). The slope of T^(-1/2) over that stage, least squares, is
// compared with the theory's. Measured: 0.984 and 0.986 of it for two seeds (a run takes ~6 s).
// At n = 0.3 the same gas cools 3.5 % slower than Enskog: velocity correlations, which Enskog
// neglects, grow with density, and a finite contact time lowers the collision rate (-1.6 % at
// k_n = 2e4 from the mean number of contacts, -4.7 % at k_n = 2000); hence the dilute gas here.
TEST(SpringDashpot, HomogeneousCoolingFollowsHaffsLawWithTheEnskogRate) {
  const double n = 0.1, sigma = 1.0, e = 0.9, dt = 3e-4, d = 2.0;
  const std::int64_t N = 10000;
  SimulationSetup setup = law_setup("spring", "dashpot", dt);
  setup.forces.parameters.set("potential.k_n", 2e4);
  setup.forces.parameters.set("dissipation.restitution", e);
  setup.sort_every = 2000;
  Simulation sim(testing::gas(N, n, 61), setup);
  sim.set_dissipation(false);  // the elastic stage
  sim.advance(std::lround(25.0 / dt));
  EXPECT_NEAR(sim.thermo().kurtosis_vx, 3.0, 0.15) << "relaxed to a Maxwellian";
  sim.set_dissipation(true);
  sim.recompute_forces();

  const double phi = n * std::numbers::pi * sigma * sigma / 4.0;
  const double chi = (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi));
  const double slope_theory = std::sqrt(std::numbers::pi) * n * sigma * chi * (1.0 - e * e) *
                              (1.0 + 3.0 * testing::sonine_a2(e, d) / 16.0) / 2.0;
  double cooled = 0.0;
  const double slope = testing::haff_slope(sim, slope_theory, cooled);
  EXPECT_LT(cooled, 0.65) << "T must have fallen (Haff: 0.59 T0)";
  EXPECT_NEAR(slope / slope_theory, 1.0, 0.03)
      << "measured " << slope << " Enskog " << slope_theory;
}

// Viscoelastic (Kuwabara-Kono) cooling is not Haff's law. For Hertz contacts with KK damping
// the restitution rises towards 1 as impacts slow down: 1 - e ~ v^(1/5) (Brilliantov and
// Poschel, "Kinetic theory of granular gases", ch. 6; Schwager and Poschel, Phys. Rev. E 57, 650
// (1998)). Averaged over a Maxwellian at T, (1 - e^2) ~ T^(1/10), so dT/dt = -B T^(3/2 + 1/10)
// = -B T^(8/5), whose solution T(t) = T0 (1 + t/tau0)^(-5/3) makes T^(-3/5) linear in t, where
// Haff's T^(-1/2) of a constant e is not (T ~ t^(-5/3) late, not t^(-2)). The gas: N = 10 000
// disks at n = 0.1, Hertz k_n = 2e4, damping 20 (e ~ 0.95 at the start), dt = 1e-3, relaxed
// elastically for 15 tau, then cooled for 160 tau (T falls to ~0.15 T0). Measured: the
// least-squares slope of T^(-3/5) on the second half [80, 160] is 0.991 of that on [10, 80]
// (the first-order theory's form), T^(-1/2)'s 0.913 (Haff's form fails by 9 %; a constant e
// would give the opposite, T^(-3/5) accelerating); ~8 s.
TEST(HertzKuwabaraKono, CoolingMakesTMinusThreeFifthsLinearNotHaffs) {
  const double dt = 1e-3;
  SimulationSetup setup = law_setup("hertz", "kuwabara-kono", dt);
  setup.forces.parameters.set("potential.k_n", 2e4);
  setup.forces.parameters.set("dissipation.damping", 20.0);
  setup.sort_every = 2000;
  Simulation sim(testing::gas(10000, 0.1, 61), setup);
  sim.set_dissipation(false);
  sim.advance(std::lround(15.0 / dt));
  sim.set_dissipation(true);
  sim.recompute_forces();
  const double T0 = sim.thermo().temperature;
  std::vector<double> t, T;
  for (int k = 1; k <= 16; ++k) {
    sim.advance(std::lround(10.0 / dt));
    t.push_back(10.0 * k);
    T.push_back(sim.thermo().temperature / T0);
  }
  // Least-squares slope of T^(-p) against t over the samples [from, to).
  auto slope = [&](double p, std::size_t from, std::size_t to) {
    double st = 0, sy = 0, stt = 0, sty = 0;
    const double m = static_cast<double>(to - from);
    for (std::size_t k = from; k < to; ++k) {
      const double y = std::pow(T[k], -p);
      st += t[k];
      sy += y;
      stt += t[k] * t[k];
      sty += t[k] * y;
    }
    return (m * sty - st * sy) / (m * stt - st * st);
  };
  EXPECT_LT(T.back(), 0.25) << "the gas must have cooled";
  const double kk = slope(0.6, 7, 16) / slope(0.6, 0, 8);  // [80, 160] over [10, 80]
  const double haff = slope(0.5, 7, 16) / slope(0.5, 0, 8);
  EXPECT_NEAR(kk, 1.0, 0.04) << "T^(-3/5) must grow linearly";
  EXPECT_LT(haff, 0.95) << "T^(-1/2) must not (Haff's law is for a constant restitution): " << haff;
}

}  // namespace
}  // namespace granmd
