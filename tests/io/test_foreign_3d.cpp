// Three-dimensional frames from LAMMPS (foreign_frame.hpp's rule): the LAMMPS-written 3D data
// file and dumps (tests/io/data/lammps3d, made by in.gas3d there), wrapped, unwrapped and scaled,
// and hand-made variants. A genuine 3D system becomes a 3D state (every coordinate moved by the
// box origin and folded into [0, L), the folds added to the image counts), a flat one stored in
// 3D stays a 2D state, and a 3D system in a box that is not a periodic cube is refused naming the
// file. Every expectation is built here from the file's own numbers, parsed by hand.
// The H5MD and GSD writers are in test_foreign_3d_h5md_gsd.cpp.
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
#include "granmd/io/lammps_data.hpp"
#include "granmd/io/lammps_dump.hpp"
#include "granmd/io/trajectory_source.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

const fs::path kDump = kDir / "gas3d.dump";
const fs::path kUnwrapped = kDir / "gas3d_unwrapped.dump";
const fs::path kScaled = kDir / "gas3d_scaled.dump";

// The box of in.gas3d: `region box block -5 7 -6 6 -2 10`, a cube of side 12.
constexpr double kL = 12.0;
constexpr std::array<double, 3> kLo{-5.0, -6.0, -2.0};
constexpr std::size_t kAtoms = 27;

// The atom rows of every frame of a dump, by id: the numbers after the id.
std::vector<std::map<long, std::vector<double>>> dump_frames(const fs::path& p) {
  const std::vector<std::string> lines = lines_of(p);
  std::vector<std::map<long, std::vector<double>>> frames;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("ITEM: ATOMS", 0) != 0) continue;
    auto& rows = frames.emplace_back();
    for (std::size_t a = 1; a <= kAtoms; ++a) {
      long id = 0;
      std::vector<double> values = numbers_after_id(lines.at(i + a), id);
      rows[id] = std::move(values);
    }
  }
  return frames;
}

// ---- LAMMPS data files --------------------------------------------------------------------------

TEST_F(Foreign3dTest, TheLammpsWritten3dDataFileIsReadAsA3dState) {
  const ParticleState s = read_lammps_data(kData);
  expect_3d(s, kAtoms, kL);
  const std::vector<std::string> lines = lines_of(kData);
  const auto atoms = section_rows(lines, "Atoms");            // type x y z ix iy iz
  const auto velocities = section_rows(lines, "Velocities");  // vx vy vz
  ASSERT_EQ(atoms.size(), kAtoms);
  ASSERT_EQ(velocities.size(), kAtoms);
  bool crossed[3] = {false, false, false};
  for (std::size_t k = 0; k < kAtoms; ++k) {
    SCOPED_TRACE(k);
    const std::vector<double>& a = atoms.at(static_cast<long>(k) + 1);  // LAMMPS id k + 1
    const std::vector<double>& v = velocities.at(static_cast<long>(k) + 1);
    ASSERT_EQ(a.size(), 7u);
    // The origin moves to 0 and the flags are kept (write_data wrote every position inside the
    // box, so nothing folds).
    std::int64_t image[3] = {static_cast<std::int64_t>(a[4]), static_cast<std::int64_t>(a[5]),
                             static_cast<std::int64_t>(a[6])};
    EXPECT_EQ(s.x[k], folded(a[1] - kLo[0], kL, image[0]));
    EXPECT_EQ(s.y[k], folded(a[2] - kLo[1], kL, image[1]));
    EXPECT_EQ(s.z[k], folded(a[3] - kLo[2], kL, image[2]));
    EXPECT_EQ(s.x[k], a[1] - kLo[0]);
    EXPECT_EQ(s.image_x[k], image[0]);
    EXPECT_EQ(s.image_y[k], image[1]);
    EXPECT_EQ(s.image_z[k], image[2]);
    EXPECT_EQ(s.vx[k], v[0]);
    EXPECT_EQ(s.vy[k], v[1]);
    EXPECT_EQ(s.vz[k], v[2]);
    for (int d = 0; d < 3; ++d) crossed[d] = crossed[d] || a[4 + d] != 0;
  }
  // The run made the spheres cross the box along every axis.
  EXPECT_TRUE(crossed[0] && crossed[1] && crossed[2]);
  // TrajectorySource and initial.file give the same state.
  InitialConfig initial;
  initial.file = kData.string();
  const ParticleState t = read_initial_file(initial);
  EXPECT_EQ(t.dimension, 3);
  EXPECT_EQ(t.z, s.z);
  EXPECT_EQ(t.vz, s.vz);
  EXPECT_EQ(t.image_z, s.image_z);
}

