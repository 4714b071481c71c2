#include "granmd/analysis/velocity_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "granmd/analysis/axis_names.hpp"
#include "granmd/analysis/checks.hpp"
#include "granmd/core/error.hpp"

namespace granmd::analysis {

namespace {
double gauss(double c) { return std::exp(-0.5 * c * c) / std::sqrt(2.0 * std::numbers::pi); }
// P(a <= c < b) for a standard normal, accurate in both tails.
double gauss_prob(double a, double b) {
  if (a >= 0.0)
    return 0.5 * (std::erfc(a / std::numbers::sqrt2) - std::erfc(b / std::numbers::sqrt2));
  if (b <= 0.0)
    return 0.5 * (std::erfc(-b / std::numbers::sqrt2) - std::erfc(-a / std::numbers::sqrt2));
  return 0.5 * (std::erf(b / std::numbers::sqrt2) - std::erf(a / std::numbers::sqrt2));
}
}  // namespace

template <int D>
VelocityDistribution<D>::VelocityDistribution(VelocityHistogramParams params) : params_(params) {
  if (params.bins < 2)
    throw InputError(fmt::format(
        "VelocityDistribution: bins = {}; expected at least 2 histogram bins", params.bins));
  if (!std::isfinite(params.range) || params.range <= 0.0)
    throw InputError(fmt::format(
        "VelocityDistribution: range = {}; expected a finite half width > 0 in units of sqrt(T)",
        params.range));
  counts_.assign(params.bins, 0);
  raw_counts_.assign(params.bins, 0);
}

template <int D>
void VelocityDistribution<D>::accumulate(const std::array<std::span<const double>, D>& v) {
  constexpr std::string_view where = "VelocityDistribution::accumulate";
  using detail::kVelocityNames;
  for (int d = 1; d < D; ++d)
    detail::require_same_length(where, "vx", v[0].size(), kVelocityNames[d], v[d].size());
  if (v[0].empty())
    throw InputError("VelocityDistribution::accumulate: vx is empty; expected N >= 1");
  for (int d = 0; d < D; ++d) detail::require_finite(where, kVelocityNames[d], v[d]);
  ++frames_;
  const std::size_t n = v[0].size();
  // T = sum_i |v_i|^2 / (D N), |v_i|^2 summed over the components first (the 2D association).
  double sum2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double speed2 = 0.0;
    for (int d = 0; d < D; ++d) speed2 += v[d][i] * v[d][i];
    sum2 += speed2;
  }
  const double T = sum2 / (static_cast<double>(D) * static_cast<double>(n));
  if (!(T > 0.0)) return;
  t_sum_ += T;
  ++t_frames_;
  if (raw_half_width_ == 0.0) raw_half_width_ = params_.range * std::sqrt(T);

  const double inv_sd = 1.0 / std::sqrt(T);
  const int nb = params_.bins;
  const double range = params_.range;
  const double scale = nb / (2.0 * range);  // bins per unit c
  const double raw_scale = nb / (2.0 * raw_half_width_);
  auto bin_of = [nb](double z, double width_scale, double half) -> int {
    // z in [-half, half) -> 0..nb-1; -1 outside
    if (!(z >= -half && z < half)) return -1;
    int b = static_cast<int>((z + half) * width_scale);
    return b >= nb ? nb - 1 : b;
  };
  auto add = [&](double vi, double& s2, double& s4) {
    const double c = vi * inv_sd;
    const double c2 = c * c;
    s2 += c2;
    s4 += c2 * c2;
    if (std::abs(c) > 3.0) ++tail_;
    const int b = bin_of(c, scale, range);
    if (b < 0)
      ++outside_;
    else
      ++counts_[b];
    const int rb = bin_of(vi, raw_scale, raw_half_width_);
    if (rb < 0)
      ++raw_outside_;
    else
      ++raw_counts_[rb];
  };
  // Frame sums per component, then pooled: sum_d (frame sum of component d).
  std::array<double, D> f2{}, f4{};
  for (int d = 0; d < D; ++d)
    for (std::size_t i = 0; i < n; ++i) add(v[d][i], f2[d], f4[d]);
  double pooled2 = 0.0, pooled4 = 0.0;
  for (int d = 0; d < D; ++d) {
    axis2_[d] += f2[d];
    axis4_[d] += f4[d];
    pooled2 += f2[d];
    pooled4 += f4[d];
  }
  c2_ += pooled2;
  c4_ += pooled4;
  samples_ += static_cast<std::size_t>(D) * n;
  samples_per_axis_ += n;
}

