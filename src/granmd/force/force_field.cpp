#include "granmd/force/force_field.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "granmd/core/error.hpp"

namespace granmd {

FrictionLaw parse_friction_law(const std::string& name) {
  if (name == "cap") return FrictionLaw::capped;
  if (name == "none") return FrictionLaw::paper;
  if (name == "smooth") return FrictionLaw::smooth;
  throw InputError("friction.regularization: expected \"cap\", \"none\" or \"smooth\", got \"" +
                   name + "\"");
}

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
}  // namespace

void ForceField::select_laws(std::string_view normal, std::string_view dissipation) {
  const std::size_t n = find_law<NormalLaws>("potential.law", normal);
  const std::size_t d = find_law<DissipationLaws>("dissipation.law", dissipation);
  const bool paired = NormalLaws::visit(n, [&](auto normal_type) {
    using Normal = typename decltype(normal_type)::type;
    return DissipationLaws::visit(
        d, [&](auto law_type) { return decltype(law_type)::type::template pairs_with<Normal>; });
  });
  if (!paired) {
    throw InputError(
        fmt::format("dissipation.law = \"{}\" is not defined with potential.law = "
                    "\"{}\" (docs/laws.md, \"Combinations\")",
                    dissipation, normal));
  }
  normal_law = n;
  dissipation_law = d;
}

double ForceField::cutoff() const {
  return NormalLaws::visit(normal_law, [&](auto law_type) {
    return decltype(law_type)::type::with(*this, [](const auto& law) { return law.cutoff(); });
  });
}

double ForceField::core() const {
  return NormalLaws::visit(normal_law, [&](auto law_type) {
    return decltype(law_type)::type::with(*this, [](const auto& law) { return law.core(); });
  });
}

}  // namespace granmd
