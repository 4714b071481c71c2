// The force laws beyond the paper's (docs/laws.md): the registry and validate() accept exactly
// the same law combinations, and Haff's law with the Enskog cooling rate of inelastic hard disks
// (and Hertz + Kuwabara-Kono's T^(-3/5) instead), each against a reference that does not use the
// code under test. Head-on collisions are in test_law_collisions.cpp, forces and energy budgets
// in test_law_forces.cpp. Units: lengths in R1 (disk diameter D = 1), m = 1, times in tau.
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
