#include "granmd/analysis/coarse_grain.hpp"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "granmd/analysis/axis_names.hpp"
#include "granmd/analysis/checks.hpp"
#include "granmd/core/error.hpp"

namespace granmd::analysis {

namespace {
// |V| of the D components; std::hypot avoids overflow and is what 2D has always used.
double norm(double a, double b) { return std::hypot(a, b); }
double norm(double a, double b, double c) { return std::hypot(a, b, c); }
}  // namespace

template <int D>
CoarseGrid<D> coarse_grain(const std::array<std::span<const double>, D>& positions,
                           const std::array<std::span<const double>, D>& velocities,
                           const Lattice<D>& lattice) {
  constexpr std::string_view where = "coarse_grain";
  using detail::kPositionNames;
  using detail::kVelocityNames;
  if (lattice.size() < 2) throw InputError("coarse_grain: the lattice is not set (M = 0)");
  const double L = lattice.box_length();
  const std::size_t n_particles = positions[0].size();
  // Checked in the order x-y(-z), x-vx, x-vy(, x-vz), then positions, then velocities: the 2D
  // messages are the ones they have always been.
  for (int d = 1; d < D; ++d)
    detail::require_same_length(where, "x", n_particles, kPositionNames[d], positions[d].size());
  for (int d = 0; d < D; ++d)
    detail::require_same_length(where, "x", n_particles, kVelocityNames[d], velocities[d].size());
  for (int d = 0; d < D; ++d) detail::require_positions(where, kPositionNames[d], positions[d], L);
  for (int d = 0; d < D; ++d) detail::require_finite(where, kVelocityNames[d], velocities[d]);

  const int M = lattice.size();
  const std::size_t sites = lattice.sites();
  CoarseGrid<D> g;
  g.lattice = lattice;
  g.particles = n_particles;
  g.mean_count = static_cast<double>(n_particles) / static_cast<double>(sites);
  g.count.assign(sites, 0);
  for (auto& c : g.v) c.assign(sites, 0.0);
  const double inv_a = M / L;
  for (std::size_t i = 0; i < n_particles; ++i) {
    std::size_t b = 0;  // row-major, x fastest: b = (iz*M + iy)*M + ix
    for (int d = D - 1; d >= 0; --d) {
      int id = static_cast<int>(positions[d][i] * inv_a);
      if (id >= M) id = M - 1;  // x just below L rounds to x/a = M
      b = b * M + static_cast<std::size_t>(id);
    }
    ++g.count[b];
    for (int d = 0; d < D; ++d) g.v[d][b] += velocities[d][i];
  }
  g.psi.resize(sites);
  for (auto& c : g.u) c.assign(sites, 0.0);
  for (std::size_t b = 0; b < sites; ++b) {
    const std::int32_t n = g.count[b];
    g.psi[b] = static_cast<double>(n) > g.mean_count ? 1.0 : -1.0;
    if (n == 0) {
      ++g.empty_boxes;
      continue;
    }
    for (int d = 0; d < D; ++d) g.v[d][b] /= n;
    const double speed = [&] {
      if constexpr (D == 2)
        return norm(g.v[0][b], g.v[1][b]);
      else
        return norm(g.v[0][b], g.v[1][b], g.v[2][b]);
    }();
    if (speed == 0.0) {
      ++g.zero_velocity_boxes;
      continue;
    }
    for (int d = 0; d < D; ++d) g.u[d][b] = g.v[d][b] / speed;
  }
  return g;
}

template CoarseGrid<2> coarse_grain<2>(const std::array<std::span<const double>, 2>&,
                                       const std::array<std::span<const double>, 2>&,
                                       const Lattice<2>&);
template CoarseGrid<3> coarse_grain<3>(const std::array<std::span<const double>, 3>&,
                                       const std::array<std::span<const double>, 3>&,
                                       const Lattice<3>&);

}  // namespace granmd::analysis
