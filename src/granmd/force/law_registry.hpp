#pragma once
// The force laws a configuration can name: one line per law in the lists below (the law itself
// is one file in model/, with its name, its parameters and its evaluator; model/pair_law.hpp
// says what a law provides). The pair loop is compiled for every (normal, dissipation) pair
// that `pairs_with` allows, plus each normal law without dissipation (the elastic stage).
// A new law also needs its config name in validate.cpp's list and its parameter keys
// (ARCHITECTURE.md, "Adding a force law").
#include <array>
#include <cstddef>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "granmd/model/hertz_contact.hpp"
#include "granmd/model/kuwabara_kono.hpp"
#include "granmd/model/linear_dashpot.hpp"
#include "granmd/model/shell_potential.hpp"
#include "granmd/model/solid_friction.hpp"
#include "granmd/model/spring_contact.hpp"

namespace granmd {

// A list of laws, looked up by name once (at setup) and visited by index (each step).
template <class... Laws>
struct LawList {
  static constexpr std::size_t size = sizeof...(Laws);
  static constexpr std::array<std::string_view, size> names = {Laws::name...};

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

// potential.law
using NormalLaws = LawList<ShellPotential, SpringContact, HertzContact>;
// dissipation.law
using DissipationLaws = LawList<SolidFriction, LinearDashpot, KuwabaraKono>;

}  // namespace granmd
