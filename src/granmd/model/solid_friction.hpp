#pragma once
// Solid (Coulomb-like) friction between disks in contact (Eq. 3 of arXiv:1609.01114).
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
//   NoFriction      mu = 0 (the elastic stage): compiled out of the pair loop.
// Each returns the scale s such that the friction force on i is  -s * g, and P = s |g|^2.
#include <algorithm>
#include <cmath>

namespace granmd {

struct NoFriction {
  static constexpr bool active = false;
  double scale(double /*fn*/, double /*g2*/) const { return 0.0; }
};

struct PaperFriction {
  static constexpr bool active = true;
  double mu;
  double scale(double fn, double g2) const {
    return g2 > 0.0 ? mu * fn / std::sqrt(g2) : 0.0;
  }
};

struct CappedFriction {
  static constexpr bool active = true;
  double mu;
  double inv_two_dt;  // 1 / (2 dt)
  double scale(double fn, double g2) const {
    if (!(g2 > 0.0)) return 0.0;
    const double g = std::sqrt(g2);
    return std::min(mu * fn, g * inv_two_dt) / g;
  }
};

struct SmoothFriction {
  static constexpr bool active = true;
  double mu;
  double eps2;  // epsilon^2
  double scale(double fn, double g2) const { return mu * fn / std::sqrt(g2 + eps2); }
};

}  // namespace granmd
