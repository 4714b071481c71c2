#pragma once
// Reduction of whole runs and ensembles (docs/analysis.md, "Run and ensemble reduction").
//
// Inputs of one run directory: config.toml (the resolved configuration), thermo.csv (rows with
// t >= 0 are used) and the per-frame analysis files analysis/frame_<step>.h5, written in situ
// (observe/in_situ_analysis.cpp) or, when a run has none, post hoc from the H5MD frames of
// trajectory.h5 with the same FrameAnalysis parameters (frame_analysis_params), so both paths give
// the same numbers for the same frame.
// Outputs, into the run directory (or an ensemble's out_dir): analysis.h5 (every table, with
// units and definitions), one CSV per curve (temperature.csv, local_exponent.csv, lengths.csv,
// porod.csv, velocity_stats.csv, clusters.csv, cluster_sizes.csv, runs.csv), the per-time curves
// in curves/ (C(r) and S(k) of psi and u at every analysis time, velocity histograms at t = 0,
// the distribution times and the end) and summary.json with the fitted numbers (tau, t0, theta,
// Porod exponents, ...), each with its error, window and rule.
// An ensemble (K runs of one configuration) averages C and S over the runs before lengths are
// read off, T(t) over the runs before tau, alpha and t0 are derived; the errors of derived
// numbers are jackknife standard errors over the runs, those of averaged curves the run-to-run
// standard errors. A single run is reduced by the same code as an ensemble of K = 1 (run-to-run
// errors NaN; fit errors reported instead where a fit has one).
// Every problem with the inputs is an InputError naming the directory, file or key.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "granmd/analysis/analysis_file.hpp"
#include "granmd/analysis/fits.hpp"
#include "granmd/analysis/frame_analysis.hpp"
#include "granmd/analysis/frame_files.hpp"
#include "granmd/analysis/time_series.hpp"
#include "granmd/config/config.hpp"

namespace granmd {
class TrajectorySource;
}  // namespace granmd

