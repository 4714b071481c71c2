#pragma once
// Local cooling exponent and the crossover time (paper Fig. "fn3"; physics-notes "What theory
// expects").
//
// alpha(t) = -d ln y / d ln t  (y = T for the temperature), computed as follows:
//  1. samples with t <= 0 are dropped (ln t undefined); the rest must be strictly increasing in
//     t with y > 0 finite;
//  2. ln y is resampled onto the uniform grid s_j = ln t_first + j h (step h, default 0.02) by
//     linear interpolation in (ln t, ln y) (exact for a power law);
//  3. alpha_j = - least-squares slope of the resampled ln y over the centred window
//     s_j - K h .. s_j + K h, K = max(1, round(w / h)) (w = 0.1 by default: K = 5, 11 points):
//         alpha_j = - sum_{m=-K..K} m f_{j+m} / (h sum m^2)
//     a centred finite difference averaged over the window (K = 1 is the plain centred
//     difference). Only grid points whose whole window lies inside the data are reported.
//     Bias for a smooth curve: -f''' (K h)^2 / 10 relative to the true slope (~2e-4 for Haff at
//     w = 0.1).
// Crossover t0 (the paper's "alpha = 1.25", made unambiguous): alpha also crosses 1.25 on its
// way up, so t0 is the first grid point after the (first) global maximum of alpha where alpha
// falls through `level`: alpha_j >= level > alpha_{j+1}, linearly interpolated in ln t,
//     ln t0 = s_j + h (alpha_j - level) / (alpha_j - alpha_{j+1}).
// Not found (NaN, found = false) if max alpha < level or alpha never falls back below it.
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace granmd::analysis {

struct LocalExponentParams {
  double window = 0.1;  // w, half width of the least-squares window in ln t (>= 0)
  double step = 0.02;   // h, resampling step in ln t (> 0)
};

struct LocalExponent {
  std::vector<double> t;      // grid times exp(s_j)
  std::vector<double> alpha;  // -d ln y / d ln t
  double step = 0.0;          // h
  int half_points = 0;        // K
  bool ok = false;
  std::string reason;  // why there is no exponent, when !ok
};

// What the data decide is a result (ok = false, the reason naming the sample): fewer than 2
// samples with t > 0, t not strictly increasing or not finite, y not finite and > 0, a range of
// ln t too short for one full window (2 K h). A caller's bug throws InputError naming the array or
// parameter: mismatched lengths, a bad window or step.
LocalExponent local_exponent(std::span<const double> t, std::span<const double> y,
                             LocalExponentParams params = {});

struct Crossover {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double level = 1.25;
  double t0 = nan;
  bool found = false;
  double alpha_max = nan;  // global maximum of alpha
  double t_max = nan;      // where it is reached
};

Crossover crossover_time(const LocalExponent& exponent, double level = 1.25);

}  // namespace granmd::analysis
