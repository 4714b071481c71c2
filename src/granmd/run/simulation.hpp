#pragma once
// The simulation: one state, one force law, one neighbour list, stepped by velocity Verlet.
// System definition (ForceField), mutable state (ParticleState) and integrator (velocity_verlet)
// are kept apart; this class only sequences them. Observers (thermo log, frames, analysis,
// checkpoints) live outside and look at the state between calls of advance().
#include <cstdint>
#include <memory>
#include <vector>

#include "granmd/core/particle_state.hpp"
#include "granmd/force/force_field.hpp"
#include "granmd/integrate/velocity_verlet.hpp"
#include "granmd/neighbor/cell_list.hpp"
#include "granmd/neighbor/contact_list.hpp"
#include "granmd/neighbor/neighbor_list.hpp"
#include "granmd/observe/thermo.hpp"
#include "granmd/run/interleave_schedule.hpp"
#include "granmd/run/timers.hpp"

namespace granmd {

struct SimulationSetup {
  ForceField forces;
  double skin = 0.3;               // outer Verlet skin (cell-list build)
  double contact_skin = 0.05;      // inner skin (contact list, rebuilt from the outer list)
  std::int64_t sort_every = 2000;  // steps between spatial sorts of particle memory (0 = never)
  // Interleave the drift and the force pass block by block when the lists stay valid through
  // the step (run/interleave_schedule.hpp): same bits, less memory traffic. Off: the separate
  // passes, the reference the interleaved step is tested against.
  bool interleave = true;
};

// What the run driver and the Python Simulation use of a simulation of either dimension (the
// calls are per advance() or per observer, never per pair: a virtual call costs nothing here).
class Engine {
 public:
  virtual ~Engine() = default;
  virtual void advance(std::int64_t steps) = 0;
  virtual const ParticleState& state() const = 0;
  virtual const PairTotals& pair_totals() const = 0;
  virtual Thermo thermo() const = 0;
  virtual Timers& timers() = 0;
  virtual double dt() const = 0;
  virtual void set_dissipation(bool on) = 0;
  virtual void recompute_forces() = 0;
};

// D = 2 or 3: the dimension the kernels are compiled for (the state's `dimension` must match).
// Simulation is the 2D one; BasicSimulation<3> runs the same model in 3D.
template <int D>
class BasicSimulation final : public Engine {
 public:
  static constexpr int dimension = D;
  // Builds the neighbour list; computes the forces unless `forces_valid` (a restart, where the
  // checkpoint carries the forces and `totals` of the last step, for a bit-for-bit continuation).
  BasicSimulation(ParticleState state, SimulationSetup setup, bool forces_valid = false,
                  const PairTotals& totals = {});

  // `steps` velocity-Verlet steps; between them the closing and the next opening half kick are
  // applied in one pass. Returns with full-step velocities. Throws PhysicsError on a broken
  // state.
  void advance(std::int64_t steps) override;
  void step() { advance(1); }

  const ParticleState& state() const override { return state_; }
  const PairTotals& pair_totals() const override { return totals_; }
  const NeighborList& neighbor_list() const { return list_; }
  const ContactList& contact_list() const { return contacts_; }
  Thermo thermo() const override { return measure_thermo(state_, totals_); }
  Timers& timers() override { return timers_; }
  std::int64_t interleaved_steps() const { return interleaved_steps_; }  // steps in one pass
  // Of those, the steps that rebuilt the contact list inside the pass.
  std::int64_t interleaved_rebuilds() const { return interleaved_rebuilds_; }
  double dt() const override { return setup_.forces.dt; }
  void set_dissipation(bool on) override { setup_.forces.dissipation_on = on; }

  // Recomputes the forces at the current positions and velocities (after a change of law).
  void recompute_forces() override;

 private:
  double one_step(bool closing_kick_pending);  // returns the drift's max |v|^2
  // The same, interleaved; `rebuild_contacts`: the contact list is rebuilt in the pass.
  double interleaved_step(bool closing_kick_pending, bool rebuild_contacts);
  void account_drift(const DriftStats& drift, double opening_work);
  void rebuild_list();      // outer, then inner
  void rebuild_contacts();  // inner only (or both when the outer list has moved too far)
  void sort_particles();
  // Brings the image counts up to date: each particle's minimum-image displacement since the
  // positions last seen (crossing_ref_) tells whether it crossed the box. Exact while every
  // displacement stays below L/2, which the outer list guarantees: it is called at every outer
  // rebuild (the list is valid only while displacements stay within the skin) and at the end of
  // advance() (observers see current counts). Outside the step loop: no change to the bits or to
  // the hot passes.
  void count_crossings();
  void compute_forces();
  void check_pair_totals() const;
  [[noreturn]] void fail_non_finite() const;

  ParticleState state_;
  SimulationSetup setup_;
  NeighborList list_;
  ContactList contacts_;
  CellList cells_;
  PairTotals totals_;
  PairWorkspace<D> workspace_;
  InterleaveSchedule schedule_;          // the force pass over the contact list
  InterleaveSchedule rebuild_schedule_;  // building the contact list from the outer list
  std::vector<std::int32_t> outer_j_min_, outer_j_max_;  // per contact block (outer list)
  std::vector<double> crossing_ref_x_, crossing_ref_y_, crossing_ref_z_;  // at the last count
  std::int64_t interleaved_steps_ = 0, interleaved_rebuilds_ = 0;
  double next_drift_speed_bound_ = 0.0;  // >= the next drift's max |v| (inside advance())
  Timers timers_;
};

using Simulation = BasicSimulation<2>;

// The simulation of the state's dimension (2 or 3), as BasicSimulation's constructor.
std::unique_ptr<Engine> make_engine(ParticleState state, SimulationSetup setup,
                                    bool forces_valid = false, const PairTotals& totals = {});
extern template class BasicSimulation<2>;
extern template class BasicSimulation<3>;

}  // namespace granmd
