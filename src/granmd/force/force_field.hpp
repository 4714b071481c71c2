#pragma once
// The force law of a run: a law in each slot (model/law_registry.hpp: potential.law,
// dissipation.normal, dissipation.tangential) with the values of every law's keys. Chooses the
// evaluators once per pass (runtime -> template), so the pair loop is compiled per combination
// of laws, and the elastic stage (dissipation switched off) pays nothing for dissipation. The
// two dissipation slots reach the loop as one evaluator (with_sum, model/pair_law.hpp): an
// inactive slot is compiled out, so the paper's shell + friction runs the loop it always had.
#include <cstddef>
#include <string_view>

#include "granmd/force/pair_force.hpp"
#include "granmd/model/law_registry.hpp"

namespace granmd {

// Thrown (std::logic_error) for laws that their pairing rules refuse; validate() refuses them
// first, naming the keys.
[[noreturn]] void unpaired_laws(std::string_view normal, std::string_view dissipation);

struct ForceField {
  // The law of each slot (an index into its list).
  std::size_t normal_law = NormalLaws::find("shell");
  std::size_t damping_law = DampingLaws::find("none");
  std::size_t tangential_law = TangentialLaws::find("friction");
  // potential.r1: every law's contact distance (the shell's hard core R1, the soft laws'
  // diameter); potential.r2: the shell's outer edge R2 (lengths in R1).
  double contact_distance = 1.0;
  double shell_edge = 1.1;
  // The values of every law's keys (the configuration's law_parameters).
  LawParameters parameters = default_law_parameters();
  double dt = 5e-4;
  bool dissipation_on = true;  // false: no dissipation at all (the elastic relaxation stage)

  // Selects the laws by their config names; InputError naming the key for an unknown name or
  // laws whose pairing rules refuse each other.
  void select_laws(std::string_view normal, std::string_view damping, std::string_view tangential);

  double cutoff() const;  // the normal law's range: pairs closer than this interact
  double core() const;    // a pair at or below this distance is a broken state

  // The forces of the state (of dimension D) over the contact list, with this run's laws.
  template <int D>
  PairTotals compute(ParticleState& s, const ContactList& contacts, PairWorkspace<D>& ws) const {
    return with_laws([&](const auto& normal, const auto& dissipation) {
      return compute_pair_forces<D>(s, contacts, normal, dissipation, dt, ws);
    });
  }

  // Calls f(normal, dissipation) with the evaluators of this run's laws (the dissipation slots
  // combined by with_sum; NoDissipation when dissipation is off), so a caller's loop is
  // compiled once per combination of laws.
  template <class F>
  decltype(auto) with_laws(F&& f) const {
    return NormalLaws::visit(normal_law, [&](auto normal_type) -> decltype(auto) {
      using Normal = typename decltype(normal_type)::type;
      return Normal::from_params(*this, [&](const auto& normal) -> decltype(auto) {
        if (!dissipation_on) return f(normal, NoDissipation{});
        return with_dissipation<Normal>(
            [&](const auto& dissipation) -> decltype(auto) { return f(normal, dissipation); });
      });
    });
  }

 private:
  // f(the evaluator of both dissipation slots) for normal law Normal.
  template <class Normal, class F>
  decltype(auto) with_dissipation(F&& f) const {
    return DampingLaws::visit(damping_law, [&](auto damping_type) -> decltype(auto) {
      using Damping = typename decltype(damping_type)::type;
      return TangentialLaws::visit(tangential_law, [&](auto tangential_type) -> decltype(auto) {
        using Tangential = typename decltype(tangential_type)::type;
        if constexpr (pairs_with<Damping, Normal> && pairs_with<Tangential, Normal>) {
          return Damping::from_params(*this, [&](const auto& damping) -> decltype(auto) {
            return Tangential::from_params(*this, [&](const auto& tangential) -> decltype(auto) {
              return with_sum(damping, tangential, f);
            });
          });
        } else {
          unpaired_laws(Normal::spec.name,
                        pairs_with<Damping, Normal> ? Tangential::spec.name : Damping::spec.name);
          return f(NoDissipation{});  // not reached; gives the branch its type
        }
      });
    });
  }
};

}  // namespace granmd
