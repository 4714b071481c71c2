#pragma once
// Reduction of whole runs and ensembles: the per-frame analysis files of a run directory
// (analysis/frame_<step>.h5, written in situ or by `granmd analyze` from trajectory frames) and
// its thermo log -> time series (T(t), alpha(t), t0, Haff fit, L(t) fits, vortex density, ...)
// -> <out>/analysis.h5, CSVs of each curve, summary.json.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "granmd/analysis/frame_analysis.hpp"

namespace granmd::analysis {

// Writes one frame's tables (frame_tables) to `file`, with the step as a file attribute.
void write_frame_file(const std::filesystem::path& file, const FrameResult& frame,
                      std::int64_t step);

// Reduces one run directory; writes analysis.h5, *.csv and summary.json into it.
void reduce_run_directory(const std::filesystem::path& run_dir);

// Reduces K run directories of the same configuration (an ensemble) into `out_dir`: curves
// averaged over runs before lengths are extracted, run-to-run standard errors for everything.
void reduce_ensemble(const std::vector<std::filesystem::path>& run_dirs,
                     const std::filesystem::path& out_dir);

}  // namespace granmd::analysis
