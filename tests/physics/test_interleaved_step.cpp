// The interleaved step (drift and forces block by block, run/interleaved_step.hpp) is a fast
// path: it must give the bits of the separate passes (the reference), for every friction law
// and thread count, through contact-list rebuilds, outer-list rebuilds and sorts.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <set>
#include <vector>

#include "engine_fixtures.hpp"
#include "granmd/force/force_field.hpp"
#include "granmd/neighbor/verlet_builder.hpp"
#include "granmd/run/interleave_schedule.hpp"

namespace granmd {
namespace {

using testing::gas;
using testing::setup_with;

struct Outcome {
  ParticleState state;
  PairTotals totals;
  std::int64_t interleaved = 0, interleaved_rebuilds = 0, contact_builds = 0, list_builds = 0;
};

Outcome run(const char* law, bool interleave, int threads, std::int64_t chunks) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  SimulationSetup setup = setup_with(0.1, 5e-4, law, 300);
  setup.interleave = interleave;
  // 12000 disks: 6 contact blocks, above the size at which loops go parallel.
  Simulation sim(gas(12000, 0.3, 41, 2.0), setup);
  for (std::int64_t c = 0; c < chunks; ++c) sim.advance(250);  // kicks fused within a chunk
  omp_set_num_threads(before);
  return {sim.state(),
          sim.pair_totals(),
          sim.interleaved_steps(),
          sim.interleaved_rebuilds(),
          sim.contact_list().builds,
          sim.neighbor_list().builds};
}

void expect_same_bits(const Outcome& a, const Outcome& b) {
  EXPECT_EQ(a.state.step, b.state.step);
  EXPECT_EQ(a.state.id, b.state.id);
  EXPECT_EQ(a.state.x, b.state.x);
  EXPECT_EQ(a.state.y, b.state.y);
  EXPECT_EQ(a.state.vx, b.state.vx);
  EXPECT_EQ(a.state.vy, b.state.vy);
  EXPECT_EQ(a.state.fx, b.state.fx);
  EXPECT_EQ(a.state.fy, b.state.fy);
  EXPECT_EQ(a.state.dissipated, b.state.dissipated);
  EXPECT_EQ(a.totals.potential_energy, b.totals.potential_energy);
  EXPECT_EQ(a.totals.virial, b.totals.virial);
  EXPECT_EQ(a.totals.contacts, b.totals.contacts);
  EXPECT_EQ(a.contact_builds, b.contact_builds);
  EXPECT_EQ(a.list_builds, b.list_builds);
}

class InterleavedStep : public ::testing::TestWithParam<const char*> {};

TEST_P(InterleavedStep, SameBitsAsSeparatePasses) {
  const Outcome reference = run(GetParam(), /*interleave=*/false, 1, 4);
  ASSERT_EQ(reference.interleaved, 0);
  ASSERT_GT(reference.state.dissipated, 0.0);
  ASSERT_GT(reference.contact_builds, 20);  // the interleaved path must meet rebuilds ...
  ASSERT_GT(reference.list_builds, 4);      // ... of both lists, and sorts (every 300 steps)
  for (int threads : {1, 2, 3}) {
    SCOPED_TRACE(threads);
    const Outcome fast = run(GetParam(), /*interleave=*/true, threads, 4);
    // Most steps take the interleaved path, most contact-list rebuilds too; the other steps
    // rebuild the outer list or sort.
    EXPECT_GT(fast.interleaved, 1000 * 6 / 10);
    EXPECT_GT(fast.interleaved_rebuilds, reference.contact_builds / 2);
    expect_same_bits(reference, fast);
  }
}

INSTANTIATE_TEST_SUITE_P(Laws, InterleavedStep, ::testing::Values("cap", "none", "smooth"));

TEST(InterleavedStep, ElasticSameBitsAsSeparatePasses) {
  // mu = 0 takes the NoFriction evaluator.
  auto go = [](bool interleave) {
    SimulationSetup setup = setup_with(0.0, 5e-4, "cap", 300);
    setup.interleave = interleave;
    Simulation sim(gas(9000, 0.3, 42, 2.0), setup);
    sim.advance(600);
    return sim.state();
  };
  const ParticleState a = go(false), b = go(true);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.fy, b.fy);
}

