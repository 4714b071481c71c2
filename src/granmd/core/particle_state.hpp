#pragma once
// The mutable state of the gas: structure of arrays, float64, unit mass.
// Particles may be reordered in memory (spatial sorting); `id` keeps their identity, and every
// output is written in id order.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granmd/core/box.hpp"
#include "granmd/core/vec.hpp"

namespace granmd {

// One particle's force, for the ~5 % of disks that feel one (the others have F = 0 exactly):
// the interleaved step keeps the forces of each block in such a list and kicks from it,
// writing the dense arrays of the state only when something reads them (run/simulation.cpp).
template <int D>
struct SparseForce {
  std::int32_t i;
  Vec<D> f;
};

struct ParticleState {
  // 2 or 3. In 2D the box is the square [0, L)^2 and z, vz, fz, image_z are empty; in 3D the
  // cube [0, L)^3 and they hold the third components. The engine's kernels are compiled for each
  // dimension (templates on D); the state says which one runs.
  int dimension = 2;
  Box box;
  std::int64_t step = 0;    // steps since t = 0 (the end of the elastic stage); negative during it
  double time = 0.0;        // t, in tau = R1 sqrt(m/eps) (docs/analysis.md, "Units")
  double dissipated = 0.0;  // W: cumulative energy removed by friction, total (not per particle)

  std::vector<double> x, y, z;     // positions, wrapped into [0, L)
  std::vector<double> vx, vy, vz;  // velocities
  std::vector<double> fx, fy, fz;  // forces at the current positions (acceleration, m = 1)
  std::vector<std::int64_t> id;    // identity 0..N-1
  // Periodic images: how many times each particle has crossed the box, counted from the initial
  // state (or as the input file gave them). The unwrapped position, for displacements and the
  // MSD, is (x + image_x L, y + image_y L). Empty means all zero (states built by hand); the
  // Simulation keeps them current (run/simulation.cpp, count_crossings).
  std::vector<std::int32_t> image_x, image_y, image_z;

  std::size_t size() const { return x.size(); }
  bool has_images() const {
    return image_x.size() == x.size() && image_y.size() == x.size() &&
           (dimension == 2 || image_z.size() == x.size());
  }

  void resize(std::size_t n) {
    x.resize(n);
    y.resize(n);
    vx.resize(n);
    vy.resize(n);
    fx.resize(n);
    fy.resize(n);
    id.resize(n);
    image_x.resize(n);
    image_y.resize(n);
    const std::size_t nz = dimension == 3 ? n : 0;
    z.resize(nz);
    vz.resize(nz);
    fz.resize(nz);
    image_z.resize(nz);
  }
};

}  // namespace granmd
