#include "granmd/force/force_field.hpp"

#include "granmd/core/error.hpp"

namespace granmd {

FrictionLaw parse_friction_law(const std::string& name) {
  if (name == "cap") return FrictionLaw::capped;
  if (name == "none") return FrictionLaw::paper;
  if (name == "smooth") return FrictionLaw::smooth;
  throw InputError("friction.regularization: expected \"cap\", \"none\" or \"smooth\", got \"" +
                   name + "\"");
}

PairTotals ForceField::compute(ParticleState& s, const ContactList& list,
                              PairWorkspace& ws) const {
  if (!friction_on || mu == 0.0) return compute_pair_forces(s, list, potential, NoFriction{}, dt, ws);
  switch (law) {
    case FrictionLaw::paper:
      return compute_pair_forces(s, list, potential, PaperFriction{mu}, dt, ws);
    case FrictionLaw::smooth:
      return compute_pair_forces(s, list, potential, SmoothFriction{mu, epsilon * epsilon}, dt, ws);
    case FrictionLaw::capped:
    default:
      return compute_pair_forces(s, list, potential, CappedFriction{mu, 0.5 / dt}, dt, ws);
  }
}

}  // namespace granmd
