#pragma once
// Hertz contact, potential.law = "hertz": the elastic repulsion of two overlapping disks of
// diameter D = potential.r1 grows as the 3/2 power of the overlap delta = D - r:
//
//   F_n = k_n delta^(3/2),   V(r) = (2/5) k_n delta^(5/2)   for r < D,   0 for r >= D.
//
// (The 3/2 power is Hertz's law for elastic spheres, the usual granular model also in 2D
// simulations; k_n absorbs the elastic moduli and the radius.) Units: k_n (potential.k_n) in
// eps / R1^(5/2), delta in R1, F_n in eps / R1, V in eps. The contact stiffens with the overlap,
// so its duration falls with the impact speed v: delta_max = (5 m_eff v^2 / (4 k_n))^(2/5) and
// t_c = 3.2181 (m_eff^2 / (k_n^2 v))^(1/5) for two unit masses (m_eff = 1/2): 0.117 tau and
// delta_max = 0.040 at v = 1, k_n = 2000. A pair at r <= D/2 is a broken state, as for the
// linear spring.
#include <algorithm>
#include <cmath>
#include <string_view>

#include "granmd/model/pair_law.hpp"
#include "granmd/model/soft_contact.hpp"

namespace granmd {

struct HertzContact : SoftContact {
  static constexpr LawSpec spec{
      .name = "hertz",
      .doc = "Hertz contact F = k_n delta^(3/2) on the overlap delta = r1 - r",
      .params = kSoftContactParams,
      .cutoff_key = "potential.r1"};
  // Parameters: D = potential.r1 (the contact distance), k_n = potential.k_n.
  template <class Params, class F>
  static decltype(auto) from_params(const Params& p, F&& f) {
    return f(HertzContact{{p.contact_distance, p.parameters.number(kContactStiffness)}});
  }

  template <int D>
  [[gnu::always_inline]] NormalForce<D> force(const PairGeometry<D>& p) const {
    // r < D up to the rounding of D^2 in the loop's cutoff test: no negative overlap under sqrt.
    const double delta = std::max(diameter - p.r, 0.0);
    const double fn = k_n * delta * std::sqrt(delta);
    const double fn_over_r = fn / p.r;
    return {scaled(fn_over_r, p.d), fn, 0.4 * fn * delta};
  }
};

}  // namespace granmd
