#pragma once
// Linear spring contact, potential.law = "spring": disks of diameter D = potential.r1 repel
// while they overlap, with a force proportional to the overlap delta = D - r:
//
//   F_n = k_n delta,   V(r) = k_n delta^2 / 2   for r < D,   0 for r >= D.
//
// Units: k_n (potential.k_n) in eps / R1^2 (force per length), delta in R1, V in eps.
// For two unit masses (reduced mass m_eff = 1/2) a contact is a half period of the oscillator
// m_eff delta'' = -k_n delta: it lasts t_c = pi sqrt(m_eff / k_n), whatever the impact speed
// (t_c = 0.0497 tau for k_n = 2000), and reaches delta_max = v sqrt(m_eff / k_n) at impact speed v.
// The law models small overlaps: a pair at r <= D/2 (overlap beyond a radius) is a broken
// state, reported like the shell's core overlap.
#include <string_view>

#include "granmd/model/pair_law.hpp"
#include "granmd/model/soft_contact.hpp"

namespace granmd {

struct SpringContact : SoftContact {
  static constexpr LawSpec spec{.name = "spring",
                                .doc = "linear spring F = k_n delta on the overlap delta = r1 - r",
                                .params = kSoftContactParams,
                                .cutoff_key = "potential.r1"};
  // Parameters: D = potential.r1 (the contact distance), k_n = potential.k_n.
  template <class Params, class F>
  static decltype(auto) from_params(const Params& p, F&& f) {
    return f(SpringContact{{p.contact_distance, p.parameters.number(kContactStiffness)}});
  }

  template <int D>
  [[gnu::always_inline]] NormalForce<D> force(const PairGeometry<D>& p) const {
    const double delta = diameter - p.r;
    const double fn = k_n * delta;
    const double fn_over_r = fn / p.r;
    return {scaled(fn_over_r, p.d), fn, 0.5 * k_n * delta * delta};
  }
};

}  // namespace granmd
