// A seed fixes a run bit for bit, whatever the thread count; a restart from the full state
// (positions, velocities, forces, W, memory order) continues the run bit for bit.
#include <gtest/gtest.h>

#include <omp.h>

#include "engine_fixtures.hpp"

namespace granmd {
namespace {

using testing::gas;
using testing::setup_with;

void expect_identical(const ParticleState& a, const ParticleState& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.dissipated, b.dissipated);
}

ParticleState run_with_threads(int threads, std::int64_t steps) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  Simulation sim(gas(12000, 0.3, 31, 1.5), setup_with(0.1, 5e-4, "cap", 300));
  for (std::int64_t k = 0; k < steps; ++k) sim.step();
  omp_set_num_threads(before);
  return sim.state();
}

TEST(Reproducibility, OneAndTwoThreadsGiveIdenticalBits) {
  const ParticleState one = run_with_threads(1, 1000);
  const ParticleState two = run_with_threads(2, 1000);
  ASSERT_GT(one.dissipated, 0.0);
  expect_identical(one, two);
}

TEST(Reproducibility, RestartContinuesBitForBit) {
  const SimulationSetup setup = setup_with(0.1, 5e-4, "cap", 300);
  Simulation straight(gas(5000, 0.3, 32, 1.5), setup);
  for (int k = 0; k < 2000; ++k) straight.step();

  Simulation first(gas(5000, 0.3, 32, 1.5), setup);
  for (int k = 0; k < 1000; ++k) first.step();
  Simulation resumed(first.state(), setup, /*forces_valid=*/true, first.pair_totals());
  for (int k = 0; k < 1000; ++k) resumed.step();
  expect_identical(straight.state(), resumed.state());
}

}  // namespace
}  // namespace granmd