namespace granmd::analysis {

// The FrameAnalysis parameters of a configuration: the same as the in-situ observer uses
// (analysis.cell_side, analysis.cluster_cut; analysis.lattice is the M argument).
FrameAnalysisParams frame_analysis_params(const Config& config);

// <dir>/frame_<step, 12 digits>.h5, the name the in-situ observer gives a frame file.
std::filesystem::path frame_file_path(const std::filesystem::path& dir, std::int64_t step);

// The frame_<step>.h5 files of a directory, sorted by step (temporary files are ignored); empty
// if the directory does not exist.
std::vector<std::filesystem::path> list_frame_files(const std::filesystem::path& dir);

// Post hoc: analyses every frame of <run_dir>/trajectory.h5 (t >= 0) with the FrameAnalysis of
// the run's config.toml (with `overrides`, "analysis.key=value") and writes
// <frames_dir>/frame_<step>.h5 (stale frame files there are removed first). Returns the files
// written.
std::vector<std::filesystem::path> analyse_trajectory(
    const std::filesystem::path& run_dir, const std::filesystem::path& frames_dir,
    const std::vector<std::string>& overrides = {});

// Post hoc, on a trajectory file of any writer (an H5MD file, a LAMMPS dump or data file, read
// through io/trajectory_source.hpp): every frame with step >= 0 analysed with the FrameAnalysis
// of `config`, positions, box and velocities divided by `length_unit` (the file's length of R1),
// into <frames_dir>/frame_<step>.h5 (stale frame files there removed first). The frames' steps
// and times must increase and N and L stay the same. A file that records no times (HOOMD-blue's
// GSD, a LAMMPS dump without ITEM: TIME) has t = step, or t = step x time_per_step when given
// (`granmd analyze FILE --set integrator.dt=DT`). Returns the files written.
std::vector<std::filesystem::path> analyse_trajectory_file(
    const TrajectorySource& source, const std::filesystem::path& frames_dir, const Config& config,
    double length_unit, std::optional<double> time_per_step = {});

struct ReductionOptions {
  // "analysis.key=value" overrides of the reduction keys (haff_start, haff_end, growth_start,
  // growth_end, porod_kl_min, porod_kmax_fraction), applied to every run's config.toml; any
  // other key is an InputError.
  std::vector<std::string> overrides;
};

// ---- Results (the same numbers as summary.json) ---------------------------------------------
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct HaffSummary {
  bool ok = false;
  std::string reason;       // why not, if !ok
  HaffFit fit;              // on the (run-averaged) T(t)
  double tau_error = kNaN;  // jackknife over runs (K > 1), else fit.tau_stderr
  double T0_error = kNaN;
  double window_start = kNaN, window_end = kNaN;
  std::string window_rule;
  // Haff's law tested by its exponent: T0 / (1 + t/tau)^p with p free, on the same window.
  HaffExponentFit exponent;
  double p_error = kNaN;  // jackknife over runs (K > 1), else exponent.p_stderr
  // The window's systematic error: the largest change of p (and of the p = 2 fit's tau) when
  // the window's start moves by 10 % and 20 % of its length and its end by -20 %
  // (kHaffWindowShifts).
  double p_systematic = kNaN, tau_systematic = kNaN;
  struct Shifted {
    double start, end, p, tau;
  };
  std::vector<Shifted> shifted;
};

struct CrossoverSummary {
  bool found = false;
  std::string reason;
  Crossover crossover;            // t0, alpha_max, t_max (level 1.25)
  double t0_error = kNaN;         // jackknife over runs (K > 1)
  double alpha_max_error = kNaN;  // jackknife over runs (K > 1)
  double alpha_end = kNaN;        // alpha at the last point of its grid (the late-time exponent)
  double t_alpha_end = kNaN;
  double alpha_end_error = kNaN;  // jackknife over runs (K > 1)
};

struct GrowthSummary {
  bool ok = false;
  std::string reason;
  std::string warning;        // e.g. lengths below one box side in the window
  PowerLawFit fit;            // L = A t^theta on the log-spaced analysis times in the window
  double theta_error = kNaN;  // jackknife over runs (K > 1), else fit.exponent_stderr
};

struct PorodSummary {
  bool ok = false;
  std::string reason;
  PorodFit fit;  // on the (run-averaged) S(k) at the last analysis time
  double time = kNaN;
  double p_error = kNaN;     // jackknife over runs (K > 1), else fit.p_stderr
  double late_mean = kNaN;   // mean of the per-time p over the growth window
  double late_error = kNaN;  // standard deviation / sqrt(points) of those
  std::size_t late_points = 0;
};

// The implicit noexcept move reaches nlohmann::json's move constructor, whose invariant check
// clang-tidy 14 sees as throwing; it throws nothing.
struct RunReduction {  // NOLINT(bugprone-exception-escape)
  std::size_t runs = 0;
  std::filesystem::path out_dir;
  std::vector<double> times;       // analysis times (frames)
  std::vector<double> L_psi, L_u;  // L at C/C(0) = 0.25 per analysis time (run-averaged C)
  double T0 = kNaN;
  HaffSummary haff;
  CrossoverSummary crossover;
  double growth_start = kNaN, growth_end = kNaN;
  std::string growth_rule;
  GrowthSummary theta_psi, theta_u;  // from L_0.25
  PorodSummary porod_psi, porod_u;
  Json summary;                    // what summary.json holds
  std::vector<std::string> notes;  // what the log should say (a bare trajectory: what was skipped)
  // wall time: reading the inputs (and any post-hoc frame analysis), reducing, writing
  double read_seconds = 0, reduce_seconds = 0, write_seconds = 0;
};

// The files and folders a reduction writes into its output directory, relative to it
// (analysis.h5, summary.json, the CSVs, curves/), and analysis_posthoc/ (--from-trajectory's
// default output): what a fresh run in an old directory should remove with its own outputs.
std::vector<std::string> reduction_outputs();

// Reduces one run directory into itself. Without frame files but with trajectory.h5, the frames
// are first analysed post hoc into <run_dir>/analysis/.
RunReduction reduce_run_directory(const std::filesystem::path& run_dir,
                                  const ReductionOptions& options = {});

// The post-hoc path forced: frames from trajectory.h5 into <out_dir>/analysis/frame_<step>.h5,
// then the reduction into out_dir (same layout as a run directory; default out_dir is
// <run_dir>/analysis_posthoc).
RunReduction reduce_run_from_trajectory(const std::filesystem::path& run_dir,
                                        const std::filesystem::path& out_dir,
                                        const ReductionOptions& options = {});

// A bare trajectory file (granmd analyze FILE --out DIR: an H5MD file of any writer, a LAMMPS
// dump or data file): its frames analysed into <out_dir>/analysis/, then reduced into out_dir as
// one run (load_bare_trajectory). What needs thermo.csv (alpha(t), t0, the Haff fit) is skipped
// and said so in summary.json ("skipped") and in `notes`.
RunReduction reduce_bare_trajectory(const std::filesystem::path& file,
                                    const std::filesystem::path& out_dir,
                                    const ReductionOptions& options = {});

// Reduces K run directories of the same configuration (config.toml equal up to initial.seed,
// run.threads and output.{progress, checkpoint_every, trajectory_times}; same analysis and
// thermo times) into `out_dir`. Errors: an empty list, a mixed configuration (naming the key and
// both runs), different times, two runs with the same seed.
RunReduction reduce_ensemble(const std::vector<std::filesystem::path>& run_dirs,
                             const std::filesystem::path& out_dir,
                             const ReductionOptions& options = {});

}  // namespace granmd::analysis
