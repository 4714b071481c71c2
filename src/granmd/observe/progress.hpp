#pragma once
// A one-line progress report for long runs, on stderr: fraction done, simulated time,
// particle-steps per second and an ETA from the rate over a sliding window of the last ~30 s
// (the rate changes as the gas cools and clusters). Quiet when stderr is not a terminal unless
// forced ("always"); "never" silences it.
#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <utility>

namespace granmd {

class ProgressLine {
 public:
  ProgressLine(std::string mode, std::int64_t first_step, std::int64_t last_step,
               std::size_t particles, double dt);
  // Cheap to call often: reads the clock, prints at most twice a second.
  void update(std::int64_t step);
  void finish();
  static std::string format_duration(double seconds);

 private:
  bool enabled_ = false;
  bool terminal_ = false;
  std::int64_t first_, last_;
  std::size_t particles_;
  double dt_;
  std::chrono::steady_clock::time_point last_print_;
  std::deque<std::pair<double, std::int64_t>> window_;  // (wall seconds, step)
  std::chrono::steady_clock::time_point start_;
};

}  // namespace granmd
