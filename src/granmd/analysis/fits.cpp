#include "granmd/analysis/fits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "granmd/analysis/checks.hpp"
#include "granmd/core/error.hpp"

namespace granmd::analysis {

namespace {

struct LineFit {
  double slope = 0, intercept = 0, slope_se = 0, intercept_se = 0, rms = 0;
};

LineFit fit_line(const std::vector<double>& X, const std::vector<double>& Y) {
  const double n = static_cast<double>(X.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < X.size(); ++i) {
    mx += X[i];
    my += Y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < X.size(); ++i) {
    sxx += (X[i] - mx) * (X[i] - mx);
    sxy += (X[i] - mx) * (Y[i] - my);
  }
  LineFit f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double ssr = 0;
  for (std::size_t i = 0; i < X.size(); ++i) {
    const double r = Y[i] - f.intercept - f.slope * X[i];
    ssr += r * r;
  }
  const double s2 = ssr / (n - 2.0);
  f.slope_se = std::sqrt(s2 / sxx);
  f.intercept_se = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
  f.rms = std::sqrt(ssr / n);
  return f;
}

// The reason a window cannot be fitted, or empty.
std::string window_problem(std::string_view where, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
    return fmt::format("{}: window [{}, {}]; expected finite bounds with min < max", where, lo, hi);
  return {};
}

}  // namespace

PowerLawFit power_law_fit(std::span<const double> x, std::span<const double> y, double x_min,
                          double x_max) {
  constexpr std::string_view where = "power_law_fit";
  detail::require_same_length(where, "x", x.size(), "y", y.size());
  PowerLawFit out;
  out.x_min = x_min;
  out.x_max = x_max;
  out.reason = window_problem(where, x_min, x_max);
  if (!out.reason.empty()) return out;
  std::vector<double> X, Y;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] >= x_min && x[i] <= x_max)) continue;
    if (!(x[i] > 0 && y[i] > 0 && std::isfinite(y[i]) && std::isfinite(x[i]))) {
      ++out.skipped;
      continue;
    }
    X.push_back(std::log(x[i]));
    Y.push_back(std::log(y[i]));
  }
  if (X.size() < 3) {
    out.reason =
        fmt::format("power_law_fit: window [{}, {}] holds {} usable samples; expected at least 3",
                    x_min, x_max, X.size());
    return out;
  }
  const LineFit f = fit_line(X, Y);
  out.points = X.size();
  out.exponent = f.slope;
  out.exponent_stderr = f.slope_se;
  out.amplitude = std::exp(f.intercept);
  out.log_amplitude_stderr = f.intercept_se;
  out.residual_rms = f.rms;
  out.ok = std::isfinite(f.slope);
  if (!out.ok) out.reason = "power_law_fit: the slope is not finite (all ln x equal?)";
  return out;
}

// The samples of a Haff fit: (t, ln T) inside [t_min, t_max]; the reason they cannot be
// fitted (a bad window, t < 0, T not finite and > 0, fewer than min_points), or empty.
static std::string haff_samples(std::string_view where, std::span<const double> t,
                                std::span<const double> T, double t_min, double t_max,
                                std::size_t min_points, std::vector<double>& ts,
                                std::vector<double>& ys) {
  std::string reason = window_problem(where, t_min, t_max);
  if (!reason.empty()) return reason;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!(t[i] >= t_min && t[i] <= t_max)) continue;
    if (t[i] < 0.0)
      return fmt::format("{}: t[{}] = {}; expected t >= 0 in the window", where, i, t[i]);
    if (!(T[i] > 0.0 && std::isfinite(T[i])))
      return fmt::format("{}: T[{}] = {}; expected finite T > 0", where, i, T[i]);
    ts.push_back(t[i]);
    ys.push_back(std::log(T[i]));
  }
  if (ts.size() < min_points)
    return fmt::format("{}: window [{}, {}] holds {} samples; expected at least {}", where, t_min,
                       t_max, ts.size(), min_points);
  return {};
}

