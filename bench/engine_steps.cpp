// Engine throughput without I/O: particle-steps per second of the time step alone.
//   engine_steps N SIGMA MU WARMUP_STEPS TIMED_STEPS [SPEED] [INTERLEAVE] [CONTACT_SKIN] [WINDOWS]
// From granmd's random state (speeds SPEED, default 1), WARMUP_STEPS untimed, then the window
// of TIMED_STEPS steps timed. A cooling gas changes from step to step, so runs at different N
// are compared over the same window of steps; to time a short window well, WINDOWS (default 1)
// runs it that many times from copies of the warmed-up simulation and reports the median.
// INTERLEAVE (default 1): 0 runs the separate drift and force passes (the reference).
// CONTACT_SKIN (default: SimulationSetup's): the inner list's skin (changes no bits, only speed).
// The whole-run benchmarks (bench/compare_lammps.sh, bench/scaling.sh) measure `granmd run`;
// this one isolates the loop for profiling (valgrind --tool=callgrind, perf).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "granmd/init/initial_state.hpp"
#include "granmd/run/simulation.hpp"

int main(int argc, char** argv) {
  using namespace granmd;
  if (argc < 6) {
    std::fprintf(stderr,
                 "usage: %s N SIGMA MU WARMUP_STEPS TIMED_STEPS [SPEED] [INTERLEAVE] "
                 "[CONTACT_SKIN] [WINDOWS]\n",
                 argv[0]);
    return 2;
  }
  const long n = std::atol(argv[1]);
  const double sigma = std::atof(argv[2]), mu = std::atof(argv[3]);
  const long warmup = std::atol(argv[4]), timed = std::atol(argv[5]);
  const double speed = argc > 6 ? std::atof(argv[6]) : 1.0;
  SimulationSetup setup;
  setup.interleave = argc > 7 ? std::atoi(argv[7]) != 0 : true;
  if (argc > 8 && std::atof(argv[8]) > 0.0) setup.contact_skin = std::atof(argv[8]);
  const long windows = argc > 9 ? std::max(1L, std::atol(argv[9])) : 1;
  if (n <= 0 || sigma <= 0.0 || warmup < 0 || timed <= 0) {
    std::fprintf(stderr, "engine_steps: N, SIGMA, TIMED_STEPS must be > 0, WARMUP_STEPS >= 0\n");
    return 2;
  }
  setup.forces.parameters.set("friction.mu", mu);
  setup.forces.dt = 5e-4;
  Simulation sim(random_initial_state(n, std::sqrt(n / sigma), 1.1, speed, 1), setup);
  sim.advance(warmup);
  sim.timers() = Timers{};

  // Every window but the last runs on a copy, so with WINDOWS = 1 nothing is copied and the
  // peak memory is the engine's own.
  std::vector<double> walls;
  Timers timers;
  for (long w = 0; w < windows; ++w) {
    auto time_window = [&](Simulation& s) {
      const double t0 = omp_get_wtime();
      s.advance(timed);
      walls.push_back(omp_get_wtime() - t0);
      if (w == 0) timers = s.timers();
    };
    if (w + 1 < windows) {
      Simulation copy = sim;
      time_window(copy);
    } else {
      time_window(sim);
    }
  }
  std::vector<double> sorted = walls;
  std::sort(sorted.begin(), sorted.end());
  const double wall = sorted[sorted.size() / 2];
  const double first_wall = walls.front();
  std::printf(
      "N %ld sigma %g mu %g threads %d steps %ld wall %.4f s  %.4g particle-steps/s  "
      "forces %.1f%% neighbor %.1f%% integration %.1f%%  builds %lld  windows %ld "
      "(wall min %.4f max %.4f s)\n",
      n, sigma, mu, omp_get_max_threads(), timed, wall, n * double(timed) / wall,
      100 * timers.get(Activity::forces) / first_wall,
      100 * timers.get(Activity::neighbor) / first_wall,
      100 * timers.get(Activity::integration) / first_wall,
      static_cast<long long>(sim.neighbor_list().builds), windows, sorted.front(), sorted.back());
  std::size_t inner = 0;
  for (const auto& b : sim.contact_list().i) inner += b.size();
  std::printf(
      "  per particle: %.3f outer-list entries, %.3f inner-list entries, %.3f contacts; "
      "contact-list builds %lld, interleaved steps %lld of %ld\n",
      double(sim.neighbor_list().neighbors.size()) / n, double(inner) / n,
      double(sim.pair_totals().contacts) / n, static_cast<long long>(sim.contact_list().builds),
      static_cast<long long>(sim.interleaved_steps()), warmup + timed);
  return 0;
}
