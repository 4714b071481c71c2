#pragma once
// The paper's hard-core + thin-shell pair potential (Eq. 1 of arXiv:1609.01114):
//
//   V(r) = V0 (r - R2)^2 / (r - R1)^2   for R1 <= r < R2,   0 for r >= R2,   infinite for r < R1.
//
// Normal force magnitude (repulsive, along the line of centres):
//   |F_n| = -dV/dr = 2 V0 (R2 - R1) (R2 - r) / (r - R1)^3.
// Units: r in R1 (the core diameter), V and V0 in energy units, |F_n| in energy / length.
// An evaluator only: no loop, no I/O. The pair loop (force/pair_force.hpp) calls it for r < R2.

namespace granmd {

struct ShellPotential {
  double r1 = 1.0;
  double r2 = 1.1;
  double v0 = 10.0;

  struct Result {
    double energy;  // V(r)
    double force;   // |F_n| = -dV/dr >= 0
  };

  double cutoff() const { return r2; }

  // Valid for r1 < r < r2; the caller treats r <= r1 as a broken state, never evaluates it.
  Result evaluate(double r) const {
    const double a = r - r1;   // distance from the core
    const double b = r2 - r;   // depth into the shell
    const double inv_a = 1.0 / a;
    const double ratio = b * inv_a;
    return {v0 * ratio * ratio, 2.0 * v0 * (r2 - r1) * ratio * inv_a * inv_a};
  }
};

}  // namespace granmd
