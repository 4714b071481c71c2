#include "granmd/analysis/reference_correlation.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "granmd/analysis/checks.hpp"
#include "granmd/core/error.hpp"

namespace granmd::analysis {

CorrelationResult reference_correlation(const Lattice& lattice,
                                        std::span<const std::span<const double>> components) {
  if (components.empty())
    throw InputError("reference_correlation: components is empty; expected at least one field");
  for (std::size_t c = 0; c < components.size(); ++c)
    detail::require_field("reference_correlation", fmt::format("component {}", c), components[c],
                          lattice);
  const int M = lattice.size();
  const std::size_t sites = lattice.sites();
  CorrelationResult res;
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
    auto at = [&](int x, int y) { return b[static_cast<std::size_t>(y % M) * M + x % M]; };
    for (int dy = 0; dy < M; ++dy)
      for (int dx = 0; dx < M; ++dx) {
        double sum = 0.0;
        for (int y = 0; y < M; ++y)
          for (int x = 0; x < M; ++x) sum += at(x, y) * at(x + dx, y + dy);
        res.c_map[static_cast<std::size_t>(dy) * M + dx] += sum / static_cast<double>(sites);
      }
    for (int qy = 0; qy < M; ++qy)
      for (int qx = 0; qx < M; ++qx) {
        double re = 0.0, im = 0.0;
        for (int y = 0; y < M; ++y)
          for (int x = 0; x < M; ++x) {
            const int j = static_cast<int>((static_cast<long>(qx) * x + static_cast<long>(qy) * y) % M);
            re += at(x, y) * cs[j];
            im -= at(x, y) * sn[j];
          }
        res.s_map[static_cast<std::size_t>(qy) * M + qx] +=
            (re * re + im * im) / static_cast<double>(sites);
      }
  }
  res.c0 = res.c_map[0];

  // Shell averages over the full plane, minimum image (-M/2, M/2].
  const int nmax = lattice.max_shell();
  std::vector<double> csum(nmax + 1, 0.0), ssum(nmax + 1, 0.0);
  std::vector<std::size_t> count(nmax + 1, 0);
  for (int j = 0; j < M; ++j)
    for (int i = 0; i < M; ++i) {
      const double mx = i <= M / 2 ? i : i - M;  // i == M/2 (even M) lies beyond n_max anyway
      const double my = j <= M / 2 ? j : j - M;
      const double rho = std::sqrt(mx * mx + my * my);
      for (int n = 0; n <= nmax; ++n)
        if (rho >= n - 0.5 && rho < n + 0.5) {
          csum[n] += res.c_map[static_cast<std::size_t>(j) * M + i];
          ssum[n] += res.s_map[static_cast<std::size_t>(j) * M + i];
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

CorrelationResult reference_correlation(const Lattice& lattice, std::span<const double> a) {
  const std::span<const double> comps[1] = {a};
  return reference_correlation(lattice, comps);
}

CorrelationResult reference_correlation(const Lattice& lattice, std::span<const double> ax,
                                        std::span<const double> ay) {
  const std::span<const double> comps[2] = {ax, ay};
  return reference_correlation(lattice, comps);
}

}  // namespace granmd::analysis