// The start of either Haff fit: the window and the samples (ts, ln T) in it, or the reason
// there are none to fit (then out.reason is set and the caller returns out).
template <class Fit>
Fit haff_fit_start(std::string_view where, std::span<const double> t, std::span<const double> T,
                   double t_min, double t_max, std::size_t min_points, std::vector<double>& ts,
                   std::vector<double>& ys) {
  detail::require_same_length(where, "t", t.size(), "T", T.size());
  Fit out;
  out.t_min = t_min;
  out.t_max = t_max;
  out.reason = haff_samples(where, t, T, t_min, t_max, min_points, ts, ys);
  if (out.reason.empty()) out.points = ts.size();
  return out;
}

HaffFit haff_fit(std::span<const double> t, std::span<const double> T, double t_min, double t_max) {
  std::vector<double> ts, ys;
  HaffFit out = haff_fit_start<HaffFit>("haff_fit", t, T, t_min, t_max, 3, ts, ys);
  if (!out.reason.empty()) return out;
  const std::size_t n = ts.size();

  // model ln T = a - 2 ln(1 + t e^-b); a solved exactly for fixed b (profile).
  auto profile_a = [&](double b) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += ys[i] + 2.0 * std::log1p(ts[i] * std::exp(-b));
    return s / static_cast<double>(n);
  };
  auto ssr_of = [&](double a, double b) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = ys[i] - a + 2.0 * std::log1p(ts[i] * std::exp(-b));
      s += r * r;
    }
    return s;
  };
  double tmax_pos = 0.0, tmin_pos = 0.0;
  for (double v : ts) {
    tmax_pos = std::max(tmax_pos, v);
    if (v > 0.0 && (tmin_pos == 0.0 || v < tmin_pos)) tmin_pos = v;
  }
  if (tmax_pos <= 0.0) tmax_pos = 1.0;
  if (tmin_pos <= 0.0) tmin_pos = tmax_pos;
  // Scan tau over [1e-3 t_min+, 1e3 t_max].
  const double b_lo = std::log(tmin_pos) - std::log(1e3), b_hi = std::log(tmax_pos) + std::log(1e3);
  double b = b_lo, best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 120; ++i) {
    const double bb = b_lo + (b_hi - b_lo) * i / 120.0;
    const double s = ssr_of(profile_a(bb), bb);
    if (s < best) {
      best = s;
      b = bb;
    }
  }
  double a = profile_a(b);
  double ssr = ssr_of(a, b);
  double lambda = 1e-3;
  auto normal = [&](double aa, double bb, double& h11, double& h12, double& h22, double& g1,
                    double& g2) {
    h11 = h12 = h22 = g1 = g2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = ts[i] * std::exp(-bb);
      const double r = ys[i] - aa + 2.0 * std::log1p(x);
      const double j1 = 1.0, j2 = 2.0 * x / (1.0 + x);  // d model / d(a, b)
      h11 += j1 * j1;
      h12 += j1 * j2;
      h22 += j2 * j2;
      g1 += j1 * r;
      g2 += j2 * r;
    }
  };
  int it = 0;
  for (; it < 500; ++it) {
    double h11, h12, h22, g1, g2;
    normal(a, b, h11, h12, h22, g1, g2);
    bool accepted = false;
    for (int tries = 0; tries < 60 && !accepted; ++tries) {
      const double d11 = h11 * (1 + lambda), d22 = h22 * (1 + lambda);
      const double det = d11 * d22 - h12 * h12;
      if (!(det > 0)) {
        lambda *= 10;
        continue;
      }
      const double da = (d22 * g1 - h12 * g2) / det;
      const double db = (d11 * g2 - h12 * g1) / det;
      const double s_new = ssr_of(a + da, b + db);
      if (s_new <= ssr) {
        const double rel = (ssr - s_new) / std::max(ssr, 1e-300);
        a += da;
        b += db;
        ssr = s_new;
        lambda = std::max(lambda / 10, 1e-12);
        accepted = true;
        if (rel < 1e-14 || (std::abs(da) < 1e-13 && std::abs(db) < 1e-13)) out.converged = true;
      } else {
        lambda *= 10;
      }
    }
    if (!accepted) {
      out.converged = true;
      break;
    }  // no downhill step left: at the minimum
    if (out.converged) break;
  }
  out.iterations = it + 1;
  double h11, h12, h22, g1, g2;
  normal(a, b, h11, h12, h22, g1, g2);
  const double det = h11 * h22 - h12 * h12;
  const double s2 = ssr / static_cast<double>(n - 2);
  const double var_a = s2 * h22 / det, var_b = s2 * h11 / det, cov = -s2 * h12 / det;
  out.T0 = std::exp(a);
  out.tau = std::exp(b);
  out.T0_stderr = out.T0 * std::sqrt(var_a);
  out.tau_stderr = out.tau * std::sqrt(var_b);
  out.correlation = cov / std::sqrt(var_a * var_b);
  out.residual_rms = std::sqrt(ssr / static_cast<double>(n));
  out.ok = std::isfinite(out.tau);
  if (!out.ok) out.reason = "the fit gave no finite tau";
  return out;
}

