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

// One scalar of a D-dimensional frame file.
template <int D>
struct Scalar {
  std::string_view table, name, units, definition;
  double (*get)(const FrameResult<D>&) = nullptr;
  void (*set)(FrameResult<D>&, double) = nullptr;  // nullptr: derived from others, written only
};

template <class T>
T from_double(double v) {
  if constexpr (std::is_floating_point_v<T>)
    return v;
  else
    return static_cast<T>(std::llround(v));  // counts and M are stored as float64
}
template <class P>
struct class_of;
template <class C, class T>
struct class_of<T C::*> {
  using type = C;
};
template <auto P>
using class_of_t = typename class_of<decltype(P)>::type;

// A member of FrameResult<D>, or a member of one of its parts (velocity, vortices, clusters).
template <auto M>
double get(const class_of_t<M>& f) {
  return static_cast<double>(f.*M);
}
template <auto M>
void set(class_of_t<M>& f, double v) {
  f.*M = from_double<std::remove_cvref_t<decltype(f.*M)>>(v);
}
template <auto P, auto M>
double get(const class_of_t<P>& f) {
  return static_cast<double>((f.*P).*M);
}
template <auto P, auto M>
void set(class_of_t<P>& f, double v) {
  (f.*P).*M = from_double<std::remove_cvref_t<decltype((f.*P).*M)>>(v);
}

template <class T, std::size_t... N>
constexpr std::array<T, (N + ...)> concat(const std::array<T, N>&... parts) {
  std::array<T, (N + ...)> out{};
  std::size_t i = 0;
  auto put = [&](const auto& part) {
    for (const T& e : part) out[i++] = e;
  };
  (put(parts), ...);
  return out;
}

// The file attribute of the 3D vortices table that marks it as not measured ("no").
inline constexpr std::string_view kMeasured = "measured";

// The scalars of both dimensions; definitions that name the dimension are chosen by D.
template <int D>
constexpr auto common_scalars() {
  using Frame = FrameResult<D>;
  using Entry = Scalar<D>;
  constexpr bool planar = D == 2;
  return std::array{
      Entry{"frame", "time", units::kTime, "time since friction was switched on", get<&Frame::time>,
            set<&Frame::time>},
      Entry{"frame", "L", units::kLength, "box side", get<&Frame::box_length>,
            set<&Frame::box_length>},
      Entry{"frame", "M", units::kDimensionless, "boxes per side of the coarse-graining lattice",
            get<&Frame::lattice>, set<&Frame::lattice>},
      Entry{"frame", "cell_side", units::kLength, "box side a = L/M",
            [](const Frame& f) { return f.box_length / f.lattice; }, nullptr},
      Entry{"frame", "N", units::kDimensionless, "particles", get<&Frame::particles>,
            set<&Frame::particles>},
      Entry{"frame", "mean_count", units::kDimensionless,
            planar ? "mean particles per box N/M^2 (psi = +1 above it)"
                   : "mean particles per box N/M^3 (psi = +1 above it)",
            get<&Frame::mean_count>, set<&Frame::mean_count>},
      Entry{"frame", "empty_boxes", units::kDimensionless, "boxes without particles (u = 0 there)",
            get<&Frame::empty_boxes>, set<&Frame::empty_boxes>},

      Entry{"velocity/stats", "T", units::kTemperature,
            planar ? "granular temperature <v^2>/2" : "granular temperature <v^2>/3",
            get<&Frame::velocity, &VelocityStats::temperature>,
            set<&Frame::velocity, &VelocityStats::temperature>},
      Entry{"velocity/stats", "kurtosis", units::kDimensionless,
            planar ? "<v_i^4>/<v_i^2>^2, x and y pooled (3 Gaussian, 1.5 equal speeds)"
                   : "<v_i^4>/<v_i^2>^2, x, y and z pooled (3 Gaussian, 1.8 equal speeds)",
            get<&Frame::velocity, &VelocityStats::kurtosis>,
            set<&Frame::velocity, &VelocityStats::kurtosis>},
      Entry{"velocity/stats", "kurtosis_x", units::kDimensionless, "<vx^4>/<vx^2>^2",
            get<&Frame::velocity, &VelocityStats::kurtosis_x>,
            set<&Frame::velocity, &VelocityStats::kurtosis_x>},
      Entry{"velocity/stats", "kurtosis_y", units::kDimensionless, "<vy^4>/<vy^2>^2",
            get<&Frame::velocity, &VelocityStats::kurtosis_y>,
            set<&Frame::velocity, &VelocityStats::kurtosis_y>},
      Entry{"velocity/stats", "tail_weight", units::kDimensionless,
            "P(|v_i| > 3 sqrt(T)) (0.0027 Gaussian)",
            get<&Frame::velocity, &VelocityStats::tail_weight>,
            set<&Frame::velocity, &VelocityStats::tail_weight>},
      Entry{"velocity/stats", "outside_fraction", units::kDimensionless,
            "fraction of components outside the histogram range",
            get<&Frame::velocity, &VelocityStats::outside_fraction>,
            set<&Frame::velocity, &VelocityStats::outside_fraction>},
      Entry{"velocity/stats", "chi2", units::kDimensionless,
            "Pearson chi^2 against MB over bins with expected count >= 10",
            get<&Frame::velocity, &VelocityStats::chi2>,
            set<&Frame::velocity, &VelocityStats::chi2>},
      Entry{"velocity/stats", "chi2_bins", units::kDimensionless, "bins in chi2",
            get<&Frame::velocity, &VelocityStats::chi2_bins>,
            set<&Frame::velocity, &VelocityStats::chi2_bins>},
      Entry{"velocity/stats", "samples", units::kDimensionless,
            planar ? "pooled components 2N" : "pooled components 3N",
            get<&Frame::velocity, &VelocityStats::samples>,
            set<&Frame::velocity, &VelocityStats::samples>},
  };
}

