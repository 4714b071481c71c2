#include "granmd/observe/in_situ_analysis.hpp"

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "granmd/analysis/frame_analysis.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/core/error.hpp"

namespace granmd {
namespace fs = std::filesystem;

std::vector<std::int64_t> analysis_steps(const Config& c) {
  const double dt = c.integrator.dt;
  const double end = c.run.duration;
  std::vector<double> times = {0.0};
  const int per_decade = c.analysis.times_per_decade;
  for (int k = 0;; ++k) {
    const double t = c.analysis.first_time * std::pow(10.0, static_cast<double>(k) / per_decade);
    if (t > end * (1.0 + 1e-12)) break;
    times.push_back(t);
  }
  for (double t : c.analysis.distribution_times) {
    if (t <= end) times.push_back(t);
  }
  times.push_back(end);
  std::vector<std::int64_t> steps;
  for (double t : times) steps.push_back(std::llround(t / dt));
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  return steps;
}

InSituAnalysis::InSituAnalysis(const Config& config, fs::path dir)
    : config_(config), dir_(std::move(dir)), trigger_(Trigger::at_steps(analysis_steps(config))) {
  fs::create_directories(dir_);
}

fs::path InSituAnalysis::frame_file(const fs::path& dir, std::int64_t step) {
  return analysis::frame_file_path(dir, step);
}

void InSituAnalysis::analyze(const ParticleState& s) {
  const std::size_t n = s.size();
  std::vector<double> x(n), y(n), vx(n), vy(n);
  for (std::size_t i = 0; i < n; ++i) {  // id order
    const auto k = static_cast<std::size_t>(s.id[i]);
    x[k] = s.x[i]; y[k] = s.y[i]; vx[k] = s.vx[i]; vy[k] = s.vy[i];
  }
  const analysis::FrameAnalysis analyse(analysis::frame_analysis_params(config_));
  const analysis::FrameResult r =
      analyse(x, y, vx, vy, s.box.length, config_.analysis.lattice, s.time);
  analysis::write_frame_file(frame_file(dir_, s.step), r, s.step);
}

void InSituAnalysis::forget_after(std::int64_t step) {
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const std::string name = entry.path().filename().string();
    long long file_step = 0;
    if (std::sscanf(name.c_str(), "frame_%lld.h5", &file_step) == 1 && file_step > step) {
      fs::remove(entry.path());
    }
  }
}

// A finished run stays finished: a reduction that cannot be done is a warning, and
// `granmd analyze` can redo it.
void InSituAnalysis::finish() {
  try {
    analysis::reduce_run_directory(dir_.parent_path());
  } catch (const InputError& e) {
    std::fprintf(stderr, "granmd: warning: the run finished but its analysis failed: %s\n"
                 "  (rerun it with: granmd analyze %s)\n", e.what(), dir_.parent_path().c_str());
  }
}

}  // namespace granmd
