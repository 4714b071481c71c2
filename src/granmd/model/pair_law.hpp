#pragma once
// What a force law is given for one pair in contact and what it returns: the interface between
// the pair loop (force/pair_force.hpp) and the laws (one file each in model/). A law is a small
// struct, no loop, no I/O; the loop is compiled once per (normal law, dissipation law), so the
// calls inline and a law costs what its arithmetic costs.
//
// Geometry of a pair (i, j) in D = 2 or 3 dimensions (lengths in R1, times in tau, m = 1):
//   d = r_i - r_j (minimum image), r = |d|, n = d / r (the unit normal, from j to i),
//   g = v_i - v_j (the relative velocity; inside a velocity-Verlet step the half-step
//   velocities, docs/friction.md), g.n < 0 while the disks approach.
//   For a contact distance D the overlap is delta = D - r > 0.
//
// A normal law (potential.law) is a struct with
//   name                      its config value,
//   with(params, f)           calls f(evaluator) with the evaluator built from the run's
//                             parameters (ForceField, force/force_field.hpp),
//   cutoff(), cutoff2()       the range of the force (r < cutoff: contact) and its square,
//   core()                    the distance at or below which the state is broken (the run stops),
//   force(PairGeometry<D>)    NormalForce<D>: the conservative force on i (on j its negative),
//                             its component along n and the pair's potential energy.
// A dissipation law (dissipation.law) is a struct with
//   name, with(params, f)     as above (f may receive one of several evaluators, or
//                             NoDissipation when the law dissipates nothing),
//   pairs_with<Normal>        whether it is defined with that normal law.
// Its evaluators have `active` (false: compiled out of the loop) and
//   force(PairGeometry<D>, NormalForce<D>)  DissipativeForce<D>: the force on i and the pair's
//                             power.
// The force() functions are templates on the dimension D: a law is written once, with the
// vector operations below (scaled, dot), which spell out the components, so the 2D loop is the
// arithmetic it always was and the 3D loop adds the z terms at compile time.
// The force() functions are [[gnu::always_inline]]: they are the loop's body, and inlined late
// (after the loop's own optimisation) they cost the paper's loop ~1 % more instructions
// (measured with callgrind, docs/benchmarks.md, "Law evaluators (issue 13)").
// The dissipative force enters the energy budget exactly (the work of the half kicks,
// force/pair_force.hpp): KE + PE + W is conserved to the conservative integrator's error.

#include "granmd/core/vec.hpp"

namespace granmd {

template <int D>
struct PairGeometry {
  Vec<D> d;       // r_i - r_j
  double r;       // |d|
  Vec<D> g = {};  // v_i - v_j (set only when a dissipation law is active)

  [[gnu::always_inline]] double normal_speed() const { return dot(g, d) / r; }  // g.n
};

template <int D>
struct NormalForce {
  Vec<D> f;          // the conservative force on i
  double magnitude;  // its component along n, > 0 repulsive (friction and the virial use it)
  double energy;     // the pair's potential energy V(r)
};

template <int D>
struct DissipativeForce {
  Vec<D> f;      // the dissipative force on i
  double power;  // -F . g: the energy the pair loses per unit time (>= 0 for these laws)
};

// The evaluator of no dissipation: the elastic stage, mu = 0, e = 1, zero damping.
struct NoDissipation {
  static constexpr bool active = false;
  template <int D>
  [[gnu::always_inline]] DissipativeForce<D> force(const PairGeometry<D>&,
                                                   const NormalForce<D>&) const {
    return {{}, 0.0};
  }
};

}  // namespace granmd
