#include "granmd/observe/in_situ_analysis.hpp"

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "granmd/analysis/analysis_times.hpp"
#include "granmd/analysis/frame_analysis.hpp"
#include "granmd/analysis/frame_files.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/core/error.hpp"
#include "granmd/io/run_layout.hpp"

namespace granmd {
namespace fs = std::filesystem;

InSituAnalysis::InSituAnalysis(const Config& config, fs::path dir)
    : config_(config),
      dir_(std::move(dir)),
      trigger_(Trigger::at_steps(analysis::analysis_steps(config))) {
  fs::create_directories(dir_);
}

fs::path InSituAnalysis::frame_file(const fs::path& dir, std::int64_t step) {
  return analysis::frame_file_path(dir, step);
}

void InSituAnalysis::analyze(const ParticleState& s) {
  const std::size_t n = s.size();
  const bool three = s.dimension == 3;
  std::vector<double> x(n), y(n), z(three ? n : 0), vx(n), vy(n), vz(three ? n : 0);
  for (std::size_t i = 0; i < n; ++i) {  // id order
    const auto k = static_cast<std::size_t>(s.id[i]);
    x[k] = s.x[i];
    y[k] = s.y[i];
    vx[k] = s.vx[i];
    vy[k] = s.vy[i];
    if (three) {
      z[k] = s.z[i];
      vz[k] = s.vz[i];
    }
  }
  const analysis::FrameAnalysis analyse(analysis::frame_analysis_params(config_));
  analysis::write_analysed_frame(frame_file(dir_, s.step), analyse, s.dimension, x, y, z, vx, vy,
                                 vz, s.box.length, config_.analysis.lattice, s.time, s.step);
}

void InSituAnalysis::forget_after(std::int64_t step) {
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const auto file_step = run_layout::frame_file_step(entry.path().filename().string());
    if (file_step && *file_step > step) fs::remove(entry.path());
  }
}

// A finished run stays finished: a reduction that cannot be done is a warning, and
// `granmd analyze` can redo it.
void InSituAnalysis::finish() {
  try {
    analysis::reduce_run_directory(dir_.parent_path());
  } catch (const InputError& e) {
    std::fprintf(stderr,
                 "granmd: warning: the run finished but its analysis failed: %s\n"
                 "  (rerun it with: granmd analyze %s)\n",
                 e.what(), dir_.parent_path().c_str());
  }
}

}  // namespace granmd