// A contact list rebuilt inside the interleaved pass is the list the separate build makes at
// the same positions (the positions after the step's drift: advance(1) changes only v after).
TEST(InterleavedStep, RebuildInThePassMakesTheSeparateBuildsList) {
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    Simulation sim(gas(12000, 0.3, 45, 2.0), setup_with(0.1, 5e-4, "cap", 300));
    int compared = 0;
    for (int k = 0; k < 400; ++k) {
      const std::int64_t rebuilds = sim.interleaved_rebuilds();
      sim.advance(1);
      if (sim.interleaved_rebuilds() == rebuilds) continue;
      ContactList separate;
      separate.contact_skin = sim.contact_list().contact_skin;
      separate.range = sim.contact_list().range;
      build_contact_list(sim.state(), sim.neighbor_list(), separate);
      EXPECT_EQ(sim.contact_list().i, separate.i);
      EXPECT_EQ(sim.contact_list().j, separate.j);
      EXPECT_EQ(sim.contact_list().j_min, separate.j_min);
      EXPECT_EQ(sim.contact_list().j_max, separate.j_max);
      ++compared;
    }
    omp_set_num_threads(before);
    EXPECT_GT(compared, 5);
  }
}

// The ranges the rebuild schedule is made from: per contact block, the lowest and highest index
// among the block's particles and all their outer-list partners (a plain scan as reference).
TEST(InterleaveSchedule, OuterBlockRangesCoverEveryOuterPartner) {
  Simulation sim(gas(30000, 0.3, 46, 1.0), setup_with(0.1, 5e-4, "cap", 300));
  const NeighborList& outer = sim.neighbor_list();
  const std::size_t n = sim.state().size();
  std::vector<std::int32_t> lo, hi;
  outer_block_ranges(outer, n, lo, hi);
  const std::size_t block = ContactList::kBlock;
  ASSERT_EQ(lo.size(), (n + block - 1) / block);
  for (std::size_t b = 0; b < lo.size(); ++b) {
    std::int32_t want_lo = static_cast<std::int32_t>(b * block);
    std::int32_t want_hi = static_cast<std::int32_t>(std::min(n, (b + 1) * block) - 1);
    for (std::size_t i = b * block; i < std::min(n, (b + 1) * block); ++i) {
      for (int k = 0; k < outer.count(i); ++k) {
        want_lo = std::min(want_lo, outer.of(i)[k]);
        want_hi = std::max(want_hi, outer.of(i)[k]);
      }
    }
    EXPECT_EQ(lo[b], want_lo) << "block " << b;
    EXPECT_EQ(hi[b], want_hi) << "block " << b;
  }
  // the periodic wrap: the first rows' partners include the last rows'
  EXPECT_GE(hi.front(), static_cast<std::int32_t>(n - block));
}

// The schedule itself: every block's forces are computed exactly once, by the thread that
// drifts it, and never before all the particles they read have drifted.
TEST(InterleaveSchedule, ComputesEveryBlockOnceAfterItsPartnersDrifted) {
  ParticleState s = gas(40000, 0.3, 43, 1.0);
  SimulationSetup setup = setup_with(0.1, 5e-4, "cap", 300);
  Simulation sim(s, setup);
  sim.advance(50);
  const ContactList& c = sim.contact_list();
  const std::size_t n = sim.state().size();
  const auto block = static_cast<std::int32_t>(ContactList::kBlock);
  for (int threads : {1, 2, 3, 7}) {
    SCOPED_TRACE(threads);
    InterleaveSchedule sched;
    build_interleave_schedule(c, n, threads, sched);
    ASSERT_EQ(sched.first_block.front(), 0);
    ASSERT_EQ(sched.first_block.back(), static_cast<std::int32_t>(c.blocks()));
    std::multiset<std::int32_t> seen;
    std::size_t deferred = 0;
    for (int t = 0; t < threads; ++t) {
      const std::int32_t b0 = sched.first_block[t], b1 = sched.first_block[t + 1];
      const std::int32_t p0 = b0 * block, p1 = std::min<std::int32_t>(b1 * block, n);
      std::int32_t last_after = -1;
      for (const auto& r : sched.local[t]) {
        seen.insert(r.force);
        EXPECT_GE(r.force, b0);
        EXPECT_LT(r.force, b1);
        EXPECT_GE(r.after_drift, last_after);  // in drift order
        last_after = r.after_drift;
        EXPECT_LT(r.after_drift, b1);
        // everything the block reads has drifted by then, and lies in this thread's range
        EXPECT_GE(c.j_min[r.force], p0);
        EXPECT_LT(c.j_max[r.force], std::min<std::int32_t>((r.after_drift + 1) * block, p1));
        EXPECT_GE(r.after_drift, r.force);
      }
      for (const std::int32_t b : sched.deferred[t]) {
        seen.insert(b);
        EXPECT_GE(b, b0);
        EXPECT_LT(b, b1);
        ++deferred;
      }
    }
    ASSERT_EQ(seen.size(), c.blocks());
    for (std::int32_t b = 0; b < static_cast<std::int32_t>(c.blocks()); ++b) {
      EXPECT_EQ(seen.count(b), 1u) << "block " << b;
    }
    // The first block has partners in the last rows (periodic wrap): it waits for the last
    // drift (one thread) or for the barrier.
    ASSERT_GE(c.j_max[0], static_cast<std::int32_t>(n) - block);
    if (threads == 1) {
      EXPECT_EQ(deferred, 0u);
      EXPECT_EQ(sched.local[0].back().after_drift, static_cast<std::int32_t>(c.blocks()) - 1);
    } else {
      EXPECT_GE(deferred, 1u);
    }
  }
}

}  // namespace
}  // namespace granmd