template <int D>
VelocityStats VelocityDistribution<D>::reduce() const {
  VelocityStats s;
  s.frames = frames_;
  s.samples = samples_;
  const int nb = params_.bins;
  const double range = params_.range;
  const double dc = 2.0 * range / nb;
  s.bin_width = dc;
  s.c.resize(nb);
  s.f_mb.resize(nb);
  for (int b = 0; b < nb; ++b) {
    s.c[b] = -range + (b + 0.5) * dc;
    s.f_mb[b] = gauss(s.c[b]);
  }
  s.f.assign(nb, VelocityStats::nan);
  if (samples_ == 0) return s;

  const double ns = static_cast<double>(samples_);
  // kurtosis = (S4/n) / (S2/n)^2 of sums S2 = sum c^2, S4 = sum c^4 over n samples.
  auto kurtosis = [](double s2, double s4, double n) { return (s4 / n) / ((s2 / n) * (s2 / n)); };
  const double n_axis = static_cast<double>(samples_per_axis_);
  s.temperature = t_sum_ / static_cast<double>(t_frames_);
  s.kurtosis = kurtosis(c2_, c4_, ns);
  double* per_axis[3] = {&s.kurtosis_x, &s.kurtosis_y, &s.kurtosis_z};
  for (int d = 0; d < D; ++d) *per_axis[d] = kurtosis(axis2_[d], axis4_[d], n_axis);
  s.tail_weight = static_cast<double>(tail_) / ns;
  s.outside_fraction = static_cast<double>(outside_) / ns;
  s.chi2 = 0.0;
  for (int b = 0; b < nb; ++b) {
    s.f[b] = static_cast<double>(counts_[b]) / (ns * dc);
    const double expected = ns * gauss_prob(-range + b * dc, -range + (b + 1) * dc);
    if (expected >= 10.0) {
      const double d = static_cast<double>(counts_[b]) - expected;
      s.chi2 += d * d / expected;
      ++s.chi2_bins;
    }
  }
  const double dv = 2.0 * raw_half_width_ / nb;
  s.raw_bin_width = dv;
  s.v.resize(nb);
  s.f_raw.resize(nb);
  s.f_mb_raw.resize(nb);
  const double sd = std::sqrt(s.temperature);
  for (int b = 0; b < nb; ++b) {
    s.v[b] = -raw_half_width_ + (b + 0.5) * dv;
    s.f_raw[b] = static_cast<double>(raw_counts_[b]) / (ns * dv);
    s.f_mb_raw[b] = gauss(s.v[b] / sd) / sd;
  }
  return s;
}

template class VelocityDistribution<2>;
template class VelocityDistribution<3>;

VelocityStats velocity_distribution(std::span<const double> vx, std::span<const double> vy,
                                    VelocityHistogramParams params) {
  VelocityDistribution<2> d(params);
  d.accumulate(vx, vy);
  return d.reduce();
}

VelocityStats velocity_distribution(std::span<const double> vx, std::span<const double> vy,
                                    std::span<const double> vz, VelocityHistogramParams params) {
  VelocityDistribution<3> d(params);
  d.accumulate(vx, vy, vz);
  return d.reduce();
}

}  // namespace granmd::analysis
