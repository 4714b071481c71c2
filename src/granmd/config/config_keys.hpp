#pragma once
// Internal to the config module: the one table of configuration keys.
//
// Every TOML key is listed exactly once, here, next to the Config field it maps to. Reading a file,
// applying --set overrides, writing to_toml, listing known keys in error messages and the generic
// finiteness check of validate() all walk this table, so a new field needs one new line and can
// not be forgotten by one of them.
#include <concepts>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "granmd/config/config.hpp"

namespace granmd::config_detail {

// Calls visit(section, key, field) for every key, in the order of config.hpp (which is also the
// order to_toml writes). C is Config or const Config, so the same table serves readers and writers.
template <class C, class Visit>
  requires std::same_as<std::remove_const_t<C>, Config>
void for_each_key(C& c, Visit&& visit) {
  visit("system", "n_particles", c.system.n_particles);
  visit("system", "number_density", c.system.number_density);
  visit("system", "box_length", c.system.box_length);

  visit("potential", "r1", c.potential.r1);
  visit("potential", "r2", c.potential.r2);
  visit("potential", "v0", c.potential.v0);

  visit("friction", "mu", c.friction.mu);
  visit("friction", "regularization", c.friction.regularization);
  visit("friction", "epsilon", c.friction.epsilon);

  visit("integrator", "dt", c.integrator.dt);

  visit("neighbor", "skin", c.neighbor.skin);
  visit("neighbor", "contact_skin", c.neighbor.contact_skin);
  visit("neighbor", "sort_every", c.neighbor.sort_every);

  visit("initial", "seed", c.initial.seed);
  visit("initial", "speed", c.initial.speed);
  visit("initial", "relax_time", c.initial.relax_time);
  visit("initial", "file", c.initial.file);

  visit("run", "duration", c.run.duration);
  visit("run", "threads", c.run.threads);
  visit("run", "adapt_threads", c.run.adapt_threads);

  visit("output", "thermo_every", c.output.thermo_every);
  visit("output", "trajectory_times", c.output.trajectory_times);
  visit("output", "checkpoint_every", c.output.checkpoint_every);
  visit("output", "progress", c.output.progress);

  visit("analysis", "enabled", c.analysis.enabled);
  visit("analysis", "cell_side", c.analysis.cell_side);
  visit("analysis", "lattice", c.analysis.lattice);
  visit("analysis", "distribution_times", c.analysis.distribution_times);
  visit("analysis", "times_per_decade", c.analysis.times_per_decade);
  visit("analysis", "first_time", c.analysis.first_time);
  visit("analysis", "cluster_cut", c.analysis.cluster_cut);
  visit("analysis", "haff_start", c.analysis.haff_start);
  visit("analysis", "haff_end", c.analysis.haff_end);
  visit("analysis", "growth_start", c.analysis.growth_start);
  visit("analysis", "growth_end", c.analysis.growth_end);
  visit("analysis", "porod_kl_min", c.analysis.porod_kl_min);
  visit("analysis", "porod_kmax_fraction", c.analysis.porod_kmax_fraction);
}

// "section.key", the name used in every message.
inline std::string dotted(std::string_view section, std::string_view key) {
  std::string name{section};
  name += '.';
  name += key;
  return name;
}

// Values as TOML writes them; to_toml and the messages of validate() share them, so a message
// shows a value exactly as the user would type it.
std::string toml_value(double v);
std::string toml_value(const std::string& s);
std::string toml_value(const std::vector<double>& v);
inline std::string toml_value(bool b) { return b ? "true" : "false"; }
template <std::integral T>
  requires(!std::same_as<T, bool>)
std::string toml_value(T v) {
  return std::to_string(v);
}

// The box is specified by at most one of number_density and box_length (both -> InputError);
// shared by the file reader, which rejects a file setting both, and by validate().
void check_box_spec(const SystemConfig& system);

}  // namespace granmd::config_detail
