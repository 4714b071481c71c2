#include "granmd/run/simulation_start.hpp"

#include <cmath>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/force/force_field.hpp"
#include "granmd/init/initial_state.hpp"
#include "granmd/io/h5md.hpp"
#include "granmd/io/trajectory_source.hpp"
#include "granmd/run/memory_estimate.hpp"

namespace granmd {

SimulationSetup simulation_setup(const Config& c) {
  SimulationSetup s;
  // The laws' own keys travel as one block (each law reads its own: model/law_registry.hpp).
  s.forces.contact_distance = c.potential.r1;
  s.forces.shell_edge = c.potential.r2;
  s.forces.parameters = c.law_parameters;
  s.forces.select_laws(c.potential.law, c.dissipation.normal, c.dissipation.tangential);
  s.forces.dt = c.integrator.dt;
  s.skin = c.neighbor.skin;
  s.contact_skin = c.neighbor.contact_skin;
  s.sort_every = c.neighbor.sort_every;
  return s;
}

ParticleState initial_state(Config& c) {
  const double dt = c.integrator.dt;
  ParticleState s;
  if (!c.initial.file.empty()) {
    s = read_initial_file(c.initial);  // H5MD, LAMMPS data or dump (trajectory_source.hpp)
    if (s.dimension != c.system.dimension)
      throw InputError(fmt::format(
          "initial.file = \"{}\" holds a {}D state; system.dimension = {} "
          "(a {}D run) needs a {}D one",
          c.initial.file, s.dimension, c.system.dimension, c.system.dimension, c.system.dimension));
    // The file defines N and the box; the resolved config says so.
    c.system.n_particles = static_cast<std::int64_t>(s.size());
    c.system.box_length = s.box.length;
    c.system.number_density.reset();
    validate(c);
    check_memory(c, c.system.n_particles);
    s.dissipated = 0.0;
  } else {
    check_memory(c, c.system.n_particles);
    s = random_initial_state(c.system.n_particles, c.box_length(), c.potential.r2, c.initial.speed,
                             c.initial.seed, c.system.dimension);
  }
  s.step = -std::llround(c.initial.relax_time / dt);
  s.time = static_cast<double>(s.step) * dt;
  return s;
}

StartedSimulation start_simulation(Config c) {
  ParticleState state = initial_state(c);
  StartedSimulation started{std::move(c), nullptr};
  const Config& config = started.config;
  try {
    started.simulation = make_engine(std::move(state), simulation_setup(config));
    started.simulation->set_dissipation(started.simulation->state().step >= 0);
    if (started.simulation->state().step < 0)
      started.simulation->recompute_forces();  // elastic stage
  } catch (const PhysicsError& e) {
    if (config.initial.file.empty()) throw;
    // A state that is broken before the first step is bad input, not a breakdown of the run:
    // no impact has happened yet, so the message says what the file holds, with its own ids.
    std::string what = e.what();
    what = what.substr(0, what.find(" Hint:"));
    if (e.id_a >= 0) {
      const TrajectoryFormat format =
          parse_trajectory_format(config.initial.format, "initial.format");
      const TrajectoryFormat read_as = format == TrajectoryFormat::automatic
                                           ? detect_trajectory_format(config.initial.file)
                                           : format;
      const bool lammps =
          read_as == TrajectoryFormat::lammps_data || read_as == TrajectoryFormat::lammps_dump;
      // LAMMPS ids are 1..N (the readers require it) and granmd's are the id - 1; other files'
      // particles are numbered 0..N-1 in the file's (id) order.
      what = lammps ? fmt::format("the atoms with LAMMPS ids {} and {} overlap: r = {:.6f}",
                                  e.id_a + 1, e.id_b + 1, e.distance)
                    : fmt::format(
                          "particles {} and {} (0-based, in the file's order) overlap: r = {:.6f}",
                          e.id_a, e.id_b, e.distance);
    }
    const std::string closest =
        config.potential.law == "shell"
            ? fmt::format("potential.r1 = {}", config.potential.r1)
            : fmt::format(
                  "potential.r1 / 2 = {} (half the contact distance of potential.law = "
                  "\"{}\")",
                  0.5 * config.potential.r1, config.potential.law);
    throw InputError(fmt::format(
        "initial.file {}: the state read from it cannot start a run: {} (every pair of disks "
        "must be farther apart than {}; check the file's units and box)",
        config.initial.file, what, closest));
  }
  return started;
}

void advance_through_stages(Engine& sim, std::int64_t steps) {
  const std::int64_t end = sim.state().step + steps;
  while (sim.state().step < end) {
    const std::int64_t step = sim.state().step;
    sim.set_dissipation(step >= 0);
    const std::int64_t until = step < 0 ? std::min<std::int64_t>(0, end) : end;
    sim.advance(until - step);
  }
}

}  // namespace granmd
