#include "granmd/observe/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace granmd {

ProgressLine::ProgressLine(std::string mode, std::int64_t first_step, std::int64_t last_step,
                           std::size_t particles, double dt)
    : first_(first_step), last_(last_step), particles_(particles), dt_(dt) {
  terminal_ = isatty(fileno(stderr)) != 0;
  enabled_ = mode == "always" || (mode == "auto" && terminal_);
  start_ = last_print_ = std::chrono::steady_clock::now();
  window_.emplace_back(0.0, first_step);
}

std::string ProgressLine::format_duration(double s) {
  if (!(s >= 0.0) || s > 1e8) return "--";
  const long long total = std::llround(s);  // s in [0, 1e8] seconds
  if (total >= 3600) return fmt::format("{}h{:02d}m", total / 3600, (total % 3600) / 60);
  if (total >= 60) return fmt::format("{}m{:02d}s", total / 60, total % 60);
  return fmt::format("{}s", total);
}

void ProgressLine::update(std::int64_t step) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_print_ < std::chrono::milliseconds(500)) return;
  last_print_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  window_.emplace_back(wall, step);
  while (window_.size() > 2 && wall - window_.front().first > 30.0) window_.pop_front();
  const auto& [w0, s0] = window_.front();
  const double steps_per_s = wall > w0 ? static_cast<double>(step - s0) / (wall - w0) : 0.0;
  const double frac = static_cast<double>(step - first_) /
                      static_cast<double>(std::max<std::int64_t>(1, last_ - first_));
  const double eta = steps_per_s > 0 ? static_cast<double>(last_ - step) / steps_per_s : -1.0;
  const std::string line = fmt::format(
      "[{:5.1f}%] t = {:.2f} / {:.2f}  {:.3g} particle-steps/s  elapsed {}  ETA {}", 100.0 * frac,
      static_cast<double>(step) * dt_, static_cast<double>(last_) * dt_,
      steps_per_s * static_cast<double>(particles_), format_duration(wall), format_duration(eta));
  if (terminal_) {
    std::fprintf(stderr, "\r%-100s", line.c_str());
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (enabled_ && terminal_) std::fprintf(stderr, "\n");
}

}  // namespace granmd
