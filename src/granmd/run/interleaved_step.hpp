#pragma once
// One velocity-Verlet step with the drift and the force pass interleaved block by block
// (the schedule and why: run/interleave_schedule.hpp). Same operations on the same values as
// kick_drift followed by compute_pair_forces, hence the same bits (but for the sign of an
// exactly -0.0 velocity component, see sparse_kick_drift_range). Valid only when the contact
// list stays valid through this drift (the caller checks that from a bound on the drift's
// speed, run/simulation.cpp) and the workspace knows which particles carry a force
// (PairWorkspace::forced_valid).
//
// `before_forces(B)` runs just before block B's forces, once B's particles and everything the
// schedule lists for B have drifted: the step that rebuilds the contact list builds block B's
// pairs there (from the outer list, with a schedule made from the outer list's ranges), so the
// rebuild, too, finds its data in cache.
//
// While a block's forces are computed, the next block to drift is requested line by line
// (PrefetchStream): the drift is bound by memory, the pair loop by arithmetic, and this lets
// the two overlap.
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
  double drift_seconds = 0.0, force_seconds = 0.0, before_seconds = 0.0;
};

template <int D, class Normal, class Dissipation, class BeforeForces>
InterleavedResult interleaved_step(ParticleState& s, const ContactList& contacts,
                                   const InterleaveSchedule& schedule, const Normal& normal,
                                   const Dissipation& dissipation, double dt, int half_kicks,
                                   PairWorkspace<D>& ws, BeforeForces&& before_forces) {
  const std::size_t n = s.size();
  const std::size_t block = ContactList::kBlock;
  ws.prepare(contacts.blocks());
  if (!ws.forced_valid) throw std::logic_error("interleaved step without the forced lists");
  InterleavedResult result;
  double* vx = s.vx.data();
  double* vy = s.vy.data();
  struct Seconds {
    double drift = 0.0, force = 0.0, before = 0.0;
  };
  // Block b's forces (after before_forces(b)), with thread 0's time split between the two.
  auto forces = [&](std::int32_t b, PrefetchStream* ahead, Seconds& sec) {
    const double t0 = omp_get_wtime();
    before_forces(b);
    const double t1 = omp_get_wtime();
    ws.blocks[b] = pair_forces_block<D>(static_cast<std::size_t>(b), s, contacts, normal,
                                        dissipation, dt, ws.dissipative[b], ws.forced[b], ahead);
    sec.before += t1 - t0;
    sec.force += omp_get_wtime() - t1;
  };
  auto run_local = [&](int t, DriftStats& drift, Seconds& sec) {
    const auto& ready = schedule.local[t];
    const std::int32_t last = schedule.first_block[t + 1];
    std::size_t r = 0;
    PrefetchStream ahead;
    ahead.written[0] = s.x.data();
    ahead.written[1] = s.y.data();
    ahead.read[0] = vx;
    ahead.read[1] = vy;
    for (std::int32_t b = schedule.first_block[t]; b < last; ++b) {
      const double t0 = omp_get_wtime();
      // Block b's forced list is still the last pass's: its forces are computed after this.
      drift.merge(sparse_kick_drift_range<D>(s, dt, half_kicks, ws.forced[b], b * block,
                                             std::min(n, (b + 1) * block)));
      sec.drift += omp_get_wtime() - t0;
      // The next block streams in while this one's ready forces are computed.
      ahead.next = ahead.end = 0;
      if (b + 1 < last) {
        ahead.next = static_cast<std::size_t>(b + 1) * block;
        ahead.end = std::min(n, static_cast<std::size_t>(b + 2) * block);
      }
      for (; r < ready.size() && ready[r].after_drift == b; ++r) {
        forces(ready[r].force, &ahead, sec);
      }
      ahead.finish();
    }
  };
  auto run_deferred = [&](int t, Seconds& sec) {
    for (const std::int32_t b : schedule.deferred[t]) forces(b, nullptr, sec);
  };

  double max_speed2 = 0.0;
  bool finite = true;
#pragma omp parallel num_threads(schedule.threads) reduction(max : max_speed2) reduction(&& : finite)
  {
    const int t = omp_get_thread_num();
    DriftStats drift;
    Seconds sec;
    if (omp_get_num_threads() == schedule.threads) {
      run_local(t, drift, sec);
#pragma omp barrier
      run_deferred(t, sec);
    } else if (t == 0) {
      // The runtime gave fewer threads than asked: one thread does every thread's share, in
      // an order that keeps the rule (all local parts, then all deferred blocks).
      for (int u = 0; u < schedule.threads; ++u) run_local(u, drift, sec);
      for (int u = 0; u < schedule.threads; ++u) run_deferred(u, sec);
    }
    max_speed2 = std::max(max_speed2, drift.max_speed2);
    finite = finite && drift.finite;
    if (t == 0) {
      result.drift_seconds = sec.drift;
      result.force_seconds = sec.force;
      result.before_seconds = sec.before;
    }
  }
  result.drift = {max_speed2, finite};
  ws.dense_current = false;  // the forces are in the lists only (materialize_forces)
  result.totals = sum_block_totals(ws.blocks);
  return result;
}

}  // namespace granmd
