#include "granmd/run/thread_governor.hpp"

#include <algorithm>

namespace granmd {
namespace {
// A probe must beat the current choice by this factor to switch: two nearly equal counts must
// not flip back and forth on noise.
constexpr double kSwitchMargin = 1.15;
// A chunk this much slower than the previous one on the same count means the load changed.
constexpr double kDropFactor = 0.6;
constexpr std::int64_t kFirstInterval = 16;
constexpr std::int64_t kMaxInterval = 1024;
}  // namespace

ThreadGovernor::ThreadGovernor(int max_threads)
    : max_(std::max(1, max_threads)), choice_(max_), first_(max_ > 1), interval_(kFirstInterval) {}

double ThreadGovernor::steps_on_one_fraction() const {
  return work_total_ > 0.0 ? work_on_one_ / work_total_ : (max_ == 1 ? 1.0 : 0.0);
}

void ThreadGovernor::record(double seconds, double particle_steps) {
  if (particle_steps <= 0.0) return;
  work_total_ += particle_steps;
  if (threads() == 1) work_on_one_ += particle_steps;
  if (max_ == 1 || seconds <= 0.0) return;
  const double rate = particle_steps / seconds;
  if (first_) {
    first_ = false;
    last_rate_ = rate;
    probing_ = true;
    ++probes_;
    return;
  }
  if (probing_) {
    finish_probe(rate);
    return;
  }
  // A sudden drop on all threads means the load arrived: probe one thread now. On one thread a
  // drop means more load, which makes all threads worse still: wait for the periodic probe.
  const bool dropped = choice_ == max_ && last_rate_ > 0.0 && rate < kDropFactor * last_rate_;
  last_rate_ = rate;
  ++chunks_;
  if (dropped || chunks_ >= interval_) {
    probing_ = true;
    ++probes_;
  }
}

void ThreadGovernor::finish_probe(double rate) {
  probing_ = false;
  chunks_ = 0;
  if (rate > kSwitchMargin * last_rate_) {
    choice_ = other();
    ++switches_;
    last_rate_ = rate;
    interval_ = kFirstInterval;
  } else {
    interval_ = std::min(kMaxInterval, 2 * interval_);
  }
}

}  // namespace granmd
