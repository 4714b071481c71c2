#pragma once
// The numbers of a frame file (analysis/frame_<step>.h5) that are single values, each stated once:
// the table it lives in, its name, units and definition, and where it lives in a FrameResult.
// The writer (frame_tables, frame_analysis.cpp) and the reader (read_frame_file, frame_files.cpp)
// both walk this list, so a scalar is added to the frame file by one line here. The curves (C(r),
// S(k), the velocity histogram, the cluster sizes) are written and read beside it.
#include <array>
#include <cmath>
#include <string_view>
#include <type_traits>

#include "granmd/analysis/frame_analysis.hpp"
#include "granmd/core/units.hpp"

namespace granmd::analysis::frame_schema {

struct Scalar {
  std::string_view table, name, units, definition;
  double (*get)(const FrameResult&);
  void (*set)(FrameResult&, double);  // nullptr: derived from others, written only
};

template <class T>
T from_double(double v) {
  if constexpr (std::is_floating_point_v<T>) return v;
  else return static_cast<T>(std::llround(v));  // counts and M are stored as float64
}
// A member of FrameResult, or a member of one of its parts (velocity, vortices, clusters).
template <auto M>
double get(const FrameResult& f) { return static_cast<double>(f.*M); }
template <auto M>
void set(FrameResult& f, double v) { f.*M = from_double<std::remove_cvref_t<decltype(f.*M)>>(v); }
template <auto P, auto M>
double get(const FrameResult& f) { return static_cast<double>((f.*P).*M); }
template <auto P, auto M>
void set(FrameResult& f, double v) { (f.*P).*M = from_double<std::remove_cvref_t<decltype((f.*P).*M)>>(v); }

using F = FrameResult;
using V = VelocityStats;
using Q = VortexCount;
using C = ClusterResult;

inline constexpr std::array<Scalar, 29> kScalars = {{
    {"frame", "time", units::kTime, "time since friction was switched on", get<&F::time>, set<&F::time>},
    {"frame", "L", units::kLength, "box side", get<&F::box_length>, set<&F::box_length>},
    {"frame", "M", units::kDimensionless, "boxes per side of the coarse-graining lattice", get<&F::lattice>, set<&F::lattice>},
    {"frame", "cell_side", units::kLength, "box side a = L/M", [](const F& f) { return f.box_length / f.lattice; }, nullptr},
    {"frame", "N", units::kDimensionless, "particles", get<&F::particles>, set<&F::particles>},
    {"frame", "mean_count", units::kDimensionless, "mean particles per box N/M^2 (psi = +1 above it)", get<&F::mean_count>, set<&F::mean_count>},
    {"frame", "empty_boxes", units::kDimensionless, "boxes without particles (u = 0 there)", get<&F::empty_boxes>, set<&F::empty_boxes>},

    {"velocity/stats", "T", units::kTemperature, "granular temperature <v^2>/2", get<&F::velocity, &V::temperature>, set<&F::velocity, &V::temperature>},
    {"velocity/stats", "kurtosis", units::kDimensionless, "<v_i^4>/<v_i^2>^2, x and y pooled (3 Gaussian, 1.5 equal speeds)", get<&F::velocity, &V::kurtosis>, set<&F::velocity, &V::kurtosis>},
    {"velocity/stats", "kurtosis_x", units::kDimensionless, "<vx^4>/<vx^2>^2", get<&F::velocity, &V::kurtosis_x>, set<&F::velocity, &V::kurtosis_x>},
    {"velocity/stats", "kurtosis_y", units::kDimensionless, "<vy^4>/<vy^2>^2", get<&F::velocity, &V::kurtosis_y>, set<&F::velocity, &V::kurtosis_y>},
    {"velocity/stats", "tail_weight", units::kDimensionless, "P(|v_i| > 3 sqrt(T)) (0.0027 Gaussian)", get<&F::velocity, &V::tail_weight>, set<&F::velocity, &V::tail_weight>},
    {"velocity/stats", "outside_fraction", units::kDimensionless, "fraction of components outside the histogram range", get<&F::velocity, &V::outside_fraction>, set<&F::velocity, &V::outside_fraction>},
    {"velocity/stats", "chi2", units::kDimensionless, "Pearson chi^2 against MB over bins with expected count >= 10", get<&F::velocity, &V::chi2>, set<&F::velocity, &V::chi2>},
    {"velocity/stats", "chi2_bins", units::kDimensionless, "bins in chi2", get<&F::velocity, &V::chi2_bins>, set<&F::velocity, &V::chi2_bins>},
    {"velocity/stats", "samples", units::kDimensionless, "pooled components 2N", get<&F::velocity, &V::samples>, set<&F::velocity, &V::samples>},

    {"vortices", "plus", units::kDimensionless, "plaquettes with winding +1", get<&F::vortices, &Q::plus>, set<&F::vortices, &Q::plus>},
    {"vortices", "minus", units::kDimensionless, "plaquettes with winding -1", get<&F::vortices, &Q::minus>, set<&F::vortices, &Q::minus>},
    {"vortices", "other", units::kDimensionless, "plaquettes with |winding| >= 2", get<&F::vortices, &Q::other>, set<&F::vortices, &Q::other>},
    {"vortices", "skipped", units::kDimensionless, "plaquettes touching an empty box", get<&F::vortices, &Q::skipped>, set<&F::vortices, &Q::skipped>},
    {"vortices", "plaquettes", units::kDimensionless, "M^2", get<&F::vortices, &Q::plaquettes>, set<&F::vortices, &Q::plaquettes>},
    {"vortices", "density_plus", units::kAreaDensity, "plus / L^2", get<&F::vortices, &Q::density_plus>, set<&F::vortices, &Q::density_plus>},
    {"vortices", "density_minus", units::kAreaDensity, "minus / L^2", get<&F::vortices, &Q::density_minus>, set<&F::vortices, &Q::density_minus>},
    {"vortices", "valid_area", units::kArea, "area of the plaquettes not skipped", get<&F::vortices, &Q::valid_area>, set<&F::vortices, &Q::valid_area>},

    // only in frames analysed with clusters (FrameResult::clusters.particles > 0)
    {"clusters", "cut", units::kLength, "friendship distance", get<&F::clusters, &C::cut>, set<&F::clusters, &C::cut>},
    {"clusters", "clusters", units::kDimensionless, "number of clusters (singletons included)", get<&F::clusters, &C::clusters>, set<&F::clusters, &C::clusters>},
    {"clusters", "largest", units::kParticles, "largest cluster", get<&F::clusters, &C::largest>, set<&F::clusters, &C::largest>},
    {"clusters", "mean_size", units::kParticles, "N / clusters", get<&F::clusters, &C::mean_size>, set<&F::clusters, &C::mean_size>},
    {"clusters", "weight_mean_size", units::kParticles, "sum s^2 n_s / N", get<&F::clusters, &C::weight_mean_size>, set<&F::clusters, &C::weight_mean_size>},
}};

// The scalars of `table` added to t (the writer).
inline void add_scalars(Table& t, const FrameResult& f, std::string_view table) {
  for (const Scalar& s : kScalars)
    if (s.table == table) t.scalar(std::string(s.name), std::string(s.units), std::string(s.definition), s.get(f));
}

}  // namespace granmd::analysis::frame_schema
