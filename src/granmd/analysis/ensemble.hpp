#pragma once
// Run-to-run statistics over K independent runs (the paper averages over ten).
//   mean           = (1/K) sum_k y_k
//   std_dev        = sqrt( sum_k (y_k - mean)^2 / (K - 1) )   (sample standard deviation)
//   standard_error = std_dev / sqrt(K)                             (NaN for K = 1)
// Curves are averaged point by point and must all have the same length. NaN inputs propagate
// (a run whose length scale was not crossed makes that point's mean NaN): filter first if a
// partial average is wanted.
// Jackknife (for quantities extracted from an average, like L from the averaged C(r)):
//   value = f(mean of all K runs),  f_i = f(mean without run i),
//   se    = sqrt( (K-1)/K sum_i (f_i - mean_i f_i)^2 )             (NaN for K = 1)
// CorrelationEnsemble applies the physics-notes rule "average C and S over runs first, then
// extract L": the mean un-normalised shell curve C_raw is divided by the mean C(0), the lengths
// are read from that curve, and their errors come from the jackknife over runs.
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "granmd/analysis/correlation.hpp"

namespace granmd::analysis {

struct ScalarStats {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double mean = nan, std_dev = nan, standard_error = nan;
  std::size_t runs = 0;
};

struct CurveStats {
  std::vector<double> mean, std_dev, standard_error;
  std::size_t runs = 0;
};

// Throws InputError("... empty run list") for K < 1; for curves also on mismatched lengths.
ScalarStats ensemble_scalar(std::span<const double> values);
CurveStats ensemble_curves(const std::vector<std::vector<double>>& runs);

// Mean curve over the runs except run `skip` (skip >= runs.size(): over all runs); the
// leave-one-out means of the jackknife.
std::vector<double> mean_curve_without(const std::vector<std::vector<double>>& runs,
                                       std::size_t skip);

// accumulate -> reduce versions of the above.
class EnsembleScalar {
 public:
  void accumulate(double value) { values_.push_back(value); }
  ScalarStats reduce() const { return ensemble_scalar(values_); }
  std::size_t runs() const { return values_.size(); }

 private:
  std::vector<double> values_;
};

class EnsembleCurve {
 public:
  // Throws InputError if the length differs from the first accumulated curve.
  void accumulate(std::span<const double> curve);
  CurveStats reduce() const { return ensemble_curves(runs_); }
  std::size_t runs() const { return runs_.size(); }

 private:
  std::vector<std::vector<double>> runs_;
};

struct JackknifeResult {
  double value = std::numeric_limits<double>::quiet_NaN();
  double standard_error = std::numeric_limits<double>::quiet_NaN();
  std::size_t runs = 0;
};

// `estimator` maps a mean curve to a number. Throws like ensemble_curves.
JackknifeResult jackknife(const std::vector<std::vector<double>>& runs,
                          const std::function<double(std::span<const double>)>& estimator);

// The jackknife standard error of estimator(mean curve); NaN for fewer than 2 runs.
double jackknife_stderr(const std::vector<std::vector<double>>& runs,
                        const std::function<double(std::span<const double>)>& estimator);

// Point by point, the jackknife standard error of a curve f(mean curve) of n points: the
// leave-one-out curves f(mean without run i) give se_j = sqrt((K-1)/K sum_i (f_ij - <f_j>)^2).
// All NaN for fewer than 2 runs, or when f returns a curve of another length (no curve).
std::vector<double> jackknife_curve_stderr(
    const std::vector<std::vector<double>>& runs,
    const std::function<std::vector<double>(std::span<const double>)>& f, std::size_t n);

struct CorrelationEnsembleResult {
  std::size_t runs = 0;
  std::vector<double> r_lattice, r;  // shells, as in CorrelationResult
  std::vector<double> c;             // mean C_raw / mean C(0)
  std::vector<double> c_stderr;      // run-to-run standard error of the per-run C/C(0)
  std::vector<double> c_raw;         // mean C_raw
  ScalarStats c0;                    // C(0) over runs
  std::vector<double> k;
  std::vector<double> s, s_stderr;  // mean S(k) and its standard error
  CorrelationLengths lengths;       // read from `c`
  double quarter_stderr = std::numeric_limits<double>::quiet_NaN();  // jackknife, length units
  double half_stderr = std::numeric_limits<double>::quiet_NaN();
  double zero_stderr = std::numeric_limits<double>::quiet_NaN();
};

// C(r) and S(k) of one field over K runs, in either dimension: the shells (r_n = n a, k_n = n
// 2 pi / L) are the same integer shells of the M^D lattice in 2D and 3D, so the result type is
// one.
template <int D>
class CorrelationEnsemble {
 public:
  // Throws InputError if the lattice (M, L) or the components differ from the first run.
  void accumulate(const CorrelationResult<D>& run);
  // Throws InputError("... empty run list") if nothing was accumulated.
  CorrelationEnsembleResult reduce() const;
  std::size_t runs() const { return c_raw_.size(); }

 private:
  Lattice<D> lattice_;
  int components_ = 0;
  std::vector<std::vector<double>> c_raw_, c_norm_, s_;
  std::vector<double> c0_;
};
extern template class CorrelationEnsemble<2>;
extern template class CorrelationEnsemble<3>;

}  // namespace granmd::analysis
