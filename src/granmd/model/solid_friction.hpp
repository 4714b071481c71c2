#pragma once
// Solid (Coulomb-like) friction between disks in contact (Eq. 3 of arXiv:1609.01114),
// dissipation.tangential = "friction" (the default).
//
// For a pair with relative velocity g = v_i - v_j and normal force magnitude |F_n|, the friction
// on j is  +mu |F_n| g/|g|  and on i  -mu |F_n| g/|g|  (third law; it opposes the relative
// velocity, along the full g: there is no rotation, so it is not purely tangential).
// Dissipated power of the pair: P = mu |F_n| |g| >= 0 (energy / time).
//
// Velocity Verlet knows g only at the half step; the pair loop passes the half-step velocities
// (docs/friction.md). The law is singular at g = 0: in lasting contacts the direction flips
// every step ("chatter"). Three evaluators, one per law, selected by friction.regularization:
//   CappedFriction  ("cap", default): the paper's law with the magnitude capped at |g| / (2 dt),
//                   so that the pair's friction impulse over one step (relative velocity change
//                   2 f dt for unit masses) cannot reverse g. Identical to the paper's law
//                   whenever |g| > 2 mu |F_n| dt.
//   PaperFriction   ("none"): mu |F_n| g/|g| exactly, 0 at g = 0.
//   SmoothFriction  ("smooth"): mu |F_n| g / sqrt(|g|^2 + eps^2).
//   NoFriction      mu = 0 (and the elastic stage): compiled out of the pair loop.
// Each has the scale s such that the friction force on i is  -s * g, and P = s |g|^2.
// |F_n| is the normal law's force along n (NormalForce::magnitude), so the law works with
// every normal law (potential.law).
#include <algorithm>
#include <cmath>
#include <string_view>

#include "granmd/model/pair_law.hpp"

namespace granmd {

using NoFriction = NoDissipation;

// friction.regularization: "cap" | "none" | "smooth", in the order of kRegularizations.
enum class FrictionRegularization { capped, paper, smooth };

namespace detail {
// Force on i  -s g  and power  s |g|^2  (g2 = |g|^2 as the scale was computed from).
template <int D>
[[gnu::always_inline]] inline DissipativeForce<D> against_g(double s, const PairGeometry<D>& p,
                                                            double g2) {
  return {negated(scaled(s, p.g)), s * g2};
}
}  // namespace detail

struct PaperFriction {
  static constexpr bool active = true;
  double mu;
  [[gnu::always_inline]] double scale(double fn, double g2) const {
    return g2 > 0.0 ? mu * fn / std::sqrt(g2) : 0.0;
  }
  template <int D>
  [[gnu::always_inline]] DissipativeForce<D> force(const PairGeometry<D>& p,
                                                   const NormalForce<D>& n) const {
    const double g2 = dot(p.g, p.g);
    return detail::against_g(scale(n.magnitude, g2), p, g2);
  }
};

struct CappedFriction {
  static constexpr bool active = true;
  double mu;
  double inv_two_dt;  // 1 / (2 dt)
  [[gnu::always_inline]] double scale(double fn, double g2) const {
    if (!(g2 > 0.0)) return 0.0;
    const double g = std::sqrt(g2);
    return std::min(mu * fn, g * inv_two_dt) / g;
  }
  template <int D>
  [[gnu::always_inline]] DissipativeForce<D> force(const PairGeometry<D>& p,
                                                   const NormalForce<D>& n) const {
    const double g2 = dot(p.g, p.g);
    return detail::against_g(scale(n.magnitude, g2), p, g2);
  }
};

struct SmoothFriction {
  static constexpr bool active = true;
  double mu;
  double eps2;  // epsilon^2
  [[gnu::always_inline]] double scale(double fn, double g2) const {
    return mu * fn / std::sqrt(g2 + eps2);
  }
  template <int D>
  [[gnu::always_inline]] DissipativeForce<D> force(const PairGeometry<D>& p,
                                                   const NormalForce<D>& n) const {
    const double g2 = dot(p.g, p.g);
    return detail::against_g(scale(n.magnitude, g2), p, g2);
  }
};

inline constexpr ParamSpec kFrictionMu{.section = "friction",
                                       .key = "mu",
                                       .unit = "1",
                                       .doc = "friction coefficient mu (0: no friction)",
                                       .default_number = 0.10,
                                       .lower = 0.0};
inline constexpr std::string_view kRegularizations[] = {"cap", "none", "smooth"};
inline constexpr ParamSpec kFrictionRegularization{
    .section = "friction",
    .key = "regularization",
    .unit = "",
    .doc = "the direction g/|g| at g -> 0: capped impulse, exact, or smoothed (docs/friction.md)",
    .choices = kRegularizations};
inline constexpr ParamSpec kFrictionEpsilon{
    .section = "friction",
    .key = "epsilon",
    .unit = "R1/tau",
    .doc = "velocity scale of the \"smooth\" regularization",
    .default_number = 1e-3,
    .lower = 0.0,
    .lower_inclusive = false};
inline constexpr const ParamSpec* kSolidFrictionParams[] = {&kFrictionMu, &kFrictionRegularization,
                                                            &kFrictionEpsilon};

// The law as the config names it: one of the evaluators above, from friction.mu,
// friction.regularization, friction.epsilon and the time step (the cap). It uses only |F_n|,
// so it pairs with every normal law.
struct SolidFriction {
  static constexpr LawSpec spec{
      .name = "friction",
      .doc = "the paper's solid friction -mu |F_n| g/|g| (Eq. 3 of arXiv:1609.01114)",
      .params = kSolidFrictionParams};

  template <class Params, class F>
  static decltype(auto) from_params(const Params& p, F&& f) {
    const double mu = p.parameters.number(kFrictionMu);
    if (mu == 0.0) return f(NoFriction{});
    switch (static_cast<FrictionRegularization>(p.parameters.choice(kFrictionRegularization))) {
      case FrictionRegularization::paper: return f(PaperFriction{mu});
      case FrictionRegularization::smooth: {
        const double epsilon = p.parameters.number(kFrictionEpsilon);
        return f(SmoothFriction{mu, epsilon * epsilon});
      }
      case FrictionRegularization::capped:
      default: return f(CappedFriction{mu, 0.5 / p.dt});
    }
  }
};

}  // namespace granmd
