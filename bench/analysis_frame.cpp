// Cost of the in-situ analysis of one frame (FrameAnalysis: coarse graining, C and S of psi and
// u, lengths, velocity statistics, vortices, clusters), to compare with the simulation time
// between two analysis times.
//   analysis_frame [N] [SIGMA] [M] [REPEATS]      defaults: 250000 0.30 128 5
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "granmd/analysis/frame_analysis.hpp"
#include "granmd/init/initial_state.hpp"

int main(int argc, char** argv) {
  using namespace granmd;
  const long n = argc > 1 ? std::atol(argv[1]) : 250000;
  const double sigma = argc > 2 ? std::atof(argv[2]) : 0.30;
  const int m = argc > 3 ? std::atoi(argv[3]) : 128;
  const int repeats = argc > 4 ? std::atoi(argv[4]) : 5;
  const double L = std::sqrt(n / sigma);
  const ParticleState s = random_initial_state(n, L, 1.1, 1.0, 1);
  const analysis::FrameAnalysis analyse;
  std::vector<double> totals;
  for (int r = 0; r < repeats; ++r) {
    const analysis::FrameResult<2> f = analyse.compute<2>({s.x, s.y}, {s.vx, s.vy}, L, m, 0.0);
    const analysis::FrameTimings& t = f.timings;
    std::printf(
        "N %ld M %d: total %.4f s (coarse %.4f, C+S %.4f, velocity %.4f, vortices %.4f, "
        "clusters %.4f)\n",
        n, m, t.total, t.coarse_grain, t.correlation, t.velocity, t.vortices, t.clusters);
    totals.push_back(t.total);
  }
  std::sort(totals.begin(), totals.end());
  std::printf("median %.4f s per frame\n", totals[totals.size() / 2]);
  return 0;
}
