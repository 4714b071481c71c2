#include "granmd/run/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <omp.h>

#include <fmt/format.h>

#include "granmd/core/error.hpp"
#include "granmd/integrate/velocity_verlet.hpp"
#include "granmd/neighbor/verlet_builder.hpp"
#include "granmd/run/interleaved_step.hpp"

namespace granmd {

template <int D>
BasicSimulation<D>::BasicSimulation(ParticleState state, SimulationSetup setup, bool forces_valid,
                                    const PairTotals& totals)
    : state_(std::move(state)), setup_(setup), totals_(totals) {
  list_.cutoff = setup_.forces.cutoff();
  list_.skin = setup_.skin;
  contacts_.contact_skin = std::min(setup_.contact_skin, 0.5 * setup_.skin);
  contacts_.range = list_.cutoff + contacts_.contact_skin;
  if (state_.dimension != D)
    throw std::invalid_argument(
        fmt::format("Simulation in {}D given a state of dimension {}", D, state_.dimension));
  if (D == 3 && (state_.z.size() != state_.size() || state_.vz.size() != state_.size() ||
                 state_.fz.size() != state_.size()))
    throw std::invalid_argument("Simulation in 3D: z, vz, fz must have one entry per particle");
  if (!state_.has_images()) {
    if (!state_.image_x.empty() || !state_.image_y.empty() || !state_.image_z.empty())
      throw std::invalid_argument(fmt::format(
          "Simulation: the state has {} particles but {} / {} / {} image counts", state_.size(),
          state_.image_x.size(), state_.image_y.size(), state_.image_z.size()));
    state_.image_x.assign(state_.size(), 0);
    state_.image_y.assign(state_.size(), 0);
    if (D == 3) state_.image_z.assign(state_.size(), 0);
  }
  crossing_ref_x_ = state_.x;
  crossing_ref_y_ = state_.y;
  if constexpr (D == 3) crossing_ref_z_ = state_.z;
  // A fresh state starts spatially sorted (a restart keeps the memory order it was saved in).
  if (!forces_valid && setup_.sort_every > 0) sort_particles();
  rebuild_list();
  if (!forces_valid) recompute_forces();
}

template <int D>
void BasicSimulation<D>::advance(std::int64_t steps) {
  if (steps <= 0) return;
  const double dt = setup_.forces.dt;
  {
    ScopedTimer timer(timers_, Activity::integration);
    next_drift_speed_bound_ = std::sqrt(next_drift_speed2_from_full_step<D>(state_, dt));
  }
  for (std::int64_t k = 0; k < steps; ++k) {
    const bool closing_kick_pending = k > 0;
    // A step may interleave drift and forces when it does not sort. Which kind it takes is
    // decided from a bound on the coming drift's displacement: within the contact skin, the
    // plain interleaved step; within the outer skin, the interleaved step that also rebuilds
    // the contact list (possibly a step earlier than the separate passes would, which changes
    // no force: contact_list.hpp); otherwise the separate passes, which make the exact test
    // after the drift and may rebuild the outer list. All paths produce the same bits, so the
    // bound only chooses the fastest one that is safe.
    const bool sorts = setup_.sort_every > 0 && (state_.step + 1) % setup_.sort_every == 0;
    const double move = next_drift_speed_bound_ * dt;
    const bool contacts_hold = contacts_.moved_bound + move <= 0.5 * contacts_.contact_skin;
    const bool outer_holds =
        list_.moved_bound + move <= 0.5 * (list_.skin - contacts_.contact_skin);
    const bool interleave = setup_.interleave && !sorts && workspace_.forced_valid;
    double speed2 = 0.0;
    if (interleave && contacts_hold) {
      speed2 = interleaved_step(closing_kick_pending, /*rebuild_contacts=*/false);
    } else if (interleave && outer_holds) {
      speed2 = interleaved_step(closing_kick_pending, /*rebuild_contacts=*/true);
    } else {
      speed2 = one_step(closing_kick_pending);
    }
    // |v + F dt/2 + F dt/2| <= |v| + dt |F|; the factor covers the rounding of the kicks.
    next_drift_speed_bound_ =
        (std::sqrt(speed2) + dt * std::sqrt(totals_.max_force2)) * (1.0 + 1e-9);
  }
  ScopedTimer timer(timers_, Activity::integration);
  materialize_forces(state_, workspace_);  // observers read F between calls
  half_kick<D>(state_, setup_.forces.dt);  // the last closing kick: full-step velocities
  count_crossings();
}

template <int D>
void BasicSimulation<D>::count_crossings() {
  // x_new - x_ref = d - k L with d the true displacement (|d| < L/2) and k the crossings in +x:
  // k = -nearbyint((x_new - x_ref) / L) exactly, since |x_new - x_ref| < L and |d| < L/2.
  // (Of the forms measured with callgrind this one costs least: ~9 instructions per component.)
  const std::size_t n = state_.size();
  const double inv_length = state_.box.inv_length;
  auto count = [&](std::vector<double>& ref, const std::vector<double>& x,
                   std::vector<std::int32_t>& image) {
    for (std::size_t i = 0; i < n; ++i) {
      image[i] -= static_cast<std::int32_t>(std::nearbyint((x[i] - ref[i]) * inv_length));
      ref[i] = x[i];
    }
  };
  count(crossing_ref_x_, state_.x, state_.image_x);
  count(crossing_ref_y_, state_.y, state_.image_y);
  if constexpr (D == 3) count(crossing_ref_z_, state_.z, state_.image_z);
}

// The same step as one_step() in one interleaved pass (run/interleaved_step.hpp); with
// `rebuild_contacts`, each block's contact pairs are rebuilt from the outer list in the pass,
// just before its forces, following a schedule made from the outer list's ranges.
template <int D>
double BasicSimulation<D>::interleaved_step(bool closing_kick_pending, bool rebuild_contacts) {
  const double dt = setup_.forces.dt;
  const double start = omp_get_wtime();
  const std::size_t n = state_.size();
  const int threads = n > kParallelMin ? omp_get_max_threads() : 1;
  InterleaveSchedule& schedule = rebuild_contacts ? rebuild_schedule_ : schedule_;
  if (rebuild_contacts) {
    if (!schedule.matches(list_.builds, n, threads)) {
      outer_block_ranges(list_, n, outer_j_min_, outer_j_max_);
      build_interleave_schedule(outer_j_min_, outer_j_max_, list_.builds, n, threads, schedule);
    }
    prepare_contact_blocks(n, contacts_);
  } else if (!schedule.matches(contacts_.builds, n, threads)) {
    build_interleave_schedule(contacts_, n, threads, schedule);
  }
  const double opening_work = totals_.opening_work;  // before the step replaces the totals
  const InterleavedResult r =
      setup_.forces.with_laws([&](const auto& normal, const auto& dissipation) {
        auto build_block = [&](std::int32_t b) {
          if (rebuild_contacts)
            build_contact_block(static_cast<std::size_t>(b), state_, list_, contacts_);
        };
        return granmd::interleaved_step<D>(state_, contacts_, schedule, normal, dissipation, dt,
                                           closing_kick_pending ? 2 : 1, workspace_, build_block);
      });
  totals_ = r.totals;
  ++interleaved_steps_;
  account_drift(r.drift, opening_work);
  if (rebuild_contacts) {
    // Built at the positions after this drift, from an outer list that must still hold every
    // pair within the contact range there.
    if (list_.moved_bound > 0.5 * (list_.skin - contacts_.contact_skin)) {
      throw std::logic_error("interleaved rebuild: the outer list went invalid during the drift");
    }
    mark_contacts_built(contacts_);
    ++interleaved_rebuilds_;
  } else if (!contacts_.valid()) {
    throw std::logic_error("interleaved step: the contact list went invalid during the drift");
  }
  // The wall time, split between the parts as thread 0 spent it.
  const double wall = omp_get_wtime() - start;
  const double parts = r.drift_seconds + r.force_seconds + r.before_seconds;
  if (parts > 0.0) {
    timers_.add(Activity::integration, wall * r.drift_seconds / parts);
    timers_.add(Activity::forces, wall * r.force_seconds / parts);
    timers_.add(Activity::neighbor, wall * r.before_seconds / parts);
  } else {
    timers_.add(Activity::integration, wall);  // too short to split
  }
  check_pair_totals();
  state_.dissipated += totals_.closing_work;  // the closing half kick's, applied next
  return r.drift.max_speed2;
}

// What every drift leaves to account for: the opening half kick's friction work, the step
// and time, the broken-state check, the displacement bounds of both lists.
template <int D>
void BasicSimulation<D>::account_drift(const DriftStats& drift, double opening_work) {
  state_.dissipated += opening_work;
  ++state_.step;
  state_.time = static_cast<double>(state_.step) * setup_.forces.dt;  // exact, not accumulated
  if (!drift.finite) fail_non_finite();
  const double moved = std::sqrt(drift.max_speed2) * setup_.forces.dt;
  list_.moved_bound += moved;
  contacts_.moved_bound += moved;
}

// One step without its closing half kick (applied by the next step's pass or by advance()).
// Returns the largest |v|^2 of its drift.
template <int D>
double BasicSimulation<D>::one_step(bool closing_kick_pending) {
  const double dt = setup_.forces.dt;
  DriftStats drift;
  {
    ScopedTimer timer(timers_, Activity::integration);
    materialize_forces(state_, workspace_);  // the dense kicks read the state's F
    drift = kick_drift<D>(state_, dt, closing_kick_pending ? 2 : 1);
    account_drift(drift, totals_.opening_work);
  }
  {
    ScopedTimer timer(timers_, Activity::neighbor);
    if (setup_.sort_every > 0 && state_.step % setup_.sort_every == 0) {
      sort_particles();
      rebuild_list();
    } else if (!contacts_.valid()) {
      rebuild_contacts();
    }
  }
  compute_forces();
  state_.dissipated += totals_.closing_work;  // the closing half kick's, applied next
  return drift.max_speed2;
}

// On a synchronized state (full-step velocities) the next half kick starts from v itself,
// which is the closing-kick expression of the pair loop's work accounting.
template <int D>
void BasicSimulation<D>::recompute_forces() {
  compute_forces();
  totals_.opening_work = totals_.closing_work;
}

template <int D>
void BasicSimulation<D>::rebuild_list() {
  count_crossings();  // the displacements since the last count are within the old list's skin
  build_verlet_list(state_, cells_, list_);
  build_contact_list(state_, list_, contacts_);
}

template <int D>
void BasicSimulation<D>::rebuild_contacts() {
  // The outer list must still hold every pair within the inner range (contact_list.hpp).
  if (list_.moved_bound > 0.5 * (list_.skin - contacts_.contact_skin)) {
    rebuild_list();
  } else {
    build_contact_list(state_, list_, contacts_);
  }
}

template <int D>
void BasicSimulation<D>::compute_forces() {
  {
    ScopedTimer timer(timers_, Activity::forces);
    totals_ = setup_.forces.compute(state_, contacts_, workspace_);
  }
  check_pair_totals();
}

template <int D>
void BasicSimulation<D>::check_pair_totals() const {
  if (totals_.bad_i < 0) return;
  const auto i = static_cast<std::size_t>(totals_.bad_i);
  const auto j = static_cast<std::size_t>(totals_.bad_j);
  if (std::isnan(totals_.bad_r)) fail_non_finite();
  if (setup_.forces.normal_law != NormalLaws::find("shell")) {  // a soft contact law
    throw PhysicsError(
        fmt::format(
            "core overlap at step {} (t = {}): particles {} and {} are at r = {:.6f} <= "
            "potential.r1 / 2 = {}: the overlap reached a disk radius, far beyond the small "
            "overlaps the contact law models; the impact was too fast for the stiffness or the "
            "time step. Hint: reduce integrator.dt (now {}) or the initial speed, or raise "
            "potential.k_n.",
            state_.step, state_.time, state_.id[i], state_.id[j], totals_.bad_r,
            setup_.forces.core(), setup_.forces.dt),
        state_.id[i], state_.id[j], totals_.bad_r);
  }
  throw PhysicsError(
      fmt::format(
          "core overlap at step {} (t = {}): particles {} and {} are at r = {:.6f} <= R1 = {}. "
          "The hard core was crossed, which the potential forbids: the impact was too fast for "
          "the time step. Hint: reduce integrator.dt (now {}) or the initial speed.",
          state_.step, state_.time, state_.id[i], state_.id[j], totals_.bad_r,
          setup_.forces.contact_distance, setup_.forces.dt),
      state_.id[i], state_.id[j], totals_.bad_r);
}

template <int D>
void BasicSimulation<D>::fail_non_finite() const {
  for (std::size_t i = 0; i < state_.size(); ++i) {
    const bool z_finite = D == 2 || (std::isfinite(state_.z[i]) && std::isfinite(state_.vz[i]));
    if (!std::isfinite(state_.x[i]) || !std::isfinite(state_.y[i]) ||
        !std::isfinite(state_.vx[i]) || !std::isfinite(state_.vy[i]) || !z_finite) {
      const std::string z = D == 3 ? fmt::format(", {}", state_.z[i]) : "";
      const std::string vz = D == 3 ? fmt::format(", {}", state_.vz[i]) : "";
      throw PhysicsError(fmt::format(
          "particle {} was lost at step {} (t = {}): position ({}, {}{}), velocity ({}, {}{}) is "
          "not finite. Hint: the integration is unstable; reduce integrator.dt (now {}).",
          state_.id[i], state_.step, state_.time, state_.x[i], state_.y[i], z, state_.vx[i],
          state_.vy[i], vz, setup_.forces.dt));
    }
  }
  throw PhysicsError(fmt::format("non-finite distance at step {}", state_.step));
}

template <int D>
void BasicSimulation<D>::sort_particles() {
  // Memory order follows the cell grid, so neighbours in space are neighbours in memory.
  cells_.build(state_.x, state_.y, state_.z, state_.box, list_.list_range());
  const std::vector<std::int32_t>& order = cells_.order();
  auto permute = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out(v.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
    v.swap(out);
  };
  permute(state_.x);
  permute(state_.y);
  permute(state_.vx);
  permute(state_.vy);
  permute(state_.fx);
  permute(state_.fy);
  permute(state_.id);
  permute(state_.image_x);
  permute(state_.image_y);
  permute(crossing_ref_x_);
  permute(crossing_ref_y_);
  if constexpr (D == 3) {
    permute(state_.z);
    permute(state_.vz);
    permute(state_.fz);
    permute(state_.image_z);
    permute(crossing_ref_z_);
  }
  workspace_.forced_valid = false;  // the forced lists name particles by their old index
}

template class BasicSimulation<2>;
template class BasicSimulation<3>;

std::unique_ptr<Engine> make_engine(ParticleState state, SimulationSetup setup, bool forces_valid,
                                    const PairTotals& totals) {
  if (state.dimension == 3)
    return std::make_unique<BasicSimulation<3>>(std::move(state), setup, forces_valid, totals);
  return std::make_unique<BasicSimulation<2>>(std::move(state), setup, forces_valid, totals);
}

}  // namespace granmd
