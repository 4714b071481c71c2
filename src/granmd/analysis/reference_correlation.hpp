#pragma once
// Brute-force reference for C(r) and S(k): the direct sums of correlation.hpp, O(M^(2D)) (M^4 in
// 2D, M^6 in 3D), written independently of the FFT path (own loops, own shell binning over the
// full periodic cell / zone). For tests on small lattices (2D M <~ 32, 3D M <~ 12); the FFT path
// must match it to rounding. With R, r, q integer vectors of D components in 0..M-1:
//   C(r) = (1/M^D) sum_c sum_R b_c(R) b_c(R + r mod M)
//   S(q) = sum_c |sum_R b_c(R) exp(-2 pi i (q.R)/M)|^2 / M^D
// Returns a CorrelationResult with the same fields (maps always kept).
#include <span>

#include "granmd/analysis/correlation.hpp"

namespace granmd::analysis {

template <int D>
CorrelationResult<D> reference_correlation(const Lattice<D>& lattice,
                                           std::span<const std::span<const double>> components);

CorrelationResult<2> reference_correlation(const Lattice<2>& lattice, std::span<const double> a);
CorrelationResult<2> reference_correlation(const Lattice<2>& lattice, std::span<const double> ax,
                                           std::span<const double> ay);
CorrelationResult<3> reference_correlation(const Lattice<3>& lattice, std::span<const double> a);
CorrelationResult<3> reference_correlation(const Lattice<3>& lattice, std::span<const double> ax,
                                           std::span<const double> ay, std::span<const double> az);

}  // namespace granmd::analysis
