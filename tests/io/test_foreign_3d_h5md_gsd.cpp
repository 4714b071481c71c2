// Three-dimensional frames from other writers than LAMMPS (foreign_frame.hpp's rule): H5MD files
// written with h5py (also in the layout of LAMMPS's dump h5md), GSD files written by python3-gsd
// and through the GSD file layer, and granmd's own 3D GSD read back. A genuine 3D system becomes
// a 3D state (every coordinate folded into [0, L), the folds added to the image counts), a flat
// one stored in 3D stays a 2D state, and a 3D system in a box that is not a periodic cube is
// refused naming the file. Every expectation is built from the values the fixture wrote.
// The LAMMPS data files and dumps are in test_foreign_3d.cpp.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "foreign_3d_support.hpp"
#include "granmd/io/gsd_file.hpp"
#include "granmd/io/gsd_trajectory.hpp"
#include "granmd/io/h5md_reader.hpp"
#include "granmd/io/trajectory_source.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

// ---- H5MD of other writers
// -----------------------------------------------------------------------

// 3D H5MD files written with h5py: two frames of four particles in the cube [0, 10)^3 (frame k =
// the values below + k/4 on every coordinate), some outside it, with image counts; variants with
// the layout of LAMMPS's dump h5md (a particles group of its own, a time-dependent box element,
// fixed-length strings), a box that is not a cube, a z that is not periodic, a flat system.
const char* const kH5mdFixture = R"(
import os, sys, h5py, numpy as np
pos = np.array([[0.5, 1.5, 2.5], [9.75, 0.25, 7.0], [-0.5, 10.5, 12.25], [3.0, 4.0, -3.5]])
vel = np.array([[0.1, -0.2, 0.3], [0.0, 1.0, -1.0], [-3.5, 2.25, 0.5], [1e-3, -1e-3, 2.0]])
image = np.array([[0, 0, 0], [1, -1, 2], [3, -4, -1], [0, 0, 5]], dtype=np.int32)
def make(path, variant):
    p, v = pos.copy(), vel.copy()
    if variant == 'flat':
        p[:, 2] = 2.5
        v[:, 2] = 0.0
    frames = np.stack([p + 0.25 * k for k in range(2)])
    vels = np.stack([v, 2 * v])
    edges = np.array([10.0, 10.0, 8.0 if variant == 'not_cube' else 10.0])
    boundary = ['periodic', 'periodic', 'none' if variant == 'z_open' else 'periodic']
    group = 'particles/gas' if variant == 'lammps' else 'particles/all'
    with h5py.File(path, 'w') as f:
        f.create_group('h5md').attrs['version'] = np.array([1, 1], dtype=np.int32)
        f['h5md'].create_group('creator').attrs['name'] = 'lammps' if variant == 'lammps' else 'h5py fixture'
        box = f.create_group(group + '/box')
        box.attrs['dimension'] = np.int32(3)
        if variant == 'lammps':
            box.attrs['boundary'] = np.array([b.encode() for b in boundary], dtype='S9')
        else:
            box.attrs['boundary'] = boundary
        for name, value in (('position', frames), ('velocity', vels), ('image', np.stack([image, image]))):
            e = f.create_group(group + '/' + name)
            e['value'] = value
            e['step'] = np.array([0, 100], dtype=np.int32)
            e['time'] = np.array([0.0, 0.5])
        if variant == 'lammps':
            e = box.create_group('edges')
            e['step'] = f[group + '/position/step']
            e['time'] = f[group + '/position/time']
            e['value'] = np.stack([edges, edges])
        else:
            box['edges'] = edges
for variant in sys.argv[2:]:
    make(os.path.join(sys.argv[1], variant + '.h5'), variant)
print('ok')
)";

// The fixture's values, as the test knows them.
constexpr double kPos[4][3] = {
    {0.5, 1.5, 2.5}, {9.75, 0.25, 7.0}, {-0.5, 10.5, 12.25}, {3.0, 4.0, -3.5}};
constexpr double kVel[4][3] = {
    {0.1, -0.2, 0.3}, {0.0, 1.0, -1.0}, {-3.5, 2.25, 0.5}, {1e-3, -1e-3, 2.0}};
