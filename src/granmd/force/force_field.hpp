#pragma once
// The force law of a run: a normal law (potential.law) and a dissipation law (dissipation.law),
// with their parameters. Chooses the two evaluators once per pass (runtime -> template,
// force/law_registry.hpp), so the pair loop is compiled per pair of laws and the elastic stage
// (dissipation switched off, mu = 0, e = 1) pays nothing for dissipation.
#include <cstddef>
#include <string>
#include <string_view>

#include "granmd/force/law_registry.hpp"
#include "granmd/force/pair_force.hpp"

namespace granmd {

FrictionLaw parse_friction_law(const std::string& name);  // "cap" | "none" | "smooth"

// Thrown (std::logic_error) for a pair of laws that `pairs_with` refuses; validate() refuses
// them first, naming the keys.
[[noreturn]] void unpaired_laws(std::string_view normal, std::string_view dissipation);

struct ForceField {
  // The normal law (an index into NormalLaws) and its parameters.
  std::size_t normal_law = NormalLaws::find("shell");
  ShellPotential potential;  // r1, r2, v0 (the shell's); r1 is every law's contact distance
  double k_n = 2000.0;       // "spring", "hertz": stiffness
  // The dissipation law (an index into DissipationLaws) and its parameters.
  std::size_t dissipation_law = DissipationLaws::find("friction");
  double mu = 0.0;  // "friction"
  FrictionLaw law = FrictionLaw::capped;
  double epsilon = 1e-3;
  double restitution = 1.0;  // "dashpot": e
  double damping = 0.0;      // "kuwabara-kono": gamma_n
  double dt = 5e-4;
  bool friction_on = true;  // false: no dissipation law at all (the elastic relaxation stage)

  // Selects the laws by their config names; InputError naming the key for an unknown name or
  // a pair that is not defined.
  void select_laws(std::string_view normal, std::string_view dissipation);

  double cutoff() const;  // the normal law's range: pairs closer than this interact
  double core() const;    // a pair at or below this distance is a broken state

  // The forces of the state (of dimension D) over the contact list, with this run's laws.
  template <int D>
  PairTotals compute(ParticleState& s, const ContactList& contacts, PairWorkspace<D>& ws) const {
    return with_laws([&](const auto& normal, const auto& dissipation) {
      return compute_pair_forces<D>(s, contacts, normal, dissipation, dt, ws);
    });
  }

  // Calls f(normal, dissipation) with the evaluators of this run's laws (NoDissipation when
  // dissipation is off), so a caller's loop is compiled once per pair of laws.
  template <class F>
  decltype(auto) with_laws(F&& f) const {
    return NormalLaws::visit(normal_law, [&](auto normal_law_type) -> decltype(auto) {
      using Normal = typename decltype(normal_law_type)::type;
      return Normal::with(*this, [&](const auto& normal) -> decltype(auto) {
        if (!friction_on) return f(normal, NoDissipation{});
        return DissipationLaws::visit(dissipation_law, [&](auto law_type) -> decltype(auto) {
          using Dissipation = typename decltype(law_type)::type;
          if constexpr (Dissipation::template pairs_with<Normal>) {
            return Dissipation::with(*this, [&](const auto& dissipation) -> decltype(auto) {
              return f(normal, dissipation);
            });
          } else {
            unpaired_laws(Normal::name, Dissipation::name);
            return f(normal, NoDissipation{});  // not reached; gives the branch its type
          }
        });
      });
    });
  }
};

}  // namespace granmd
