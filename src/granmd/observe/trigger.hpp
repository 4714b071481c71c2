#pragma once
// When an observer acts: at every multiple of a stride, or at a given set of steps.
// Steps are absolute (t = step * dt, t = 0 at the end of the elastic stage), so a restarted run
// fires at the same steps as an uninterrupted one.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace granmd {

class Trigger {
 public:
  static Trigger every(std::int64_t stride) {
    Trigger t;
    t.stride_ = stride;
    return t;
  }
  static Trigger at_steps(std::vector<std::int64_t> steps) {
    std::sort(steps.begin(), steps.end());
    steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
    Trigger t;
    t.steps_ = std::move(steps);
    return t;
  }
  // Times -> nearest steps.
  static Trigger at_times(const std::vector<double>& times, double dt) {
    std::vector<std::int64_t> steps;
    steps.reserve(times.size());
    for (double time : times) steps.push_back(std::llround(time / dt));
    return at_steps(std::move(steps));
  }

  bool operator()(std::int64_t step) const {
    if (stride_ > 0) return step % stride_ == 0;
    return std::binary_search(steps_.begin(), steps_.end(), step);
  }
  // The first step after `step` at which the trigger fires (INT64_MAX if none).
  std::int64_t next_after(std::int64_t step) const {
    if (stride_ > 0) {
      const std::int64_t q = step / stride_ - (step % stride_ < 0 ? 1 : 0);  // floor division
      return (q + 1) * stride_;
    }
    const auto it = std::upper_bound(steps_.begin(), steps_.end(), step);
    return it == steps_.end() ? std::numeric_limits<std::int64_t>::max() : *it;
  }
  const std::vector<std::int64_t>& steps() const { return steps_; }

 private:
  std::int64_t stride_ = 0;
  std::vector<std::int64_t> steps_;
};

}  // namespace granmd