HaffExponentFit haff_exponent_fit(std::span<const double> t, std::span<const double> T,
                                  double t_min, double t_max) {
  constexpr std::string_view where = "haff_exponent_fit";
  std::vector<double> ts, ys;
  HaffExponentFit out = haff_fit_start<HaffExponentFit>(where, t, T, t_min, t_max, 4, ts, ys);
  if (!out.reason.empty()) return out;
  const std::size_t n = ts.size();
  // For b = ln tau: x_i = ln(1 + t_i e^-b), ln T_i = a - p x_i, (a, p) by linear least squares.
  struct Linear {
    double a = 0, p = 0, ssr = std::numeric_limits<double>::infinity();
  };
  auto solve = [&](double b) {
    Linear L;
    double mx = 0, my = 0;
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = std::log1p(ts[i] * std::exp(-b));
      mx += x[i];
      my += ys[i];
    }
    mx /= static_cast<double>(n);
    my /= static_cast<double>(n);
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < n; ++i) {
      sxx += (x[i] - mx) * (x[i] - mx);
      sxy += (x[i] - mx) * (ys[i] - my);
    }
    if (!(sxx > 0)) return L;
    L.p = -sxy / sxx;
    L.a = my + L.p * mx;
    L.ssr = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = ys[i] - L.a + L.p * x[i];
      L.ssr += r * r;
    }
    return L;
  };
  double tmax_pos = 0.0, tmin_pos = 0.0;
  for (double v : ts) {
    tmax_pos = std::max(tmax_pos, v);
    if (v > 0.0 && (tmin_pos == 0.0 || v < tmin_pos)) tmin_pos = v;
  }
  if (!(tmax_pos > tmin_pos && tmin_pos > 0.0)) {
    out.reason = fmt::format("{}: the window [{}, {}] needs samples at two times t > 0", where,
                             t_min, t_max);
    return out;
  }
  // Scan tau over [1e-2 t_min+, 1e2 t_max] (241 points), then golden section on the bracket.
  constexpr int kScan = 240;
  const double b_lo = std::log(tmin_pos) - std::log(1e2), b_hi = std::log(tmax_pos) + std::log(1e2);
  const double db = (b_hi - b_lo) / kScan;
  int best = 0;
  double best_ssr = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kScan; ++i) {
    const double s = solve(b_lo + db * i).ssr;
    if (s < best_ssr) {
      best_ssr = s;
      best = i;
    }
  }
  if (best == 0 || best == kScan) {
    out.reason = fmt::format(
        "{}: the least squares put tau at the edge of its scan ({:.3g}): over [{}, {}] the "
        "exponent and tau are not separately determined",
        where, std::exp(b_lo + db * best), t_min, t_max);
    return out;
  }
  double lo = b_lo + db * (best - 1), hi = b_lo + db * (best + 1);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = hi - g * (hi - lo), d = lo + g * (hi - lo);
  double fc = solve(c).ssr, fd = solve(d).ssr;
  for (int it = 0; it < 200 && hi - lo > 1e-13; ++it) {
    if (fc < fd) {
      hi = d;
      d = c;
      fd = fc;
      c = hi - g * (hi - lo);
      fc = solve(c).ssr;
    } else {
      lo = c;
      c = d;
      fc = fd;
      d = lo + g * (hi - lo);
      fd = solve(d).ssr;
    }
  }
  const double b = 0.5 * (lo + hi);
  const Linear L = solve(b);
  // Covariance of (a, p, b): sigma^2 (J^T J)^-1, J rows (1, -x_i, p t_i e^-b / (1 + t_i e^-b)).
  double H[3][3] = {};
  for (std::size_t i = 0; i < n; ++i) {
    const double u = ts[i] * std::exp(-b);
    const double J[3] = {1.0, -std::log1p(u), L.p * u / (1.0 + u)};
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) H[r][q] += J[r] * J[q];
  }
  const double det = H[0][0] * (H[1][1] * H[2][2] - H[1][2] * H[2][1]) -
                     H[0][1] * (H[1][0] * H[2][2] - H[1][2] * H[2][0]) +
                     H[0][2] * (H[1][0] * H[2][1] - H[1][1] * H[2][0]);
  const double s2 = L.ssr / static_cast<double>(n - 3);
  // diagonal of the inverse: cofactors / det
  const double inv00 = (H[1][1] * H[2][2] - H[1][2] * H[2][1]) / det;
  const double inv11 = (H[0][0] * H[2][2] - H[0][2] * H[2][0]) / det;
  const double inv22 = (H[0][0] * H[1][1] - H[0][1] * H[1][0]) / det;
  out.T0 = std::exp(L.a);
  out.p = L.p;
  out.tau = std::exp(b);
  out.T0_stderr = out.T0 * std::sqrt(s2 * inv00);
  out.p_stderr = std::sqrt(s2 * inv11);
  out.tau_stderr = out.tau * std::sqrt(s2 * inv22);
  out.residual_rms = std::sqrt(L.ssr / static_cast<double>(n));
  out.ok = std::isfinite(out.p) && std::isfinite(out.tau);
  if (!out.ok) out.reason = fmt::format("{}: the fit gave no finite p and tau", where);
  return out;
}

