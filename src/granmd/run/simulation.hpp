#pragma once
// The simulation: one state, one force law, one neighbour list, stepped by velocity Verlet.
// System definition (ForceField), mutable state (ParticleState) and integrator (velocity_verlet)
// are kept apart; this class only sequences them. Observers (thermo log, frames, analysis,
// checkpoints) live outside and look at the state between steps (run/run_driver.cpp).
#include <cstdint>

#include "granmd/core/particle_state.hpp"
#include "granmd/force/force_field.hpp"
#include "granmd/neighbor/cell_list.hpp"
#include "granmd/neighbor/neighbor_list.hpp"
#include "granmd/observe/thermo.hpp"
#include "granmd/run/timers.hpp"

namespace granmd {

struct SimulationSetup {
  ForceField forces;
  double skin = 0.3;
  std::int64_t sort_every = 2000;  // steps between spatial sorts of particle memory (0 = never)
};

class Simulation {
 public:
  // Builds the neighbour list; computes the forces unless `forces_valid` (a restart, where the
  // checkpoint carries the forces and `totals` of the last step, for a bit-for-bit continuation).
  Simulation(ParticleState state, SimulationSetup setup, bool forces_valid = false,
             const PairTotals& totals = {});

  // One velocity-Verlet step. Throws PhysicsError on a broken state.
  void step();

  const ParticleState& state() const { return state_; }
  ParticleState& mutable_state() { return state_; }
  const PairTotals& pair_totals() const { return totals_; }
  const NeighborList& neighbor_list() const { return list_; }
  Thermo thermo() const { return measure_thermo(state_, totals_); }
  Timers& timers() { return timers_; }
  double dt() const { return setup_.forces.dt; }
  void set_friction(bool on) { setup_.forces.friction_on = on; }

  // Recomputes the forces at the current positions and velocities (after a change of law).
  void recompute_forces();

 private:
  void rebuild_list();
  void sort_particles();
  void compute_forces();
  [[noreturn]] void fail_non_finite() const;

  ParticleState state_;
  SimulationSetup setup_;
  NeighborList list_;
  CellList cells_;
  PairTotals totals_;
  Timers timers_;
};

}  // namespace granmd
