#include "granmd/analysis/analysis_times.hpp"

#include <cmath>

namespace granmd::analysis {

namespace {
std::int64_t step_of(double t, const Config& c) { return std::llround(t / c.integrator.dt); }
}  // namespace

std::set<std::int64_t> log_grid_steps(const Config& c) {
  std::set<std::int64_t> steps;
  const int per_decade = c.analysis.times_per_decade;
  for (int k = 0;; ++k) {
    const double t = c.analysis.first_time * std::pow(10.0, static_cast<double>(k) / per_decade);
    if (t > c.run.duration * (1.0 + 1e-12)) break;
    steps.insert(step_of(t, c));
  }
  return steps;
}

std::set<std::int64_t> distribution_steps(const Config& c) {
  std::set<std::int64_t> steps;
  for (double t : c.analysis.distribution_times)
    if (t <= c.run.duration) steps.insert(step_of(t, c));
  return steps;
}

std::vector<std::int64_t> analysis_steps(const Config& c) {
  std::set<std::int64_t> all = log_grid_steps(c);
  all.merge(distribution_steps(c));
  all.insert(step_of(0.0, c));
  all.insert(step_of(c.run.duration, c));
  return {all.begin(), all.end()};
}

}  // namespace granmd::analysis
