#pragma once
// In-situ analysis: at the analysis times (analysis/analysis_times.hpp: log-spaced from
// analysis.first_time to run.duration, t = 0, analysis.distribution_times and the end) the frame
// is analysed in memory
// (analysis/frame_analysis.hpp) and its tables written to <run>/analysis/frame_<step>.h5, so a
// 250 000-disk run need not store hundreds of trajectory frames. Particles are passed in id
// order, as in H5MD frames, so `granmd analyze` on a stored frame gives the same numbers.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "granmd/config/config.hpp"
#include "granmd/core/particle_state.hpp"
#include "granmd/observe/trigger.hpp"

namespace granmd {

class InSituAnalysis {
 public:
  InSituAnalysis(const Config& config, std::filesystem::path dir);
  bool due(std::int64_t step) const { return trigger_(step); }
  std::int64_t next_after(std::int64_t step) const { return trigger_.next_after(step); }
  void analyze(const ParticleState& state);
  // A restart redoes the frames after its checkpoint: drop the files of later steps.
  void forget_after(std::int64_t step);
  // The end of the run: reduce the frame files and the thermo log into the run's analysis.
  void finish();

  static std::filesystem::path frame_file(const std::filesystem::path& dir, std::int64_t step);

 private:
  Config config_;
  std::filesystem::path dir_;
  Trigger trigger_;
};

}  // namespace granmd
