// Head-on collisions of two disks under each force law (docs/laws.md), against references that
// do not use the code under test: the exact restitution and contact time of the linear
// spring-dashpot (and how its error depends on dt and e), Hertz's contact depth and time, an RK4
// integration (written here) of the Hertz + Kuwabara-Kono contact ODE, the friction restitution
// sqrt((1-mu)/(1+mu)) of any repulsive law, and the error an overlap beyond a radius raises.
// Units: lengths in R1 (disk diameter D = 1), m = 1, times in tau.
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

}  // namespace
}  // namespace granmd
