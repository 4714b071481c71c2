#pragma once
// The end of a `granmd run` (run_driver.cpp): the timing breakdown printed like LAMMPS's, and
// timing.json with the same seconds and how the threads were used.
#include <filesystem>
#include <string>

#include "granmd/run/run_driver.hpp"
#include "granmd/run/timers.hpp"

namespace granmd {

// How the run's steps were spread over threads.
struct ThreadUse {
  int max_threads = 1;    // run.threads (or all cores), what the governor may use
  int threads_used = 1;   // the most threads a step ran on (1 below kParallelMin particles)
  bool governed = false;  // run.adapt_threads and more than one thread to choose from
  long long switches = 0;
  double steps_on_one_fraction = 0.0;  // of the loop's steps, run on 1 thread
  std::string note;                    // appended to the performance line ("" if none)
};

// Adds the wall time no activity accounted for to Activity::other, prints the table and writes
// `dir`/timing.json.
void report_timing(const RunSummary& summary, Timers& timers, std::size_t particles,
                   const ThreadUse& threads, const std::filesystem::path& dir);

}  // namespace granmd
