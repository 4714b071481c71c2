// The temperature stage of a reduction (reduction_state.hpp): T(t) averaged over the runs, the
// reduced temperature T/T(0), the local exponent alpha(t) = -d ln T / d ln t of the mean T, the
// crossover time t0 (alpha = 1.25 on the way down) and Haff's law T0 / (1 + t/tau)^2 fitted on
// an early window; errors by the jackknife over the runs.
#include <cmath>

#include <fmt/format.h>

#include "granmd/analysis/reduction_state.hpp"

namespace granmd::analysis::reduction {

namespace {

std::vector<double> ratio_to_first(std::span<const double> m) {
  std::vector<double> r(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) r[i] = m[i] / m[0];
  return r;
}

// The reason t0 was not found, from the maximum of alpha.
std::string crossover_reason(const Crossover& c, const LocalExponent& alpha) {
  if (c.alpha_max < kCrossoverLevel)
    return fmt::format("alpha never reaches {} (its maximum is {:.4g} at t = {:.4g})",
                       kCrossoverLevel, c.alpha_max, c.t_max);
  return fmt::format(
      "alpha does not fall back below {} after its maximum {:.4g} at t = {:.4g} before the end of "
      "the series (t = {:.4g})",
      kCrossoverLevel, c.alpha_max, c.t_max, alpha.t.back());
}

template <int D>
void crossover(Reduction<D>& r) {
  Temperature& T = r.temperature;
  CrossoverSummary& cs = r.result.crossover;
  if (!T.alpha.ok) {
    cs.reason = "no local exponent: " + T.alpha.reason;
    return;
  }
  auto alpha_of = [&](std::span<const double> mean) {
    return local_exponent(T.t, mean, kAlphaParams);
  };
  T.alpha_stderr = jackknife_curve_stderr(
      T.T_runs, [&](std::span<const double> m) { return alpha_of(m).alpha; }, T.alpha.alpha.size());
  cs.crossover = crossover_time(T.alpha, kCrossoverLevel);
  cs.found = cs.crossover.found;
  if (!cs.found) cs.reason = crossover_reason(cs.crossover, T.alpha);
  cs.t0_error = jackknife_stderr(T.T_runs, [&](std::span<const double> m) {
    const Crossover c = crossover_time(alpha_of(m), kCrossoverLevel);
    return c.found ? c.t0 : nan;
  });
  cs.alpha_max_error = jackknife_stderr(T.T_runs, [&](std::span<const double> m) {
    return crossover_time(alpha_of(m), kCrossoverLevel).alpha_max;
  });
  if (!T.alpha.alpha.empty()) {
    cs.alpha_end = T.alpha.alpha.back();
    cs.t_alpha_end = T.alpha.t.back();
    if (T.alpha_stderr.size() == T.alpha.alpha.size()) cs.alpha_end_error = T.alpha_stderr.back();
  }
}

// The free exponent p of T0 / (1 + t/tau)^p on Haff's window, its run-to-run error, and the
// window's systematic error: p and the p = 2 tau refitted on windows whose start moves by
// 10 % and 20 % of the window's length and whose end moves back by 20 %. A fit on the mean
// T(t) of many runs has a tiny statistical error; how much the answer depends on where the
// window is put is then the larger error, and a verdict must include it.
template <int D>
void haff_exponent(Reduction<D>& r, double a, double b) {
  const Temperature& T = r.temperature;
  HaffSummary& h = r.result.haff;
  h.exponent = haff_exponent_fit(T.t, T.T_mean, a, b);
  if (!h.exponent.ok) return;
  h.p_error = r.K > 1
                  ? jackknife_stderr(T.T_runs,
                                     [&](std::span<const double> mean) {
                                       const HaffExponentFit f = haff_exponent_fit(T.t, mean, a, b);
                                       return f.ok ? f.p : nan;
                                     })
                  : h.exponent.p_stderr;
  double p_sys = 0.0, tau_sys = 0.0;
  bool every_window_fitted = true;
  for (const auto& [start_shift, end_shift] : kHaffWindowShifts) {
    const double s = a + start_shift * (b - a), e = b - end_shift * (b - a);
    const HaffExponentFit f = haff_exponent_fit(T.t, T.T_mean, s, e);
    const HaffFit f2 = haff_fit(T.t, T.T_mean, s, e);
    h.shifted.push_back({s, e, f.ok ? f.p : nan, f2.ok ? f2.tau : nan});
    every_window_fitted = every_window_fitted && f.ok && f2.ok;
    if (f.ok) p_sys = std::max(p_sys, std::abs(f.p - h.exponent.p));
    if (f2.ok) tau_sys = std::max(tau_sys, std::abs(f2.tau - h.fit.tau));
  }
  // a shifted window the data cannot fit leaves the systematic error unknown (NaN), not small
  h.p_systematic = every_window_fitted ? p_sys : nan;
  h.tau_systematic = every_window_fitted ? tau_sys : nan;
}

// Haff's window: [analysis.haff_start, analysis.haff_end] if set, else up to half the time of
// the maximum of alpha (Haff's law holds while alpha rises as 2t/(t + tau)).
template <int D>
void haff(Reduction<D>& r) {
  const Temperature& T = r.temperature;
  const Settings& set = r.settings;
  const CrossoverSummary& cs = r.result.crossover;
  HaffSummary& h = r.result.haff;
  h.window_start = set.haff_start;
  if (set.haff_end > 0) {
    h.window_end = set.haff_end;
    h.window_rule = fmt::format("[analysis.haff_start, analysis.haff_end] = [{}, {}] (set)",
                                set.haff_start, set.haff_end);
  } else if (T.alpha.ok && std::isfinite(cs.crossover.t_max)) {
    h.window_end = 0.5 * cs.crossover.t_max;
    h.window_rule = fmt::format(
        "auto: from analysis.haff_start = {} to half the time of the maximum of alpha "
        "(alpha_max = {:.4g} at t = {:.4g})",
        set.haff_start, cs.crossover.alpha_max, cs.crossover.t_max);
  } else {
    h.window_end = T.t.back();
    h.window_rule = fmt::format(
        "auto: alpha not available, from analysis.haff_start = {} to "
        "the end of the run",
        set.haff_start);
  }
  const double a = h.window_start, b = h.window_end;
  h.fit = haff_fit(T.t, T.T_mean, a, b);
  h.ok = h.fit.ok;
  if (!h.ok)
    h.reason = h.fit.reason;
  else if (!h.fit.converged)
    h.reason = "the Levenberg-Marquardt iteration did not converge";
  if (!h.ok) return;
  auto fitted = [&](double HaffFit::*member) {
    return [&, member](std::span<const double> mean) {
      const HaffFit f = haff_fit(T.t, mean, a, b);
      return f.ok ? f.*member : nan;
    };
  };
  h.tau_error = r.K > 1 ? jackknife_stderr(T.T_runs, fitted(&HaffFit::tau)) : h.fit.tau_stderr;
  h.T0_error = r.K > 1 ? jackknife_stderr(T.T_runs, fitted(&HaffFit::T0)) : h.fit.T0_stderr;
  haff_exponent(r, a, b);
}

}  // namespace

template <int D>
void reduce_temperature(Reduction<D>& r) {
  Temperature& T = r.temperature;
  T.t = r.runs[0].t;
  for (const auto& run : r.runs) {
    T.T_runs.push_back(run.T);
    T.kurtosis_runs.push_back(run.kurtosis_vx);
  }
  const CurveStats mean_T = ensemble_curves(T.T_runs);
  T.T_mean = mean_T.mean;
  T.T_stderr = mean_T.standard_error;
  const CurveStats kurtosis = ensemble_curves(T.kurtosis_runs);
  T.kurtosis_mean = kurtosis.mean;
  T.kurtosis_stderr = kurtosis.standard_error;
  r.result.T0 = T.T_mean[0];
  T.T0_stderr = T.T_stderr[0];
  T.T_ratio = ratio_to_first(T.T_mean);
  T.T_ratio_stderr = jackknife_curve_stderr(T.T_runs, ratio_to_first, T.t.size());
  if (r.runs[0].bare) {
    // A bare trajectory has T(t) only at its frames, far too sparse for alpha = -dlnT/dlnt on
    // a window of +-0.1 in ln t, and Haff's fit is a statement about the thermo series.
    const std::string why = std::string(kSkippedNoThermo);
    T.alpha.reason = why;
    r.result.crossover.reason = why;
    r.result.haff.reason = why;
    r.result.haff.window_rule = why;
    return;
  }
  T.alpha = local_exponent(T.t, T.T_mean, kAlphaParams);
  crossover(r);
  haff(r);
}

template void reduce_temperature<2>(Reduction<2>&);
template void reduce_temperature<3>(Reduction<3>&);

}  // namespace granmd::analysis::reduction