TEST_F(Foreign3dTest, A3dDataFileNeedsACubeBox) {
  const std::vector<std::string> lines = lines_of(kData);
  const std::size_t xlo = line_of(lines, "-5 7 xlo xhi"), zlo = line_of(lines, "-2 10 zlo zhi");
  const fs::path thin = edited("thin.data", {{zlo, "-0.5 0.5 zlo zhi"}});
  expect_input_error([&] { read_lammps_data(thin); },
                     {thin.string() + ":", "a three-dimensional system",
                      fmt::format("the box (lines {}-{}) is 12 x 12 x 1, not a cube", xlo, zlo),
                      "every particle has the same z and vz = 0", "a cube [L, L, L]"});
  const fs::path tall = edited("tall.data", {{zlo, "-2 10.5 zlo zhi"}});
  expect_input_error([&] { read_lammps_data(tall); },
                     {tall.string() + ":", "12 x 12 x 12.5, not a cube", "periodic in x, y and z"});
  const fs::path none = edited("none.data", {{zlo, ""}});
  expect_input_error(
      [&] { read_lammps_data(none); },
      {none.string() + ":", "a three-dimensional system", "no 'zlo zhi' line", "has no z side"});
  // x and y not square: the square check, as in 2D.
  const fs::path wide = edited("wide.data", {{xlo, "-5 8 xlo xhi"}});
  expect_input_error([&] { read_lammps_data(wide); }, {wide.string(), "13 x 12, not square"});
}