// only in frames analysed with clusters (FrameResult::clusters.particles > 0)
template <int D>
constexpr auto cluster_scalars() {
  using Frame = FrameResult<D>;
  using Entry = Scalar<D>;
  return std::array{
      Entry{"clusters", "cut", units::kLength, "friendship distance",
            get<&Frame::clusters, &ClusterResult::cut>, set<&Frame::clusters, &ClusterResult::cut>},
      Entry{"clusters", "clusters", units::kDimensionless,
            "number of clusters (singletons included)",
            get<&Frame::clusters, &ClusterResult::clusters>,
            set<&Frame::clusters, &ClusterResult::clusters>},
      Entry{"clusters", "largest", units::kParticles, "largest cluster",
            get<&Frame::clusters, &ClusterResult::largest>,
            set<&Frame::clusters, &ClusterResult::largest>},
      Entry{"clusters", "mean_size", units::kParticles, "N / clusters",
            get<&Frame::clusters, &ClusterResult::mean_size>,
            set<&Frame::clusters, &ClusterResult::mean_size>},
      Entry{"clusters", "weight_mean_size", units::kParticles, "sum s^2 n_s / N",
            get<&Frame::clusters, &ClusterResult::weight_mean_size>,
            set<&Frame::clusters, &ClusterResult::weight_mean_size>},
  };
}

// 2D only: the vortex counts.
constexpr auto vortex_scalars() {
  using Frame = FrameResult<2>;
  return std::array{
      Scalar<2>{"vortices", "plus", units::kDimensionless, "plaquettes with winding +1",
                get<&Frame::vortices, &VortexCount::plus>,
                set<&Frame::vortices, &VortexCount::plus>},
      Scalar<2>{"vortices", "minus", units::kDimensionless, "plaquettes with winding -1",
                get<&Frame::vortices, &VortexCount::minus>,
                set<&Frame::vortices, &VortexCount::minus>},
      Scalar<2>{"vortices", "other", units::kDimensionless, "plaquettes with |winding| >= 2",
                get<&Frame::vortices, &VortexCount::other>,
                set<&Frame::vortices, &VortexCount::other>},
      Scalar<2>{"vortices", "skipped", units::kDimensionless, "plaquettes touching an empty box",
                get<&Frame::vortices, &VortexCount::skipped>,
                set<&Frame::vortices, &VortexCount::skipped>},
      Scalar<2>{"vortices", "plaquettes", units::kDimensionless, "M^2",
                get<&Frame::vortices, &VortexCount::plaquettes>,
                set<&Frame::vortices, &VortexCount::plaquettes>},
      Scalar<2>{"vortices", "density_plus", units::kAreaDensity, "plus / L^2",
                get<&Frame::vortices, &VortexCount::density_plus>,
                set<&Frame::vortices, &VortexCount::density_plus>},
      Scalar<2>{"vortices", "density_minus", units::kAreaDensity, "minus / L^2",
                get<&Frame::vortices, &VortexCount::density_minus>,
                set<&Frame::vortices, &VortexCount::density_minus>},
      Scalar<2>{"vortices", "valid_area", units::kArea, "area of the plaquettes not skipped",
                get<&Frame::vortices, &VortexCount::valid_area>,
                set<&Frame::vortices, &VortexCount::valid_area>},
  };
}

// 3D only: the dimension (a frame file without it is 2D) and the third velocity component.
constexpr auto three_d_scalars() {
  using Frame = FrameResult<3>;
  using Entry = Scalar<3>;
  return std::array{
      Entry{"frame", "dimension", units::kDimensionless,
            "dimension d of the box and of the lattice (a frame without it is 2D)",
            [](const Frame&) { return static_cast<double>(Frame::dimension); }, nullptr},
      Entry{"velocity/stats", "kurtosis_z", units::kDimensionless, "<vz^4>/<vz^2>^2",
            get<&Frame::velocity, &VelocityStats::kurtosis_z>,
            set<&Frame::velocity, &VelocityStats::kurtosis_z>},
  };
}

template <int D>
constexpr auto scalars() {
  if constexpr (D == 2)
    return concat(common_scalars<2>(), vortex_scalars(), cluster_scalars<2>());
  else
    return concat(common_scalars<3>(), three_d_scalars(), cluster_scalars<3>());
}

template <int D>
inline constexpr auto kScalars = scalars<D>();
static_assert(kScalars<2>.size() == 29, "the 2D frame file holds 29 scalars");

// The scalars of `table` added to t (the writer).
template <int D>
void add_scalars(Table& t, const FrameResult<D>& f, std::string_view table) {
  for (const Scalar<D>& s : kScalars<D>)
    if (s.table == table)
      t.scalar(std::string(s.name), std::string(s.units), std::string(s.definition), s.get(f));
}

}  // namespace granmd::analysis::frame_schema
