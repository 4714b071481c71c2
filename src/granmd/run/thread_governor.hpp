#pragma once
// How many threads the next chunk of steps runs on.
//
// On a machine shared with other processes, OpenMP threads that meet at barriers wait for a
// partner that the scheduler has taken off its core: a 2-thread run has been measured 20x slower
// than on an idle machine while one thread only lost its share of the CPU (docs/benchmarks.md,
// "Contention"). A granmd run gives the same bits for any thread count, so the thread count can
// follow the load without changing a result. The governor times the chunks of steps (advance()
// between observers) and now and then runs a short probe chunk on the other count:
//   - on `max` threads it probes 1 thread when a chunk is much slower than the one before (the
//     load changed) and otherwise at growing intervals (the idle machine pays almost nothing);
//   - if the probe is faster by a margin it switches, else it keeps its count and waits longer
//     before the next probe (exponential back-off, so a losing probe under load costs little).
// Rates are particle-steps per second of advance() alone, so observers do not bias them.
#include <cstdint>

namespace granmd {

class ThreadGovernor {
 public:
  // max_threads <= 1: always 1, never probes.
  explicit ThreadGovernor(int max_threads);

  int threads() const { return probing_ ? other() : choice_; }
  bool probing() const { return probing_; }
  // The next chunk should be short (kProbeSteps): the first one, which is compared at once with
  // a probe so that a run started on a loaded machine finds out within ~100 steps, and probes.
  bool short_chunk() const { return probing_ || first_; }
  // The steps of a probe chunk: short, because under load a probe on `max` threads is slow.
  static constexpr std::int64_t kProbeSteps = 50;

  // The chunk that just ran on threads(): `seconds` of advance() for `particle_steps`.
  void record(double seconds, double particle_steps);

  int switches() const { return switches_; }
  int probes() const { return probes_; }
  double steps_on_one_fraction() const;  // of the particle-steps recorded, on 1 thread

 private:
  int other() const { return choice_ == max_ ? 1 : max_; }
  void finish_probe(double rate);

  int max_;
  int choice_;
  bool probing_ = false;
  bool first_ = true;
  double last_rate_ = 0.0;     // of the last chunk on choice_
  std::int64_t chunks_ = 0;    // on choice_ since the last probe
  std::int64_t interval_ = 0;  // chunks between periodic probes
  int switches_ = 0, probes_ = 0;
  double work_total_ = 0.0, work_on_one_ = 0.0;
};

}  // namespace granmd