// Hand-made files: coordinates outside the box fold into it and the folds join the image flags;
// a flat system in a cube stays a 2D state, as it always was.
TEST_F(Foreign3dTest, DataFileFoldsEveryAxisAndAFlatSystemStays2d) {
  const std::string head =
      "3D by hand\n\n3 atoms\n1 atom types\n0 10 xlo xhi\n-5 5 ylo yhi\n2 12 zlo zhi\n\n";
  write_bytes(file("folds.data"), head +
                                      "Atoms # atomic\n\n"
                                      "3 1 12.5 -7.5 1.5 0 0 2\n"
                                      "1 1 2.5 3.5 4.5 1 -1 0\n"
                                      "2 1 -0.5 5.0 22.25 0 3 -1\n"
                                      "\nVelocities\n\n2 0.5 -0.25 0.125\n3 0 0 -2\n1 1 2 3\n");
  const ParticleState s = read_lammps_data(file("folds.data"));
  expect_3d(s, 3, 10.0);
  // id 1 (particle 0): inside; id 2: x -0.5 -> 9.5 (-1), y 5 - (-5) = 10 -> 0 (+1), z 22.25 - 2
  // = 20.25 -> 0.25 (+2); id 3: x 12.5 -> 2.5 (+1), y -7.5 + 5 = -2.5 -> 7.5 (-1), z 1.5 - 2 =
  // -0.5 -> 9.5 (-1).
  const std::vector<std::array<double, 3>> raw = {
      {2.5, 3.5, 4.5}, {-0.5, 5.0, 22.25}, {12.5, -7.5, 1.5}};
  const std::vector<std::array<std::int64_t, 3>> flags = {{1, -1, 0}, {0, 3, -1}, {0, 0, 2}};
  const std::array<double, 3> lo{0.0, -5.0, 2.0};
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    std::array<std::int64_t, 3> image = flags[k];
    EXPECT_EQ(s.x[k], folded(raw[k][0] - lo[0], 10.0, image[0]));
    EXPECT_EQ(s.y[k], folded(raw[k][1] - lo[1], 10.0, image[1]));
    EXPECT_EQ(s.z[k], folded(raw[k][2] - lo[2], 10.0, image[2]));
    EXPECT_EQ(s.image_x[k], image[0]);
    EXPECT_EQ(s.image_y[k], image[1]);
    EXPECT_EQ(s.image_z[k], image[2]);
  }
  EXPECT_EQ(s.z, (std::vector<double>{2.5, 0.25, 9.5}));  // the same, by hand
  EXPECT_EQ(s.image_z, (std::vector<std::int32_t>{0, 1, 1}));
  EXPECT_EQ(s.vx, (std::vector<double>{1, 0.5, 0}));
  EXPECT_EQ(s.vz, (std::vector<double>{3, 0.125, -2}));

  // Every z equal and vz = 0 in the same cube: a 2D state, z and iz dropped.
  write_bytes(file("flat.data"), head +
                                     "Atoms # atomic\n\n"
                                     "1 1 2.5 3.5 7 1 -1 4\n"
                                     "2 1 12.5 -7.5 7 0 0 0\n"
                                     "3 1 4 4 7 0 0 0\n"
                                     "\nVelocities\n\n1 1 2 0\n2 -1 0.5 0\n3 0 1 0\n");
  const ParticleState f = read_lammps_data(file("flat.data"));
  EXPECT_EQ(f.dimension, 2);
  EXPECT_TRUE(f.z.empty());
  EXPECT_TRUE(f.vz.empty());
  EXPECT_TRUE(f.image_z.empty());
  EXPECT_EQ(f.x, (std::vector<double>{2.5, 2.5, 4}));
  EXPECT_EQ(f.y, (std::vector<double>{8.5, 7.5, 9}));
  EXPECT_EQ(f.image_x, (std::vector<std::int32_t>{1, 1, 0}));
  EXPECT_EQ(f.image_y, (std::vector<std::int32_t>{-1, -1, 0}));
  EXPECT_EQ(f.vy, (std::vector<double>{2, 0.5, 1}));
}

// ---- LAMMPS text dumps --------------------------------------------------------------------------

TEST_F(Foreign3dTest, TheLammpsWritten3dDumpIsReadFrameByFrame) {
  const std::vector<LammpsDumpFrame> index = index_lammps_dump(kDump);
  ASSERT_EQ(index.size(), 3u);
  const auto frames = dump_frames(kDump);  // type x y z vx vy vz ix iy iz
  ASSERT_EQ(frames.size(), 3u);
  bool crossed = false;
  for (std::size_t f = 0; f < 3; ++f) {
    SCOPED_TRACE(f);
    const ParticleState s = read_lammps_dump_frame(kDump, index[f]);
    expect_3d(s, kAtoms, kL);
    EXPECT_EQ(s.step, static_cast<std::int64_t>(1000 * f));
    EXPECT_EQ(s.time, 5.0 * static_cast<double>(f));  // ITEM: TIME, dt = 0.005
    for (std::size_t k = 0; k < kAtoms; ++k) {
      const std::vector<double>& r = frames[f].at(static_cast<long>(k) + 1);
      ASSERT_EQ(r.size(), 10u);
      std::int64_t image[3] = {static_cast<std::int64_t>(r[7]), static_cast<std::int64_t>(r[8]),
                               static_cast<std::int64_t>(r[9])};
      EXPECT_EQ(s.x[k], folded(r[1] - kLo[0], kL, image[0])) << k;
      EXPECT_EQ(s.y[k], folded(r[2] - kLo[1], kL, image[1])) << k;
      EXPECT_EQ(s.z[k], folded(r[3] - kLo[2], kL, image[2])) << k;
      EXPECT_EQ(s.vx[k], r[4]) << k;
      EXPECT_EQ(s.vy[k], r[5]) << k;
      EXPECT_EQ(s.vz[k], r[6]) << k;
      EXPECT_EQ(s.image_x[k], image[0]) << k;
      EXPECT_EQ(s.image_y[k], image[1]) << k;
      EXPECT_EQ(s.image_z[k], image[2]) << k;
      crossed = crossed || r[9] != 0;
    }
  }
  EXPECT_TRUE(crossed);
  // The last frame is the data file's state (write_data after the same run).
  const ParticleState last = read_lammps_dump_frame(kDump, index[2]);
  const ParticleState data = read_lammps_data(kData);
  for (std::size_t k = 0; k < kAtoms; ++k) {
    EXPECT_NEAR(last.z[k], data.z[k], 1e-12 * kL) << k;
    EXPECT_EQ(last.image_z[k], data.image_z[k]) << k;
    EXPECT_NEAR(last.vz[k], data.vz[k], 1e-12) << k;
  }
}

