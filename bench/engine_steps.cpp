// Engine throughput without I/O: particle-steps per second of the time step alone.
//   engine_steps N SIGMA MU WARMUP_STEPS TIMED_STEPS [SPEED] [INTERLEAVE] [CONTACT_SKIN]
// INTERLEAVE (default 1): 0 runs the separate drift and force passes (the reference).
// CONTACT_SKIN (default: SimulationSetup's): the inner list's skin (changes no bits, only speed).
// The whole-run benchmarks (bench/compare_lammps.sh, bench/scaling.sh) measure `granmd run`; this one
// isolates the loop for profiling (valgrind --tool=callgrind, perf).
#include <omp.h>

#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <string>

#include "granmd/init/initial_state.hpp"
#include "granmd/run/simulation.hpp"

int main(int argc, char** argv) {
  using namespace granmd;
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s N SIGMA MU WARMUP_STEPS TIMED_STEPS [SPEED] [INTERLEAVE] [CONTACT_SKIN]\n", argv[0]);
    return 2;
  }
  const long n = std::atol(argv[1]);
  const double sigma = std::atof(argv[2]), mu = std::atof(argv[3]);
  const long warmup = std::atol(argv[4]), timed = std::atol(argv[5]);
  const double speed = argc > 6 ? std::atof(argv[6]) : 1.0;
  SimulationSetup setup;
  setup.interleave = argc > 7 ? std::atoi(argv[7]) != 0 : true;
  if (argc > 8) setup.contact_skin = std::atof(argv[8]);
  setup.forces.mu = mu;
  setup.forces.dt = 5e-4;
  Simulation sim(random_initial_state(n, std::sqrt(n / sigma), 1.1, speed, 1), setup);
  sim.advance(warmup);
  sim.timers() = Timers{};
  const double t0 = omp_get_wtime();
  sim.advance(timed);
  const double wall = omp_get_wtime() - t0;
  Timers& t = sim.timers();
  std::printf("N %ld sigma %g mu %g threads %d steps %ld wall %.3f s  %.4g particle-steps/s  "
              "forces %.1f%% neighbor %.1f%% integration %.1f%%  builds %lld\n",
              n, sigma, mu, omp_get_max_threads(), timed, wall, n * double(timed) / wall,
              100 * t.get(Activity::forces) / wall, 100 * t.get(Activity::neighbor) / wall,
              100 * t.get(Activity::integration) / wall,
              static_cast<long long>(sim.neighbor_list().builds));
  std::size_t inner = 0;
  for (const auto& b : sim.contact_list().i) inner += b.size();
  std::printf("  per particle: %.3f outer-list entries, %.3f inner-list entries, %.3f contacts; "
              "contact-list builds %lld, interleaved steps %lld of %ld\n",
              double(sim.neighbor_list().neighbors.size()) / n, double(inner) / n,
              double(sim.pair_totals().contacts) / n,
              static_cast<long long>(sim.contact_list().builds),
              static_cast<long long>(sim.interleaved_steps()), warmup + timed);
  return 0;
}
