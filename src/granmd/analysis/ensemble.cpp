#include "granmd/analysis/ensemble.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "granmd/core/error.hpp"

namespace granmd::analysis {

namespace {
void require_runs(std::string_view where, std::size_t k) {
  if (k < 1) throw InputError(fmt::format("{}: empty run list; expected K >= 1 runs", where));
}
void require_lengths(std::string_view where, const std::vector<std::vector<double>>& runs) {
  for (std::size_t k = 1; k < runs.size(); ++k)
    if (runs[k].size() != runs[0].size())
      throw InputError(
          fmt::format("{}: run {} has {} points but run 0 has {}; expected curves of equal length",
                      where, k, runs[k].size(), runs[0].size()));
}
}  // namespace

std::vector<double> mean_curve_without(const std::vector<std::vector<double>>& runs,
                                       std::size_t skip) {
  std::vector<double> m(runs[0].size(), 0.0);
  std::size_t used = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (k == skip) continue;
    ++used;
    for (std::size_t i = 0; i < m.size(); ++i) m[i] += runs[k][i];
  }
  for (double& v : m) v /= static_cast<double>(used);
  return m;
}

ScalarStats ensemble_scalar(std::span<const double> values) {
  require_runs("ensemble_scalar", values.size());
  ScalarStats s;
  s.runs = values.size();
  const double K = static_cast<double>(values.size());
  double m = 0;
  for (double v : values) m += v;
  m /= K;
  s.mean = m;
  if (values.size() > 1) {
    double ss = 0;
    for (double v : values) ss += (v - m) * (v - m);
    s.std_dev = std::sqrt(ss / (K - 1.0));
    s.standard_error = s.std_dev / std::sqrt(K);
  }
  return s;
}

CurveStats ensemble_curves(const std::vector<std::vector<double>>& runs) {
  require_runs("ensemble_curves", runs.size());
  require_lengths("ensemble_curves", runs);
  CurveStats c;
  c.runs = runs.size();
  const std::size_t n = runs[0].size();
  const double K = static_cast<double>(runs.size());
  c.mean = mean_curve_without(runs, runs.size());
  c.std_dev.assign(n, std::numeric_limits<double>::quiet_NaN());
  c.standard_error = c.std_dev;
  if (runs.size() > 1)
    for (std::size_t i = 0; i < n; ++i) {
      double ss = 0;
      for (const auto& r : runs) ss += (r[i] - c.mean[i]) * (r[i] - c.mean[i]);
      c.std_dev[i] = std::sqrt(ss / (K - 1.0));
      c.standard_error[i] = c.std_dev[i] / std::sqrt(K);
    }
  return c;
}

void EnsembleCurve::accumulate(std::span<const double> curve) {
  if (!runs_.empty() && curve.size() != runs_[0].size())
    throw InputError(fmt::format(
        "EnsembleCurve::accumulate: curve has {} points but the first run had {}; expected "
        "curves of equal length",
        curve.size(), runs_[0].size()));
  runs_.emplace_back(curve.begin(), curve.end());
}

JackknifeResult jackknife(const std::vector<std::vector<double>>& runs,
                          const std::function<double(std::span<const double>)>& estimator) {
  require_runs("jackknife", runs.size());
  require_lengths("jackknife", runs);
  JackknifeResult j;
  j.runs = runs.size();
  j.value = estimator(mean_curve_without(runs, runs.size()));
  const std::size_t K = runs.size();
  if (K < 2) return j;
  std::vector<double> f(K);
  double fm = 0;
  for (std::size_t i = 0; i < K; ++i) {
    f[i] = estimator(mean_curve_without(runs, i));
    fm += f[i];
  }
  fm /= static_cast<double>(K);
  double ss = 0;
  for (double v : f) ss += (v - fm) * (v - fm);
  j.standard_error = std::sqrt(static_cast<double>(K - 1) / static_cast<double>(K) * ss);
  return j;
}

