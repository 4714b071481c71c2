#pragma once
// Input validation shared by the analysis classes. Every failure throws granmd::InputError with a
// message that names the function, the parameter and what was expected.
#include <cstddef>
#include <span>
#include <string_view>

#include "granmd/analysis/lattice.hpp"

namespace granmd::analysis::detail {

// `name_b` must have as many elements as `name_a`.
void require_same_length(std::string_view where, std::string_view name_a, std::size_t a,
                         std::string_view name_b, std::size_t b);

// Every value finite.
void require_finite(std::string_view where, std::string_view name, std::span<const double> v);

// Every coordinate finite and inside [0, L).
void require_positions(std::string_view where, std::string_view name, std::span<const double> v,
                       double box_length);

// A lattice field: exactly M^2 finite values.
void require_field(std::string_view where, std::string_view name, std::span<const double> v,
                   const Lattice<2>& lattice);
// A 3D lattice field: exactly M^3 finite values.
void require_field(std::string_view where, std::string_view name, std::span<const double> v,
                   const Lattice<3>& lattice);

// A finite, strictly positive parameter.
void require_positive(std::string_view where, std::string_view name, double value);

}  // namespace granmd::analysis::detail
