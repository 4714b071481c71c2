// Image counts: the engine counts box crossings only at outer-list rebuilds and at the end of
// advance(); the reference unwraps the same trajectory independently, step by step, from the
// minimum-image displacement of every step (a step moves a disk far less than L/2). Both see the
// same positions bit for bit (same seed, same steps), so the counts must agree exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine_fixtures.hpp"

namespace granmd::testing {
namespace {

// A dilute elastic gas in a small box, fast enough that every disk crosses it several times:
// N = 100 at density 0.2 (L = 22.4), speed 2, t = 80 (160 length units: ~7 boxes).
constexpr std::int64_t kN = 100;
constexpr double kSigma = 0.2, kSpeed = 2.0, kDt = 5e-4;
constexpr std::int64_t kSteps = 160000;

Simulation make_gas(bool interleave) {
  SimulationSetup setup = setup_with(/*mu=*/0.0, kDt, "cap", /*sort_every=*/700);
  setup.interleave = interleave;
  return Simulation(gas(kN, kSigma, 7, kSpeed), setup);
}

struct Unwrapped {
  std::vector<double> x, y;  // id order
};

// The engine's unwrapped positions x + image L, in id order.
Unwrapped from_images(const ParticleState& s) {
  Unwrapped u{std::vector<double>(s.size()), std::vector<double>(s.size())};
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto k = static_cast<std::size_t>(s.id[i]);
    u.x[k] = s.x[i] + s.image_x[i] * s.box.length;
    u.y[k] = s.y[i] + s.image_y[i] * s.box.length;
  }
  return u;
}

TEST(ImageCounts, AgreeWithAStepByStepUnwrapping) {
  // Reference: one step per advance(), unwrapped here from each step's minimum-image move.
  Simulation ref = make_gas(true);
  const double L = ref.state().box.length;
  Unwrapped reference = from_images(ref.state());  // the initial positions (images 0)
  std::vector<double> last_x = reference.x, last_y = reference.y;
  for (std::int64_t s = 0; s < kSteps; ++s) {
    ref.step();
    const ParticleState& st = ref.state();
    for (std::size_t i = 0; i < st.size(); ++i) {
      const auto k = static_cast<std::size_t>(st.id[i]);
      reference.x[k] += st.box.minimum_image(st.x[i] - last_x[k]);
      reference.y[k] += st.box.minimum_image(st.y[i] - last_y[k]);
      last_x[k] = st.x[i];
      last_y[k] = st.y[i];
    }
  }

  // The engine in long, uneven advance() calls (rebuilds and sorts inside), interleaved steps
  // and the separate passes.
  for (bool interleave : {true, false}) {
    SCOPED_TRACE(interleave ? "interleaved" : "separate passes");
    Simulation sim = make_gas(interleave);
    for (std::int64_t done = 0, chunk = 17000; done < kSteps; done += chunk) {
      chunk = std::min(chunk + 3001, kSteps - done);
      sim.advance(chunk);
    }
    ASSERT_EQ(sim.state().step, ref.state().step);
    ASSERT_EQ(sim.state().x, ref.state().x);  // the same trajectory, bit for bit
    const Unwrapped u = from_images(sim.state());
    int crossed = 0, both_ways = 0, most = 0;
    for (std::size_t k = 0; k < u.x.size(); ++k) {
      // The sums of per-step moves carry rounding of ~1e-12; a wrong count is off by L.
      EXPECT_NEAR(u.x[k], reference.x[k], 1e-6 * L) << "id " << k;
      EXPECT_NEAR(u.y[k], reference.y[k], 1e-6 * L) << "id " << k;
    }
    for (std::size_t i = 0; i < sim.state().size(); ++i) {
      const int ix = sim.state().image_x[i], iy = sim.state().image_y[i];
      crossed += ix != 0 || iy != 0;
      both_ways += ix < 0 || iy < 0;
      most = std::max({most, std::abs(ix), std::abs(iy)});
    }
    // The test has teeth: most disks crossed, in both directions, some several times.
    EXPECT_GT(crossed, kN / 2);
    EXPECT_GT(both_ways, 0);
    EXPECT_GE(most, 3);
  }
}

TEST(ImageCounts, AStateWithoutCountsStartsAtZeroAndMismatchedCountsAreRefused) {
  ParticleState s = gas(kN, kSigma, 3, kSpeed);
  s.image_x.clear();
  s.image_y.clear();
  const Simulation fresh(s, setup_with(0.0, kDt));
  EXPECT_EQ(fresh.state().image_x, std::vector<std::int32_t>(kN, 0));
  EXPECT_EQ(fresh.state().image_y, std::vector<std::int32_t>(kN, 0));
  s.image_x.assign(kN - 1, 0);
  s.image_y.assign(kN, 0);
  EXPECT_THROW(Simulation(s, setup_with(0.0, kDt)), std::invalid_argument);
}

}  // namespace
}  // namespace granmd::testing
