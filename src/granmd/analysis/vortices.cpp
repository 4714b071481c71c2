#include "granmd/analysis/vortices.hpp"

#include <cmath>
#include <numbers>

#include "granmd/analysis/checks.hpp"

namespace granmd::analysis {

VortexCount count_vortices(std::span<const double> ux, std::span<const double> uy,
                           const Lattice<2>& lattice) {
  constexpr std::string_view where = "count_vortices";
  detail::require_field(where, "ux", ux, lattice);
  detail::require_field(where, "uy", uy, lattice);
  const int M = lattice.size();
  const std::size_t sites = lattice.sites();
  VortexCount out;
  out.plaquettes = sites;
  out.charge.assign(sites, 0);
  auto idx = [M](int ix, int iy) {
    return static_cast<std::size_t>(iy % M) * M + static_cast<std::size_t>(ix % M);
  };
  auto empty = [&](std::size_t i) { return ux[i] == 0.0 && uy[i] == 0.0; };
  auto turn = [&](std::size_t i, std::size_t j) {
    double d = std::atan2(ux[i] * uy[j] - uy[i] * ux[j], ux[i] * ux[j] + uy[i] * uy[j]);
    if (d <= -std::numbers::pi) d += 2.0 * std::numbers::pi;  // (-pi, pi]
    return d;
  };
  for (int iy = 0; iy < M; ++iy)
    for (int ix = 0; ix < M; ++ix) {
      const std::size_t c0 = idx(ix, iy), c1 = idx(ix + 1, iy), c2 = idx(ix + 1, iy + 1),
                        c3 = idx(ix, iy + 1);
      if (empty(c0) || empty(c1) || empty(c2) || empty(c3)) {
        ++out.skipped;
        continue;
      }
      const double sum = turn(c0, c1) + turn(c1, c2) + turn(c2, c3) + turn(c3, c0);
      const long q = std::lround(sum / (2.0 * std::numbers::pi));
      out.charge[c0] = static_cast<std::int8_t>(q);
      if (q == 1)
        ++out.plus;
      else if (q == -1)
        ++out.minus;
      else if (q != 0)
        ++out.other;
    }
  const double area = lattice.box_length() * lattice.box_length();
  out.density_plus = static_cast<double>(out.plus) / area;
  out.density_minus = static_cast<double>(out.minus) / area;
  const double a = lattice.cell_side();
  out.valid_area = static_cast<double>(out.plaquettes - out.skipped) * a * a;
  return out;
}

}  // namespace granmd::analysis