template <int D>
void CorrelationEnsemble<D>::accumulate(const CorrelationResult<D>& run) {
  if (c_raw_.empty()) {
    lattice_ = run.lattice;
    components_ = run.components;
  } else if (run.lattice.size() != lattice_.size() ||
             run.lattice.box_length() != lattice_.box_length() || run.components != components_) {
    throw InputError(fmt::format(
        "CorrelationEnsemble::accumulate: run has M = {}, L = {}, {} components but the first "
        "run had M = {}, L = {}, {}; expected the same lattice and field",
        run.lattice.size(), run.lattice.box_length(), run.components, lattice_.size(),
        lattice_.box_length(), components_));
  }
  c_raw_.push_back(run.c_raw);
  c_norm_.push_back(run.c);
  s_.push_back(run.s);
  c0_.push_back(run.c0);
}

template <int D>
CorrelationEnsembleResult CorrelationEnsemble<D>::reduce() const {
  require_runs("CorrelationEnsemble::reduce", c_raw_.size());
  CorrelationEnsembleResult out;
  out.runs = c_raw_.size();
  const int nmax = lattice_.max_shell();
  const double a = lattice_.cell_side();
  for (int n = 0; n <= nmax; ++n) {
    out.r_lattice.push_back(n);
    out.r.push_back(n * a);
  }
  for (int n = 1; n <= nmax; ++n) out.k.push_back(n * lattice_.dk());
  out.c_raw = ensemble_curves(c_raw_).mean;
  out.c0 = ensemble_scalar(c0_);
  // c_raw[0] is C(0) of each run, so normalising the mean curve by its first point divides by
  // the mean C(0).
  auto normalise = [](std::span<const double> raw) {
    std::vector<double> g(raw.size(), std::numeric_limits<double>::quiet_NaN());
    if (!raw.empty() && raw[0] > 0.0)
      for (std::size_t i = 0; i < raw.size(); ++i) g[i] = raw[i] / raw[0];
    return g;
  };
  out.c = normalise(out.c_raw);
  out.c_stderr = ensemble_curves(c_norm_).standard_error;
  const CurveStats s = ensemble_curves(s_);
  out.s = s.mean;
  out.s_stderr = s.standard_error;
  out.lengths = correlation_lengths(out.c, a);
  auto length_at = [&](double thr) {
    return jackknife(c_raw_,
                     [&](std::span<const double> raw) {
                       return crossing_length(normalise(raw), thr, a).length;
                     })
        .standard_error;
  };
  out.quarter_stderr = length_at(0.25);
  out.half_stderr = length_at(0.5);
  out.zero_stderr = length_at(0.0);
  return out;
}

template class CorrelationEnsemble<2>;
template class CorrelationEnsemble<3>;

double jackknife_stderr(const std::vector<std::vector<double>>& runs,
                        const std::function<double(std::span<const double>)>& estimator) {
  if (runs.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  return jackknife(runs, estimator).standard_error;
}

std::vector<double> jackknife_curve_stderr(
    const std::vector<std::vector<double>>& runs,
    const std::function<std::vector<double>(std::span<const double>)>& f, std::size_t n) {
  std::vector<double> se(n, std::numeric_limits<double>::quiet_NaN());
  const std::size_t K = runs.size();
  if (K < 2) return se;
  std::vector<std::vector<double>> fi(K);
  for (std::size_t i = 0; i < K; ++i) {
    fi[i] = f(mean_curve_without(runs, i));
    if (fi[i].size() != n) return se;
  }
  for (std::size_t j = 0; j < n; ++j) {
    double m = 0;
    for (std::size_t i = 0; i < K; ++i) m += fi[i][j];
    m /= static_cast<double>(K);
    double ss = 0;
    for (std::size_t i = 0; i < K; ++i) ss += (fi[i][j] - m) * (fi[i][j] - m);
    se[j] = std::sqrt(static_cast<double>(K - 1) / static_cast<double>(K) * ss);
  }
  return se;
}

}  // namespace granmd::analysis
