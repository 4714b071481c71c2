#pragma once
// Equal-time correlation function C(r) and structure factor S(k) of a lattice field, by FFT
// (paper Eqs. for C_psipsi and C_uu; physics-notes "Analysis conventions"), on the periodic
// M^D lattice, D = 2 (the paper's) or 3.
//
// Field a with n components a_c(R) on the lattice (n = 1 for psi, n = D for u), R and r integer
// vectors in lattice units, <.> the average over the M^D sites:
//   b_c(R) = a_c(R) - <a_c>
//   C(r)   = sum_c [ <a_c(R) a_c(R+r)> - <a_c>^2 ] = (1/M^D) sum_R sum_c b_c(R) b_c(R+r)
//   B_c(q) = sum_R b_c(R) exp(-i q.R),  q = 2 pi (qx, qy[, qz])/M   (FFTW forward, unnormalised)
//   S(q)   = sum_c |B_c(q)|^2 / M^D      so that C(r) = (1/M^D) sum_q S(q) exp(i q.r)
//                                        and S(q) = sum_r C(r) exp(-i q.r)  (lattice sums).
//   Parseval: sum_q S(q) = M^D C(0) = M^D sum_c var(a_c).
// Radial averages, unit-width shells in lattice units (circles in 2D, spheres in 3D): shell n
// collects the displacements (minimum image) with n - 1/2 <= |r| < n + 1/2, n = 0..n_max,
// n_max = floor((M-1)/2) (the shells that fit entirely inside the periodic cell). C(n) is the
// plain mean over the r_count[n] vectors of the shell; r is reported as n (lattice units) and
// n a (length units R1, a = L/M).
// In k the same integer shells: shell n collects the wavevectors with n - 1/2 <= |(qx,qy[,qz])|
// < n + 1/2, i.e. k-shells of width 2 pi / L centred on k_n = 2 pi n / L (1/R1); n = 0 (k = 0,
// where S = 0 identically after subtracting the mean) is excluded from the output.
// Normalisation: c = C / C(0); the un-normalised shell averages c_raw and C(0) = c0 are kept
// (c0 = 1 - <psi>^2 for psi; for u, empty boxes lower it below 1 - |<u>|^2). A constant field
// (variance <= 1e-24 <a^2>) has no normalisation: c is NaN and no length is crossed.
// S here is per lattice site (dimensionless); multiply by a^D for S in R1^D units.
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "granmd/analysis/lattice.hpp"

namespace granmd::analysis {

// A length read off a normalised correlation curve g(n) (g(0) = 1) as the first point where g
// falls to `threshold`: the first shell n >= 1 with g(n) <= threshold (g(n-1) > threshold), then
// linear interpolation between the bracketing shells,
//   r* = (n-1) + (g(n-1) - threshold) / (g(n-1) - g(n))     [lattice units]
// `crossed` is false and the values NaN if g never falls to the threshold (or g(0) <= it).
struct LengthScale {
  double threshold = std::numeric_limits<double>::quiet_NaN();
  double lattice = std::numeric_limits<double>::quiet_NaN();  // r* in lattice units
  double length = std::numeric_limits<double>::quiet_NaN();   // r* a, length units (R1)
  bool crossed = false;
};

// The three lengths of the paper's analysis: L at C/C(0) = 0.25 (the paper's definition of the
// cluster size), at 0.5, and the first zero.
struct CorrelationLengths {
  LengthScale quarter;  // 0.25
  LengthScale half;     // 0.5
  LengthScale zero;     // 0
};

LengthScale crossing_length(std::span<const double> g, double threshold, double cell_side);
CorrelationLengths correlation_lengths(std::span<const double> g, double cell_side);

template <int D>
struct CorrelationResult {
  Lattice<D> lattice;
  int components = 0;
  std::vector<double> mean;                              // <a_c>, one per component
  double c0 = std::numeric_limits<double>::quiet_NaN();  // un-normalised C(0)
  std::vector<double> r_lattice;                         // n = 0..n_max
  std::vector<double> r;                                 // n a
  std::vector<std::size_t> r_count;                      // lattice vectors in shell n
  std::vector<double> c_raw;                             // shell-averaged C(r), un-normalised
  std::vector<double> c;                                 // c_raw / c0
  std::vector<double> k;                                 // 2 pi n / L, n = 1..n_max
  std::vector<std::size_t> k_count;                      // wavevectors in shell n
  std::vector<double> s;                                 // shell-averaged S(k)
  CorrelationLengths lengths;                            // from c
  // Full maps (only with CorrelationOptions::keep_maps): un-normalised C at displacement
  // (dx, dy[, dz]) and S at wavevector (qx, qy[, qz]), both at the site index of that integer
  // vector (2D [dy*M + dx], 3D [(dz*M + dy)*M + dx]), components 0..M-1 (periodic: M-1 is -1).
  std::vector<double> c_map;
  std::vector<double> s_map;
};

struct CorrelationOptions {
  bool keep_maps = false;
};

// Computes C and S of lattice fields. Cheap to construct (FFTW plans are cached per M and D,
// see fft_plans.hpp); compute() is const and thread-safe.
template <int D>
class FieldCorrelation {
 public:
  explicit FieldCorrelation(Lattice<D> lattice, CorrelationOptions options = {});

  const Lattice<D>& lattice() const { return lattice_; }

  // One component (psi).
  CorrelationResult<D> scalar(std::span<const double> a) const;
  // D components (u): C = <u.u'> - <u>.<u>, S summed over components.
  CorrelationResult<D> vector(std::span<const double> ax, std::span<const double> ay) const
      requires(D == 2);
  CorrelationResult<D> vector(std::span<const double> ax, std::span<const double> ay,
                              std::span<const double> az) const requires(D == 3);
  // Any number of components (>= 1), each M^D finite values; throws InputError otherwise.
  CorrelationResult<D> compute(std::span<const std::span<const double>> components) const;

 private:
  Lattice<D> lattice_;
  CorrelationOptions options_;
};

extern template class FieldCorrelation<2>;
extern template class FieldCorrelation<3>;

namespace detail {
// Fills the normalised curve and the lengths of a result whose c_raw and c0 are set; shared by
// the FFT path and the direct-sum reference.
template <int D>
void finish_correlation(CorrelationResult<D>& res, double variance, double mean_square);
}  // namespace detail

}  // namespace granmd::analysis
