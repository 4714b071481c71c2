#pragma once
// The simulation: one state, one force law, one neighbour list, stepped by velocity Verlet.
// System definition (ForceField), mutable state (ParticleState) and integrator (velocity_verlet)
// are kept apart; this class only sequences them. Observers (thermo log, frames, analysis,
// checkpoints) live outside and look at the state between calls of advance().
#include <cstdint>

#include "granmd/core/particle_state.hpp"
#include "granmd/force/force_field.hpp"
#include "granmd/neighbor/cell_list.hpp"
#include "granmd/neighbor/contact_list.hpp"
#include "granmd/neighbor/neighbor_list.hpp"
#include "granmd/observe/thermo.hpp"
#include "granmd/run/timers.hpp"

namespace granmd {

struct SimulationSetup {
  ForceField forces;
  double skin = 0.3;          // outer Verlet skin (cell-list build)
  double contact_skin = 0.05; // inner skin (contact list, rebuilt from the outer list)
  std::int64_t sort_every = 2000;  // steps between spatial sorts of particle memory (0 = never)
};

class Simulation {
 public:
  // Builds the neighbour list; computes the forces unless `forces_valid` (a restart, where the
  // checkpoint carries the forces and `totals` of the last step, for a bit-for-bit continuation).
  Simulation(ParticleState state, SimulationSetup setup, bool forces_valid = false,
             const PairTotals& totals = {});

  // `steps` velocity-Verlet steps; between them the closing and the next opening half kick are
  // applied in one pass. Returns with full-step velocities. Throws PhysicsError on a broken
  // state.
  void advance(std::int64_t steps);
  void step() { advance(1); }

  const ParticleState& state() const { return state_; }
  const PairTotals& pair_totals() const { return totals_; }
  const NeighborList& neighbor_list() const { return list_; }
  const ContactList& contact_list() const { return contacts_; }
  Thermo thermo() const { return measure_thermo(state_, totals_); }
  Timers& timers() { return timers_; }
  double dt() const { return setup_.forces.dt; }
  void set_friction(bool on) { setup_.forces.friction_on = on; }

  // Recomputes the forces at the current positions and velocities (after a change of law).
  void recompute_forces();

 private:
  void one_step(bool closing_kick_pending);
  void rebuild_list();      // outer, then inner
  void rebuild_contacts();  // inner only (or both when the outer list has moved too far)
  void sort_particles();
  void compute_forces();
  [[noreturn]] void fail_non_finite() const;

  ParticleState state_;
  SimulationSetup setup_;
  NeighborList list_;
  ContactList contacts_;
  CellList cells_;
  PairTotals totals_;
  PairWorkspace workspace_;
  Timers timers_;
};

}  // namespace granmd