// LAMMPS's xu yu zu (the crossings in the coordinate) and xs ys zs (scaled by the box) of the
// same steps give the wrapped dump's state: the same positions (to the rounding of x + ix L and
// of xs L) and, for xu, the same image counts.
TEST_F(Foreign3dTest, UnwrappedAndScaledLammpsDumpsGiveTheSameState) {
  const std::vector<LammpsDumpFrame> plain = index_lammps_dump(kDump);
  const std::vector<LammpsDumpFrame> unwrapped = index_lammps_dump(kUnwrapped);
  const std::vector<LammpsDumpFrame> scaled = index_lammps_dump(kScaled);
  ASSERT_EQ(unwrapped.size(), 2u);
  ASSERT_EQ(scaled.size(), 2u);
  const auto unwrapped_rows = dump_frames(kUnwrapped);  // xu yu zu vx vy vz
  for (std::size_t f = 0; f < 2; ++f) {
    SCOPED_TRACE(f);
    const ParticleState p = read_lammps_dump_frame(kDump, plain[2 * f]);  // steps 0 and 2000
    const ParticleState u = read_lammps_dump_frame(kUnwrapped, unwrapped[f]);
    const ParticleState s = read_lammps_dump_frame(kScaled, scaled[f]);
    EXPECT_EQ(u.step, p.step);
    EXPECT_EQ(s.step, p.step);
    expect_3d(u, kAtoms, kL);
    expect_3d(s, kAtoms, kL);
    for (std::size_t k = 0; k < kAtoms; ++k) {
      SCOPED_TRACE(k);
      const std::vector<double>& r = unwrapped_rows[f].at(static_cast<long>(k) + 1);
      const double xu[3] = {r[0], r[1], r[2]};
      const double* wrapped[3] = {&u.x[k], &u.y[k], &u.z[k]};
      const std::int32_t images[3] = {u.image_x[k], u.image_y[k], u.image_z[k]};
      for (int d = 0; d < 3; ++d) {
        // xu - lo = the folded position + image L
        EXPECT_NEAR(*wrapped[d] + images[d] * kL, xu[d] - kLo[d], 1e-12 * kL) << d;
      }
      EXPECT_NEAR(u.x[k], p.x[k], 1e-12 * kL);
      EXPECT_NEAR(u.y[k], p.y[k], 1e-12 * kL);
      EXPECT_NEAR(u.z[k], p.z[k], 1e-12 * kL);
      EXPECT_EQ(u.image_x[k], p.image_x[k]);
      EXPECT_EQ(u.image_y[k], p.image_y[k]);
      EXPECT_EQ(u.image_z[k], p.image_z[k]);
      EXPECT_EQ(u.vz[k], p.vz[k]);
      // Scaled coordinates carry no crossings (no ix iy iz columns).
      EXPECT_NEAR(s.x[k], p.x[k], 1e-12 * kL);
      EXPECT_NEAR(s.y[k], p.y[k], 1e-12 * kL);
      EXPECT_NEAR(s.z[k], p.z[k], 1e-12 * kL);
      EXPECT_EQ(s.image_z[k], 0);
      EXPECT_EQ(s.vz[k], p.vz[k]);
    }
  }
  // After 2000 steps some sphere has crossed in z: the unwrapped dump has it.
  const ParticleState u = read_lammps_dump_frame(kUnwrapped, unwrapped[1]);
  EXPECT_TRUE(std::ranges::any_of(u.image_z, [](std::int32_t i) { return i != 0; }));
}

