#pragma once
// The force law of a run: the shell potential plus the configured friction evaluator.
// Chooses the friction evaluator once (runtime -> template) so the pair loop is compiled per
// law and the elastic stage (mu = 0 or friction switched off) pays nothing for friction.
#include <string>

#include "granmd/force/pair_force.hpp"

namespace granmd {

enum class FrictionLaw { capped, paper, smooth };

FrictionLaw parse_friction_law(const std::string& name);  // "cap" | "none" | "smooth"

struct ForceField {
  ShellPotential potential;
  double mu = 0.0;
  FrictionLaw law = FrictionLaw::capped;
  double epsilon = 1e-3;
  double dt = 5e-4;
  bool friction_on = true;  // off during the elastic relaxation stage

  PairTotals compute(ParticleState& s, const ContactList& contacts, PairWorkspace& ws) const;

  // Calls f(evaluator) with the friction evaluator of this law (NoFriction when off), so a
  // caller's loop is compiled once per law.
  template <class F>
  decltype(auto) with_friction(F&& f) const {
    if (!friction_on || mu == 0.0) return f(NoFriction{});
    switch (law) {
      case FrictionLaw::paper: return f(PaperFriction{mu});
      case FrictionLaw::smooth: return f(SmoothFriction{mu, epsilon * epsilon});
      case FrictionLaw::capped:
      default: return f(CappedFriction{mu, 0.5 / dt});
    }
  }
};

}  // namespace granmd
