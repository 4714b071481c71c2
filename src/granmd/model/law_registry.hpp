#pragma once
// The force laws a configuration can name: one line per law in the lists below, one list per
// slot (as LAMMPS GRANULAR's normal / damping / tangential):
//   potential.law           the normal law (conservative),
//   dissipation.normal      normal damping,
//   dissipation.tangential  the friction force (issue 26 adds tangential laws with history here).
// The law itself is one file in model/, with its declaration (LawSpec: name, keys, defaults,
// bounds, pairing; model/law_spec.hpp) and its evaluator (model/pair_law.hpp). The
// configuration's key table and validation (config/), the run's ForceField (force/) and the docs
// table walk these lists; the pair loop is compiled for every normal law with every pair of
// dissipation evaluators that the laws' pairing rules allow (ARCHITECTURE.md, "Adding a force
// law").
#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "granmd/model/hertz_contact.hpp"
#include "granmd/model/kuwabara_kono.hpp"
#include "granmd/model/law_spec.hpp"
#include "granmd/model/linear_dashpot.hpp"
#include "granmd/model/pair_law.hpp"
#include "granmd/model/shell_potential.hpp"
#include "granmd/model/solid_friction.hpp"
#include "granmd/model/spring_contact.hpp"

namespace granmd {

// A list of laws, looked up by name once (at setup) and visited by index (each step).
template <class... Laws>
struct LawList {
  static constexpr std::size_t size = sizeof...(Laws);
  static constexpr std::array<std::string_view, size> names = {Laws::spec.name...};
  static constexpr std::array<const LawSpec*, size> specs = {&Laws::spec...};

  // The index of the law called `name`; `size` if there is none.
  static constexpr std::size_t find(std::string_view name) {
    for (std::size_t k = 0; k < size; ++k)
      if (names[k] == name) return k;
    return size;
  }

  // f(std::type_identity<Law>{}) for the law at `index` (< size): a runtime index to a type.
  template <class F>
  static decltype(auto) visit(std::size_t index, F&& f) {
    return visit_from<0>(index, f);
  }

 private:
  template <std::size_t I, class F>
  static decltype(auto) visit_from(std::size_t index, F& f) {
    if constexpr (I + 1 < size) {
      if (index != I) return visit_from<I + 1>(index, f);
    }
    return f(std::type_identity<std::tuple_element_t<I, std::tuple<Laws...>>>{});
  }
};

// ---- The registry: one line per law -------------------------------------------------------
using NormalLaws = LawList<ShellPotential, SpringContact, HertzContact>;
using DampingLaws = LawList<NoDissipationLaw, LinearDashpot, KuwabaraKono>;
using TangentialLaws = LawList<NoDissipationLaw, SolidFriction>;

// A slot: the key that names its law, its default and its laws.
struct LawSlot {
  std::string_view key;
  std::string_view default_law;
  std::string_view doc;
  std::span<const LawSpec* const> laws;
};
inline constexpr LawSlot kLawSlots[] = {
    {"potential.law", "shell", "the normal (conservative) contact force", NormalLaws::specs},
    {"dissipation.normal", "none", "normal damping", DampingLaws::specs},
    {"dissipation.tangential", "friction", "the friction force", TangentialLaws::specs},
};

// Every law's keys, each once (a key two laws read, like potential.k_n, is one ParamSpec), in
// slot and law order: the order of the key table and of LawParameters.
inline std::vector<const ParamSpec*> law_param_specs() {
  std::vector<const ParamSpec*> out;
  for (const LawSlot& slot : kLawSlots)
    for (const LawSpec* law : slot.laws)
      for (const ParamSpec* p : law->params)
        if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  return out;
}

// The defaults of every law's keys.
inline LawParameters default_law_parameters() { return LawParameters(law_param_specs()); }

// The law called `name` in a slot, or nullptr.
inline const LawSpec* find_law(const LawSlot& slot, std::string_view name) {
  for (const LawSpec* law : slot.laws)
    if (law->name == name) return law;
  return nullptr;
}

}  // namespace granmd
