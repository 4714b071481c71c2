#pragma once
// Fits of the paper's laws: power laws (L ~ t^theta, T ~ t^-alpha, Porod tails) and Haff's law.
//
// Power law y = A x^theta on a window [x_min, x_max]: ordinary least squares of ln y on ln x over
// the samples inside the window with x > 0 and y > 0 finite (others skipped and counted):
//   theta = Sxy / Sxx,  ln A = <ln y> - theta <ln x>,  sigma^2 = sum resid^2 / (n - 2),
//   se(theta) = sqrt(sigma^2 / Sxx),  se(ln A) = sqrt(sigma^2 (1/n + <ln x>^2 / Sxx)).
//
// Haff: T(t) = T0 / (1 + t/tau)^2 on [t_min, t_max] (t >= 0), nonlinear least squares on ln T
// (relative errors weighted equally) in the parameters (ln T0, ln tau) by Levenberg-Marquardt,
// started from the best point of a log-spaced scan of tau (with ln T0 solved exactly at each
// tau). Covariance sigma^2 (J^T J)^-1 at the optimum, sigma^2 = SSR/(n-2); the standard errors
// of T0 and tau follow by the delta method (se(T0) = T0 se(ln T0), se(tau) = tau se(ln tau)).
//
// Haff with a free exponent: T(t) = T0 / (1 + t/tau)^p on [t_min, t_max], least squares on ln T
// in (ln T0, p, ln tau). For fixed tau the model ln T = ln T0 - p ln(1 + t/tau) is linear in
// (ln T0, p), solved exactly; the residual is minimised over ln tau by a log-spaced scan
// followed by golden-section refinement. Covariance sigma^2 (J^T J)^-1 (3 x 3) at the optimum,
// sigma^2 = SSR/(n-3). p = 2 is Haff's law; the free p tests it (p and tau are separately
// determined only when the window reaches t ~ tau: a minimum at the edge of the scan is
// ok = false with that reason).
//
// Porod tail S(k) ~ k^-p: a power-law fit over k in [kl_min / L, kmax_fraction * k_last], L the
// domain length (e.g. L_0.25 in length units), k_last the largest k given; defaults kl_min = 3
// and kmax_fraction = 0.5 (past a few domain sizes, below half the lattice cut-off where the
// box discretisation flattens S). p = -theta. Expected p = d + 1 = 3 (psi), d + n = 4 (u).
#include <cstddef>
#include <limits>
#include <span>
#include <string>

namespace granmd::analysis {

struct PowerLawFit {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double exponent = nan;  // theta
  double exponent_stderr = nan;
  double amplitude = nan;             // A
  double log_amplitude_stderr = nan;  // se(ln A)
  double x_min = nan, x_max = nan;    // the window
  std::size_t points = 0;             // samples used
  std::size_t skipped = 0;            // samples in the window with x <= 0, y <= 0 or not finite
  double residual_rms = nan;          // sqrt(SSR / n) in ln y
  bool ok = false;
  std::string reason;  // why not, when !ok
};

// What the data decide is a result: a window that is empty or not finite, or fewer than 3 usable
// samples in it, gives ok = false and the reason. Mismatched lengths (a caller's bug) throw
// InputError naming the arrays.
PowerLawFit power_law_fit(std::span<const double> x, std::span<const double> y, double x_min,
                          double x_max);

struct HaffFit {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double T0 = nan, tau = nan;
  double T0_stderr = nan, tau_stderr = nan;
  double correlation = nan;  // corr(ln T0, ln tau)
  double t_min = nan, t_max = nan;
  std::size_t points = 0;
  double residual_rms = nan;  // sqrt(SSR / n) in ln T
  int iterations = 0;
  bool converged = false;
  bool ok = false;     // a fit was made (see converged for the iteration)
  std::string reason;  // why not, when !ok
};

// ok = false with the reason: a bad window, t < 0 or T <= 0 (or not finite) in the window, fewer
// than 3 samples in it. Mismatched lengths throw InputError.
HaffFit haff_fit(std::span<const double> t, std::span<const double> T, double t_min, double t_max);

struct HaffExponentFit {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double T0 = nan, tau = nan, p = nan;
  double T0_stderr = nan, tau_stderr = nan, p_stderr = nan;
  double t_min = nan, t_max = nan;
  std::size_t points = 0;
  double residual_rms = nan;  // sqrt(SSR / n) in ln T
  bool ok = false;
  std::string reason;  // why not, when !ok
};

// ok = false with the reason: as haff_fit, or fewer than 4 samples, or the optimum at the edge
// of the tau scan. Mismatched lengths throw InputError.
HaffExponentFit haff_exponent_fit(std::span<const double> t, std::span<const double> T,
                                  double t_min, double t_max);

struct PorodFit {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double p = nan, p_stderr = nan;  // S ~ k^-p
  double amplitude = nan;
  double k_min = nan, k_max = nan;  // the window used
  std::size_t points = 0;
  bool ok = false;  // false (NaNs) if the window holds fewer than 3 usable points
};

// Data-dependent window: never throws for a short window (ok = false instead); throws
// InputError for mismatched lengths or non-positive parameters.
PorodFit porod_fit(std::span<const double> k, std::span<const double> S, double domain_length,
                   double kl_min = 3.0, double kmax_fraction = 0.5);

}  // namespace granmd::analysis
