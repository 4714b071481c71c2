#pragma once
// Linear normal damping (dashpot), dissipation.normal = "dashpot", with the linear spring
// (potential.law = "spring"): while the disks overlap, the force on i
//
//   F_i = -gamma_n (g.n) n,     power  P = -F_i . g = gamma_n (g.n)^2 >= 0,
//
// opposes the normal relative velocity only (g.n < 0 approaching: pushes the disks apart;
// g.n > 0 separating: holds them back, so near the end of a contact the total normal force can
// be attractive; the contact ends at r = D, as the law is written). Units: gamma_n in
// m / tau (force per velocity).
//
// gamma_n from the coefficient of restitution e (dissipation.restitution). Two unit masses,
// reduced mass m_eff = 1/2, head on: the overlap delta = D - r obeys, from the first contact
// (delta = 0, delta' = v) on,
//   m_eff delta'' = -k_n delta - gamma_n delta',
// a damped oscillator with w0 = sqrt(k_n / m_eff), zeta = gamma_n / (2 sqrt(m_eff k_n)) and
// (for zeta < 1) wd = w0 sqrt(1 - zeta^2):
//   delta(t) = (v / wd) exp(-zeta w0 t) sin(wd t).
// The contact ends when delta returns to 0, at t_c = pi / wd, with
//   delta'(t_c) = -v exp(-zeta w0 pi / wd),
// so the ratio of the normal relative speeds after and before is
//   e = exp(-pi zeta / sqrt(1 - zeta^2)),
// independent of the impact speed. Inverted, with L = -ln e >= 0:
//   zeta = L / sqrt(pi^2 + L^2),   gamma_n = 2 zeta sqrt(m_eff k_n).
// (e = 1: gamma_n = 0, no dissipation; e -> 0: zeta -> 1, critical damping.) Example:
// k_n = 2000, e = 0.9: zeta = 0.0335, gamma_n = 2.12, t_c = 0.0497 tau.
#include <cmath>
#include <numbers>
#include <string_view>

#include "granmd/model/pair_law.hpp"
#include "granmd/model/spring_contact.hpp"

namespace granmd {

// Two disks of unit mass: m_eff = m m / (m + m).
inline constexpr double kReducedMass = 0.5;

// The gamma_n that gives the restitution e (0 < e <= 1) to a linear spring of stiffness k_n
// between two unit masses (derivation above).
inline double dashpot_damping(double restitution, double k_n) {
  const double L = -std::log(restitution);
  const double zeta = L / std::sqrt(std::numbers::pi * std::numbers::pi + L * L);
  return 2.0 * zeta * std::sqrt(kReducedMass * k_n);
}

inline constexpr ParamSpec kDashpotRestitution{
    .section = "dissipation",
    .key = "restitution",
    .unit = "1",
    .doc = "normal coefficient of restitution e of the dashpot (sets gamma_n from potential.k_n)",
    .default_number = 0.9,
    .lower = 0.0,
    .lower_inclusive = false,
    .upper = 1.0,
    .note = "1 = elastic"};
inline constexpr const ParamSpec* kDashpotParams[] = {&kDashpotRestitution, &kContactStiffness};
inline constexpr std::string_view kDashpotNormals[] = {"spring"};

struct LinearDashpot {
  static constexpr LawSpec spec{
      .name = "dashpot",
      .doc = "linear normal damping -gamma_n (g.n) n, gamma_n from a restitution e",
      .params = kDashpotParams,
      .needs_normal = kDashpotNormals,
      .needs_why = "its gamma_n is set from dissipation.restitution for the linear spring"};
  // Parameters: dissipation.restitution and potential.k_n.
  template <class Params, class F>
  static decltype(auto) from_params(const Params& p, F&& f) {
    const double gamma_n = dashpot_damping(p.parameters.number(kDashpotRestitution),
                                           p.parameters.number(kContactStiffness));
    if (gamma_n == 0.0) return f(NoDissipation{});
    return f(LinearDashpot{gamma_n});
  }

  static constexpr bool active = true;
  double gamma_n;

  template <int D>
  [[gnu::always_inline]] DissipativeForce<D> force(const PairGeometry<D>& p,
                                                   const NormalForce<D>&) const {
    const double gn = p.normal_speed();    // g.n
    const double s = -gamma_n * gn / p.r;  // F_i = s d = -gamma_n (g.n) n
    return {scaled(s, p.d), gamma_n * gn * gn};
  }
};

}  // namespace granmd
