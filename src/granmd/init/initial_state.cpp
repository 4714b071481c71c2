#include "granmd/init/initial_state.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include <algorithm>
#include <vector>
#include "granmd/core/error.hpp"

namespace granmd {

PlacementGrid placement_grid(double box_length, double min_distance, std::size_t n, int dimension) {
  // Cells at least min_distance wide, so that every disk closer than min_distance to a trial
  // position lies in its own or one of the 8 adjacent cells; but no more than ~2 N cells, so
  // that the grid is O(N) however dilute the gas (side L / min_distance alone would give
  // 1e11 cells for 1000 disks at density 1e-5). ~0.5 disks per cell at the end.
  const double by_distance = std::floor(box_length / min_distance);
  const double by_count = dimension == 3 ? std::ceil(std::cbrt(2.0 * static_cast<double>(n)))
                                         : std::ceil(std::sqrt(2.0 * static_cast<double>(n)));
  PlacementGrid g;
  g.side = static_cast<std::int64_t>(std::max(1.0, std::min(by_distance, by_count)));
  g.cell = box_length / static_cast<double>(g.side);
  return g;
}

void place_randomly(ParticleState& s, double min_distance, Rng& rng) {
  const Box box = s.box;
  const std::size_t n = s.size();
  const bool three = s.dimension == 3;
  const PlacementGrid g = placement_grid(box.length, min_distance, n, s.dimension);
  const std::int64_t side = g.side;
  const std::int64_t planes = three ? side : 1;  // cells along z (1 in 2D)
  const std::int64_t reach_z = three ? 1 : 0;    // neighbouring planes searched
  const double cell = g.cell;
  // The disks placed so far, per cell, as linked lists: head[c] is the last disk placed in c,
  // next[i] the one placed in the same cell before i (-1 ends a list). 4 bytes per cell and
  // per disk. The order in which a cell's disks are tested does not matter: a trial position is
  // rejected if any of them is closer than min_distance, so the decisions, and with them the
  // random sequence and the positions, are those of any other exact neighbour search.
  std::vector<std::int32_t> head(static_cast<std::size_t>(side * side * planes), -1);
  std::vector<std::int32_t> next(n, -1);
  const double min2 = min_distance * min_distance;
  // Far beyond what random addition needs below the validated density limit.
  const std::int64_t max_attempts = 100000;

  for (std::size_t i = 0; i < n; ++i) {
    bool placed = false;
    for (std::int64_t attempt = 0; attempt < max_attempts && !placed; ++attempt) {
      const double x = box.length * rng.uniform();
      const double y = box.length * rng.uniform();
      const double z = three ? box.length * rng.uniform() : 0.0;  // 2D: no third draw
      const std::int64_t cx = std::min(static_cast<std::int64_t>(x / cell), side - 1);
      const std::int64_t cy = std::min(static_cast<std::int64_t>(y / cell), side - 1);
      const std::int64_t cz = three ? std::min(static_cast<std::int64_t>(z / cell), side - 1) : 0;
      bool clash = false;
      for (std::int64_t dz = -reach_z; dz <= reach_z && !clash; ++dz) {
        for (std::int64_t dy = -1; dy <= 1 && !clash; ++dy) {
          for (std::int64_t dx = -1; dx <= 1 && !clash; ++dx) {
            const std::int64_t plane = (cz + dz + planes) % planes;
            const std::int64_t c =
                (plane * side + (cy + dy + side) % side) * side + (cx + dx + side) % side;
            for (std::int32_t j = head[static_cast<std::size_t>(c)]; j >= 0; j = next[j]) {
              const double ddx = box.minimum_image(x - s.x[j]);
              const double ddy = box.minimum_image(y - s.y[j]);
              double d2 = ddx * ddx + ddy * ddy;
              if (three) {
                const double ddz = box.minimum_image(z - s.z[j]);
                d2 += ddz * ddz;
              }
              if (d2 < min2) {
                clash = true;
                break;
              }
            }
          }
        }
      }
      if (clash) continue;
      s.x[i] = x;
      s.y[i] = y;
      if (three) s.z[i] = z;
      std::int32_t& first = head[static_cast<std::size_t>((cz * side + cy) * side + cx)];
      next[i] = first;
      first = static_cast<std::int32_t>(i);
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
    s.vx[0] = speed;
    s.vy[0] = 0.0;
    s.vx[1] = -0.5 * speed;
    s.vy[1] = h;
    s.vx[2] = -0.5 * speed;
    s.vy[2] = -h;
    i = 3;
  }
  // (3D: the triple lies in the xy plane, vz = 0.)
  for (; i + 1 < n; i += 2) {
    if (s.dimension == 3) {
      // Uniform on the sphere: cos(theta) uniform in [-1, 1], the azimuth uniform.
      const double c = 2.0 * rng.uniform() - 1.0;
      const double angle = 2.0 * std::numbers::pi * rng.uniform();
      const double r = speed * std::sqrt(std::max(0.0, 1.0 - c * c));
      s.vx[i] = r * std::cos(angle);
      s.vy[i] = r * std::sin(angle);
      s.vz[i] = speed * c;
      s.vz[i + 1] = -s.vz[i];
    } else {
      const double angle = 2.0 * std::numbers::pi * rng.uniform();
      s.vx[i] = speed * std::cos(angle);
      s.vy[i] = speed * std::sin(angle);
    }
    s.vx[i + 1] = -s.vx[i];
    s.vy[i + 1] = -s.vy[i];
  }
}

ParticleState random_initial_state(std::int64_t n, double box_length, double min_distance,
                                   double speed, std::uint64_t seed, int dimension) {
  ParticleState s;
  s.dimension = dimension;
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
