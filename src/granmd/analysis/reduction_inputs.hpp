#pragma once
// Internal to the run and ensemble reduction (run_reduction.hpp): one run directory read and
// checked, and the checks that K runs form an ensemble. Every problem is an InputError naming
// the directory, file or key.
#include <filesystem>
#include <string>
#include <vector>

#include "granmd/analysis/frame_files.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/config/config.hpp"

namespace granmd::analysis::reduction {

// What a reduction knows of one run besides its frames.
struct RunBase {
  std::filesystem::path dir;
  Config config;
  std::vector<double> t, T, kurtosis_vx;  // thermo rows with t >= 0
  std::filesystem::path frames_dir;
  bool frames_from_trajectory = false;  // analysed post hoc by this reduction
  // A bare trajectory (granmd analyze FILE): no config.toml and no thermo.csv. t, T and
  // kurtosis_vx are those of the frames (their velocities); every frame is a growth-fit time;
  // what needs the thermo series (alpha, t0, Haff) is skipped. `source` describes the file and
  // how its units were taken (summary.json "source").
  bool bare = false;
  Json source;
};

// One run of dimension D (2: disks, 3: spheres; the run's system.dimension) and its frames.
template <int D>
struct RunInput : RunBase {
  std::vector<FrameFile<D>> frames;  // sorted by step, t >= 0
};

// Only the reduction's keys (kReductionOnly in the key table) may be overridden after a run, and
// with --from-trajectory (posthoc) also the frame analysis's (kFrameAnalysis).
void check_overrides(const ReductionOptions& options, bool posthoc = false);

void require_run_dir(const std::filesystem::path& dir);

// A run directory opened: its dir and its config.toml with the overrides (InputError naming the
// directory or the file when either is missing). The config's system.dimension says which
// load_run<D> reads its frames.
RunBase open_run(const std::filesystem::path& dir, const ReductionOptions& options);

// An opened run completed: thermo.csv and the frame files of frames_dir, which must be
// D-dimensional; without frame files but with trajectory.h5, and allow_posthoc, the frames are
// first analysed post hoc there.
template <int D>
RunInput<D> load_run(RunBase opened, const std::filesystem::path& frames_dir, bool allow_posthoc);

// A trajectory file of any writer (io/trajectory_source.hpp) as a run: its frames analysed into
// frames_dir with the FrameAnalysis of the default configuration and `options` (the frame
// analysis and reduction keys, and potential.r1 = the file's length of R1, by which lengths and
// velocities are divided; R1 = 1 file unit by default). `dimension` is that of its frames (2 or
// 3, as the file holds them); load_bare_trajectory<dimension> then reads them back as a run with
// bare = true.
struct BareTrajectory {
  RunBase run;
  int dimension = 2;
};
BareTrajectory analyse_bare_trajectory(const std::filesystem::path& file,
                                       const std::filesystem::path& frames_dir,
                                       const ReductionOptions& options);
template <int D>
RunInput<D> load_bare_trajectory(BareTrajectory analysed);

// The runs of an ensemble: one configuration up to the keys that may differ
// (kMayDifferInEnsemble; so one dimension), distinct seeds (checked on the opened runs, before
// any frame is read), the same analysis and thermo times.
void check_same_configuration(const std::vector<RunBase>& runs);
template <int D>
void check_same_times(const std::vector<RunInput<D>>& runs);

}  // namespace granmd::analysis::reduction
