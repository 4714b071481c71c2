// Forces against the finite-difference gradient of the energy, momentum conservation with
// friction on, and the neighbour list (fast path) against all pairs (reference).
#include <gtest/gtest.h>

#include <cmath>

#include "granmd/force/force_field.hpp"
#include "granmd/init/initial_state.hpp"
#include "granmd/neighbor/contact_list.hpp"
#include "granmd/neighbor/verlet_builder.hpp"
#include "granmd/observe/thermo.hpp"

namespace granmd {
namespace {

// A dense random configuration with many shell contacts (min distance just above R1).
ParticleState dense_state(std::int64_t n, double density, std::uint64_t seed) {
  ParticleState s = random_initial_state(n, std::sqrt(n / density), 1.02, 1.0, seed);
  Rng rng(seed + 7);
  for (std::size_t i = 0; i < s.size(); ++i) {  // random velocities, not just +-pairs
    s.vx[i] = 2.0 * rng.uniform() - 1.0;
    s.vy[i] = 2.0 * rng.uniform() - 1.0;
  }
  return s;
}

NeighborList fresh_list(const ParticleState& s, double skin) {
  NeighborList l;
  l.cutoff = 1.1;
  l.skin = skin;
  CellList cells;
  build_verlet_list(s, cells, l);
  return l;
}

// Forces over the contact list derived from an outer list (inner skin 0.02).
PairTotals compute(ParticleState& s, const NeighborList& l, const ForceField& ff) {
  ContactList contacts;
  contacts.contact_skin = 0.02;
  contacts.range = l.cutoff + contacts.contact_skin;
  build_contact_list(s, l, contacts);
  PairWorkspace<2> ws;
  return ff.compute(s, contacts, ws);
}

double potential_energy(ParticleState s, const NeighborList& l, const ForceField& ff) {
  return compute(s, l, ff).potential_energy;
}

TEST(Forces, EqualMinusFiniteDifferenceGradientOfEnergy) {
  ParticleState s = dense_state(400, 0.6, 3);
  ForceField ff;  // mu = 0: conservative forces only
  ff.parameters.set("friction.mu", 0.0);
  const NeighborList l = fresh_list(s, 0.3);
  ParticleState with_forces = s;
  const PairTotals t = compute(with_forces, l, ff);
  ASSERT_GT(t.contacts, 50) << "the test needs many contacts";
  const double h = 1e-6;
  int checked = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (with_forces.fx[i] == 0.0 && with_forces.fy[i] == 0.0) continue;
    for (int axis = 0; axis < 2; ++axis) {
      ParticleState plus = s, minus = s;
      (axis == 0 ? plus.x : plus.y)[i] += h;
      (axis == 0 ? minus.x : minus.y)[i] -= h;
      const double grad =
          (potential_energy(plus, l, ff) - potential_energy(minus, l, ff)) / (2 * h);
      const double f = axis == 0 ? with_forces.fx[i] : with_forces.fy[i];
      EXPECT_NEAR(f, -grad, 1e-5 * std::max(1.0, std::abs(f))) << "particle " << i;
    }
    if (++checked >= 40) break;
  }
  EXPECT_GE(checked, 40);
}

TEST(Forces, MomentumConservedToRoundOffWithFriction) {
  for (const char* law : {"cap", "none", "smooth"}) {
    ParticleState s = dense_state(2000, 0.6, 5);
    ForceField ff;
    ff.parameters.set("friction.mu", 0.3);
    ff.parameters.set("friction.regularization", law);
    const NeighborList l = fresh_list(s, 0.3);
    const PairTotals t = compute(s, l, ff);
    ASSERT_GT(t.contacts, 100);
    EXPECT_GT(t.dissipated_power, 0.0);
    double sx = 0, sy = 0, scale = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      sx += s.fx[i];
      sy += s.fy[i];
      scale += std::abs(s.fx[i]) + std::abs(s.fy[i]);
    }
    EXPECT_LT(std::abs(sx), 1e-13 * scale) << law;
    EXPECT_LT(std::abs(sy), 1e-13 * scale) << law;
  }
}

TEST(NeighborList, CellListMatchesAllPairs) {
  for (double density : {0.05, 0.3, 0.55}) {
    ParticleState s = dense_state(3000, density, 11);
    NeighborList fast = fresh_list(s, 0.4);
    NeighborList slow;
    slow.cutoff = 1.1;
    slow.skin = 0.4;
    build_all_pairs_list(s, slow);
    ASSERT_EQ(fast.offset, slow.offset) << density;
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (int k = 0; k < fast.count(i); ++k) {
        ASSERT_EQ(fast.of(i)[k], slow.of(i)[k]) << "particle " << i << " density " << density;
      }
    }
  }
}

TEST(NeighborList, ForcesIndependentOfListAndSkin) {
  ParticleState s = dense_state(2000, 0.55, 13);
  ForceField ff;
  ff.parameters.set("friction.mu", 0.2);
  ParticleState a = s, b = s;
  compute(a, fresh_list(s, 0.1), ff);
  NeighborList slow;
  slow.cutoff = 1.1;
  slow.skin = 0.9;
  build_all_pairs_list(s, slow);
  compute(b, slow, ff);
  EXPECT_EQ(a.fx, b.fx);  // bit for bit: same pairs summed in the same (ascending j) order
  EXPECT_EQ(a.fy, b.fy);
}

}  // namespace
}  // namespace granmd
