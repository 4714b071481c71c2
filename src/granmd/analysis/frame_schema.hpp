#pragma once
// Every number measured on a frame that is a single value, each described once: its name, units
// and definition, the frame-file table it lives in, how it is read from and put into a
// FrameResult, how a run and an ensemble reduce it (the per-time table that averages it over the
// runs, with or without its run-to-run standard error) and what summary.json shows of it.
//
// - kFrameNumbers<D>: the frame's numbers (frame, velocity/stats, vortices, clusters) and the
//   numbers the reductions derive from them (kurtosis_x_minus_y, chi2_per_bin, vortex_density:
//   no frame table). The frame writer (frame_tables, frame_analysis.cpp) and reader
//   (read_frame_file, frame_files.cpp) walk the stored ones; the reductions walk the selections
//   of observables.hpp (kVelocityScalars<D>, kVortexScalars<D>, kClusterScalars<D>), made from
//   this list by `reduced`, for the per-time tables, the ensemble statistics and summary.json.
// - kFieldNumbers<D>: the numbers of each field's C(r) and S(k) tables (C0, the means, the three
//   lengths, the Porod fit), written and read for psi and u alike.
//
// Adding a per-frame scalar is one entry here and its computation in FrameAnalysis. The curves
// (C(r), S(k), the velocity histogram, the cluster sizes) are written and read beside these.
// python: granmd._granmd.observables() returns both lists (frame_bindings.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

#include "granmd/analysis/axis_names.hpp"
#include "granmd/analysis/frame_analysis.hpp"
#include "granmd/core/units.hpp"

namespace granmd::analysis {

// What summary.json shows of a reduced number (velocity: at the distribution times; the others:
// at the end).
enum class InSummary { no, value, value_and_stderr };

// The per-time table of a reduction that averages a frame number over the runs (mean and
// run-to-run standard error at every analysis time): velocity_stats, the vortex columns of
// lengths, clusters; `no`: the frame file only.
enum class Reduced { no, velocity, vortices, clusters };

template <int D>
struct FrameNumber {
  std::string_view table;  // its table in the frame file; empty: derived by the reductions only
  std::string_view name;   // in the frame file (`column` in the reduction's table, if given)
  std::string_view units, definition;
  double (*get)(const FrameResult<D>&) = nullptr;
  void (*set)(FrameResult<D>&, double) = nullptr;  // nullptr: derived from others, not read
  Reduced reduced = Reduced::no;
  bool table_stderr = false;  // the reduction's table also has <column>_stderr
  InSummary summary = InSummary::no;
  std::string_view column = {};              // the reduction's column name, when not `name`
  std::string_view summary_definition = {};  // written after it in summary.json, if not empty

