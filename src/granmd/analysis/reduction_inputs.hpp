#pragma once
// Internal to the run and ensemble reduction (run_reduction.hpp): one run directory read and
// checked, and the checks that K runs form an ensemble. Every problem is an InputError naming
// the directory, file or key.
#include <filesystem>
#include <string>
#include <vector>

#include "granmd/analysis/run_reduction.hpp"
#include "granmd/config/config.hpp"

namespace granmd::analysis::reduction {

struct RunInput {
  std::filesystem::path dir;
  Config config;
  std::vector<double> t, T, kurtosis_vx;  // thermo rows with t >= 0
  std::vector<FrameFile> frames;          // sorted by step, t >= 0
  std::filesystem::path frames_dir;
  bool frames_from_trajectory = false;    // analysed post hoc by this reduction
  // A bare trajectory (granmd analyze FILE): no config.toml and no thermo.csv. t, T and
  // kurtosis_vx are those of the frames (their velocities); every frame is a growth-fit time;
  // what needs the thermo series (alpha, t0, Haff) is skipped. `source` describes the file and
  // how its units were taken (summary.json "source").
  bool bare = false;
  Json source;
};

// Only the reduction's keys (kReductionOnly in the key table) may be overridden after a run, and
// with --from-trajectory (posthoc) also the frame analysis's (kFrameAnalysis).
void check_overrides(const ReductionOptions& options, bool posthoc = false);

void require_run_dir(const std::filesystem::path& dir);

// config.toml (with the overrides), thermo.csv and the frame files of frames_dir; without frame
// files but with trajectory.h5, and allow_posthoc, the frames are first analysed post hoc there.
RunInput load_run(const std::filesystem::path& dir, const std::filesystem::path& frames_dir,
                  bool allow_posthoc, const ReductionOptions& options);

// A trajectory file of any writer (io/trajectory_source.hpp) as a run: its frames analysed into
// frames_dir with the FrameAnalysis of the default configuration and `options` (the frame
// analysis and reduction keys, and potential.r1 = the file's length of R1, by which lengths and
// velocities are divided; R1 = 1 file unit by default), then read back as a RunInput with
// bare = true.
RunInput load_bare_trajectory(const std::filesystem::path& file,
                              const std::filesystem::path& frames_dir,
                              const ReductionOptions& options);

// The runs of an ensemble: one configuration up to the keys that may differ
// (kMayDifferInEnsemble), distinct seeds, the same analysis and thermo times.
void check_same_configuration(const std::vector<RunInput>& runs);
void check_same_times(const std::vector<RunInput>& runs);

}  // namespace granmd::analysis::reduction
