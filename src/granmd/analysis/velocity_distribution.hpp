#pragma once
// Velocity distribution of the components (paper Fig. "fnv", Eq. for P_MB), in d = D = 2 (the
// paper's) or 3 dimensions; velocities in R1/tau, temperatures in eps/k_B.
//
// Per frame with N particles the dN components v_i in {vx, vy[, vz]} are pooled:
//   T      = <v^2>/d = (sum_i |v_i|^2) / (dN)           (m = k_B = 1; lab frame, no mean
//            subtracted: the total momentum is zero in the simulation)
//   c      = v_i / sqrt(T)                               (scaled component, <c^2> = 1)
//   f(c)   = histogram density of c: count_bin / (samples * dc), fixed bins on [-range, range]
//            so that sum f dc = 1 - outside_fraction (= 1 when no sample lies outside)
//   P_MB   = exp(-c^2/2)/sqrt(2 pi) in scaled units,  sqrt(1/(2 pi T)) exp(-v^2/(2T)) raw
//            (each Cartesian component of a Maxwell-Boltzmann gas is this Gaussian in any d)
//   kurtosis    = <c^4>/<c^2>^2 (moments about zero, pooled over the d components; kurtosis_x,
//                 _y, _z per component): 3 for a Gaussian in any d; for equal speeds in random
//                 directions (c = s cos(angle)) 3/2 in 2D and 9/5 in 3D (<cos^4>/<cos^2>^2 with
//                 cos uniform on [-1, 1]: (1/5)/(1/3)^2)
//   tail_weight = P(|c| > 3) = P(|v_i| > 3 sqrt(T)) (0.0027 for a Gaussian)
//   chi2        = sum over bins with expected count E >= 10 of (O - E)^2 / E, E from the exact
//                 MB bin probabilities (erf); chi2_bins = number of such bins
// Two histograms are reported, both as densities:
//   scaled ("c" columns): bins in units of the instantaneous sqrt(T) of each frame
//   raw    ("v" columns): bins in velocity units, edges fixed at the first accumulated frame as
//          range * sqrt(T_first); the MB curve uses the mean T over the accumulated frames.
// accumulate() adds a frame (or a run at the same time); reduce() pools the counts and moments.
#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace granmd::analysis {

struct VelocityHistogramParams {
  int bins = 120;      // number of bins on [-range, range] (>= 2)
  double range = 6.0;  // half width in units of sqrt(T) (> 0)
};

struct VelocityStats {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::size_t frames = 0;
  std::size_t samples = 0;   // pooled components, dN per frame
  double temperature = nan;  // mean over frames of T = <v^2>/d
  double kurtosis = nan, kurtosis_x = nan, kurtosis_y = nan;
  double kurtosis_z = nan;  // 3D only (NaN in 2D)
  double tail_weight = nan;
  double outside_fraction = nan;
  double chi2 = nan;
  std::size_t chi2_bins = 0;
  double bin_width = nan;        // dc
  double raw_bin_width = nan;    // dv
  std::vector<double> c;         // scaled bin centres
  std::vector<double> f;         // density in c
  std::vector<double> f_mb;      // MB density at the centres (scaled)
  std::vector<double> v;         // raw bin centres
  std::vector<double> f_raw;     // density in v (1/velocity)
  std::vector<double> f_mb_raw;  // MB density at T (raw)
};

template <int D>
class VelocityDistribution {
  static_assert(D == 2 || D == 3, "velocity distributions are two- or three-dimensional");

 public:
  // Throws InputError naming `bins` (< 2) or `range` (not finite and > 0).
  explicit VelocityDistribution(VelocityHistogramParams params = {});

  // Throws InputError on mismatched lengths, an empty frame or non-finite velocities (naming vx,
  // vy, vz). A frame with T = 0 (all velocities zero) is counted in `frames` but adds no samples.
  void accumulate(const std::array<std::span<const double>, D>& v);  // (vx, vy[, vz])
  // (The components are assigned one by one, not braced: clang 14 instantiates a constrained
  // member's body in an explicit instantiation even when its constraint fails.)
  void accumulate(std::span<const double> vx, std::span<const double> vy) requires(D == 2) {
    std::array<std::span<const double>, D> c;
    c[0] = vx;
    c[1] = vy;
    accumulate(c);
  }
  void accumulate(std::span<const double> vx, std::span<const double> vy,
                  std::span<const double> vz) requires(D == 3) {
    std::array<std::span<const double>, D> c;
    c[0] = vx;
    c[1] = vy;
    if constexpr (D == 3) c[2] = vz;
    accumulate(c);
  }
  VelocityStats reduce() const;

  std::size_t frames() const { return frames_; }
  const VelocityHistogramParams& params() const { return params_; }

 private:
  VelocityHistogramParams params_;
  std::size_t frames_ = 0, samples_ = 0;
  std::size_t samples_per_axis_ = 0;  // N summed over frames: the samples of each component
  double t_sum_ = 0.0;
  std::size_t t_frames_ = 0;
  double c2_ = 0.0, c4_ = 0.0;               // pooled sum c^2, c^4
  std::array<double, D> axis2_{}, axis4_{};  // the same per component
  std::size_t tail_ = 0, outside_ = 0, raw_outside_ = 0;
  double raw_half_width_ = 0.0;
  std::vector<std::size_t> counts_, raw_counts_;
};

extern template class VelocityDistribution<2>;
extern template class VelocityDistribution<3>;

// One frame: VelocityDistribution(params).accumulate(vx, vy) then reduce().
VelocityStats velocity_distribution(std::span<const double> vx, std::span<const double> vy,
                                    VelocityHistogramParams params = {});
// One 3D frame: VelocityDistribution<3>(params).accumulate(vx, vy, vz) then reduce().
VelocityStats velocity_distribution(std::span<const double> vx, std::span<const double> vy,
                                    std::span<const double> vz,
                                    VelocityHistogramParams params = {});

}  // namespace granmd::analysis
