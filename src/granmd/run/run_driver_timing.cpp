#include "granmd/run/run_driver_timing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "granmd/analysis/analysis_file.hpp"
#include "granmd/io/run_layout.hpp"

namespace granmd {

void report_timing(const RunSummary& summary, Timers& t, std::size_t particles,
                   const ThreadUse& threads, const std::filesystem::path& dir) {
  const double accounted = t.total();
  t.add(Activity::other, std::max(0.0, summary.wall_seconds - accounted));
  std::string table = fmt::format("\nTiming breakdown ({} steps, {} particles, {} threads):\n",
                                  summary.steps, particles, threads.max_threads);
  table += fmt::format("  {:<12} {:>10} {:>7}\n", "section", "seconds", "%");
  analysis::Json j = analysis::Json::object();
  for (int a = 0; a < static_cast<int>(Activity::count); ++a) {
    const auto act = static_cast<Activity>(a);
    const double sec = t.get(act);
    table += fmt::format("  {:<12} {:>10.3f} {:>6.1f}%\n", Timers::name(act), sec,
                         summary.wall_seconds > 0 ? 100.0 * sec / summary.wall_seconds : 0.0);
    j[std::string(Timers::name(act)) + "_seconds"] = sec;
  }
  const double steps_per_s =
      summary.wall_seconds > 0 ? static_cast<double>(summary.steps) / summary.wall_seconds : 0.0;
  table += fmt::format("  {:<12} {:>10.3f}\n", "total", summary.wall_seconds);
  table += fmt::format("Performance: {:.4g} particle-steps/s, {:.4g} steps/s{}\n",
                       summary.particle_steps_per_second, steps_per_s, threads.note);
  j["wall_seconds"] = summary.wall_seconds;
  j["steps"] = static_cast<long long>(summary.steps);
  j["particles"] = static_cast<unsigned long>(particles);
  j["threads"] = threads.max_threads;
  j["threads_used"] = threads.threads_used;
  // The OpenMP wait policy in force ("passive" unless the user set another: apps/granmd.cpp).
  const char* wait_policy = std::getenv("OMP_WAIT_POLICY");
  j["omp_wait_policy"] = wait_policy ? wait_policy : "";
  j["threads_governed"] = threads.governed;
  j["thread_switches"] = threads.switches;
  j["steps_on_one_thread_fraction"] = threads.steps_on_one_fraction;
  j["particle_steps_per_second"] = summary.particle_steps_per_second;
  fmt::print("{}", table);
  analysis::write_json(dir / run_layout::kTiming, j);
}

}  // namespace granmd
