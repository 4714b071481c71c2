#pragma once
// The names and layout of a run directory, stated once (docs/formats.md).
//
//   DIR/config.toml          the resolved configuration (every key, docs/config.md)
//   DIR/run.json             how the run was started (program, version, seed, command line)
//   DIR/timing.json          where the wall time went
//   DIR/thermo.csv           the thermo log (thermo.csv.partial while the run is not finished)
//   DIR/trajectory.h5        H5MD frames at output.trajectory_times (.partial while running)
//   DIR/trajectory.gsd       the same frames as GSD (HOOMD schema), if output.formats has "gsd"
//   DIR/trajectory.xyz       the same frames as extended XYZ, if output.formats has "xyz"
//   DIR/checkpoint.h5        the last checkpoint (restart)
//   DIR/progress.json        where the run stands (state, step, rate, ETA;
//   observe/progress_file.hpp) DIR/analysis/frame_<step, 12 digits>.h5   one frame's analysis (in
//   situ or post hoc) DIR/.granmd.lock         the one-writer lock (io/directory_lock.hpp)
// and the reduction's outputs, in the run directory or an ensemble's directory:
//   analysis.h5, summary.json, the tables' CSVs, curves/ (per-time C, S, f(v)), and
//   analysis_posthoc/ (granmd analyze --from-trajectory's default output, a reduction directory
//   of its own with its frames in analysis_posthoc/analysis/).
#include <array>
#include <cctype>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace granmd::run_layout {

inline constexpr const char* kConfig = "config.toml";
inline constexpr const char* kRunInfo = "run.json";
inline constexpr const char* kTiming = "timing.json";
inline constexpr const char* kThermo = "thermo.csv";
inline constexpr const char* kTrajectory = "trajectory.h5";
inline constexpr const char* kCheckpoint = "checkpoint.h5";
inline constexpr const char* kProgress = "progress.json";
inline constexpr const char* kFrames = "analysis";  // folder of frame_<step>.h5

inline constexpr const char* kAnalysisFile = "analysis.h5";
inline constexpr const char* kSummary = "summary.json";
inline constexpr const char* kCurves = "curves";
inline constexpr const char* kPosthoc = "analysis_posthoc";

// The reduction's tables written as CSV files (name.csv), in the order summary.json lists them;
// the clusters tables exist only when the frames were analysed with clusters.
inline constexpr std::array<const char*, 6> kTableFiles = {
    "temperature.csv", "local_exponent.csv", "lengths.csv",
    "porod.csv",       "velocity_stats.csv", "runs.csv"};
inline constexpr std::array<const char*, 2> kClusterTableFiles = {"clusters.csv",
                                                                  "cluster_sizes.csv"};

// What a fresh run in an old directory removes: the run's own files (a ".partial" of a file
// lives beside it), its trajectory files (each format's run_file in io/trajectory_formats.hpp,
// trajectory.h5 the first, and their .partial) and everything a reduction writes.
inline constexpr std::array<const char*, 8> kRunFiles = {
    "config.toml",        "run.json",      "timing.json",   "thermo.csv",
    "thermo.csv.partial", "checkpoint.h5", "progress.json", "analysis"};
// (each CSV with its <name>.csv-metadata.json, analysis_file.hpp)
inline constexpr std::array<const char*, 20> kReductionOutputs = {
    "analysis.h5",
    "summary.json",
    "temperature.csv",
    "local_exponent.csv",
    "lengths.csv",
    "porod.csv",
    "velocity_stats.csv",
    "clusters.csv",
    "cluster_sizes.csv",
    "runs.csv",
    "temperature.csv-metadata.json",
    "local_exponent.csv-metadata.json",
    "lengths.csv-metadata.json",
    "porod.csv-metadata.json",
    "velocity_stats.csv-metadata.json",
    "clusters.csv-metadata.json",
    "cluster_sizes.csv-metadata.json",
    "runs.csv-metadata.json",
    "curves",
    "analysis_posthoc"};
// Files only `granmd run` writes: one of them beside config.toml marks a run directory.
inline constexpr std::array<const char*, 4> kRunMarkers = {"run.json", "thermo.csv",
                                                           "thermo.csv.partial", "checkpoint.h5"};

// frame_<step>.h5, the step with 12 digits (a '-' and 11 for the elastic stage).
inline std::string frame_file_name(std::int64_t step) {
  return fmt::format("frame_{:012d}.h5", step);
}

// The step of a frame file's name; nothing for any other name (temporaries included).
inline std::optional<std::int64_t> frame_file_step(std::string_view name) {
  constexpr std::string_view prefix = "frame_", suffix = ".h5";
  if (name.size() <= prefix.size() + suffix.size() || name.substr(0, prefix.size()) != prefix ||
      name.substr(name.size() - suffix.size()) != suffix)
    return std::nullopt;
  const std::string_view digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  std::int64_t value = 0;
  const bool negative = digits.front() == '-';
  if (negative && digits.size() == 1) return std::nullopt;
  for (std::size_t i = negative ? 1 : 0; i < digits.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(digits[i])) ||
        value > 99'999'999'999'999'999LL / 10)
      return std::nullopt;
    value = value * 10 + (digits[i] - '0');
  }
  return negative ? -value : value;
}

}  // namespace granmd::run_layout
