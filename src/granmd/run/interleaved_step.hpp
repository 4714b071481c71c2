#pragma once
// One velocity-Verlet step with the drift and the force pass interleaved block by block
// (the schedule and why: run/interleave_schedule.hpp). Same operations on the same values as
// kick_drift followed by compute_pair_forces, hence the same bits (but for the sign of an
// exactly -0.0 velocity component, see sparse_kick_drift_range). Valid only when the contact
// list stays valid through this drift (the caller checks that from a bound on the drift's
// speed, run/simulation.cpp) and the workspace knows which particles carry a force
// (PairWorkspace::forced_valid).
#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "granmd/force/pair_force.hpp"
#include "granmd/integrate/velocity_verlet.hpp"
#include "granmd/run/interleave_schedule.hpp"

namespace granmd {

struct InterleavedResult {
  DriftStats drift;
  PairTotals totals;
  // Thread 0's seconds in each part, to split the step's wall time in the timing breakdown.
  double drift_seconds = 0.0, force_seconds = 0.0;
};

template <class Friction>
InterleavedResult interleaved_step(ParticleState& s, const ContactList& contacts,
                                   const InterleaveSchedule& schedule, const ShellPotential& pot,
                                   const Friction& friction, double dt, int half_kicks,
                                   PairWorkspace& ws) {
  const std::size_t n = s.size();
  const std::size_t block = ContactList::kBlock;
  ws.prepare(contacts.blocks());
  if (!ws.forced_valid) throw std::logic_error("interleaved step without the forced lists");
  InterleavedResult result;
  double* vx = s.vx.data();
  double* vy = s.vy.data();
  const double* fx = s.fx.data();
  const double* fy = s.fy.data();
  auto forces = [&](std::int32_t b) {
    ws.blocks[b] = pair_forces_block(static_cast<std::size_t>(b), s, contacts, pot, friction,
                                     dt, ws.frictional[b], ws.forced[b], /*forced_valid=*/true);
  };
  auto run_local = [&](int t, DriftStats& drift, double& drift_s, double& force_s) {
    const auto& ready = schedule.local[t];
    std::size_t r = 0;
    for (std::int32_t b = schedule.first_block[t]; b < schedule.first_block[t + 1]; ++b) {
      // The next block's kicks touch scattered lines of v and F: ask for them a block early,
      // so at large N they do not each wait for memory.
      if (b + 1 < schedule.first_block[t + 1]) {
        for (const std::int32_t i : ws.forced[b + 1]) {
          __builtin_prefetch(vx + i, 1);
          __builtin_prefetch(vy + i, 1);
          __builtin_prefetch(fx + i, 0);
          __builtin_prefetch(fy + i, 0);
        }
      }
      const double t0 = omp_get_wtime();
      // Block b's forced list is still the last pass's: its forces are computed after this.
      drift.merge(sparse_kick_drift_range(s, dt, half_kicks, ws.forced[b], b * block,
                                          std::min(n, (b + 1) * block)));
      const double t1 = omp_get_wtime();
      for (; r < ready.size() && ready[r].after_drift == b; ++r) forces(ready[r].force);
      drift_s += t1 - t0;
      force_s += omp_get_wtime() - t1;
    }
  };
  auto run_deferred = [&](int t, double& force_s) {
    const double t0 = omp_get_wtime();
    for (const std::int32_t b : schedule.deferred[t]) forces(b);
    force_s += omp_get_wtime() - t0;
  };

  double max_speed2 = 0.0;
  bool finite = true;
#pragma omp parallel num_threads(schedule.threads) reduction(max : max_speed2) reduction(&& : finite)
  {
    const int t = omp_get_thread_num();
    DriftStats drift;
    double drift_s = 0.0, force_s = 0.0;
    if (omp_get_num_threads() == schedule.threads) {
      run_local(t, drift, drift_s, force_s);
#pragma omp barrier
      run_deferred(t, force_s);
    } else if (t == 0) {
      // The runtime gave fewer threads than asked: one thread does every thread's share, in
      // an order that keeps the rule (all local parts, then all deferred blocks).
      for (int u = 0; u < schedule.threads; ++u) run_local(u, drift, drift_s, force_s);
      for (int u = 0; u < schedule.threads; ++u) run_deferred(u, force_s);
    }
    max_speed2 = std::max(max_speed2, drift.max_speed2);
    finite = finite && drift.finite;
    if (t == 0) {
      result.drift_seconds = drift_s;
      result.force_seconds = force_s;
    }
  }
  result.drift = {max_speed2, finite};
  result.totals = sum_block_totals(ws.blocks);
  return result;
}

}  // namespace granmd
