#pragma once
// Brute-force reference for C(r) and S(k): the direct sums of correlation.hpp, O(M^4), written
// independently of the FFT path (own loops, own shell binning over the full plane). For tests
// on small lattices (M <~ 32); the FFT path must match it to rounding.
//   C(dx, dy) = (1/M^2) sum_c sum_{x,y} b_c(x, y) b_c(x+dx mod M, y+dy mod M)
//   S(qx, qy) = sum_c |sum_{x,y} b_c(x, y) exp(-2 pi i (qx x + qy y)/M)|^2 / M^2
// Returns a CorrelationResult with the same fields (maps always kept).
#include <span>

#include "granmd/analysis/correlation.hpp"

namespace granmd::analysis {

CorrelationResult reference_correlation(const Lattice& lattice,
                                        std::span<const std::span<const double>> components);
CorrelationResult reference_correlation(const Lattice& lattice, std::span<const double> a);
CorrelationResult reference_correlation(const Lattice& lattice, std::span<const double> ax,
                                        std::span<const double> ay);

}  // namespace granmd::analysis
