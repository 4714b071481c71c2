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
struct ScalarD {
  std::string_view table, name, units, definition;
  double (*get)(const FrameResultD<D>&) = nullptr;
  void (*set)(FrameResultD<D>&, double) = nullptr;  // nullptr: derived from others, written only
};
using Scalar = ScalarD<2>;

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

// A member of FrameResultD<D>, or a member of one of its parts (velocity, vortices, clusters).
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

using V = VelocityStats;
using C = ClusterResult;

// The scalars of both dimensions; definitions that name the dimension are chosen by D (the 2D
// ones are the words written before 3D).
template <int D>
constexpr auto common_scalars() {
  using F = FrameResultD<D>;
  using S = ScalarD<D>;
  constexpr bool two = D == 2;
  return std::array{
      S{"frame", "time", units::kTime, "time since friction was switched on", get<&F::time>,
        set<&F::time>},
      S{"frame", "L", units::kLength, "box side", get<&F::box_length>, set<&F::box_length>},
      S{"frame", "M", units::kDimensionless, "boxes per side of the coarse-graining lattice",
        get<&F::lattice>, set<&F::lattice>},
      S{"frame", "cell_side", units::kLength, "box side a = L/M",
        [](const F& f) { return f.box_length / f.lattice; }, nullptr},
      S{"frame", "N", units::kDimensionless, "particles", get<&F::particles>, set<&F::particles>},
      S{"frame", "mean_count", units::kDimensionless,
        two ? "mean particles per box N/M^2 (psi = +1 above it)"
            : "mean particles per box N/M^3 (psi = +1 above it)",
        get<&F::mean_count>, set<&F::mean_count>},
      S{"frame", "empty_boxes", units::kDimensionless, "boxes without particles (u = 0 there)",
        get<&F::empty_boxes>, set<&F::empty_boxes>},

      S{"velocity/stats", "T", units::kTemperature,
        two ? "granular temperature <v^2>/2" : "granular temperature <v^2>/3",
        get<&F::velocity, &V::temperature>, set<&F::velocity, &V::temperature>},
      S{"velocity/stats", "kurtosis", units::kDimensionless,
        two ? "<v_i^4>/<v_i^2>^2, x and y pooled (3 Gaussian, 1.5 equal speeds)"
            : "<v_i^4>/<v_i^2>^2, x, y and z pooled (3 Gaussian, 1.8 equal speeds)",
        get<&F::velocity, &V::kurtosis>, set<&F::velocity, &V::kurtosis>},
      S{"velocity/stats", "kurtosis_x", units::kDimensionless, "<vx^4>/<vx^2>^2",
        get<&F::velocity, &V::kurtosis_x>, set<&F::velocity, &V::kurtosis_x>},
      S{"velocity/stats", "kurtosis_y", units::kDimensionless, "<vy^4>/<vy^2>^2",
        get<&F::velocity, &V::kurtosis_y>, set<&F::velocity, &V::kurtosis_y>},
      S{"velocity/stats", "tail_weight", units::kDimensionless,
        "P(|v_i| > 3 sqrt(T)) (0.0027 Gaussian)", get<&F::velocity, &V::tail_weight>,
        set<&F::velocity, &V::tail_weight>},
      S{"velocity/stats", "outside_fraction", units::kDimensionless,
        "fraction of components outside the histogram range",
        get<&F::velocity, &V::outside_fraction>, set<&F::velocity, &V::outside_fraction>},
      S{"velocity/stats", "chi2", units::kDimensionless,
        "Pearson chi^2 against MB over bins with expected count >= 10", get<&F::velocity, &V::chi2>,
        set<&F::velocity, &V::chi2>},
      S{"velocity/stats", "chi2_bins", units::kDimensionless, "bins in chi2",
        get<&F::velocity, &V::chi2_bins>, set<&F::velocity, &V::chi2_bins>},
      S{"velocity/stats", "samples", units::kDimensionless,
        two ? "pooled components 2N" : "pooled components 3N", get<&F::velocity, &V::samples>,
        set<&F::velocity, &V::samples>},
  };
}