  constexpr bool stored() const { return !table.empty(); }
  constexpr std::string_view reduced_name() const { return column.empty() ? name : column; }
};

// A number of a field's tables (<field>/correlation, <field>/structure_factor), psi's and u's.
// A `per_component` number is written once per component of the field: "mean" for psi, "mean_x",
// "mean_y"[, "mean_z"] for u.
template <int D>
struct FieldNumber {
  std::string_view table;  // "correlation" or "structure_factor", under the field's name
  std::string_view name, units, definition;
  double (*get)(const CorrelationResult<D>&, const PorodFit&, int component) = nullptr;
  void (*set)(CorrelationResult<D>&, PorodFit&, int component, double) = nullptr;
  bool per_component = false;
};

namespace frame_schema {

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

// The frame and its velocity statistics, in both dimensions; definitions that name the
// dimension are chosen by D.
template <int D>
constexpr auto common_numbers() {
  using Frame = FrameResult<D>;
  constexpr bool planar = D == 2;
  using Number = FrameNumber<D>;
  return std::array{
      Number{"frame", "time", units::kTime, "time since friction was switched on",
             get<&Frame::time>, set<&Frame::time>},
      Number{"frame", "L", units::kLength, "box side", get<&Frame::box_length>,
             set<&Frame::box_length>},
      Number{"frame", "M", units::kDimensionless, "boxes per side of the coarse-graining lattice",
             get<&Frame::lattice>, set<&Frame::lattice>},
      Number{"frame", "cell_side", units::kLength, "box side a = L/M",
             [](const Frame& f) { return f.box_length / f.lattice; }},
      Number{"frame", "N", units::kDimensionless, "particles", get<&Frame::particles>,
             set<&Frame::particles>},
      Number{"frame", "mean_count", units::kDimensionless,
             planar ? "mean particles per box N/M^2 (psi = +1 above it)"
                    : "mean particles per box N/M^3 (psi = +1 above it)",
             get<&Frame::mean_count>, set<&Frame::mean_count>},
      Number{"frame", "empty_boxes", units::kDimensionless, "boxes without particles (u = 0 there)",
             get<&Frame::empty_boxes>, set<&Frame::empty_boxes>},

      Number{"velocity/stats", "T", units::kTemperature, planar ? "<v^2>/2" : "<v^2>/3",
             get<&Frame::velocity, &VelocityStats::temperature>,
             set<&Frame::velocity, &VelocityStats::temperature>, Reduced::velocity, true,
             InSummary::value_and_stderr},
      // c = v_i / sqrt(T); the ratio is that of the v_i (3 for MB, 1.5 for equal speeds in 2D,
      // 1.8 in 3D)
      Number{"velocity/stats", "kurtosis", units::kDimensionless,
             planar ? "<c^4>/<c^2>^2, x and y pooled (3 for MB)"
                    : "<c^4>/<c^2>^2, x, y and z pooled (3 for MB)",
             get<&Frame::velocity, &VelocityStats::kurtosis>,
             set<&Frame::velocity, &VelocityStats::kurtosis>, Reduced::velocity, true,
             InSummary::value_and_stderr},
      Number{"velocity/stats", "kurtosis_x", units::kDimensionless, "<vx^4>/<vx^2>^2",
             get<&Frame::velocity, &VelocityStats::kurtosis_x>,
             set<&Frame::velocity, &VelocityStats::kurtosis_x>, Reduced::velocity, false,
             InSummary::value},
      Number{"velocity/stats", "kurtosis_y", units::kDimensionless, "<vy^4>/<vy^2>^2",
             get<&Frame::velocity, &VelocityStats::kurtosis_y>,
             set<&Frame::velocity, &VelocityStats::kurtosis_y>, Reduced::velocity, false,
             InSummary::value},
      // the x/y asymmetry of one run is collective (box-scale flows along an axis), so its error
      // is the run-to-run one of the difference, not the components' sampling errors
      Number{"", "kurtosis_x_minus_y", units::kDimensionless,
             "<vx^4>/<vx^2>^2 - <vy^4>/<vy^2>^2 (0 for an isotropic gas)",
             [](const Frame& f) { return f.velocity.kurtosis_x - f.velocity.kurtosis_y; }, nullptr,
             Reduced::velocity, true, InSummary::value_and_stderr},
      Number{"velocity/stats", "tail_weight", units::kDimensionless,
             "P(|v_i| > 3 sqrt(T)) (0.0027 for MB)",
             get<&Frame::velocity, &VelocityStats::tail_weight>,
             set<&Frame::velocity, &VelocityStats::tail_weight>, Reduced::velocity, true,
             InSummary::value_and_stderr},
      Number{"velocity/stats", "outside_fraction", units::kDimensionless,
             "fraction of components outside the histogram range",
             get<&Frame::velocity, &VelocityStats::outside_fraction>,
             set<&Frame::velocity, &VelocityStats::outside_fraction>},
      Number{"velocity/stats", "chi2", units::kDimensionless,
             "Pearson chi^2 against MB over bins with expected count >= 10",
             get<&Frame::velocity, &VelocityStats::chi2>,
             set<&Frame::velocity, &VelocityStats::chi2>},
      Number{"velocity/stats", "chi2_bins", units::kDimensionless, "bins in chi2",
             get<&Frame::velocity, &VelocityStats::chi2_bins>,
             set<&Frame::velocity, &VelocityStats::chi2_bins>},
      Number{"", "chi2_per_bin", units::kDimensionless,
             "Pearson chi^2 against MB per bin (bins with >= 10 expected)",
             [](const Frame& f) {
               return f.velocity.chi2_bins > 0
                          ? f.velocity.chi2 / static_cast<double>(f.velocity.chi2_bins)
                          : std::numeric_limits<double>::quiet_NaN();
             },
             nullptr, Reduced::velocity, true, InSummary::value},
      Number{"velocity/stats", "samples", units::kDimensionless,
             planar ? "pooled components 2N" : "pooled components 3N",
             get<&Frame::velocity, &VelocityStats::samples>,
             set<&Frame::velocity, &VelocityStats::samples>},
  };
}

// Only in frames analysed with clusters (FrameResult::clusters.particles > 0).
template <int D>
constexpr auto cluster_numbers() {
  using Frame = FrameResult<D>;
  using Number = FrameNumber<D>;
  return std::array{
      Number{"clusters", "cut", units::kLength, "friendship distance",
             get<&Frame::clusters, &ClusterResult::cut>,
             set<&Frame::clusters, &ClusterResult::cut>},
      Number{"clusters", "clusters", units::kDimensionless,
             "number of clusters (singletons included)",
             get<&Frame::clusters, &ClusterResult::clusters>,
             set<&Frame::clusters, &ClusterResult::clusters>, Reduced::clusters, true,
             InSummary::value_and_stderr},
      Number{"clusters", "largest", units::kParticles, "largest cluster",
             get<&Frame::clusters, &ClusterResult::largest>,
             set<&Frame::clusters, &ClusterResult::largest>, Reduced::clusters, true,
             InSummary::value_and_stderr},
      Number{"clusters", "mean_size", units::kParticles, "N / clusters",
             get<&Frame::clusters, &ClusterResult::mean_size>,
             set<&Frame::clusters, &ClusterResult::mean_size>, Reduced::clusters, true,
             InSummary::value_and_stderr},
      Number{"clusters", "weight_mean_size", units::kParticles, "sum s^2 n_s / N",
             get<&Frame::clusters, &ClusterResult::weight_mean_size>,
             set<&Frame::clusters, &ClusterResult::weight_mean_size>, Reduced::clusters, true,
             InSummary::value_and_stderr},
  };
}

// 2D only: the vortex counts. Their reduced columns (in lengths) are means over runs.
constexpr auto vortex_numbers() {
  using Frame = FrameResult<2>;
  using Number = FrameNumber<2>;
  return std::array{
      Number{"",
             "vortex_density",
             units::kAreaDensity,
             "(plus + minus) / L^2: plaquettes of u with winding +-1 per area",
             [](const Frame& f) { return f.vortices.density_plus + f.vortices.density_minus; },
             nullptr,
             Reduced::vortices,
             true,
             InSummary::value_and_stderr,
             {},
             "(plus + minus) / L^2, winding +-1 plaquettes of u per R1^2"},
      Number{"vortices", "plus", units::kDimensionless, "plaquettes with winding +1",
             get<&Frame::vortices, &VortexCount::plus>, set<&Frame::vortices, &VortexCount::plus>,
             Reduced::vortices, false, InSummary::value, "vortices_plus"},
      Number{"vortices", "minus", units::kDimensionless, "plaquettes with winding -1",
             get<&Frame::vortices, &VortexCount::minus>, set<&Frame::vortices, &VortexCount::minus>,
             Reduced::vortices, false, InSummary::value, "vortices_minus"},
      Number{"vortices", "other", units::kDimensionless, "plaquettes with |winding| >= 2",
             get<&Frame::vortices, &VortexCount::other>,
             set<&Frame::vortices, &VortexCount::other>},
      Number{"vortices", "skipped", units::kDimensionless, "plaquettes touching an empty box",
             get<&Frame::vortices, &VortexCount::skipped>,
             set<&Frame::vortices, &VortexCount::skipped>, Reduced::vortices, false,
             InSummary::value, "plaquettes_skipped"},
      Number{"vortices", "plaquettes", units::kDimensionless, "M^2",
             get<&Frame::vortices, &VortexCount::plaquettes>,
             set<&Frame::vortices, &VortexCount::plaquettes>},
      Number{"vortices", "density_plus", units::kAreaDensity, "plus / L^2",
             get<&Frame::vortices, &VortexCount::density_plus>,
             set<&Frame::vortices, &VortexCount::density_plus>},
      Number{"vortices", "density_minus", units::kAreaDensity, "minus / L^2",
             get<&Frame::vortices, &VortexCount::density_minus>,
             set<&Frame::vortices, &VortexCount::density_minus>},
      Number{"vortices", "valid_area", units::kArea, "area of the plaquettes not skipped",
             get<&Frame::vortices, &VortexCount::valid_area>,
             set<&Frame::vortices, &VortexCount::valid_area>},
  };
}

// 3D only: the dimension (a frame file without it is 2D) and the third velocity component.
constexpr auto three_d_numbers() {
  using Frame = FrameResult<3>;
  using Number = FrameNumber<3>;
  return std::array{
      Number{"frame", "dimension", units::kDimensionless,
             "dimension d of the box and of the lattice (a frame without it is 2D)",
             [](const Frame&) { return static_cast<double>(Frame::dimension); }},
      Number{"velocity/stats", "kurtosis_z", units::kDimensionless, "<vz^4>/<vz^2>^2",
             get<&Frame::velocity, &VelocityStats::kurtosis_z>,
             set<&Frame::velocity, &VelocityStats::kurtosis_z>, Reduced::velocity, false,
             InSummary::value},
  };
}

template <int D>
constexpr auto frame_numbers() {
  if constexpr (D == 2)
    return concat(common_numbers<2>(), vortex_numbers(), cluster_numbers<2>());
  else
    return concat(common_numbers<3>(), three_d_numbers(), cluster_numbers<3>());
}

// A length of C/C(0) (kLengths of observables.hpp: 0.25, 0.5, zero) in R1 or in boxes; its
// threshold and `crossed` are set by the reader.
template <int D, LengthScale CorrelationLengths::*Length, double LengthScale::*Member>
constexpr FieldNumber<D> length_number(std::string_view name, std::string_view units,
                                       std::string_view definition) {
  return {
      "correlation",
      name,
      units,
      definition,
      [](const CorrelationResult<D>& c, const PorodFit&, int) {
        return (c.lengths.*Length).*Member;
      },
      [](CorrelationResult<D>& c, PorodFit&, int, double v) { (c.lengths.*Length).*Member = v; }};
}
template <int D, double PorodFit::*P>
constexpr FieldNumber<D> porod_number(std::string_view name, std::string_view units,
                                      std::string_view definition) {
  return {"structure_factor",
          name,
          units,
          definition,
          [](const CorrelationResult<D>&, const PorodFit& p, int) { return p.*P; },
          [](CorrelationResult<D>&, PorodFit& p, int, double v) { p.*P = v; }};
}

template <int D>
constexpr auto field_numbers() {
  using Correlation = CorrelationResult<D>;
  using Lengths = CorrelationLengths;
  constexpr std::string_view lattice = "the same length in units of the box side a = L/M";
  return std::array{
      FieldNumber<D>{"correlation", "C0", units::kDimensionless,
                     "un-normalised C(0) = variance of the field (summed over components)",
                     [](const Correlation& c, const PorodFit&, int) { return c.c0; },
                     [](Correlation& c, PorodFit&, int, double v) { c.c0 = v; }},
      FieldNumber<D>{"correlation", "mean", units::kDimensionless,
                     "lattice average <a> of the component",
                     [](const Correlation& c, const PorodFit&, int d) { return c.mean[d]; },
                     [](Correlation& c, PorodFit&, int d, double v) {
                       c.mean.resize(static_cast<std::size_t>(d) + 1);
                       c.mean[d] = v;
                     },
                     true},
      length_number<D, &Lengths::quarter, &LengthScale::length>(
          "L_0.25", units::kLength,
          "correlation length: where C/C(0) first falls to 0.25, linear interpolation between "
          "unit shells; NaN if not crossed"),
      length_number<D, &Lengths::quarter, &LengthScale::lattice>("L_0.25_lattice",
                                                                 units::kLatticeLength, lattice),
      length_number<D, &Lengths::half, &LengthScale::length>(
          "L_0.5", units::kLength,
          "correlation length: where C/C(0) first falls to 0.5, linear interpolation between "
          "unit shells; NaN if not crossed"),
      length_number<D, &Lengths::half, &LengthScale::lattice>("L_0.5_lattice",
                                                              units::kLatticeLength, lattice),
      length_number<D, &Lengths::zero, &LengthScale::length>(
          "L_zero", units::kLength,
          "correlation length: the first zero of C/C(0), linear interpolation between unit "
          "shells; NaN if not crossed"),
      length_number<D, &Lengths::zero, &LengthScale::lattice>("L_zero_lattice",
                                                              units::kLatticeLength, lattice),
      porod_number<D, &PorodFit::p>(
          "porod_p", units::kDimensionless,
          "Porod exponent p of S ~ k^-p, least squares in log-log over [k_min, k_max]"),
      porod_number<D, &PorodFit::p_stderr>("porod_p_stderr", units::kDimensionless,
                                           "standard error of porod_p"),
      porod_number<D, &PorodFit::k_min>("porod_k_min", units::kWavenumber,
                                        "Porod window start: kl_min / L_0.25"),
      porod_number<D, &PorodFit::k_max>("porod_k_max", units::kWavenumber,
                                        "Porod window end: kmax_fraction * largest k"),
      FieldNumber<D>{
          "structure_factor", "porod_points", units::kDimensionless, "shells in the Porod window",
          [](const Correlation&, const PorodFit& p, int) { return static_cast<double>(p.points); },
          [](Correlation&, PorodFit& p, int, double v) {
            p.points = static_cast<std::size_t>(std::max(0.0, v));
          }},
  };
}

}  // namespace frame_schema

template <int D>
inline constexpr auto kFrameNumbers = frame_schema::frame_numbers<D>();
template <int D>
inline constexpr auto kFieldNumbers = frame_schema::field_numbers<D>();

// The 29 scalars of every 2D frame file. A stored number added here is a new frame-file format:
// read_frame_file asks for every stored number, so it refuses the frame files written before,
// naming the missing scalar (a derived number, without a table, changes nothing there).
static_assert([] {
  std::size_t n = 0;
  for (const auto& s : kFrameNumbers<2>) n += s.stored();
  return n;
}() == 29);

// The name of component d of a field number in a field of `components` components: the name
// itself for a number that is not per component or a one-component field (psi's "mean"), else
// name_x, name_y, name_z (u's "mean_x", ...).
template <int D>
std::string field_number_name(const FieldNumber<D>& n, int d, int components) {
  if (!n.per_component || components == 1) return std::string(n.name);
  return std::string(n.name) + "_" + std::string(detail::kPositionNames[d]);
}

namespace frame_schema {

// The stored numbers of `table` added to t (the writer).
template <int D>
void add_scalars(Table& t, const FrameResult<D>& f, std::string_view table) {
  for (const FrameNumber<D>& s : kFrameNumbers<D>)
    if (s.table == table)
      t.scalar(std::string(s.name), std::string(s.units), std::string(s.definition), s.get(f));
}

}  // namespace frame_schema

}  // namespace granmd::analysis
