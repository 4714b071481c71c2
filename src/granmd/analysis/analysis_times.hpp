#pragma once
// The analysis times of a configuration, as steps: the one rule the in-situ observer (which
// analyses a frame at each) and the reductions (which tell the kinds of time apart) share.
//
//   log grid:      t_k = analysis.first_time * 10^(k / analysis.times_per_decade), k = 0, 1, ...
//                  while t_k <= run.duration (1 + 1e-12)
//   distributions: analysis.distribution_times up to run.duration
//   all:           t = 0, the log grid, the distribution times and t = run.duration
// A time t becomes the step llround(t / dt), so a time given in the configuration lands exactly
// on the step a trigger fires at.
#include <cstdint>
#include <set>
#include <vector>

#include "granmd/config/config.hpp"

namespace granmd::analysis {

std::set<std::int64_t> log_grid_steps(const Config& config);
std::set<std::int64_t> distribution_steps(const Config& config);
// Sorted and unique, within [0, duration].
std::vector<std::int64_t> analysis_steps(const Config& config);

}  // namespace granmd::analysis
