#include "granmd/analysis/coarse_grain.hpp"

#include <cmath>

#include <fmt/format.h>

#include "granmd/analysis/checks.hpp"
#include "granmd/core/error.hpp"

namespace granmd::analysis {

CoarseGrid coarse_grain(std::span<const double> x, std::span<const double> y,
                        std::span<const double> vx, std::span<const double> vy,
                        const Lattice& lattice) {
  constexpr std::string_view where = "coarse_grain";
  if (lattice.size() < 2) throw InputError("coarse_grain: the lattice is not set (M = 0)");
  const double L = lattice.box_length();
  detail::require_same_length(where, "x", x.size(), "y", y.size());
  detail::require_same_length(where, "x", x.size(), "vx", vx.size());
  detail::require_same_length(where, "x", x.size(), "vy", vy.size());
  detail::require_positions(where, "x", x, L);
  detail::require_positions(where, "y", y, L);
  detail::require_finite(where, "vx", vx);
  detail::require_finite(where, "vy", vy);

  const int M = lattice.size();
  const std::size_t sites = lattice.sites();
  CoarseGrid g;
  g.lattice = lattice;
  g.particles = x.size();
  g.mean_count = static_cast<double>(x.size()) / static_cast<double>(sites);
  g.count.assign(sites, 0);
  g.vx.assign(sites, 0.0);
  g.vy.assign(sites, 0.0);
  const double inv_a = M / L;
  for (std::size_t i = 0; i < x.size(); ++i) {
    int ix = static_cast<int>(x[i] * inv_a);
    int iy = static_cast<int>(y[i] * inv_a);
    if (ix >= M) ix = M - 1;
    if (iy >= M) iy = M - 1;
    const std::size_t b = static_cast<std::size_t>(iy) * M + ix;
    ++g.count[b];
    g.vx[b] += vx[i];
    g.vy[b] += vy[i];
  }
  g.psi.resize(sites);
  g.ux.assign(sites, 0.0);
  g.uy.assign(sites, 0.0);
  for (std::size_t b = 0; b < sites; ++b) {
    const std::int32_t n = g.count[b];
    g.psi[b] = static_cast<double>(n) > g.mean_count ? 1.0 : -1.0;
    if (n == 0) {
      ++g.empty_boxes;
      continue;
    }
    g.vx[b] /= n;
    g.vy[b] /= n;
    const double speed = std::hypot(g.vx[b], g.vy[b]);
    if (speed == 0.0) {
      ++g.zero_velocity_boxes;
      continue;
    }
    g.ux[b] = g.vx[b] / speed;
    g.uy[b] = g.vy[b] / speed;
  }
  return g;
}

}  // namespace granmd::analysis
