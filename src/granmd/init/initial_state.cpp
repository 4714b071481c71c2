#include "granmd/init/initial_state.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "granmd/core/error.hpp"
#include <algorithm>

namespace granmd {

void place_randomly(ParticleState& s, double min_distance, Rng& rng) {
  const Box box = s.box;
  const std::size_t n = s.size();
  // A grid of cells at least min_distance wide; each holds the disks placed in it so far.
  const int side = std::max(1, static_cast<int>(std::floor(box.length / min_distance)));
  const double cell = box.length / side;
  std::vector<std::vector<std::int32_t>> grid(static_cast<std::size_t>(side) * side);
  const double min2 = min_distance * min_distance;
  // Far beyond what random addition needs below the validated density limit.
  const std::int64_t max_attempts = 100000;

  for (std::size_t i = 0; i < n; ++i) {
    bool placed = false;
    for (std::int64_t attempt = 0; attempt < max_attempts && !placed; ++attempt) {
      const double x = box.length * rng.uniform();
      const double y = box.length * rng.uniform();
      const int cx = std::min(static_cast<int>(x / cell), side - 1);
      const int cy = std::min(static_cast<int>(y / cell), side - 1);
      bool clash = false;
      for (int dy = -1; dy <= 1 && !clash; ++dy) {
        for (int dx = -1; dx <= 1 && !clash; ++dx) {
          const int c = ((cy + dy + side) % side) * side + (cx + dx + side) % side;
          for (const std::int32_t j : grid[c]) {
            const double ddx = box.minimum_image(x - s.x[j]);
            const double ddy = box.minimum_image(y - s.y[j]);
            if (ddx * ddx + ddy * ddy < min2) { clash = true; break; }
          }
        }
      }
      if (clash) continue;
      s.x[i] = x;
      s.y[i] = y;
      grid[cy * side + cx].push_back(static_cast<std::int32_t>(i));
      placed = true;
    }
    if (!placed) {
      throw InputError(fmt::format(
          "system.number_density: could not place disk {} of {} at distance >= {} from all "
          "others after {} random attempts; the density is too high for random placement",
          i, n, min_distance, max_attempts));
    }
  }
}

void assign_equal_speeds(ParticleState& s, double speed, Rng& rng) {
  const std::size_t n = s.size();
  std::size_t i = 0;
  if (n % 2 == 1) {
    // Three velocities at 120 degrees: x components s - s/2 - s/2 = 0 exactly, y components
    // +-s sqrt(3)/2 cancel exactly.
    const double h = 0.5 * speed * std::numbers::sqrt3;
    s.vx[0] = speed;       s.vy[0] = 0.0;
    s.vx[1] = -0.5 * speed; s.vy[1] = h;
    s.vx[2] = -0.5 * speed; s.vy[2] = -h;
    i = 3;
  }
  for (; i + 1 < n; i += 2) {
    const double angle = 2.0 * std::numbers::pi * rng.uniform();
    s.vx[i] = speed * std::cos(angle);
    s.vy[i] = speed * std::sin(angle);
    s.vx[i + 1] = -s.vx[i];
    s.vy[i + 1] = -s.vy[i];
  }
}

ParticleState random_initial_state(std::int64_t n, double box_length, double min_distance,
                                   double speed, std::uint64_t seed) {
  ParticleState s;
  s.box = Box(box_length);
  s.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) s.id[i] = i;
  Rng rng(seed);
  place_randomly(s, min_distance, rng);
  assign_equal_speeds(s, speed, rng);
  std::fill(s.fx.begin(), s.fx.end(), 0.0);
  std::fill(s.fy.begin(), s.fy.end(), 0.0);
  return s;
}

}  // namespace granmd
