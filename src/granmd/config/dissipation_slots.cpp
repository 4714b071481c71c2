#include "granmd/config/dissipation_slots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string_view>

#include "granmd/config/config_keys.hpp"
#include "granmd/core/error.hpp"

namespace granmd::config_detail {
namespace {

// The old names and the slots they mean. This list is frozen: new laws are named by the slot
// keys only.
struct LegacyLaw {
  std::string_view name, normal, tangential;
};
constexpr LegacyLaw kLegacyLaws[] = {
    {"friction", "none", "friction"},
    {"dashpot", "dashpot", "none"},
    {"kuwabara-kono", "kuwabara-kono", "none"},
};

const LegacyLaw& legacy_law(const std::string& name) {
  for (const LegacyLaw& l : kLegacyLaws)
    if (l.name == name) return l;
  std::string names;
  for (const LegacyLaw& l : kLegacyLaws)
    names += (names.empty() ? "" : ", ") + toml_value(std::string(l.name));
  throw InputError(fmt::format(
      "dissipation.law must be one of {} (the single dissipation slot of older configurations; "
      "new ones set dissipation.normal and dissipation.tangential), got {}",
      names, toml_value(name)));
}

[[noreturn]] void conflict(const LegacyLaw& l, std::string_view key, const std::string& value) {
  throw InputError(fmt::format(
      "dissipation.law = {} means dissipation.normal = {} and dissipation.tangential = {}, but "
      "{} = {} is set too; drop dissipation.law (the older single slot) and set both "
      "dissipation.normal and dissipation.tangential",
      toml_value(std::string(l.name)), toml_value(std::string(l.normal)),
      toml_value(std::string(l.tangential)), key, toml_value(value)));
}

}  // namespace

void resolve_legacy_dissipation_law(Config& c, const std::vector<std::string>& assigned) {
  DissipationConfig& d = c.dissipation;
  if (!d.law) return;
  const LegacyLaw& l = legacy_law(*d.law);
  auto named = [&](std::string_view key) {
    return std::find(assigned.begin(), assigned.end(), key) != assigned.end();
  };
  if (named("dissipation.normal") && d.normal != l.normal)
    conflict(l, "dissipation.normal", d.normal);
  if (named("dissipation.tangential") && d.tangential != l.tangential)
    conflict(l, "dissipation.tangential", d.tangential);
  d.normal = l.normal;
  d.tangential = l.tangential;
}

void check_legacy_dissipation_law(const DissipationConfig& d) {
  if (!d.law) return;
  const LegacyLaw& l = legacy_law(*d.law);
  if (d.normal != l.normal) conflict(l, "dissipation.normal", d.normal);
  if (d.tangential != l.tangential) conflict(l, "dissipation.tangential", d.tangential);
}

}  // namespace granmd::config_detail