// A two-atom dump in the cube [-5, 5)^3 (origin -5 on every axis).
std::string dump3d(const std::string& columns, const std::string& atoms,
                   const std::string& bounds = "pp pp pp", const std::string& z = "-5 5") {
  return "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS " + bounds +
         "\n-5 5\n-5 5\n" + z + "\nITEM: ATOMS " + columns + "\n" + atoms;
}

TEST_F(Foreign3dTest, HandMadeDumpsFoldUnwrappedAndScaledColumns) {
  // zu 14.5 -> 19.5 - 10 = 9.5, one crossing; zu -11 -> -6 + 10 = 4, minus one.
  write_bytes(file("u.dump"), dump3d("id xu yu zu vx vy vz",
                                     "2 4.5 -4.5 -11 0.5 0.25 -1\n1 -1 1 14.5 -0.5 -0.25 2\n"));
  const ParticleState u =
      read_lammps_dump_frame(file("u.dump"), index_lammps_dump(file("u.dump"))[0]);
  expect_3d(u, 2, 10.0);
  EXPECT_EQ(u.x, (std::vector<double>{4, 9.5}));
  EXPECT_EQ(u.y, (std::vector<double>{6, 0.5}));
  EXPECT_EQ(u.z, (std::vector<double>{9.5, 4}));
  EXPECT_EQ(u.image_z, (std::vector<std::int32_t>{1, -1}));
  EXPECT_EQ(u.image_x, (std::vector<std::int32_t>{0, 0}));
  EXPECT_EQ(u.vz, (std::vector<double>{2, -1}));
  // Wrapped z with its flag iz, plus the fold of a z outside the box; the flags of unwrapped
  // columns are not added twice.
  write_bytes(file("flags.dump"), dump3d("id x y z vx vy vz ix iy iz",
                                         "1 0 0 6 1 1 1 0 0 -3\n2 1 2 -4 0 0 -1 5 6 7\n"));
  const ParticleState g =
      read_lammps_dump_frame(file("flags.dump"), index_lammps_dump(file("flags.dump"))[0]);
  expect_3d(g, 2, 10.0);
  EXPECT_EQ(g.z, (std::vector<double>{1, 1}));
  EXPECT_EQ(g.image_z, (std::vector<std::int32_t>{-2, 7}));
  EXPECT_EQ(g.image_x, (std::vector<std::int32_t>{0, 5}));
  write_bytes(file("both.dump"), dump3d("id x y zu vx vy vz ix iy iz",
                                        "1 0 0 16 1 1 1 0 0 -3\n2 1 2 -4 0 0 -1 5 6 7\n"));
  const ParticleState b =
      read_lammps_dump_frame(file("both.dump"), index_lammps_dump(file("both.dump"))[0]);
  EXPECT_EQ(b.z, (std::vector<double>{1, 1}));
  EXPECT_EQ(b.image_z, (std::vector<std::int32_t>{2, 0}));  // iz ignored beside zu
  EXPECT_EQ(b.image_x, (std::vector<std::int32_t>{0, 5}));  // ix kept beside x
  // Scaled: xs 0.95 -> -5 + 9.5 = 4.5 -> 9.5; zs 0.25 -> 2.5; zsu 1.25 -> 12.5, one crossing.
  write_bytes(file("s.dump"),
              dump3d("id xs ys zs vx vy vz", "1 0.95 0.05 0.25 1 1 1\n2 0.5 0.75 0.5 0 0 -1\n"));
  const ParticleState s =
      read_lammps_dump_frame(file("s.dump"), index_lammps_dump(file("s.dump"))[0]);
  expect_3d(s, 2, 10.0);
  EXPECT_DOUBLE_EQ(s.x[0], 9.5);
  EXPECT_DOUBLE_EQ(s.y[0], 0.5);
  EXPECT_DOUBLE_EQ(s.z[0], 2.5);
  EXPECT_DOUBLE_EQ(s.z[1], 5.0);
  write_bytes(file("su.dump"), dump3d("id xsu ysu zsu vx vy vz",
                                      "1 0.95 0.05 1.25 1 1 1\n2 0.5 0.75 -0.5 0 0 -1\n"));
  const ParticleState su =
      read_lammps_dump_frame(file("su.dump"), index_lammps_dump(file("su.dump"))[0]);
  EXPECT_DOUBLE_EQ(su.z[0], 2.5);
  EXPECT_DOUBLE_EQ(su.z[1], 5.0);
  EXPECT_EQ(su.image_z, (std::vector<std::int32_t>{1, -1}));
  // A flat system (every z equal, vz = 0) in the cube: a 2D state, as before.
  write_bytes(file("flat.dump"), dump3d("id x y z vx vy vz",
                                        "2 4.5 -4.5 0.25 0.5 0.25 0\n1 -1 1 0.25 -0.5 -0.25 0\n"));
  const ParticleState f =
      read_lammps_dump_frame(file("flat.dump"), index_lammps_dump(file("flat.dump"))[0]);
  EXPECT_EQ(f.dimension, 2);
  EXPECT_TRUE(f.z.empty());
  EXPECT_EQ(f.x, (std::vector<double>{4, 9.5}));
  EXPECT_EQ(f.y, (std::vector<double>{6, 0.5}));
}

