// LAMMPS text dumps (the one LAMMPS wrote, tests/data/lammps/gas2d.dump, and hand-made variants)
// and TrajectorySource, which tells the formats apart and picks a frame by index or by time.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "granmd/io/lammps_dump.hpp"
#include "granmd/io/trajectory_source.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

const fs::path kData = fs::path(GRANMD_SOURCE_DIR) / "tests/data/lammps";
const fs::path kDump = kData / "gas2d.dump";

// A one-frame dump of two atoms in a 10 x 10 box with its origin at -5.
std::string small_dump(const std::string& box = "ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\n",
                       const std::string& columns = "id type x y vx vy",
                       const std::string& atoms = "2 1 4.5 -4.5 0.5 0.25\n1 1 -1 1 -0.5 -0.25\n") {
  return "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\n" + box + "ITEM: ATOMS " + columns + "\n" +
         atoms;
}

using LammpsDumpTest = IoTest;

TEST_F(LammpsDumpTest, TheLammpsWrittenDumpIsIndexedAndReadExactly) {
  const std::vector<LammpsDumpFrame> index = index_lammps_dump(kDump);
  ASSERT_EQ(index.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(index[k].step, static_cast<std::int64_t>(200 * k));
    ASSERT_TRUE(index[k].time.has_value());
    EXPECT_EQ(*index[k].time, static_cast<double>(k));  // ITEM: TIME, dt = 0.005
    EXPECT_EQ(index[k].atoms, 144u);
  }
  for (std::size_t k : {0u, 2u, 4u}) {
    SCOPED_TRACE(k);
    const ParticleState s = read_lammps_dump_frame(kDump, index[k]);
    EXPECT_EQ(s.step, static_cast<std::int64_t>(200 * k));
    EXPECT_EQ(s.time, static_cast<double>(k));
    ASSERT_EQ(s.size(), 144u);
    EXPECT_EQ(s.box.length, 40.0);
    const auto rows = lammps_fixture_frame(k);
    ASSERT_EQ(rows.size(), 144u);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::vector<double>& r = rows.at(static_cast<long>(i) + 1);  // LAMMPS id i + 1
      EXPECT_EQ(s.id[i], static_cast<std::int64_t>(i));
      EXPECT_EQ(s.x[i], s.box.wrap(r[0] + 20.0)) << i;  // the origin -20 moved to 0
      EXPECT_EQ(s.y[i], s.box.wrap(r[1] + 20.0)) << i;
      EXPECT_EQ(s.vx[i], r[2]) << i;
      EXPECT_EQ(s.vy[i], r[3]) << i;
    }
  }
}

// "ITEM:" without the space is an ITEM line too: its flags and columns are the words after the
// item's name (they were counted from the line's third word, which dropped the id column).
TEST_F(LammpsDumpTest, ItemLinesWithoutTheSpaceReadTheSame) {
  std::string tight = small_dump();
  for (const std::string item : {"ITEM: BOX BOUNDS", "ITEM: ATOMS"}) {
    const std::size_t at = tight.find(item);
    ASSERT_NE(at, std::string::npos);
    tight.erase(at + 5, 1);
  }
  ASSERT_NE(tight.find("ITEM:ATOMS id type"), std::string::npos);
  write_bytes(file("spaced.dump"), small_dump());
  write_bytes(file("tight.dump"), tight);
  const ParticleState a =
      read_lammps_dump_frame(file("spaced.dump"), index_lammps_dump(file("spaced.dump"))[0]);
  const ParticleState b =
      read_lammps_dump_frame(file("tight.dump"), index_lammps_dump(file("tight.dump"))[0]);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.id, b.id);
}

