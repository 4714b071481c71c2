#pragma once
// Viscoelastic normal damping of Kuwabara and Kono (Jpn. J. Appl. Phys. 26, 1230 (1987);
// derived by Brilliantov, Spahn, Hertzsch and Poeschel, Phys. Rev. E 53, 5382 (1996)),
// dissipation.normal = "kuwabara-kono", with Hertz contact (potential.law = "hertz"): while the
// disks overlap by delta = D - r,
//
//   F_i = -gamma_n sqrt(delta) (g.n) n,     power  P = gamma_n sqrt(delta) (g.n)^2 >= 0.
//
// With F_n = k_n delta^(3/2) the head-on overlap obeys
//   m_eff delta'' = -k_n delta^(3/2) - gamma_n sqrt(delta) delta'      (m_eff = 1/2),
// which has no closed-form solution. Scaling delta by (m_eff v^2 / k_n)^(2/5) and t by that over
// v leaves one parameter, gamma_n k_n^(-3/5) m_eff^(-2/5) v^(1/5): the coefficient of restitution
// falls with the impact speed v (1 - e ~ v^(1/5) for weak damping), unlike the dashpot's.
// Units: gamma_n (dissipation.damping) in m / (tau R1^(1/2)) = eps tau / R1^(5/2).
#include <algorithm>
#include <cmath>
#include <string_view>

#include "granmd/model/hertz_contact.hpp"
#include "granmd/model/pair_law.hpp"

namespace granmd {

inline constexpr ParamSpec kKuwabaraKonoDamping{
    .section = "dissipation",
    .key = "damping",
    .unit = "eps tau/R1^(5/2)",
    .doc = "viscoelastic damping gamma_n of Kuwabara-Kono",
    .default_number = 5.0,
    .lower = 0.0,
    .note = "0 = elastic"};
inline constexpr const ParamSpec* kKuwabaraKonoParams[] = {&kKuwabaraKonoDamping};
inline constexpr std::string_view kKuwabaraKonoNormals[] = {"hertz"};

struct KuwabaraKono {
  static constexpr LawSpec spec{
      .name = "kuwabara-kono",
      .doc = "viscoelastic normal damping -gamma_n sqrt(delta) (g.n) n of Hertz contact",
      .params = kKuwabaraKonoParams,
      .needs_normal = kKuwabaraKonoNormals,
      .needs_why = "the viscoelastic damping of Hertz contact"};
  // Parameters: dissipation.damping and D = potential.r1.
  template <class Params, class F>
  static decltype(auto) from_params(const Params& p, F&& f) {
    const double damping = p.parameters.number(kKuwabaraKonoDamping);
    if (damping == 0.0) return f(NoDissipation{});
    return f(KuwabaraKono{damping, p.contact_distance});
  }

  static constexpr bool active = true;
  double gamma_n;
  double diameter;  // D: the contact distance (the Hertz law's)

  template <int D>
  [[gnu::always_inline]] DissipativeForce<D> force(const PairGeometry<D>& p,
                                                   const NormalForce<D>&) const {
    const double gn = p.normal_speed();                                   // g.n
    const double c = gamma_n * std::sqrt(std::max(diameter - p.r, 0.0));  // gamma_n sqrt(delta)
    const double s = -c * gn / p.r;                                       // F_i = s d
    return {scaled(s, p.d), c * gn * gn};
  }
};

}  // namespace granmd
