#pragma once
// The tiny run the CLI tests share (about a second at one thread): 3000 disks, mu = 0.3, a short
// elastic stage, 12 time units of cooling; trajectory frames at t = 0, 1, 10 and the end 12, all
// of them in-situ analysis times too (t = 0, the log-spaced 10^(k/5), the distribution time 10
// and the end).
namespace granmd::testing {

inline constexpr const char* kTinyRunConfig = R"([system]
n_particles = 3000
[friction]
mu = 0.3
[initial]
relax_time = 2.0
seed = 7
[run]
duration = 12.0
[output]
thermo_every = 0.25
trajectory_times = [0.0, 1.0, 10.0, 12.0]
checkpoint_every = 0.0
progress = "never"
[analysis]
times_per_decade = 5
distribution_times = [10.0]
)";

}  // namespace granmd::testing