TEST_F(Foreign3dTest, A3dDumpNeedsAPeriodicCubeAndVz) {
  struct Case {
    std::string name, text;
    std::vector<std::string> message;
  };
  const std::string atoms = "2 4.5 -4.5 0.25 0.5 0.25 1\n1 -1 1 -3 -0.5 -0.25 0\n";
  const std::vector<Case> cases = {
      {"walls_z",
       dump3d("id x y z vx vy vz", atoms, "pp pp ff"),
       {":10: ", "a three-dimensional system", "the box (line 5) is not periodic in z",
        "'ff' in ITEM: BOX BOUNDS", "periodic in x, y and z"}},
      {"not_cube",
       dump3d("id x y z vx vy vz", atoms, "pp pp pp", "-5 7"),
       {":10: ", "a three-dimensional system", "the box (line 5) is 10 x 10 x 12, not a cube",
        "a cube [L, L, L]"}},
      {"no_vz",
       dump3d("id x y z vx vy", "2 4.5 -4.5 0.25 0.5 0.25\n1 -1 1 -3 -0.5 -0.25\n"),
       {":10: ", "a three-dimensional system: z = 0.25 here", "the file has no vz"}},
      {"no_z",
       dump3d("id x y vx vy vz", "2 4.5 -4.5 0.5 0.25 1\n1 -1 1 -0.5 -0.25 0\n"),
       {":10: ", "a three-dimensional system: vz = 1", "the file has no z"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path p = file(c.name + ".dump");
    write_bytes(p, c.text);
    std::vector<std::string> parts = c.message;
    parts.push_back(p.string());
    expect_input_error([&] { read_lammps_dump_frame(p, index_lammps_dump(p)[0]); }, parts);
  }
}

}  // namespace
}  // namespace granmd::test
