#pragma once
// A simulation started from a configuration the way `granmd run` starts one, for every caller
// that steps the engine (the run driver, the Python Simulation): the force law and lists from the
// config, the initial state (random placement with equal speeds, or initial.file) placed at
// t = -initial.relax_time, friction off during that elastic stage and on from t = 0.
#include <cstdint>
#include <memory>

#include "granmd/config/config.hpp"
#include "granmd/core/particle_state.hpp"
#include "granmd/run/simulation.hpp"

namespace granmd {

// The force field and neighbour-list settings of a configuration.
SimulationSetup simulation_setup(const Config& c);

// The initial state at step -round(relax_time / dt). With initial.file the file defines N and
// the box, and `c` is updated to say so (system.n_particles, system.box_length) and validated
// again; the memory estimate is checked before anything large is allocated.
ParticleState initial_state(Config& c);

struct StartedSimulation {
  Config config;                       // resolved: N and the box as the state has them
  std::unique_ptr<Engine> simulation;  // of the configuration's dimension
};

// initial_state + a Simulation with friction set for the state's step. A state read from
// initial.file that cannot start (core overlap, ...) is an InputError naming the file.
StartedSimulation start_simulation(Config c);

// Advances `steps` steps with friction off while step < 0 and on from step 0 exactly (the
// elastic stage ends at t = 0), as the run loop does.
void advance_through_stages(Engine& sim, std::int64_t steps);

}  // namespace granmd
