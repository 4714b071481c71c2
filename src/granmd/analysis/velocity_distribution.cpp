#include "granmd/analysis/velocity_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "granmd/analysis/checks.hpp"
#include "granmd/core/error.hpp"

namespace granmd::analysis {

namespace {
double gauss(double c) { return std::exp(-0.5 * c * c) / std::sqrt(2.0 * std::numbers::pi); }
// P(a <= c < b) for a standard normal, accurate in both tails.
double gauss_prob(double a, double b) {
  if (a >= 0.0) return 0.5 * (std::erfc(a / std::numbers::sqrt2) - std::erfc(b / std::numbers::sqrt2));
  if (b <= 0.0) return 0.5 * (std::erfc(-b / std::numbers::sqrt2) - std::erfc(-a / std::numbers::sqrt2));
  return 0.5 * (std::erf(b / std::numbers::sqrt2) - std::erf(a / std::numbers::sqrt2));
}
}  // namespace

VelocityDistribution::VelocityDistribution(VelocityHistogramParams params) : params_(params) {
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

void VelocityDistribution::accumulate(std::span<const double> vx, std::span<const double> vy) {
  constexpr std::string_view where = "VelocityDistribution::accumulate";
  detail::require_same_length(where, "vx", vx.size(), "vy", vy.size());
  if (vx.empty()) throw InputError("VelocityDistribution::accumulate: vx is empty; expected N >= 1");
  detail::require_finite(where, "vx", vx);
  detail::require_finite(where, "vy", vy);
  ++frames_;
  const std::size_t n = vx.size();
  double sum2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum2 += vx[i] * vx[i] + vy[i] * vy[i];
  const double T = sum2 / (2.0 * static_cast<double>(n));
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
  auto add = [&](double v, double& s2, double& s4) {
    const double c = v * inv_sd;
    const double c2 = c * c;
    s2 += c2;
    s4 += c2 * c2;
    if (std::abs(c) > 3.0) ++tail_;
    const int b = bin_of(c, scale, range);
    if (b < 0) ++outside_; else ++counts_[b];
    const int rb = bin_of(v, raw_scale, raw_half_width_);
    if (rb < 0) ++raw_outside_; else ++raw_counts_[rb];
  };
  double x2 = 0.0, x4 = 0.0, y2 = 0.0, y4 = 0.0;
  for (std::size_t i = 0; i < n; ++i) add(vx[i], x2, x4);
  for (std::size_t i = 0; i < n; ++i) add(vy[i], y2, y4);
  cx2_ += x2; cx4_ += x4; cy2_ += y2; cy4_ += y4;
  c2_ += x2 + y2;
  c4_ += x4 + y4;
  samples_ += 2 * n;
  samples_x_ += n;
}

VelocityStats VelocityDistribution::reduce() const {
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
  const double nx = static_cast<double>(samples_x_);
  s.temperature = t_sum_ / static_cast<double>(t_frames_);
  s.kurtosis = (c4_ / ns) / ((c2_ / ns) * (c2_ / ns));
  s.kurtosis_x = (cx4_ / nx) / ((cx2_ / nx) * (cx2_ / nx));
  s.kurtosis_y = (cy4_ / nx) / ((cy2_ / nx) * (cy2_ / nx));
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

VelocityStats velocity_distribution(std::span<const double> vx, std::span<const double> vy,
                                    VelocityHistogramParams params) {
  VelocityDistribution d(params);
  d.accumulate(vx, vy);
  return d.reduce();
}

}  // namespace granmd::analysis
