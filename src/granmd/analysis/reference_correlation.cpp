#include "granmd/analysis/reference_correlation.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "granmd/analysis/checks.hpp"
#include "granmd/core/error.hpp"

namespace granmd::analysis {

template <int D>
CorrelationResult<D> reference_correlation(const Lattice<D>& lattice,
                                           std::span<const std::span<const double>> components) {
  if (components.empty())
    throw InputError("reference_correlation: components is empty; expected at least one field");
  for (std::size_t c = 0; c < components.size(); ++c)
    detail::require_field("reference_correlation", fmt::format("component {}", c), components[c],
                          lattice);
  const int M = lattice.size();
  const std::size_t sites = lattice.sites();
  CorrelationResult<D> res;
  res.lattice = lattice;
  res.components = static_cast<int>(components.size());
  res.c_map.assign(sites, 0.0);
  res.s_map.assign(sites, 0.0);

  // exp(-2 pi i j / M) for j = 0..M-1; phases reduced mod M exactly in integers.
  std::vector<double> cs(M), sn(M);
  for (int j = 0; j < M; ++j) {
    cs[j] = std::cos(2.0 * std::numbers::pi * j / M);
    sn[j] = std::sin(2.0 * std::numbers::pi * j / M);
  }
  // Site index of R + r (mod M in each component), and the phase index (q.R) mod M.
  auto shifted = [&](const std::array<int, D>& R, const std::array<int, D>& r) {
    std::array<int, D> s{};
    for (int d = 0; d < D; ++d) s[d] = (R[d] + r[d]) % M;
    return lattice.index(s);
  };
  auto phase = [&](const std::array<int, D>& q, const std::array<int, D>& R) {
    long qr = 0;
    for (int d = 0; d < D; ++d) qr += static_cast<long>(q[d]) * R[d];
    return static_cast<int>(qr % M);
  };
  double variance = 0.0, mean_square = 0.0;
  for (const auto& a : components) {
    double mean = 0.0;
    for (double v : a) mean += v;
    mean /= static_cast<double>(sites);
    res.mean.push_back(mean);
    std::vector<double> b(sites);
    for (std::size_t i = 0; i < sites; ++i) {
      b[i] = a[i] - mean;
      variance += b[i] * b[i] / static_cast<double>(sites);
      mean_square += a[i] * a[i] / static_cast<double>(sites);
    }
    for (std::size_t ir = 0; ir < sites; ++ir) {
      const std::array<int, D> r = lattice.coords(ir);
      double sum = 0.0;
      for (std::size_t iR = 0; iR < sites; ++iR) sum += b[iR] * b[shifted(lattice.coords(iR), r)];
      res.c_map[ir] += sum / static_cast<double>(sites);
    }
    for (std::size_t iq = 0; iq < sites; ++iq) {
      const std::array<int, D> q = lattice.coords(iq);
      double re = 0.0, im = 0.0;
      for (std::size_t iR = 0; iR < sites; ++iR) {
        const int j = phase(q, lattice.coords(iR));
        re += b[iR] * cs[j];
        im -= b[iR] * sn[j];
      }
      res.s_map[iq] += (re * re + im * im) / static_cast<double>(sites);
    }
  }
  res.c0 = res.c_map[0];

  // Shell averages over the full cell, minimum image (-M/2, M/2] in each component.
  const int nmax = lattice.max_shell();
  std::vector<double> csum(nmax + 1, 0.0), ssum(nmax + 1, 0.0);
  std::vector<std::size_t> count(nmax + 1, 0);
  for (std::size_t i = 0; i < sites; ++i) {
    const std::array<int, D> m = lattice.coords(i);
    double rho2 = 0.0;
    for (int d = 0; d < D; ++d) {
      const double md = m[d] <= M / 2 ? m[d] : m[d] - M;  // m = M/2 (even M) lies beyond n_max
      rho2 += md * md;
    }
    const double rho = std::sqrt(rho2);
    for (int n = 0; n <= nmax; ++n)
      if (rho >= n - 0.5 && rho < n + 0.5) {
        csum[n] += res.c_map[i];
        ssum[n] += res.s_map[i];
        ++count[n];
      }
  }
  res.r_count = count;
  res.c_raw.resize(nmax + 1);
  for (int n = 0; n <= nmax; ++n) res.c_raw[n] = csum[n] / static_cast<double>(count[n]);
  for (int n = 1; n <= nmax; ++n) {
    res.s.push_back(ssum[n] / static_cast<double>(count[n]));
    res.k_count.push_back(count[n]);
  }
  detail::finish_correlation(res, variance, mean_square);
  return res;
}

template CorrelationResult<2> reference_correlation<2>(const Lattice<2>&,
                                                       std::span<const std::span<const double>>);
template CorrelationResult<3> reference_correlation<3>(const Lattice<3>&,
                                                       std::span<const std::span<const double>>);

CorrelationResult<2> reference_correlation(const Lattice<2>& lattice, std::span<const double> a) {
  const std::span<const double> comps[1] = {a};
  return reference_correlation<2>(lattice, comps);
}

CorrelationResult<2> reference_correlation(const Lattice<2>& lattice, std::span<const double> ax,
                                           std::span<const double> ay) {
  const std::span<const double> comps[2] = {ax, ay};
  return reference_correlation<2>(lattice, comps);
}

CorrelationResult<3> reference_correlation(const Lattice<3>& lattice, std::span<const double> a) {
  const std::span<const double> comps[1] = {a};
  return reference_correlation<3>(lattice, comps);
}

CorrelationResult<3> reference_correlation(const Lattice<3>& lattice, std::span<const double> ax,
                                           std::span<const double> ay, std::span<const double> az) {
  const std::span<const double> comps[3] = {ax, ay, az};
  return reference_correlation<3>(lattice, comps);
}

}  // namespace granmd::analysis
