#pragma once
// Internal to the config module: the one table of configuration keys.
//
// Every TOML key is listed exactly once, here, next to the Config field it maps to; the force
// laws' own keys come from the laws' declarations (visit_law_keys). Reading a file,
// applying --set overrides, writing to_toml, listing known keys in error messages and the generic
// finiteness check of validate() all walk this table, so a new field needs one new line and can
// not be forgotten by one of them.
#include <algorithm>
#include <concepts>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "granmd/config/config.hpp"

namespace granmd::config_detail {

// The keys the laws declare (model/law_registry.hpp) in `section`, in registry order: a word
// key's field is a std::string, a number key's a double.
template <class C, class Visit>
void visit_law_keys(C& c, std::string_view section, Visit& visit) {
  for (auto& v : c.law_parameters.values()) {
    if (v.spec->section != section) continue;
    if (v.spec->is_word())
      visit(section, v.spec->key, v.word, kNoFacts);
    else
      visit(section, v.spec->key, v.number, kNoFacts);
  }
}

// The sections that hold laws' keys only (not "potential" or "dissipation"), in registry order.
inline const std::vector<std::string_view>& law_only_sections() {
  static const std::vector<std::string_view> sections = [] {
    std::vector<std::string_view> out;
    for (const ParamSpec* p : law_param_specs()) {
      if (p->section == "potential" || p->section == "dissipation") continue;
      if (std::find(out.begin(), out.end(), p->section) == out.end()) out.push_back(p->section);
    }
    return out;
  }();
  return sections;
}

// Calls visit(section, key, field, facts) for every key, in the order of config.hpp (which is
// also the order to_toml writes). C is Config or const Config, so the same table serves readers
// and writers. `facts` (KeyFact bits, config.hpp) say what else may be done with a key: change
// it on a restart, let it differ between the runs of an ensemble, change it after a run (the
// reduction's windows) or on a post-hoc analysis of the trajectory (the frame analysis).
template <class C, class Visit>
requires std::same_as<std::remove_const_t<C>, Config>
void for_each_key(C& c, Visit&& visit) {
  visit("system", "dimension", c.system.dimension, kNoFacts);
  visit("system", "n_particles", c.system.n_particles, kNoFacts);
  visit("system", "number_density", c.system.number_density, kNoFacts);
  visit("system", "box_length", c.system.box_length, kNoFacts);

  visit("potential", "law", c.potential.law, kNoFacts);
  visit("potential", "r1", c.potential.r1, kNoFacts);
  visit("potential", "r2", c.potential.r2, kNoFacts);
  visit_law_keys(c, "potential", visit);
  // The sections only laws' keys are in ([friction], and any a new law declares).
  for (const std::string_view section : law_only_sections()) visit_law_keys(c, section, visit);
  visit("dissipation", "normal", c.dissipation.normal, kNoFacts);
  visit("dissipation", "tangential", c.dissipation.tangential, kNoFacts);
  visit("dissipation", "law", c.dissipation.law, kNoFacts);
  visit_law_keys(c, "dissipation", visit);

  visit("integrator", "dt", c.integrator.dt, kNoFacts);

  visit("neighbor", "skin", c.neighbor.skin, kNoFacts);
  visit("neighbor", "contact_skin", c.neighbor.contact_skin, kNoFacts);
  visit("neighbor", "sort_every", c.neighbor.sort_every, kNoFacts);

  visit("initial", "seed", c.initial.seed, kMayDifferInEnsemble);
  visit("initial", "speed", c.initial.speed, kNoFacts);
  visit("initial", "relax_time", c.initial.relax_time, kNoFacts);
  visit("initial", "file", c.initial.file, kNoFacts);
  visit("initial", "format", c.initial.format, kNoFacts);
  visit("initial", "frame", c.initial.frame, kNoFacts);
  visit("initial", "time", c.initial.time, kNoFacts);

  visit("run", "duration", c.run.duration, kMayChangeOnRestart);
  visit("run", "threads", c.run.threads, kMayChangeOnRestart | kMayDifferInEnsemble);
  visit("run", "adapt_threads", c.run.adapt_threads, kMayChangeOnRestart | kMayDifferInEnsemble);

  visit("output", "thermo_every", c.output.thermo_every, kNoFacts);
  visit("output", "trajectory_times", c.output.trajectory_times, kMayDifferInEnsemble);
  visit("output", "checkpoint_every", c.output.checkpoint_every,
        kMayChangeOnRestart | kMayDifferInEnsemble);
  visit("output", "progress", c.output.progress, kMayChangeOnRestart | kMayDifferInEnsemble);
  visit("output", "formats", c.output.formats, kMayDifferInEnsemble);
  visit("output", "author", c.output.author, kMayChangeOnRestart | kMayDifferInEnsemble);

  visit("analysis", "enabled", c.analysis.enabled, kNoFacts);
  visit("analysis", "cell_side", c.analysis.cell_side, kFrameAnalysis);
  visit("analysis", "lattice", c.analysis.lattice, kFrameAnalysis);
  visit("analysis", "distribution_times", c.analysis.distribution_times, kNoFacts);
  visit("analysis", "times_per_decade", c.analysis.times_per_decade, kNoFacts);
  visit("analysis", "first_time", c.analysis.first_time, kNoFacts);
  visit("analysis", "cluster_cut", c.analysis.cluster_cut, kFrameAnalysis);
  visit("analysis", "haff_start", c.analysis.haff_start, kReductionOnly);
  visit("analysis", "haff_end", c.analysis.haff_end, kReductionOnly);
  visit("analysis", "growth_start", c.analysis.growth_start, kReductionOnly);
  visit("analysis", "growth_end", c.analysis.growth_end, kReductionOnly);
  visit("analysis", "porod_kl_min", c.analysis.porod_kl_min, kReductionOnly);
  visit("analysis", "porod_kmax_fraction", c.analysis.porod_kmax_fraction, kReductionOnly);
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
std::string toml_value(const std::vector<std::string>& v);
std::string toml_value(const std::optional<std::string>& s);  // "(unset)" when unset
inline std::string toml_value(bool b) { return b ? "true" : "false"; }
template <std::integral T>
requires(!std::same_as<T, bool>) std::string toml_value(T v) { return std::to_string(v); }

// A law key's bounds as an expectation: "> 0", ">= 0", "in (0, 1]", with the key's note.
std::string expected_range(const ParamSpec& p);

// The box is specified by at most one of number_density and box_length (both -> InputError);
// shared by the file reader, which rejects a file setting both, and by validate().
void check_box_spec(const SystemConfig& system);

}  // namespace granmd::config_detail
