// The paper's pair loops, compiled here on their own (why: the end of pair_force.hpp).
#include "granmd/force/pair_force.hpp"

namespace granmd {

template GRANMD_PAIR_LOOP(ShellPotential, NoDissipation);
template GRANMD_PAIR_LOOP(ShellPotential, CappedFriction);
template GRANMD_PAIR_LOOP(ShellPotential, PaperFriction);
template GRANMD_PAIR_LOOP(ShellPotential, SmoothFriction);

}  // namespace granmd
