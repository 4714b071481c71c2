#include "granmd/force/force_field.hpp"

#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "granmd/core/error.hpp"

namespace granmd {

void unpaired_laws(std::string_view normal, std::string_view dissipation) {
  throw std::logic_error(fmt::format("dissipation law \"{}\" is not defined with normal law \"{}\"",
                                     dissipation, normal));
}

namespace {
template <class List>
std::size_t find_law(std::string_view key, std::string_view name) {
  const std::size_t k = List::find(name);
  if (k < List::size) return k;
  std::string known;
  for (const std::string_view n : List::names)
    known += fmt::format("{}\"{}\"", known.empty() ? "" : ", ", n);
  throw InputError(fmt::format("{}: expected one of {}, got \"{}\"", key, known, name));
}

// The pairing rule of a dissipation law (LawSpec::needs_normal), naming both keys.
void check_pairing(std::string_view key, const LawSpec& law, std::string_view normal) {
  if (law.pairs_with(normal)) return;
  throw InputError(
      fmt::format("{} = \"{}\" is not defined with potential.law = \"{}\" ({}; docs/laws.md, "
                  "\"Combinations\")",
                  key, law.name, normal, law.needs_why));
}
}  // namespace

void ForceField::select_laws(std::string_view normal, std::string_view damping,
                             std::string_view tangential) {
  const std::size_t n = find_law<NormalLaws>("potential.law", normal);
  const std::size_t d = find_law<DampingLaws>("dissipation.normal", damping);
  const std::size_t t = find_law<TangentialLaws>("dissipation.tangential", tangential);
  check_pairing("dissipation.normal", *DampingLaws::specs[d], normal);
  check_pairing("dissipation.tangential", *TangentialLaws::specs[t], normal);
  normal_law = n;
  damping_law = d;
  tangential_law = t;
}

double ForceField::cutoff() const {
  return NormalLaws::visit(normal_law, [&](auto law_type) {
    return decltype(law_type)::type::from_params(*this,
                                                 [](const auto& law) { return law.cutoff(); });
  });
}

double ForceField::core() const {
  return NormalLaws::visit(normal_law, [&](auto law_type) {
    return decltype(law_type)::type::from_params(*this, [](const auto& law) { return law.core(); });
  });
}

}  // namespace granmd
