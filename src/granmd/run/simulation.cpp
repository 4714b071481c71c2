#include "granmd/run/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "granmd/core/error.hpp"
#include "granmd/integrate/velocity_verlet.hpp"
#include "granmd/neighbor/verlet_builder.hpp"

namespace granmd {

Simulation::Simulation(ParticleState state, SimulationSetup setup, bool forces_valid,
                       const PairTotals& totals)
    : state_(std::move(state)), setup_(setup), totals_(totals) {
  list_.cutoff = setup_.forces.potential.cutoff();
  list_.skin = setup_.skin;
  contacts_.contact_skin = std::min(setup_.contact_skin, 0.5 * setup_.skin);
  contacts_.range = list_.cutoff + contacts_.contact_skin;
  // A fresh state starts spatially sorted (a restart keeps the memory order it was saved in).
  if (!forces_valid && setup_.sort_every > 0) sort_particles();
  rebuild_list();
  if (!forces_valid) recompute_forces();
}

void Simulation::advance(std::int64_t steps) {
  for (std::int64_t k = 0; k < steps; ++k) one_step(/*closing_kick_pending=*/k > 0);
  if (steps > 0) {
    ScopedTimer timer(timers_, Activity::integration);
    half_kick(state_, setup_.forces.dt);  // the last closing kick: full-step velocities
  }
}

// One step without its closing half kick (applied by the next step's pass or by advance()).
void Simulation::one_step(bool closing_kick_pending) {
  const double dt = setup_.forces.dt;
  {
    ScopedTimer timer(timers_, Activity::integration);
    const DriftStats drift = kick_drift(state_, dt, closing_kick_pending ? 2 : 1);
    state_.dissipated += totals_.opening_work;  // the friction work of the opening half kick
    ++state_.step;
    state_.time = static_cast<double>(state_.step) * dt;  // exact, no accumulated rounding
    if (!drift.finite) fail_non_finite();
    const double moved = std::sqrt(drift.max_speed2) * dt;
    list_.moved_bound += moved;
    contacts_.moved_bound += moved;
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
}

// On a synchronized state (full-step velocities) the next half kick starts from v itself,
// which is the closing-kick expression of the pair loop's work accounting.
void Simulation::recompute_forces() {
  compute_forces();
  totals_.opening_work = totals_.closing_work;
}

void Simulation::rebuild_list() {
  build_verlet_list(state_, cells_, list_);
  build_contact_list(state_, list_, contacts_);
}

void Simulation::rebuild_contacts() {
  // The outer list must still hold every pair within the inner range (contact_list.hpp).
  if (list_.moved_bound > 0.5 * (list_.skin - contacts_.contact_skin)) {
    rebuild_list();
  } else {
    build_contact_list(state_, list_, contacts_);
  }
}

void Simulation::compute_forces() {
  ScopedTimer timer(timers_, Activity::forces);
  totals_ = setup_.forces.compute(state_, contacts_, workspace_);
  if (totals_.bad_i < 0) return;
  const auto i = static_cast<std::size_t>(totals_.bad_i);
  const auto j = static_cast<std::size_t>(totals_.bad_j);
  if (std::isnan(totals_.bad_r)) fail_non_finite();
  throw PhysicsError(fmt::format(
      "core overlap at step {} (t = {}): particles {} and {} are at r = {:.6f} <= R1 = {}. "
      "The hard core was crossed, which the potential forbids: the impact was too fast for "
      "the time step. Hint: reduce integrator.dt (now {}) or the initial speed.",
      state_.step, state_.time, state_.id[i], state_.id[j], totals_.bad_r,
      setup_.forces.potential.r1, setup_.forces.dt));
}

void Simulation::fail_non_finite() const {
  for (std::size_t i = 0; i < state_.size(); ++i) {
    if (!std::isfinite(state_.x[i]) || !std::isfinite(state_.y[i]) ||
        !std::isfinite(state_.vx[i]) || !std::isfinite(state_.vy[i])) {
      throw PhysicsError(fmt::format(
          "particle {} was lost at step {} (t = {}): position ({}, {}), velocity ({}, {}) is "
          "not finite. Hint: the integration is unstable; reduce integrator.dt (now {}).",
          state_.id[i], state_.step, state_.time, state_.x[i], state_.y[i], state_.vx[i],
          state_.vy[i], setup_.forces.dt));
    }
  }
  throw PhysicsError(fmt::format("non-finite distance at step {}", state_.step));
}

void Simulation::sort_particles() {
  // Memory order follows the cell grid, so neighbours in space are neighbours in memory.
  cells_.build(state_.x, state_.y, state_.box, list_.list_range());
  const std::vector<std::int32_t>& order = cells_.order();
  auto permute = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out(v.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
    v.swap(out);
  };
  permute(state_.x); permute(state_.y);
  permute(state_.vx); permute(state_.vy);
  permute(state_.fx); permute(state_.fy);
  permute(state_.id);
}

}  // namespace granmd
