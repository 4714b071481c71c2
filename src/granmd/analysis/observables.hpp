#pragma once
// The observables of a frame as the reductions see them, each described once (docs/analysis.md).
//
// - Fields: the two coarse-grained fields, psi (hardened density) and u (velocity direction),
//   with their correlation result in a FrameResult and the Porod exponent theory expects.
// - Lengths: the three lengths read off C(r)/C(0) (at 0.25, the paper's L; at 0.5; the first
//   zero), with where each lives in CorrelationLengths and CorrelationEnsembleResult.
// - Frame scalars: the numbers of kFrameNumbers<D> (frame_schema.hpp, where each is described:
//   name, units, definition, accessor, table, reduction, summary entry) that a reduction averages
//   over runs (mean and run-to-run standard error) at every analysis time, selected by the table
//   they go to: the velocity statistics, the vortex counts and the clusters.
//
// The per-time tables (velocity_stats.csv, lengths.csv, clusters.csv), the summary and the
// ensemble accumulation walk these lists; adding a frame scalar is one entry in frame_schema.hpp
// (plus the measurement itself in frame_analysis).
#include <array>
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "granmd/analysis/correlation.hpp"
#include "granmd/analysis/ensemble.hpp"
#include "granmd/analysis/frame_analysis.hpp"
#include "granmd/analysis/frame_schema.hpp"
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
  double CorrelationEnsembleResult::*standard_error;  // jackknife standard error over runs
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
// The numbers of kFrameNumbers<D> (frame_schema.hpp) that a reduction averages over the runs, by
// the per-time table they go to, in the list's order: velocity statistics (velocity_stats.csv;
// summary.json velocity.at), vortices of u (columns of lengths.csv; summary.json end) and
// friends-of-friends clusters (clusters.csv; summary.json end.clusters; absent when a frame was
// analysed without clusters). In 3D the velocity list has kurtosis_z too; the vortex list is
// empty (a 3D frame has no vortices: VorticesNotMeasured), so no table or summary has vortex
// columns there.
template <int D, Reduced R>
constexpr auto reduced_numbers() {
  constexpr std::size_t n = [] {
    std::size_t k = 0;
    for (const FrameNumber<D>& s : kFrameNumbers<D>) k += s.reduced == R;
    return k;
  }();
  std::array<FrameNumber<D>, n> out{};
  std::size_t k = 0;
  for (const FrameNumber<D>& s : kFrameNumbers<D>)
    if (s.reduced == R) out[k++] = s;
  return out;
}
template <int D>
inline constexpr auto kVelocityScalars = reduced_numbers<D, Reduced::velocity>();
template <int D>
inline constexpr auto kVortexScalars = reduced_numbers<D, Reduced::vortices>();
template <int D>
inline constexpr auto kClusterScalars = reduced_numbers<D, Reduced::clusters>();
static_assert(kVortexScalars<3>.empty() &&
              kVelocityScalars<3>.size() == kVelocityScalars<2>.size() + 1);

// Position of a frame scalar in its list, by name (checked at compile time where it is used).
template <int D, std::size_t N>
constexpr std::size_t index_of(const std::array<FrameNumber<D>, N>& list, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i)
    if (list[i].reduced_name() == name) return i;
  return N;
}

// The statistics of a list of frame scalars over the runs at one analysis time.
template <std::size_t N>
using FrameScalarStats = std::array<ScalarStats, N>;

}  // namespace granmd::analysis