constexpr std::int64_t kImage[4][3] = {{0, 0, 0}, {1, -1, 2}, {3, -4, -1}, {0, 0, 5}};

class Foreign3dH5md : public IoTest {
 protected:
  void fixtures(const std::vector<std::string>& variants) {
    std::vector<std::string> args{dir_.string()};
    args.insert(args.end(), variants.begin(), variants.end());
    EXPECT_PYTHON_OK(run_python(dir_, kH5mdFixture, args));
  }
};

TEST_F(Foreign3dH5md, A3dFileOfAnotherWriterIsReadAsA3dState) {
  fixtures({"cube", "lammps"});
  for (const char* variant : {"cube", "lammps"}) {
    SCOPED_TRACE(variant);
    const fs::path p = file(std::string(variant) + ".h5");
    ASSERT_EQ(h5md_frame_count(p), 2);
    for (int f = 0; f < 2; ++f) {
      SCOPED_TRACE(f);
      const ParticleState s = read_h5md_frame(p, f);
      expect_3d(s, 4, 10.0);
      EXPECT_EQ(s.step, 100 * f);
      EXPECT_EQ(s.time, 0.5 * f);
      for (std::size_t k = 0; k < 4; ++k) {
        SCOPED_TRACE(k);
        std::int64_t image[3] = {kImage[k][0], kImage[k][1], kImage[k][2]};
        const double* got[3] = {&s.x[k], &s.y[k], &s.z[k]};
        for (int d = 0; d < 3; ++d)
          EXPECT_EQ(*got[d], folded(kPos[k][d] + 0.25 * f, 10.0, image[d])) << d;
        EXPECT_EQ(s.image_x[k], image[0]);
        EXPECT_EQ(s.image_y[k], image[1]);
        EXPECT_EQ(s.image_z[k], image[2]);
        EXPECT_EQ(s.vx[k], (f + 1) * kVel[k][0]);
        EXPECT_EQ(s.vy[k], (f + 1) * kVel[k][1]);
        EXPECT_EQ(s.vz[k], (f + 1) * kVel[k][2]);
      }
    }
    // By hand, frame 1: particle 1's x = 10 is 0 of the next box; particle 2's z = 12.5 is 2.5
    // (image -1 + 1); particle 3's z = -3.25 is 6.75 (image 5 - 1).
    const ParticleState s = read_h5md_frame(p, 1);
    EXPECT_EQ(s.x[1], 0.0);
    EXPECT_EQ(s.image_x[1], 2);
    EXPECT_EQ(s.z, (std::vector<double>{2.75, 7.25, 2.5, 6.75}));
    EXPECT_EQ(s.image_z, (std::vector<std::int32_t>{0, 2, 0, 4}));
  }
}

TEST_F(Foreign3dH5md, A3dSystemNeedsAPeriodicCubeAndAFlatOneStays2d) {
  fixtures({"not_cube", "z_open", "flat"});
  const fs::path not_cube = file("not_cube.h5"), z_open = file("z_open.h5");
  expect_input_error(
      [&] { read_h5md_frame(not_cube); },
      {not_cube.string() + ": dataset 'particles/all/position/value', frame 1, particle",
       "a three-dimensional system",
       "the box (dataset 'particles/all/box/edges') is 10 x 10 x 8, not a cube",
       "a cube [L, L, L]"});
  expect_input_error(
      [&] { read_h5md_frame(z_open); },
      {z_open.string() + ": dataset 'particles/all/position/value'", "a three-dimensional system",
       "not periodic in z", "\"none\" in attribute 'boundary' of 'particles/all/box'"});
  const ParticleState s = read_h5md_frame(file("flat.h5"), 0);
  EXPECT_EQ(s.dimension, 2);
  EXPECT_TRUE(s.z.empty());
  EXPECT_TRUE(s.image_z.empty());
  for (std::size_t k = 0; k < 4; ++k) {
    std::int64_t ix = kImage[k][0], iy = kImage[k][1];
    EXPECT_EQ(s.x[k], folded(kPos[k][0], 10.0, ix));
    EXPECT_EQ(s.y[k], folded(kPos[k][1], 10.0, iy));
    EXPECT_EQ(s.image_x[k], ix);
    EXPECT_EQ(s.image_y[k], iy);
    EXPECT_EQ(s.vx[k], kVel[k][0]);
  }
}

