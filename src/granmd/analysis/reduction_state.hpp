#pragma once
// Internal to the run and ensemble reduction (run_reduction.hpp): what the stages compute and
// hand on. One reduction runs the stages in order on one Reduction:
//
//   reduce_temperature  T(t) over the runs, T/T(0), alpha(t), t0, Haff's tau
//   (reduction_temperature.cpp) reduce_frames       every analysis time: C, S, lengths, Porod,
//   frame scalars (reduction_frames.cpp) fit_growth          L(t) = A t^theta for each field and
//   length               (reduction_frames.cpp) summarise_porod     the Porod exponent at the end
//   and over the late window   (reduction_frames.cpp) reduction_summary   summary.json
//   (reduction_summary.cpp) reduction_tables    analysis.h5's tables and the CSV files
//   (reduction_tables.cpp)
//
// Each is a template on the dimension D of the runs (Reduction<D>), compiled for D = 2 and 3.
//
// Errors: derived numbers of K > 1 runs are jackknife standard errors over the runs, averaged
// curves carry run-to-run standard errors; K = 1 gives NaN for both and the fit's own standard
// error where a fit has one.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "granmd/analysis/observables.hpp"
#include "granmd/analysis/reduction_inputs.hpp"
#include "granmd/analysis/run_reduction.hpp"

namespace granmd::analysis::reduction {

inline constexpr double nan = kNaN;
inline constexpr double kCrossoverLevel = 1.25;       // t0: alpha = 1.25 on the way down
inline constexpr LocalExponentParams kAlphaParams{};  // w = 0.1, h = 0.02
// Haff's window moved to measure its systematic error: (start + f_s (end - start),
// end - f_e (end - start)) for each (f_s, f_e).
inline constexpr std::array<std::pair<double, double>, 5> kHaffWindowShifts{
    {{0.1, 0.0}, {0.2, 0.0}, {0.0, 0.2}, {0.1, 0.2}, {0.2, 0.2}}};
// Why a bare trajectory (RunInput::bare) has no alpha(t), t0 or Haff fit.
inline constexpr std::string_view kSkippedNoThermo =
    "skipped: no thermo.csv (a bare trajectory: T(t) only at its frames)";

struct Settings {  // the reduction keys of the first run's configuration
  double haff_start = 0, haff_end = 0, growth_start = 0, growth_end = 0;
  double porod_kl_min = 3.0, porod_kmax_fraction = 0.5;
};

struct Temperature {
  std::vector<double> t;                                   // thermo times, t >= 0
  std::vector<std::vector<double>> T_runs, kurtosis_runs;  // per run
  std::vector<double> T_mean, T_stderr, kurtosis_mean, kurtosis_stderr;
  std::vector<double> T_ratio, T_ratio_stderr;  // T(t)/T(0) of the mean, jackknife
  double T0_stderr = nan;
  LocalExponent alpha;               // of the mean T (alpha.ok, alpha.reason)
  std::vector<double> alpha_stderr;  // jackknife, on alpha's grid
};

// One coarse-grained field at one analysis time.
struct FieldPoint {
  CorrelationEnsembleResult c;  // C and S averaged over the runs, lengths read off the mean C
  PorodFit porod;               // on the mean S, window from the mean C's L_0.25
  double porod_error = nan;     // jackknife (K > 1), else the fit's standard error
};

// One analysis time, reduced over the runs (3D: no vortex scalars, kVortexScalars<3> is empty).
template <int D>
struct TimePoint {
  std::int64_t step = 0;
  double t = nan;
  bool log_grid = false, distribution = false, histogram = false, growth_fit = false;
  std::array<FieldPoint, kFields<D>.size()> field;
  FrameScalarStats<kVelocityScalars<D>.size()> velocity;
  FrameScalarStats<kVortexScalars<D>.size()> vortices;
  bool clusters = false;  // every run has clusters at this time
  FrameScalarStats<kClusterScalars<D>.size()> cluster;
  CurveStats f_c;  // the velocity histogram (histogram times only)
  std::vector<double> c, f_mb_c;
};

struct GrowthEntry {
  std::size_t field = 0, length = 0;  // indices into kFields, kLengths
  GrowthSummary g;
  std::string name() const {
    return std::string(kFields<2>[field].name) + "_" + std::string(kLengths[length].tag);
  }
};

// The reduction of K runs of dimension D (2 or 3). The stages below are templates on D, compiled
// for both in their own files; what differs is the frame type, the Porod expectations (d + n)
// and the words of the definitions (<v^2>/d, the components pooled).
template <int D>
struct Reduction {
  static constexpr int dimension = D;
  using Run = RunInput<D>;
  using Point = TimePoint<D>;

  Reduction(const std::vector<Run>& inputs, std::filesystem::path out_dir, std::string kind_name);

  const std::vector<Run>& runs;
  std::filesystem::path out;
  std::string kind;  // "run", "ensemble" or "trajectory"
  std::size_t K;
  Settings settings;
  RunReduction result;  // what the caller gets (summary.json among it)

  Temperature temperature;
  std::vector<Point> points;
  bool clusters = false;  // every analysis time has clusters
  double box = nan, cell = nan;
  int M = 0;
  std::size_t N = 0;
  std::vector<GrowthEntry> growth;

  // How the errors were made, as the tables and summary.json say it.
  std::string stderr_method() const;
  std::string run_to_run() const;        // definition of a run-to-run standard error column
  std::string jackknifed() const;        // definition of a jackknife standard error column
  std::string fit_or_jackknife() const;  // a fitted number's error: jackknife (K > 1) or the fit's
  double t0() const { return result.crossover.found ? result.crossover.crossover.t0 : nan; }
};

// The words of a definition that depend on the dimension.
template <int D>
struct DimensionWords {
  static constexpr std::string_view temperature = D == 2 ? "<v^2>/2" : "<v^2>/3";
  static constexpr std::string_view components = D == 2 ? "vx, vy" : "vx, vy, vz";
};

template <int D>
void reduce_temperature(Reduction<D>& r);
template <int D>
void reduce_frames(Reduction<D>& r);
template <int D>
void fit_growth(Reduction<D>& r);
template <int D>
void summarise_porod(Reduction<D>& r);

template <int D>
Json reduction_summary(const Reduction<D>& r);

struct Outputs {
  std::vector<Table> tables;                             // analysis.h5
  std::vector<std::pair<Table, std::string>> csv_files;  // table, file relative to the output dir
};
template <int D>
Outputs reduction_tables(const Reduction<D>& r);

}  // namespace granmd::analysis::reduction