TEST_F(LammpsDumpTest, ScaledAndUnwrappedColumnsWithoutTime) {
  write_bytes(file("scaled.dump"),
              small_dump("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\n", "id xs ys vx vy z vz",
                         "2 0.95 0.05 0.5 0.25 0 0\n1 0.4 0.6 -0.5 -0.25 0 0\n"));
  const auto index = index_lammps_dump(file("scaled.dump"));
  ASSERT_EQ(index.size(), 1u);
  EXPECT_FALSE(index[0].time.has_value());
  const ParticleState s = read_lammps_dump_frame(file("scaled.dump"), index[0]);
  EXPECT_EQ(s.time, 100.0);  // no ITEM: TIME: the step
  EXPECT_DOUBLE_EQ(s.x[1], 9.5);
  EXPECT_DOUBLE_EQ(s.y[1], 0.5);
  EXPECT_DOUBLE_EQ(s.x[0], 4.0);
  EXPECT_EQ(s.vx[0], -0.5);
  write_bytes(file("unwrapped.dump"),
              small_dump("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\n", "id xu yu vx vy",
                         "2 14.5 -4.5 0.5 0.25\n1 -1 -11 -0.5 -0.25\n"));
  const ParticleState u =
      read_lammps_dump_frame(file("unwrapped.dump"), index_lammps_dump(file("unwrapped.dump"))[0]);
  EXPECT_EQ(u.x[1], 9.5);  // 14.5 + 5 - 10
  EXPECT_EQ(u.y[0], 4.0);  // -11 + 5 + 10
  // Unwrapped columns keep their box crossings as image counts.
  EXPECT_EQ(u.image_x[1], 1);
  EXPECT_EQ(u.image_y[1], 0);
  EXPECT_EQ(u.image_x[0], 0);
  EXPECT_EQ(u.image_y[0], -1);
  // Wrapped columns with image flags: the flags (plus any fold of a coordinate outside the box).
  write_bytes(file("flags.dump"),
              small_dump("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\n", "id x y vx vy ix iy",
                         "2 4.5 -4.5 0.5 0.25 3 -2\n1 6 1 -0.5 -0.25 0 7\n"));
  const ParticleState g =
      read_lammps_dump_frame(file("flags.dump"), index_lammps_dump(file("flags.dump"))[0]);
  EXPECT_EQ(g.image_x[1], 3);
  EXPECT_EQ(g.image_y[1], -2);
  EXPECT_EQ(g.x[0], 1.0);      // 6 + 5 - 10
  EXPECT_EQ(g.image_x[0], 1);  // flag 0, plus the fold
  EXPECT_EQ(g.image_y[0], 7);
  // Both: the unwrapped column holds the crossings already, the flags are not added twice.
  write_bytes(
      file("both.dump"),
      small_dump("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\n", "id xu yu vx vy ix iy",
                 "2 14.5 -4.5 0.5 0.25 1 0\n1 -1 -11 -0.5 -0.25 0 -1\n"));
  const ParticleState b =
      read_lammps_dump_frame(file("both.dump"), index_lammps_dump(file("both.dump"))[0]);
  EXPECT_EQ(b.image_x, u.image_x);
  EXPECT_EQ(b.image_y, u.image_y);
}