namespace granmd {
namespace {

// A dense write zeroes only the forces the last dense write set (PairWorkspace::dense_set),
// and a pass that writes only the lists (the interleaved step's) is brought into the dense
// arrays by materialize_forces. After the particles move, both must leave exactly the forces
// of a pass that zeroes everything, and the forced lists must hold every non-zero force (the
// sparse kicks read them).
TEST(ForcedLists, SparseZeroingGivesTheForcesOfAFullZeroing) {
  ParticleState s = random_initial_state(9000, std::sqrt(9000 / 0.6), 1.02, 1.0, 44);
  NeighborList outer;
  outer.cutoff = 1.1;
  outer.skin = 0.3;
  CellList cells;
  ContactList contacts;
  contacts.contact_skin = 0.05;
  contacts.range = outer.cutoff + contacts.contact_skin;
  ForceField ff;
  ff.parameters.set("friction.mu", 0.2);
  PairWorkspace<2> reused;
  std::int64_t changed = 0;
  for (int round = 0; round < 4; ++round) {
    build_verlet_list(s, cells, outer);
    build_contact_list(s, outer, contacts);
    ParticleState sparse = s, dense = s;
    const bool sparse_zeroing = reused.forced_valid;
    if (round % 2 == 1) {  // lists only, as the interleaved step does, then into the arrays
      const std::vector<double> stale = sparse.fx;
      reused.prepare(contacts.blocks());
      for (std::size_t b = 0; b < contacts.blocks(); ++b) {
        pair_forces_block(b, sparse, contacts,
                          ShellPotential{ff.contact_distance, ff.shell_edge,
                                         ff.parameters.number(kShellAmplitude)},
                          CappedFriction{ff.parameters.number(kFrictionMu), 0.5 / ff.dt}, ff.dt,
                          reused.dissipative[b], reused.forced[b]);
      }
      EXPECT_EQ(sparse.fx, stale);  // untouched
      reused.dense_current = false;
      materialize_forces(sparse, reused);
    } else {
      ff.compute(sparse, contacts, reused);
    }
    PairWorkspace<2> fresh;  // forced_valid = false: zeroes every force
    ff.compute(dense, contacts, fresh);
    EXPECT_EQ(sparse.fx, dense.fx);
    EXPECT_EQ(sparse.fy, dense.fy);
    EXPECT_EQ(round > 0, sparse_zeroing);
    // every non-zero force is listed
    std::vector<char> listed(s.size(), 0);
    for (const auto& block : reused.forced) {
      for (const SparseForce<2>& f : block) {
        listed[f.i] = 1;
        EXPECT_EQ(f.f.x, sparse.fx[f.i]);
        EXPECT_EQ(f.f.y, sparse.fy[f.i]);
      }
    }
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (sparse.fx[i] != 0.0 || sparse.fy[i] != 0.0) {
        EXPECT_TRUE(listed[i]) << "particle " << i;
      }
    }
    // Move the particles (keeping the forces of this pass in the state) so that contacts
    // open and close before the next pass. Not dynamics: a bookkeeping test (a pair pushed
    // inside the core would be skipped by both passes alike).
    for (std::size_t i = 0; i < s.size(); ++i) {
      if ((sparse.fx[i] != 0.0) != (s.fx[i] != 0.0)) ++changed;
      sparse.x[i] = s.box.wrap(sparse.x[i] + 0.03 * sparse.vx[i]);
      sparse.y[i] = s.box.wrap(sparse.y[i] + 0.03 * sparse.vy[i]);
    }
    s = sparse;
  }
  EXPECT_GT(changed, 100);  // particles entered and left contact between passes
}

}  // namespace
}  // namespace granmd