// only in frames analysed with clusters (FrameResult::clusters.particles > 0)
template <int D>
constexpr auto cluster_scalars() {
  using F = FrameResultD<D>;
  using S = ScalarD<D>;
  return std::array{
      S{"clusters", "cut", units::kLength, "friendship distance", get<&F::clusters, &C::cut>,
        set<&F::clusters, &C::cut>},
      S{"clusters", "clusters", units::kDimensionless, "number of clusters (singletons included)",
        get<&F::clusters, &C::clusters>, set<&F::clusters, &C::clusters>},
      S{"clusters", "largest", units::kParticles, "largest cluster", get<&F::clusters, &C::largest>,
        set<&F::clusters, &C::largest>},
      S{"clusters", "mean_size", units::kParticles, "N / clusters",
        get<&F::clusters, &C::mean_size>, set<&F::clusters, &C::mean_size>},
      S{"clusters", "weight_mean_size", units::kParticles, "sum s^2 n_s / N",
        get<&F::clusters, &C::weight_mean_size>, set<&F::clusters, &C::weight_mean_size>},
  };
}

// 2D only: the vortex counts.
constexpr auto vortex_scalars() {
  using F = FrameResult;
  using Q = VortexCount;
  return std::array{
      Scalar{"vortices", "plus", units::kDimensionless, "plaquettes with winding +1",
             get<&F::vortices, &Q::plus>, set<&F::vortices, &Q::plus>},
      Scalar{"vortices", "minus", units::kDimensionless, "plaquettes with winding -1",
             get<&F::vortices, &Q::minus>, set<&F::vortices, &Q::minus>},
      Scalar{"vortices", "other", units::kDimensionless, "plaquettes with |winding| >= 2",
             get<&F::vortices, &Q::other>, set<&F::vortices, &Q::other>},
      Scalar{"vortices", "skipped", units::kDimensionless, "plaquettes touching an empty box",
             get<&F::vortices, &Q::skipped>, set<&F::vortices, &Q::skipped>},
      Scalar{"vortices", "plaquettes", units::kDimensionless, "M^2",
             get<&F::vortices, &Q::plaquettes>, set<&F::vortices, &Q::plaquettes>},
      Scalar{"vortices", "density_plus", units::kAreaDensity, "plus / L^2",
             get<&F::vortices, &Q::density_plus>, set<&F::vortices, &Q::density_plus>},
      Scalar{"vortices", "density_minus", units::kAreaDensity, "minus / L^2",
             get<&F::vortices, &Q::density_minus>, set<&F::vortices, &Q::density_minus>},
      Scalar{"vortices", "valid_area", units::kArea, "area of the plaquettes not skipped",
             get<&F::vortices, &Q::valid_area>, set<&F::vortices, &Q::valid_area>},
  };
}

// 3D only: the dimension (a frame file without it is 2D) and the third velocity component.
constexpr auto three_d_scalars() {
  using F = FrameResult3;
  using S = ScalarD<3>;
  return std::array{
      S{"frame", "dimension", units::kDimensionless,
        "dimension d of the box and of the lattice (a frame without it is 2D)",
        [](const F&) { return static_cast<double>(F::dimension); }, nullptr},
      S{"velocity/stats", "kurtosis_z", units::kDimensionless, "<vz^4>/<vz^2>^2",
        get<&F::velocity, &V::kurtosis_z>, set<&F::velocity, &V::kurtosis_z>},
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
inline constexpr auto kScalarsD = scalars<D>();
inline constexpr const auto& kScalars = kScalarsD<2>;
static_assert(kScalars.size() == 29, "the 2D frame file holds the 29 scalars it held before 3D");

// The scalars of `table` added to t (the writer).
template <int D>
void add_scalars(Table& t, const FrameResultD<D>& f, std::string_view table) {
  for (const ScalarD<D>& s : kScalarsD<D>)
    if (s.table == table)
      t.scalar(std::string(s.name), std::string(s.units), std::string(s.definition), s.get(f));
}

}  // namespace granmd::analysis::frame_schema
