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
  return with_friction([&](const auto& friction) {
    return compute_pair_forces(s, list, potential, friction, dt, ws);
  });
}

}  // namespace granmd
