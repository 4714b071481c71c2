#include "granmd/analysis/time_series.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granmd/analysis/checks.hpp"
#include "granmd/core/error.hpp"

namespace granmd::analysis {

LocalExponent local_exponent(std::span<const double> t, std::span<const double> y,
                             LocalExponentParams params) {
  constexpr std::string_view where = "local_exponent";
  detail::require_same_length(where, "t", t.size(), "y", y.size());
  if (!std::isfinite(params.window) || params.window < 0.0)
    throw InputError(
        fmt::format("local_exponent: window = {}; expected a finite w >= 0 (ln t)", params.window));
  detail::require_positive(where, "step", params.step);
  LocalExponent out;
  std::vector<double> s, f;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) {
      out.reason = fmt::format("local_exponent: t[{}] = {} is not finite", i, t[i]);
      return out;
    }
    if (t[i] <= 0.0) continue;
    if (!(std::isfinite(y[i]) && y[i] > 0.0)) {
      out.reason = fmt::format("local_exponent: y[{}] = {}; expected finite y > 0", i, y[i]);
      return out;
    }
    if (!s.empty() && !(std::log(t[i]) > s.back())) {
      out.reason = fmt::format(
          "local_exponent: t[{}] = {} does not increase; expected strictly increasing times", i,
          t[i]);
      return out;
    }
    s.push_back(std::log(t[i]));
    f.push_back(std::log(y[i]));
  }
  if (s.size() < 2) {
    out.reason =
        fmt::format("local_exponent: {} samples with t > 0; expected at least 2", s.size());
    return out;
  }
  const double h = params.step;
  const int K = std::max(1, static_cast<int>(std::lround(params.window / h)));
  const auto n =
      static_cast<std::size_t>(std::floor((s.back() - s.front()) / h * (1.0 + 1e-12))) + 1;
  if (n < 2 * static_cast<std::size_t>(K) + 1) {
    out.reason = fmt::format(
        "local_exponent: ln t spans {} but the window needs 2 K h = {} (window = {}, step = {})",
        s.back() - s.front(), 2 * K * h, params.window, h);
    return out;
  }
  // Resample ln y at s_j by linear interpolation.
  std::vector<double> g(n);
  std::size_t seg = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const double sj = std::min(s.front() + static_cast<double>(j) * h, s.back());
    while (seg + 2 < s.size() && s[seg + 1] < sj) ++seg;
    const double w = (sj - s[seg]) / (s[seg + 1] - s[seg]);
    g[j] = f[seg] + w * (f[seg + 1] - f[seg]);
  }
  out.step = h;
  out.half_points = K;
  out.ok = true;
  const double norm = h * K * (K + 1) * (2 * K + 1) / 3.0;
  for (std::size_t j = K; j + K < n; ++j) {
    double sum = 0.0;
    for (int m = -K; m <= K; ++m) sum += m * g[j + m];
    out.t.push_back(std::exp(s.front() + static_cast<double>(j) * h));
    out.alpha.push_back(-sum / norm);
  }
  return out;
}

Crossover crossover_time(const LocalExponent& e, double level) {
  Crossover c;
  c.level = level;
  if (e.alpha.empty()) return c;
  std::size_t jmax = 0;
  for (std::size_t j = 1; j < e.alpha.size(); ++j)
    if (e.alpha[j] > e.alpha[jmax]) jmax = j;
  c.alpha_max = e.alpha[jmax];
  c.t_max = e.t[jmax];
  if (!(c.alpha_max >= level)) return c;
  for (std::size_t j = jmax; j + 1 < e.alpha.size(); ++j) {
    if (e.alpha[j] >= level && e.alpha[j + 1] < level) {
      const double frac = (e.alpha[j] - level) / (e.alpha[j] - e.alpha[j + 1]);
      const double s0 = std::log(e.t[j]), s1 = std::log(e.t[j + 1]);
      c.t0 = std::exp(s0 + frac * (s1 - s0));
      c.found = true;
      return c;
    }
  }
  return c;
}

}  // namespace granmd::analysis
