#include "granmd/analysis/checks.hpp"

#include <cmath>

#include <fmt/format.h>

#include "granmd/core/error.hpp"

namespace granmd::analysis::detail {

void require_same_length(std::string_view where, std::string_view name_a, std::size_t a,
                         std::string_view name_b, std::size_t b) {
  if (a != b)
    throw InputError(fmt::format("{}: {} has {} elements but {} has {}; expected equal lengths",
                                 where, name_b, b, name_a, a));
}

void require_finite(std::string_view where, std::string_view name, std::span<const double> v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InputError(fmt::format("{}: {}[{}] = {} is not finite", where, name, i, v[i]));
}

void require_positions(std::string_view where, std::string_view name, std::span<const double> v,
                       double box_length) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(v[i] >= 0.0 && v[i] < box_length))
      throw InputError(fmt::format(
          "{}: {}[{}] = {} is outside [0, L) with L = {}; wrap positions into the box first", where,
          name, i, v[i], box_length));
}

void require_field(std::string_view where, std::string_view name, std::span<const double> v,
                   const Lattice<2>& lattice) {
  if (lattice.size() < 2)
    throw InputError(fmt::format("{}: the lattice is not set (M = {})", where, lattice.size()));
  if (v.size() != lattice.sites())
    throw InputError(fmt::format("{}: field {} has {} values; expected M^2 = {} (M = {})", where,
                                 name, v.size(), lattice.sites(), lattice.size()));
  require_finite(where, name, v);
}

void require_positive(std::string_view where, std::string_view name, double value) {
  if (!std::isfinite(value) || value <= 0.0)
    throw InputError(fmt::format("{}: {} = {}; expected a finite value > 0", where, name, value));
}

void require_field(std::string_view where, std::string_view name, std::span<const double> v,
                   const Lattice<3>& lattice) {
  const int M = lattice.size();
  if (M < 2) throw InputError(fmt::format("{}: the 3D lattice is not set (M = {})", where, M));
  if (v.size() == lattice.sites()) return require_finite(where, name, v);
  throw InputError(fmt::format("{}: field {} has {} values; expected M^3 = {} (M = {})", where,
                               name, v.size(), lattice.sites(), M));
}

}  // namespace granmd::analysis::detail