PorodFit porod_fit(std::span<const double> k, std::span<const double> S, double domain_length,
                   double kl_min, double kmax_fraction) {
  constexpr std::string_view where = "porod_fit";
  detail::require_same_length(where, "k", k.size(), "S", S.size());
  detail::require_positive(where, "domain_length", domain_length);
  detail::require_positive(where, "kl_min", kl_min);
  detail::require_positive(where, "kmax_fraction", kmax_fraction);
  PorodFit out;
  if (k.empty()) return out;
  double k_last = 0;
  for (double v : k)
    if (std::isfinite(v)) k_last = std::max(k_last, v);
  out.k_min = kl_min / domain_length;
  out.k_max = kmax_fraction * k_last;
  std::vector<double> X, Y;
  for (std::size_t i = 0; i < k.size(); ++i)
    if (k[i] >= out.k_min && k[i] <= out.k_max && k[i] > 0 && S[i] > 0 && std::isfinite(S[i])) {
      X.push_back(std::log(k[i]));
      Y.push_back(std::log(S[i]));
    }
  out.points = X.size();
  if (X.size() < 3) return out;
  const LineFit f = fit_line(X, Y);
  out.p = -f.slope;
  out.p_stderr = f.slope_se;
  out.amplitude = std::exp(f.intercept);
  out.ok = std::isfinite(out.p);
  return out;
}

}  // namespace granmd::analysis