TEST_F(LammpsDumpTest, EveryBadDumpNamesFileLineAndExpectation) {
  struct Case {
    std::string name, text;
    std::vector<std::string> message;
  };
  const std::vector<Case> cases = {
      {"triclinic",
       small_dump("ITEM: BOX BOUNDS xy xz yz pp pp pp\n-5 5 0\n-5 5 0\n-0.5 0.5 0\n"),
       {":5: ", "a triclinic box", "ITEM: BOX BOUNDS pp pp pp"}},
      {"walls",
       small_dump("ITEM: BOX BOUNDS ff pp pp\n-5 5\n-5 5\n-0.5 0.5\n"),
       {":5: ", "box boundaries 'BOX BOUNDS ff pp pp'", "periodic in x and y"}},
      {"no_velocity",
       small_dump("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\n", "id type x y",
                  "2 1 4.5 -4.5\n1 1 -1 1\n"),
       {":9: ", "no vx and vy columns", "dump custom ... id x y vx vy"}},
      {"duplicate_id",
       small_dump("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\n", "id type x y vx vy",
                  "2 1 4.5 -4.5 0.5 0.25\n2 1 -1 1 -0.5 -0.25\n"),
       {":11: ", "atom id 2 appears twice (first at line 10)"}},
      {"two_types",
       small_dump("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\n", "id type x y vx vy",
                  "2 1 4.5 -4.5 0.5 0.25\n1 2 -1 1 -0.5 -0.25\n"),
       {":11: ", "type 2 here, but type 1 at line 10", "one atom type is expected"}},
      {"three_d",
       small_dump("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\n", "id x y z vx vy vz",
                  "2 4.5 -4.5 0.25 0.5 0.25 0\n1 -1 1 0 -0.5 -0.25 0\n"),
       {":10: ", "a three-dimensional system", "z = 0.25 here but z = 0 for the first particle"}},
      {"not_square",
       small_dump("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 6\n-0.5 0.5\n"),
       {":5: ", "10 x 11, not square"}},
      {"short",
       small_dump("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\n", "id type x y vx vy",
                  "2 1 4.5 -4.5 0.5 0.25\n"),
       {"the file ends after line 10", "1 of the 2 atom lines", "ITEM: ATOMS (line 9)"}},
      {"columns",
       small_dump("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\n", "id type x y vx vy",
                  "2 1 4.5 -4.5 0.5\n1 1 -1 1 -0.5 -0.25\n"),
       {":10: ", "5 values; expected 6"}},
      // an item name that runs on into its last word: the reader counted the line's words and
      // erased three that were not there (ASan, the fuzzer, issue 24's merge)
      {"item_runs_on",
       small_dump("ITEM:BOX BOUNDS0\n-5 5\n-5 5\n-0.5 0.5\n"),
       {":5: ", "expected 'ITEM: BOX BOUNDS' followed by a space", "got 'ITEM:BOX BOUNDS0'"}},
      {"not_a_dump", "x y z\n1 2 3\n", {":1: ", "expected ITEM: TIMESTEP", "got 'x y z'"}},
      {"no_timestep",
       "ITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id x y vx "
       "vy\n1 0 0 0 0\n",
       {":7: ", "ITEM: ATOMS before ITEM: TIMESTEP"}},
      // a header count that cannot fit in the file is refused before anything is allocated for it
      // (it took 10 GB and 51 s, issue 23)
      {"huge_count",
       "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n100000000\nITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 "
       "5\n"
       "-0.5 0.5\nITEM: ATOMS id type x y vx vy\n1 1 0 0 0 0\n",
       {":4: ", "'ITEM: NUMBER OF ATOMS' says 100000000 atoms", "bytes"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path p = file(c.name + ".dump");
    write_bytes(p, c.text);
    std::vector<std::string> parts = c.message;
    parts.push_back(p.string());
    expect_input_error(
        [&] {
          for (const LammpsDumpFrame& f : index_lammps_dump(p)) read_lammps_dump_frame(p, f);
        },
        parts);
  }
}

TEST_F(LammpsDumpTest, TrajectorySourceTellsFormatsApartAndPicksFrames) {
  EXPECT_EQ(detect_trajectory_format(kDump), TrajectoryFormat::lammps_dump);
  EXPECT_EQ(detect_trajectory_format(kData / "gas2d.data"), TrajectoryFormat::lammps_data);
  {  // an empty file is named as such, whatever its suffix (it was "expected a LAMMPS data file")
    const fs::path empty = fs::temp_directory_path() / "granmd-empty-input.gsd";
    std::ofstream(empty).close();
    expect_input_error([&] { (void)detect_trajectory_format(empty); },
                       {empty.string(), "the file is empty (0 bytes)"});
    fs::remove(empty);
  }
  const TrajectorySource dump(kDump);
  ASSERT_EQ(dump.frames(), 5u);
  EXPECT_TRUE(dump.has_times());
  EXPECT_EQ(dump.select({-1, std::nullopt}, "initial.frame = -1"), 4u);
  EXPECT_EQ(dump.select({-5, std::nullopt}, "initial.frame = -5"), 0u);
  EXPECT_EQ(dump.select({1, std::nullopt}, "initial.frame = 1"), 1u);
  EXPECT_EQ(dump.select({-1, 2.0}, "initial.time = 2"), 2u);
  EXPECT_EQ(dump.select({-1, 3.0 + 1e-12}, "initial.time = 3"), 3u);  // within 1e-9 relative
  EXPECT_EQ(dump.frame(2).step, 400);
  expect_input_error(
      [&] {
        dump.select({-1, 2.5}, "initial.time = 2.5");
      },
      {kDump.string(), "no frame at time 2.5 (initial.time = 2.5)",
       "nearest frames are at 2 and 3"});
  expect_input_error(
      [&] {
        dump.select({5, std::nullopt}, "initial.frame = 5");
      },
      {kDump.string(), "frame 5 requested (initial.frame = 5)", "5 frame(s)"});
  expect_input_error(
      [&] {
        dump.select({-6, std::nullopt}, "initial.frame = -6");
      },
      {"frame -6 requested"});

  const TrajectorySource data(kData / "gas2d.data");
  EXPECT_EQ(data.frames(), 1u);
  EXPECT_EQ(data.select({0, std::nullopt}, "initial.frame = 0"), 0u);
  EXPECT_EQ(data.frame(0).size(), 144u);

  write_bytes(file("untimed.dump"), small_dump());
  const TrajectorySource untimed(file("untimed.dump"));
  EXPECT_FALSE(untimed.has_times());
  expect_input_error(
      [&] {
        untimed.select({-1, 100.0}, "initial.time = 100");
      },
      {"untimed.dump", "records no times", "dump_modify ID time yes"});
  // The format may be named: a dump read as a data file fails at its first line.
  expect_input_error([&] { TrajectorySource(kDump, TrajectoryFormat::lammps_data).frame(0); },
                     {kDump.string() + ":2: ", "expected a header line"});
  expect_input_error([&] { parse_trajectory_format("xyz", "initial.format"); },
                     {"initial.format must be one of", "\"lammps-dump\"", "got \"xyz\""});
}

TEST_F(LammpsDumpTest, ReadInitialFileFollowsTheKeys) {
  InitialConfig initial;
  initial.file = kDump.string();
  initial.time = 1.0;
  ParticleState s = read_initial_file(initial);
  EXPECT_EQ(s.step, 200);
  initial.time.reset();
  initial.frame = -2;
  s = read_initial_file(initial);
  EXPECT_EQ(s.step, 600);
  initial.format = "h5md";
  expect_input_error([&] { read_initial_file(initial); }, {kDump.string(), "not an HDF5 file"});
}

}  // namespace
}  // namespace granmd::test
