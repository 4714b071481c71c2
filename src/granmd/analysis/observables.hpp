#pragma once
// The observables of a frame as the reductions see them, each described once (docs/analysis.md).
//
// - Fields: the two coarse-grained fields, psi (hardened density) and u (velocity direction),
//   with their correlation result in a FrameResult and the Porod exponent theory expects.
// - Lengths: the three lengths read off C(r)/C(0) (at 0.25, the paper's L; at 0.5; the first
//   zero), with where each lives in CorrelationLengths and CorrelationEnsembleResult.
// - Frame scalars: numbers measured on every frame that a reduction averages over runs (mean and
//   run-to-run standard error) at every analysis time: the velocity statistics, the vortex counts
//   and the clusters. Each has its column name, units, definition, how it is read from a
//   FrameResult and where it appears (a table's standard-error column, summary.json).
//
// The per-time tables (velocity_stats.csv, lengths.csv, clusters.csv), the summary and the
// ensemble accumulation walk these lists; adding a frame scalar is one line here (plus the
// measurement itself in frame_analysis).
#include <array>
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "granmd/analysis/correlation.hpp"
#include "granmd/analysis/ensemble.hpp"
#include "granmd/analysis/frame_analysis.hpp"
#include "granmd/core/units.hpp"

namespace granmd::analysis {

// ---- fields ------------------------------------------------------------------------------------
// The Porod tail of S(k) at k L >> 1 (Bray's generalised Porod law): a field with n components
// whose defects are the sharp walls (n = 1) or the cores (n >= 2) of a d-dimensional ordering
// has S(k) ~ k^-(d + n) (dimensionless exponent; n <= d). psi (n = 1): k^-(d+1), 3 in 2D and 4
// in 3D; u (n = d components): k^-2d, 4 in 2D and 6 in 3D.
constexpr double porod_exponent(int d, int n) { return static_cast<double>(d + n); }

template <int D>
struct FieldDescription {
  std::string_view name;  // "psi", "u": table paths, CSV names, column suffixes
  int components;         // n: 1 for psi, D for u
  double expected_porod;  // porod_exponent(D, components)
  CorrelationResult<D> FrameResult<D>::*correlation;
  PorodFit FrameResult<D>::*porod;
};
template <int D>
inline constexpr std::array<FieldDescription<D>, 2> kFields = {{
    {"psi", 1, porod_exponent(D, 1), &FrameResult<D>::psi, &FrameResult<D>::psi_porod},
    {"u", D, porod_exponent(D, D), &FrameResult<D>::u, &FrameResult<D>::u_porod},
}};
static_assert(kFields<2>[0].expected_porod == 3.0 && kFields<2>[1].expected_porod == 4.0);
static_assert(kFields<3>[0].expected_porod == 4.0 && kFields<3>[1].expected_porod == 6.0);
inline constexpr std::size_t kPsi = 0, kU = 1;  // indices into kFields<D>

// ---- lengths -----------------------------------------------------------------------------------
struct LengthDescription {
  std::string_view tag;       // "0.25", "0.5", "zero": column and fit names (L_psi_0.25, psi_0.25)
  double threshold;           // the C/C(0) level that defines it
  std::string_view crossing;  // "C/C(0) = 0.25", "first zero of C/C(0)"
  std::string_view summary;   // how summary.json names it
  LengthScale CorrelationLengths::*scale;
  double CorrelationEnsembleResult::*stderr_;  // jackknife standard error over runs
};
inline constexpr std::array<LengthDescription, 3> kLengths = {{
    {"0.25", 0.25, "C/C(0) = 0.25", "L at C/C(0) = 0.25 (the paper's L)",
     &CorrelationLengths::quarter, &CorrelationEnsembleResult::quarter_stderr},
    {"0.5", 0.5, "C/C(0) = 0.5", "L at C/C(0) = 0.5", &CorrelationLengths::half,
     &CorrelationEnsembleResult::half_stderr},
    {"zero", 0.0, "first zero of C/C(0)", "first zero of C/C(0)", &CorrelationLengths::zero,
     &CorrelationEnsembleResult::zero_stderr},
}};
inline constexpr std::size_t kQuarter = 0;  // the paper's L

// ---- frame scalars -----------------------------------------------------------------------------
enum class InSummary { no, value, value_and_stderr };

template <int D>
struct FrameScalar {
  std::string_view name, units, definition;  // the column of the per-time table
  double (*get)(const FrameResult<D>&);
  bool table_stderr;  // the table also has name_stderr (run-to-run standard error)
  InSummary
      summary;  // what summary.json shows (velocity: at the distribution times; others: at the end)
  std::string_view summary_definition = {};  // written after it in summary.json, if not empty
};

// Velocity statistics (velocity_stats.csv; summary.json velocity.at), vortices of u (columns of
// lengths.csv; summary.json end) and friends-of-friends clusters (clusters.csv; summary.json
// end.clusters; absent when a frame was analysed without clusters). In 3D the velocity list has
// kurtosis_z too and T is <v^2>/3; the vortex list is empty (a 3D frame has no vortices:
// VorticesNotMeasured), so no table or summary has vortex columns there.
template <int D>
inline constexpr auto kVelocityScalars = [] {
  using F = FrameResult<D>;
  constexpr bool planar = D == 2;
  std::array<FrameScalar<D>, planar ? 7 : 8> list{{
      {"T", units::kTemperature, planar ? "<v^2>/2" : "<v^2>/3",
       [](const F& f) { return f.velocity.temperature; }, true, InSummary::value_and_stderr},
      {"kurtosis", units::kDimensionless,
       planar ? "<c^4>/<c^2>^2, x and y pooled (3 for MB)"
              : "<c^4>/<c^2>^2, x, y and z pooled (3 for MB)",
       [](const F& f) { return f.velocity.kurtosis; }, true, InSummary::value_and_stderr},
      {"kurtosis_x", units::kDimensionless, "<vx^4>/<vx^2>^2",
       [](const F& f) { return f.velocity.kurtosis_x; }, false, InSummary::value},
      {"kurtosis_y", units::kDimensionless, "<vy^4>/<vy^2>^2",
       [](const F& f) { return f.velocity.kurtosis_y; }, false, InSummary::value},
      // the x/y asymmetry of one run is collective (box-scale flows along an axis), so its error
      // is the run-to-run one of the difference, not the components' sampling errors
      {"kurtosis_x_minus_y", units::kDimensionless,
       "<vx^4>/<vx^2>^2 - <vy^4>/<vy^2>^2 (0 for an isotropic gas)",
       [](const F& f) { return f.velocity.kurtosis_x - f.velocity.kurtosis_y; }, true,
       InSummary::value_and_stderr},
      {"tail_weight", units::kDimensionless, "P(|v_i| > 3 sqrt(T)) (0.0027 for MB)",
       [](const F& f) { return f.velocity.tail_weight; }, true, InSummary::value_and_stderr},
      {"chi2_per_bin", units::kDimensionless,
       "Pearson chi^2 against MB per bin (bins with >= 10 expected)",
       [](const F& f) {
         return f.velocity.chi2_bins > 0
                    ? f.velocity.chi2 / static_cast<double>(f.velocity.chi2_bins)
                    : std::numeric_limits<double>::quiet_NaN();
       },
       true, InSummary::value},
  }};
  if constexpr (!planar)
    list[7] = {"kurtosis_z",
               units::kDimensionless,
               "<vz^4>/<vz^2>^2",
               [](const F& f) { return f.velocity.kurtosis_z; },
               false,
               InSummary::value};
  return list;
}();

template <int D>
inline constexpr auto kVortexScalars = std::array<FrameScalar<D>, 0>{};
template <>
inline constexpr auto kVortexScalars<2> = std::array<FrameScalar<2>, 4>{{
    {"vortex_density", units::kAreaDensity,
     "(plus + minus) / L^2: plaquettes of u with winding +-1 per area, mean over runs",
     [](const FrameResult<2>& f) { return f.vortices.density_plus + f.vortices.density_minus; },
     true, InSummary::value_and_stderr,
     "(plus + minus) / L^2, winding +-1 plaquettes of u per R1^2"},
    {"vortices_plus", units::kDimensionless, "plaquettes with winding +1, mean over runs",
     [](const FrameResult<2>& f) { return static_cast<double>(f.vortices.plus); }, false,
     InSummary::value},
    {"vortices_minus", units::kDimensionless, "plaquettes with winding -1, mean over runs",
     [](const FrameResult<2>& f) { return static_cast<double>(f.vortices.minus); }, false,
     InSummary::value},
    {"plaquettes_skipped", units::kDimensionless,
     "plaquettes touching an empty box, mean over runs",
     [](const FrameResult<2>& f) { return static_cast<double>(f.vortices.skipped); }, false,
     InSummary::value},
}};

template <int D>
inline constexpr std::array<FrameScalar<D>, 4> kClusterScalars = {{
    {"clusters", units::kDimensionless, "number of clusters (singletons included)",
     [](const FrameResult<D>& f) { return static_cast<double>(f.clusters.clusters); }, true,
     InSummary::value_and_stderr},
    {"largest", units::kParticles, "largest cluster",
     [](const FrameResult<D>& f) { return static_cast<double>(f.clusters.largest); }, true,
     InSummary::value_and_stderr},
    {"mean_size", units::kParticles, "N / clusters",
     [](const FrameResult<D>& f) { return f.clusters.mean_size; }, true,
     InSummary::value_and_stderr},
    {"weight_mean_size", units::kParticles, "sum s^2 n_s / N",
     [](const FrameResult<D>& f) { return f.clusters.weight_mean_size; }, true,
     InSummary::value_and_stderr},
}};

// Position of a frame scalar in its list, by name (checked at compile time where it is used).
template <int D, std::size_t N>
constexpr std::size_t index_of(const std::array<FrameScalar<D>, N>& list, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i)
    if (list[i].name == name) return i;
  return N;
}

// The statistics of a list of frame scalars over the runs at one analysis time.
template <std::size_t N>
using FrameScalarStats = std::array<ScalarStats, N>;

}  // namespace granmd::analysis
