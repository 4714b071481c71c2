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
// Every law declares itself in a LawSpec (model/law_spec.hpp): `spec` (its config name, the
// keys it reads with their defaults, units and bounds, the normal laws it pairs with), and has
//   from_params(params, f)    calls f(evaluator) with the evaluator built from the run's
//                             parameters (ForceField, force/force_field.hpp: the law's keys in
//                             ForceField::parameters, the contact distance, dt).
// A normal law (slot potential.law) has in addition
//   cutoff(), cutoff2()       the range of the force (r < cutoff: contact) and its square,
//   core()                    the distance at or below which the state is broken (the run stops),
//   force(PairGeometry<D>)    NormalForce<D>: the conservative force on i (on j its negative),
//                             its component along n and the pair's potential energy.
// A dissipation law (slots dissipation.normal: normal damping, dissipation.tangential: the
// friction force) passes to f one of several evaluators, or NoDissipation when it dissipates
// nothing. Its evaluators have `active` (false: compiled out of the loop) and
//   force(PairGeometry<D>, NormalForce<D>)  DissipativeForce<D>: the force on i and the pair's
//                             power.
// The two dissipation slots enter the loop as one evaluator (with_sum below): the sum of both,
// or the active one alone, so a run with one slot active has the loop of that law only.
// The force() functions are templates on the dimension D: a law is written once, with the
// vector operations below (scaled, dot), which spell out the components, so the 2D loop is the
// arithmetic it always was and the 3D loop adds the z terms at compile time.
// The force() functions are [[gnu::always_inline]]: they are the loop's body, and inlined late
// (after the loop's own optimisation) they cost the paper's loop ~1 % more instructions
// (measured with callgrind, docs/benchmarks.md, "Law evaluators (issue 13)").
// The dissipative force enters the energy budget exactly (the work of the half kicks,
// force/pair_force.hpp): KE + PE + W is conserved to the conservative integrator's error.

#include <string_view>

#include "granmd/core/vec.hpp"
#include "granmd/model/law_spec.hpp"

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

// The law "none" of a dissipation slot (dissipation.normal, dissipation.tangential).
struct NoDissipationLaw {
  static constexpr LawSpec spec{"none", "nothing in this slot"};
  template <class Params, class F>
  static decltype(auto) from_params(const Params&, F&& f) {
    return f(NoDissipation{});
  }
};

// The evaluator of two dissipation slots at once: forces and powers summed (the normal damping
// first, then the friction, so each sum has one fixed order).
template <class Damping, class Tangential>
struct DissipationSum {
  static constexpr bool active = true;
  Damping damping;
  Tangential tangential;
  template <int D>
  [[gnu::always_inline]] DissipativeForce<D> force(const PairGeometry<D>& p,
                                                   const NormalForce<D>& n) const {
    const DissipativeForce<D> a = damping.force(p, n);
    const DissipativeForce<D> b = tangential.force(p, n);
    return {a.f + b.f, a.power + b.power};
  }
};

// f(the evaluator of both slots): the sum when both are active, else the active one itself (an
// inactive slot is compiled out, so e.g. the paper's friction alone runs the loop it always had).
template <class Damping, class Tangential, class F>
decltype(auto) with_sum(const Damping& damping, const Tangential& tangential, F&& f) {
  if constexpr (!Damping::active) {
    return f(tangential);
  } else if constexpr (!Tangential::active) {
    return f(damping);
  } else {
    return f(DissipationSum<Damping, Tangential>{damping, tangential});
  }
}

}  // namespace granmd
