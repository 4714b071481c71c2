#pragma once
// progress.json: where a run stands, for a person or a tool that is not watching its terminal
// (`granmd reproduce --status`, a workflow manager on a cluster's login node). Rewritten
// atomically at most every `interval` seconds of wall time while the run goes, and once when it
// ends, however it ends short of a kill (finished, or stopped by a signal with a checkpoint).
//
//   state                      "running", "finished" or "stopped"
//   step, last_step            the step reached and the run's last step (step 0 is t = 0)
//   time, t_end                step x dt and last_step x dt (simulation time units)
//   particles                  N
//   particle_steps_per_second  N x steps / wall seconds over the last ~5 min of this process
//   eta_seconds                (last_step - step) / that step rate; null before a rate exists
//   wall_seconds               since this process started stepping
//   host, pid                  who is running it (a stale "running" from a killed process is
//                              told apart by its age: updated_unix + 3 x interval_seconds)
//   updated_unix, interval_seconds
// A kill -9 leaves the last state written ("running", with an old updated_unix).
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <string>
#include <utility>

namespace granmd {

class ProgressFile {
 public:
  ProgressFile(std::filesystem::path path, std::int64_t last_step, std::size_t particles, double dt,
               double interval_seconds = 30.0);
  // Cheap to call often: reads the clock; writes when `interval` has passed since the last write
  // (and on the first call).
  void update(std::int64_t step);
  // The last write: "finished" or "stopped".
  void finish(std::int64_t step, const char* state);

 private:
  void write(std::int64_t step, const char* state, double wall);

  std::filesystem::path path_;
  std::int64_t last_;
  std::size_t particles_;
  double dt_;
  double interval_;
  bool written_ = false;
  std::chrono::steady_clock::time_point start_, last_write_;
  std::deque<std::pair<double, std::int64_t>> window_;  // (wall seconds, step)
};

}  // namespace granmd