// ---- GSD of other writers -----------------------------------------------------------------------

// HOOMD-blue's 3D form written by python3-gsd: dimensions 3, the cube [10, 10, 10], positions
// centred in [-5, 5) (one z beyond 5), velocities, image counts.
TEST_F(Foreign3dTest, AHoomd3dGsdFileIsReadAsA3dState) {
  const fs::path path = file("hoomd3d.gsd");
  const char* script = R"PY(
import sys, gsd.hoomd
with gsd.hoomd.open(sys.argv[1], 'wb') as t:
    s = gsd.hoomd.Snapshot()
    s.configuration.step = 42
    s.configuration.dimensions = 3
    s.configuration.box = [10, 10, 10, 0, 0, 0]
    s.particles.N = 3
    s.particles.position = [[-5, -5, -5], [0, 0.5, 4.75], [4.5, -0.5, 5.5]]
    s.particles.velocity = [[1, 2, 3], [3, 4, -5], [5, 6, 0.25]]
    s.particles.image = [[1, -1, 2], [0, 0, 0], [-3, 2, -1]]
    t.append(s)
)PY";
  const PythonResult py = run_python(dir_, script, {path.string()});
  ASSERT_EQ(py.status, 0) << py.output;
  const ParticleState s = read_gsd_frame(path);
  expect_3d(s, 3, 10.0);
  EXPECT_EQ(s.step, 42);
  // HOOMD's [-L/2, L/2) plus L/2; z = 5.5 is 10.5: 0.5 of the next box (image -1 + 1).
  EXPECT_EQ(s.x, (std::vector<double>{0, 5, 9.5}));
  EXPECT_EQ(s.y, (std::vector<double>{0, 5.5, 4.5}));
  EXPECT_EQ(s.z, (std::vector<double>{0, 9.75, 0.5}));
  EXPECT_EQ(s.vz, (std::vector<double>{3, -5, 0.25}));
  EXPECT_EQ(s.image_x, (std::vector<std::int32_t>{1, 0, -3}));
  EXPECT_EQ(s.image_y, (std::vector<std::int32_t>{-1, 0, 2}));
  EXPECT_EQ(s.image_z, (std::vector<std::int32_t>{2, 0, 0}));
}

// One HOOMD-schema 3D frame of three particles through the GSD file layer.
fs::path write_gsd3d(const fs::path& path, const std::vector<float>& box,
                     const std::vector<float>& z, const std::vector<float>& vz) {
  gsd::GsdFileWriter w(path, "another writer", {"hoomd", 1, 4});
  const std::uint32_t n = 3;
  const std::uint8_t dimensions = 3;
  w.write_chunk<float>("configuration/box", box, 6, 1);
  w.write_chunk<std::uint8_t>("configuration/dimensions", std::span(&dimensions, 1), 1, 1);
  w.write_chunk<std::uint32_t>("particles/N", std::span(&n, 1), 1, 1);
  const std::vector<float> p{-4.5f, 0.5f, z[0], 1.5f, -2.5f, z[1], 4.75f, 3.0f, z[2]};
  const std::vector<float> v{1, 2, vz[0], -1, 0.5f, vz[1], 0.25f, 0, vz[2]};
  w.write_chunk<float>("particles/position", p, 3, 3);
  w.write_chunk<float>("particles/velocity", v, 3, 3);
  w.end_frame();
  w.close();
  return path;
}

