#pragma once
// The paper's hard-core + thin-shell pair potential (Eq. 1 of arXiv:1609.01114),
// potential.law = "shell" (the default):
//
//   V(r) = V0 (r - R2)^2 / (r - R1)^2   for R1 <= r < R2,   0 for r >= R2,   infinite for r < R1.
//
// Normal force magnitude (repulsive, along the line of centres):
//   |F_n| = -dV/dr = 2 V0 (R2 - R1) (R2 - r) / (r - R1)^3.
// Units: r in R1 (the core diameter), V and V0 in energy units, |F_n| in energy / length.
// An evaluator only (model/pair_law.hpp): no loop, no I/O. The pair loop
// (force/pair_force.hpp) calls it for R1 < r < R2; r <= R1 is a broken state.
#include <string_view>

#include "granmd/model/pair_law.hpp"

namespace granmd {

inline constexpr ParamSpec kShellAmplitude{
    .section = "potential",
    .key = "v0",
    .unit = "eps",
    .doc = "amplitude V0 of the shell: V(r) = V0 (r - r2)^2 / (r - r1)^2 on [r1, r2)",
    .default_number = 10.0,
    .lower = 0.0,
    .lower_inclusive = false};
inline constexpr const ParamSpec* kShellParams[] = {&kShellAmplitude};

struct ShellPotential {
  static constexpr LawSpec spec{
      .name = "shell",
      .doc = "the paper's hard core r1 + thin shell to r2 (Eq. 1 of arXiv:1609.01114)",
      .params = kShellParams,
      .cutoff_key = "potential.r2"};
  // Parameters: R1 = potential.r1 (the contact distance), R2 = potential.r2, V0 = potential.v0.
  template <class Params, class F>
  static decltype(auto) from_params(const Params& p, F&& f) {
    return f(
        ShellPotential{p.contact_distance, p.shell_edge, p.parameters.number(kShellAmplitude)});
  }

  double r1 = 1.0;
  double r2 = 1.1;
  double v0 = 10.0;

  struct Result {
    double energy;  // V(r)
    double force;   // |F_n| = -dV/dr >= 0
  };

  double cutoff() const { return r2; }
  double cutoff2() const { return r2 * r2; }
  double core() const { return r1; }  // the hard core: r <= R1 is a broken state

  // Valid for r1 < r < r2; the caller treats r <= r1 as a broken state, never evaluates it.
  [[gnu::always_inline]] Result evaluate(double r) const {
    const double a = r - r1;  // distance from the core
    const double b = r2 - r;  // depth into the shell
    const double inv_a = 1.0 / a;
    const double ratio = b * inv_a;
    return {v0 * ratio * ratio, 2.0 * v0 * (r2 - r1) * ratio * inv_a * inv_a};
  }

  // F_i = |F_n| n, computed as (|F_n| / r) d.
  template <int D>
  [[gnu::always_inline]] NormalForce<D> force(const PairGeometry<D>& p) const {
    const Result e = evaluate(p.r);
    const double fn_over_r = e.force / p.r;
    return {scaled(fn_over_r, p.d), e.force, e.energy};
  }
};

}  // namespace granmd
