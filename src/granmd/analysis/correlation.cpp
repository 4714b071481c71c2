#include "granmd/analysis/correlation.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "granmd/analysis/checks.hpp"
#include "granmd/analysis/fft_plans.hpp"
#include "granmd/core/error.hpp"

namespace granmd::analysis {

LengthScale crossing_length(std::span<const double> g, double threshold, double cell_side) {
  LengthScale out;
  out.threshold = threshold;
  if (g.empty() || !(g[0] > threshold)) return out;
  for (std::size_t n = 1; n < g.size(); ++n) {
    if (!std::isfinite(g[n])) return out;
    if (g[n] <= threshold) {
      const double hi = g[n - 1], lo = g[n];
      out.lattice = static_cast<double>(n - 1) + (hi - threshold) / (hi - lo);
      out.length = out.lattice * cell_side;
      out.crossed = true;
      return out;
    }
  }
  return out;
}

CorrelationLengths correlation_lengths(std::span<const double> g, double cell_side) {
  return {crossing_length(g, 0.25, cell_side), crossing_length(g, 0.5, cell_side),
          crossing_length(g, 0.0, cell_side)};
}

namespace detail {

template <int D>
void finish_correlation(CorrelationResult<D>& res, double variance, double mean_square) {
  const int nmax = res.lattice.max_shell();
  const double a = res.lattice.cell_side();
  res.r_lattice.resize(nmax + 1);
  res.r.resize(nmax + 1);
  for (int n = 0; n <= nmax; ++n) {
    res.r_lattice[n] = n;
    res.r[n] = n * a;
  }
  res.k.resize(nmax);
  for (int n = 1; n <= nmax; ++n) res.k[n - 1] = n * res.lattice.dk();
  res.c.assign(res.c_raw.size(), std::numeric_limits<double>::quiet_NaN());
  const bool degenerate = !(variance > 1e-24 * mean_square) || !(res.c0 > 0.0);
  if (!degenerate)
    for (std::size_t n = 0; n < res.c_raw.size(); ++n) res.c[n] = res.c_raw[n] / res.c0;
  res.lengths = correlation_lengths(res.c, a);
}

template void finish_correlation<2>(CorrelationResult<2>&, double, double);
template void finish_correlation<3>(CorrelationResult<3>&, double, double);

}  // namespace detail

template <int D>
FieldCorrelation<D>::FieldCorrelation(Lattice<D> lattice, CorrelationOptions options)
    : lattice_(lattice), options_(options) {
  if (lattice_.size() < 2)
    throw InputError("FieldCorrelation: the lattice is not set (M = 0); expected M >= 2");
}

template <int D>
CorrelationResult<D> FieldCorrelation<D>::scalar(std::span<const double> a) const {
  const std::span<const double> comps[1] = {a};
  return compute(comps);
}

template <int D>
CorrelationResult<D> FieldCorrelation<D>::vector(std::span<const double> ax,
                                                 std::span<const double> ay) const
    requires(D == 2) {
  const std::span<const double> comps[2] = {ax, ay};
  return compute(comps);
}

template <int D>
CorrelationResult<D> FieldCorrelation<D>::vector(std::span<const double> ax,
                                                 std::span<const double> ay,
                                                 std::span<const double> az) const
    requires(D == 3) {
  const std::span<const double> comps[3] = {ax, ay, az};
  return compute(comps);
}

template <int D>
CorrelationResult<D> FieldCorrelation<D>::compute(
    std::span<const std::span<const double>> components) const {
  constexpr std::string_view where = "FieldCorrelation";
  if (components.empty())
    throw InputError("FieldCorrelation: components is empty; expected at least one field");
  for (std::size_t c = 0; c < components.size(); ++c)
    detail::require_field(where, fmt::format("component {}", c), components[c], lattice_);

  const int M = lattice_.size();
  const detail::SpectralPlan<D>& plan = detail::spectral_plan<D>(M);
  const std::size_t sites = lattice_.sites();
  const std::size_t half = plan.half;
  const double inv_sites = 1.0 / static_cast<double>(sites);

  CorrelationResult<D> res;
  res.lattice = lattice_;
  res.components = static_cast<int>(components.size());

  detail::RealBuffer real = detail::make_real_buffer(sites);
  detail::ComplexBuffer cplx = detail::make_complex_buffer(half);
  std::vector<double> spectrum(half, 0.0);  // sum_c |B_c(q)|^2 on the half spectrum
  double variance = 0.0, mean_square = 0.0;
  for (const auto& a : components) {
    double sum = 0.0;
    for (std::size_t i = 0; i < sites; ++i) sum += a[i];
    const double mean = sum * inv_sites;
    res.mean.push_back(mean);
    double var = 0.0, sq = 0.0;
    for (std::size_t i = 0; i < sites; ++i) {
      const double b = a[i] - mean;
      real[i] = b;
      var += b * b;
      sq += a[i] * a[i];
    }
    variance += var * inv_sites;
    mean_square += sq * inv_sites;
    fftw_execute_dft_r2c(plan.r2c, real.get(), cplx.get());
    for (std::size_t j = 0; j < half; ++j)
      spectrum[j] += cplx[j][0] * cplx[j][0] + cplx[j][1] * cplx[j][1];
  }
  for (std::size_t j = 0; j < half; ++j) {
    spectrum[j] *= inv_sites;  // S(q)
    cplx[j][0] = spectrum[j];
    cplx[j][1] = 0.0;
  }
  fftw_execute_dft_c2r(plan.c2r, cplx.get(), real.get());
  // C(r) = (1/M^D) sum_q S(q) e^{iqr}; FFTW's backward transform is the unnormalised sum.
  for (std::size_t i = 0; i < sites; ++i) real[i] *= inv_sites;
  res.c0 = real[0];

  const int nmax = plan.max_shell;
  res.r_count = plan.r_count;
  res.c_raw.assign(nmax + 1, 0.0);
  for (std::size_t i = 0; i < sites; ++i) {
    const int n = plan.r_shell[i];
    if (n >= 0) res.c_raw[n] += real[i];
  }
  for (int n = 0; n <= nmax; ++n) res.c_raw[n] /= static_cast<double>(plan.r_count[n]);

  std::vector<double> s_shell(nmax + 1, 0.0);
  for (std::size_t j = 0; j < half; ++j) {
    const int n = plan.k_shell[j];
    if (n >= 0) s_shell[n] += plan.k_weight[j] * spectrum[j];
  }
  res.s.resize(nmax);
  res.k_count.resize(nmax);
  for (int n = 1; n <= nmax; ++n) {
    res.s[n - 1] = s_shell[n] / static_cast<double>(plan.k_count[n]);
    res.k_count[n - 1] = plan.k_count[n];
  }

  if (options_.keep_maps) {
    res.c_map.assign(real.get(), real.get() + sites);
    res.s_map.resize(sites);
    for (std::size_t i = 0; i < sites; ++i) {
      // S(-q) = S(q) for a real field: the wavevectors with qx >= nkx are mirrors of stored ones,
      // -q = (M - qx, (M - qy) mod M[, (M - qz) mod M]).
      std::array<int, D> q = lattice_.coords(i);
      if (q[0] >= plan.nkx) {
        q[0] = M - q[0];
        for (int d = 1; d < D; ++d) q[d] = (M - q[d]) % M;
      }
      std::size_t j = 0;  // half-spectrum index ((qz*M + qy)*nkx + qx)
      for (int d = D - 1; d >= 1; --d) j = j * M + static_cast<std::size_t>(q[d]);
      res.s_map[i] = spectrum[j * plan.nkx + static_cast<std::size_t>(q[0])];
    }
  }
  detail::finish_correlation(res, variance, mean_square);
  return res;
}

template class FieldCorrelation<2>;
template class FieldCorrelation<3>;

}  // namespace granmd::analysis
