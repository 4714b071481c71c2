// ThreadGovernor: the thread count of a run follows the load. Fed with synthetic chunk timings
// (a rate model of the machine), it must keep all threads on an idle machine at a negligible
// probing cost, move to one thread soon after the cores become contended, and come back when
// they are free again. The bits do not depend on the thread count (RunCli and InterleavedStep
// tests), so only the choice is tested here.
#include <gtest/gtest.h>

#include <functional>

#include "granmd/run/thread_governor.hpp"

namespace granmd {
namespace {

// Runs `chunks` chunks of 250 steps x 250000 particles (probe chunks are shorter) on a machine
// whose rate (particle-steps/s) for a thread count and chunk index is `rate`; returns the wall
// time and fills the thread count used per chunk.
double drive(ThreadGovernor& g, int chunks, const std::function<double(int, int)>& rate,
             std::vector<int>* used = nullptr) {
  double wall = 0.0;
  for (int c = 0; c < chunks; ++c) {
    const double steps = g.short_chunk() ? ThreadGovernor::kProbeSteps : 250.0;
    const double work = steps * 250000.0;
    const double seconds = work / rate(g.threads(), c);
    if (used) used->push_back(g.threads());
    g.record(seconds, work);
    wall += seconds;
  }
  return wall;
}

TEST(ThreadGovernor, IdleMachineKeepsAllThreadsAtNegligibleCost) {
  ThreadGovernor g(2);
  // Idle: 2 threads 1.7x one thread, with +-5 % chunk-to-chunk noise.
  auto idle = [](int threads, int c) {
    const double noise = 1.0 + 0.05 * ((c * 7919) % 11 - 5) / 5.0;
    return (threads == 2 ? 3.6e8 : 2.1e8) * noise;
  };
  std::vector<int> used;
  const double wall = drive(g, 5000, idle, &used);
  EXPECT_EQ(g.switches(), 0);
  EXPECT_EQ(g.threads(), 2);
  // Against always 2 threads the probes cost < 0.5 % (5000 chunks: a paper run has ~4400).
  double ideal = 0.0;
  for (int c = 0; c < 5000; ++c) ideal += 250.0 * 250000.0 / idle(2, c);
  EXPECT_LT(wall, 1.005 * ideal) << "probes: " << g.probes();
  EXPECT_LE(g.probes(), 13);
}

TEST(ThreadGovernor, ContentionMovesToOneThreadAndBackWhenTheLoadEnds) {
  ThreadGovernor g(2);
  // Loaded from the start for one thread-count decision: it runs on 1 thread from chunk 2 on.
  {
    ThreadGovernor early(2);
    std::vector<int> first;
    drive(
        early, 10, [](int threads, int) { return threads == 2 ? 1.8e7 : 1.2e8; }, &first);
    EXPECT_EQ(first[1], 1);
    EXPECT_EQ(first[9], 1);
  }
  // Loaded and noisy (chunk rates jumping by 2x, as with busy competitors): on one thread the
  // noise must not set off probes of two threads, each of which costs a slow chunk.
  {
    ThreadGovernor noisy(2);
    drive(noisy, 1000, [](int threads, int c) {
      const double jump = (c * 2654435761u) % 3 == 0 ? 0.5 : 1.0;
      return (threads == 2 ? 4e7 : 1.2e8) * jump;
    });
    EXPECT_EQ(noisy.threads(), 1);
    EXPECT_LE(noisy.probes(), 10);
  }
  // Chunks 0-99 idle, 100-1099 another process on one core (2 threads 20x slower, 1 thread at
  // about half speed), then idle again.
  auto machine = [](int threads, int c) {
    const bool loaded = c >= 100 && c < 1100;
    if (!loaded) return threads == 2 ? 3.6e8 : 2.1e8;
    return threads == 2 ? 1.8e7 : 1.2e8;
  };
  std::vector<int> used;
  drive(g, 1600, machine, &used);
  // Within a few chunks of the load's start it runs on one thread ...
  int first_one = -1;
  for (int c = 100; c < 1100 && first_one < 0; ++c)
    if (used[c] == 1) first_one = c;
  ASSERT_GE(first_one, 0);
  EXPECT_LE(first_one, 103);
  // ... and most of the loaded chunks ran on one thread.
  int on_one = 0;
  for (int c = 100; c < 1100; ++c) on_one += used[c] == 1;
  EXPECT_GT(on_one, 950);
  // After the load ends it returns to 2 threads.
  EXPECT_EQ(used.back(), 2);
  EXPECT_GE(g.switches(), 2);
  // Overall faster than staying on 2 threads, and not slower than 1 thread throughout.
  double wall_gov = 0.0, wall_two = 0.0, wall_one = 0.0;
  {
    ThreadGovernor again(2);
    wall_gov = drive(again, 1600, machine);
  }
  for (int c = 0; c < 1600; ++c) {
    wall_two += 250.0 * 250000.0 / machine(2, c);
    wall_one += 250.0 * 250000.0 / machine(1, c);
  }
  EXPECT_LT(wall_gov, 0.2 * wall_two);
  EXPECT_LT(wall_gov, wall_one);
}

TEST(ThreadGovernor, OneThreadNeverProbes) {
  ThreadGovernor g(1);
  drive(g, 200, [](int, int) { return 1e8; });
  EXPECT_EQ(g.probes(), 0);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_DOUBLE_EQ(g.steps_on_one_fraction(), 1.0);
}

}  // namespace
}  // namespace granmd
