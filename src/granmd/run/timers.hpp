#pragma once
// Wall-clock time per activity, reported at the end of a run like LAMMPS's breakdown.
#include <array>
#include <string>

#include <omp.h>

namespace granmd {

enum class Activity { forces, neighbor, integration, analysis, output, other, count };

class Timers {
 public:
  void add(Activity a, double seconds) { seconds_[static_cast<int>(a)] += seconds; }
  double get(Activity a) const { return seconds_[static_cast<int>(a)]; }
  double total() const {
    double t = 0.0;
    for (double s : seconds_) t += s;
    return t;
  }
  static const char* name(Activity a) {
    static const char* names[] = {"forces",   "neighbor", "integration",
                                  "analysis", "output",   "other"};
    return names[static_cast<int>(a)];
  }

 private:
  std::array<double, static_cast<int>(Activity::count)> seconds_{};
};

// Adds the lifetime of the scope to one activity.
class ScopedTimer {
 public:
  ScopedTimer(Timers& t, Activity a) : timers_(t), activity_(a), start_(omp_get_wtime()) {}
  ~ScopedTimer() { timers_.add(activity_, omp_get_wtime() - start_); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  Timers& timers_;
  Activity activity_;
  double start_;
};

}  // namespace granmd