TEST_F(Foreign3dTest, A3dGsdFrameNeedsACubeAndAFlatOneStays2d) {
  const std::vector<float> cube{10, 10, 10, 0, 0, 0};
  const ParticleState s =
      read_gsd_frame(write_gsd3d(file("a.gsd"), cube, {-1, 2, 4.5f}, {0, 1, -1}));
  expect_3d(s, 3, 10.0);
  EXPECT_EQ(s.x, (std::vector<double>{0.5, 6.5, 9.75}));
  EXPECT_EQ(s.z, (std::vector<double>{4, 7, 9.5}));
  EXPECT_EQ(s.vz, (std::vector<double>{0, 1, -1}));
  EXPECT_EQ(s.image_z, (std::vector<std::int32_t>{0, 0, 0}));  // no particles/image: 0
  const fs::path b = write_gsd3d(file("b.gsd"), {10, 10, 9, 0, 0, 0}, {-1, 2, 4.5f}, {0, 1, -1});
  expect_input_error([&] { read_gsd_frame(b); },
                     {b.string() + ": chunk 'particles/position' of frame 0, particle",
                      "a three-dimensional system",
                      "the box (chunk 'configuration/box' of frame 0) is 10 x 10 x 9, not a cube",
                      "a cube [L, L, L]"});
  const fs::path c =
      write_gsd3d(file("c.gsd"), {10, 10, 10, 0, 0.5f, 0}, {-1, 2, 4.5f}, {0, 1, -1});
  expect_input_error([&] { read_gsd_frame(c); }, {c.string(), "configuration/box", "tilts"});
  // vz alone makes a system three-dimensional (every z equal here).
  const fs::path d = write_gsd3d(file("d.gsd"), {10, 10, 0.5f, 0, 0, 0}, {0, 0, 0}, {0, 1, 0});
  expect_input_error([&] { read_gsd_frame(d); },
                     {d.string() + ": chunk 'particles/velocity' of frame 0, particle 1",
                      "a three-dimensional system: vz = 1", "10 x 10 x 0.5, not a cube"});
  // Flat (every z equal, vz = 0): a 2D state, whatever the z side.
  const ParticleState f = read_gsd_frame(
      write_gsd3d(file("f.gsd"), {10, 10, 0.5f, 0, 0, 0}, {0.25f, 0.25f, 0.25f}, {0, 0, 0}));
  EXPECT_EQ(f.dimension, 2);
  EXPECT_TRUE(f.z.empty());
  EXPECT_EQ(f.x, (std::vector<double>{0.5, 6.5, 9.75}));
  EXPECT_EQ(f.y, (std::vector<double>{5.5, 2.5, 8}));
}

// granmd's own 3D trajectory.gsd (the HOOMD 3D form its writer makes) reads back as the 3D state,
// to float32 precision, with the image counts of every axis.
TEST_F(Foreign3dTest, Granmds3dGsdTrajectoryReadsBackAs3d) {
  const double L = 9.0;
  ParticleState s = shuffled_state(50, L, 7);
  s.dimension = 3;
  s.resize(50);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.z[i] = L * static_cast<double>((i * 37) % 50) / 50.0;
    s.vz[i] = 0.125 * static_cast<double>(i % 9) - 0.5;
    s.image_z[i] = static_cast<std::int32_t>(i % 13) - 6;
  }
  s.step = 300;
  const fs::path path = file("own3d.gsd");
  GsdTrajectoryWriter w;
  w.open(path, s.size(), L, {.version = "test", .diameter = 1.0, .dimension = 3});
  w.append(s);
  w.close();
  const ParticleState r = read_gsd_frame(path);
  expect_3d(r, 50, L);
  EXPECT_EQ(r.step, 300);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto k = static_cast<std::size_t>(s.id[i]);
    SCOPED_TRACE(k);
    // Unwrapped positions agree to float32 rounding (a fold at the box edge moves a count).
    EXPECT_NEAR(r.x[k] + r.image_x[k] * L, s.x[i] + s.image_x[i] * L, 1e-5);
    EXPECT_NEAR(r.y[k] + r.image_y[k] * L, s.y[i] + s.image_y[i] * L, 1e-5);
    EXPECT_NEAR(r.z[k] + r.image_z[k] * L, s.z[i] + s.image_z[i] * L, 1e-5);
    EXPECT_EQ(r.vz[k], static_cast<double>(static_cast<float>(s.vz[i])));
  }
}

}  // namespace
}  // namespace granmd::test
