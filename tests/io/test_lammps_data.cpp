// LAMMPS data files as initial states: the file LAMMPS itself wrote (tests/data/lammps, made by
// in.gas2d) read exactly, the three atom styles, and one error per kind of bad file, each naming
// the file, the line and what was expected.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "granmd/io/lammps_data.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

const fs::path kFixture = fs::path(GRANMD_SOURCE_DIR) / "tests/data/lammps/gas2d.data";

class LammpsDataTest : public IoTest {
 protected:
  // The fixture with line `number` (1-based) replaced by `text` ("" deletes nothing: it blanks).
  fs::path edited(const std::string& name, const std::map<std::size_t, std::string>& replace,
                  const std::vector<std::size_t>& erase = {}) {
    std::vector<std::string> lines = lines_of(kFixture);
    for (const auto& [number, text] : replace) lines.at(number - 1) = text;
    std::string out;
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (std::find(erase.begin(), erase.end(), i + 1) == erase.end()) out += lines[i] + "\n";
    const fs::path p = file(name);
    write_bytes(p, out);
    return p;
  }
};

TEST_F(LammpsDataTest, TheLammpsWrittenFileIsReadExactly) {
  const ParticleState s = read_lammps_data(kFixture);
  ASSERT_EQ(s.size(), 144u);
  EXPECT_EQ(s.box.length, 40.0);
  EXPECT_EQ(s.step, 0);
  EXPECT_EQ(s.time, 0.0);
  const std::vector<std::string> lines = lines_of(kFixture);
  const auto atoms = section_rows(lines, "Atoms");
  const auto velocities = section_rows(lines, "Velocities");
  ASSERT_EQ(atoms.size(), 144u);
  ASSERT_EQ(velocities.size(), 144u);
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_EQ(s.id[k], static_cast<std::int64_t>(k));
    // LAMMPS id k + 1 is granmd's particle k; the box [-20, 20) is moved to [0, 40).
    const std::vector<double>& a = atoms.at(static_cast<long>(k) + 1);       // type x y z ix iy iz
    const std::vector<double>& v = velocities.at(static_cast<long>(k) + 1);  // vx vy vz
    EXPECT_EQ(s.x[k], s.box.wrap(a[1] - (-20.0))) << k;
    EXPECT_EQ(s.y[k], s.box.wrap(a[2] - (-20.0))) << k;
    EXPECT_GE(s.x[k], 0.0);
    EXPECT_LT(s.x[k], 40.0);
    EXPECT_EQ(s.vx[k], v[0]) << k;
    EXPECT_EQ(s.vy[k], v[1]) << k;
    EXPECT_EQ(s.fx[k], 0.0);
    // LAMMPS's image flags ix iy are kept (the box is entered at its lower corner, so no shift).
    EXPECT_EQ(s.image_x[k], static_cast<std::int32_t>(a[4])) << k;
    EXPECT_EQ(s.image_y[k], static_cast<std::int32_t>(a[5])) << k;
  }
  // The fixture has crossings of both kinds (a flag -1 in x and in y).
  EXPECT_TRUE(std::ranges::any_of(s.image_x, [](std::int32_t i) { return i != 0; }));
  EXPECT_TRUE(std::ranges::any_of(s.image_y, [](std::int32_t i) { return i != 0; }));
}

TEST_F(LammpsDataTest, AtomStylesSphereAndFullAndNoComment) {
  // Two atoms in a 10 x 10 box at the origin 0; sphere: d = 1 and the density of unit mass.
  const std::string head =
      "title\n\n2 atoms\n1 atom types\n0 10 xlo xhi\n0 10 ylo yhi\n-0.5 0.5 zlo zhi\n\n";
  const std::string velocities = "\nVelocities\n\n1 0.5 -0.25 0\n2 -0.5 0.25 0\n";
  const std::string sphere_velocities =
      "\nVelocities\n\n1 0.5 -0.25 0 0 0 3\n2 -0.5 0.25 0 0 0 -3\n";
  const std::string rho = "1.909859317102744";  // 6 / pi: density * pi d^3 / 6 = 1
  write_bytes(file("sphere.data"), head + "Atoms # sphere\n\n1 1 1 " + rho +
                                       " 2.5 3.5 0 0 0 0\n2 1 1 " + rho + " 7.5 1.5 0 1 0 0\n" +
                                       sphere_velocities);
  write_bytes(file("full.data"),
              head + "Atoms # full\n\n2 7 1 0.0 7.5 1.5 0\n1 7 1 0.0 2.5 3.5 0\n" + velocities);
  write_bytes(file("bare.data"), head + "Atoms\n\n1 1 2.5 3.5 0\n2 1 7.5 1.5 0\n" + velocities);
  for (const char* name : {"sphere.data", "full.data", "bare.data"}) {
    SCOPED_TRACE(name);
    const ParticleState s = read_lammps_data(file(name));
    ASSERT_EQ(s.size(), 2u);
    EXPECT_EQ(s.box.length, 10.0);
    EXPECT_EQ(s.x[0], 2.5);
    EXPECT_EQ(s.y[0], 3.5);
    EXPECT_EQ(s.x[1], 7.5);
    EXPECT_EQ(s.y[1], 1.5);
    EXPECT_EQ(s.vx[0], 0.5);
    EXPECT_EQ(s.vy[1], 0.25);
  }
  // Seven columns and no comment: sphere or full? Refused, asking for the comment.
  write_bytes(file("ambiguous.data"),
              head + "Atoms\n\n1 7 1 0.0 2.5 3.5 0\n2 7 1 0.0 7.5 1.5 0\n" + velocities);
  expect_input_error([&] { read_lammps_data(file("ambiguous.data")); },
                     {file("ambiguous.data").string() + ":11: ", "could be atom_style sphere",
                      "'Atoms # sphere'"});
  // A sphere of another mass (LAMMPS's density 1 at d = 1 is m = pi/6).
  write_bytes(
      file("heavy.data"),
      head + "Atoms # sphere\n\n1 1 1 1 2.5 3.5 0\n2 1 1 1 7.5 1.5 0\n" + sphere_velocities);
  expect_input_error(
      [&] { read_lammps_data(file("heavy.data")); },
      {file("heavy.data").string() + ":11: ", "atom id 1", "unit mass", "density = 6 / (pi d^3)"});
  write_bytes(file("bond.data"),
              head + "Atoms # bond\n\n1 1 1 2.5 3.5 0\n2 1 1 7.5 1.5 0\n" + velocities);
  expect_input_error(
      [&] { read_lammps_data(file("bond.data")); },
      {file("bond.data").string() + ":11: ", "atom_style 'bond'", "atomic, sphere or full"});
}

TEST_F(LammpsDataTest, EveryBadFileNamesFileLineAndExpectation) {
  const std::vector<std::string> lines = lines_of(kFixture);
  const std::size_t atoms_header = line_of(lines, "144 atoms");
  const std::size_t ylo = line_of(lines, "-20 20 ylo yhi");
  const std::size_t atoms = line_of(lines, "Atoms");
  const std::size_t first = atoms + 2, second = atoms + 3;  // the first two atom lines
  const std::size_t velocities = line_of(lines, "Velocities");
  const std::size_t masses = line_of(lines, "Masses");
  // The first two atoms of the fixture ("2 1 x y 0 0 -1 0", "4 1 ...").
  auto atom = [&](std::size_t line, const std::string& id, const std::string& type,
                  const std::string& z) {
    std::istringstream w(lines[line - 1]);
    std::string i, t, x, y;
    w >> i >> t >> x >> y;
    return id + " " + type + " " + x + " " + y + " " + z + " 0 0 0";
  };
  struct Case {
    std::string name;
    std::map<std::size_t, std::string> replace;
    std::vector<std::size_t> erase;
    std::vector<std::string> message;  // besides the file name
  };
  const std::vector<Case> cases = {
      {"bad_header",
       {{atoms_header, "144 atomz"}},
       {},
       {fmt::format(":{}: ", atoms_header), "unknown header keyword 'atomz'", "'<N> atoms'"}},
      {"bad_count",
       {{atoms_header, "14x atoms"}},
       {},
       {fmt::format(":{}: ", atoms_header), "expected a header line", "got '14x atoms'"}},
      // counts that cannot fit in the file: refused before anything is allocated (100000000 took
      // 10 GB and 51 s, 9e18 asked std::vector for more than max_size, issue 23)
      {"huge_count",
       {{atoms_header, "100000000 atoms"}},
       {},
       {fmt::format(":{}: ", atoms_header), "'<N> atoms' says 100000000 atoms", "bytes"}},
      {"absurd_count",
       {{atoms_header, "9000000000000000000 atoms"}},
       {},
       {fmt::format(":{}: ", atoms_header), "says 9000000000000000000 atoms"}},
      {"no_atoms_section",
       {{atoms, "Nothing # atomic"}},
       {},
       {"the file ends after line", "no Atoms section",
        "expected a line 'Atoms' followed by the 144 atoms"}},
      {"duplicate_id",
       {{second, atom(first, "2", "1", "0")}},
       {},
       {fmt::format(":{}: ", second), "atom id 2 appears twice",
        fmt::format("first at line {}", first)}},
      {"id_gap",
       {{first, atom(first, "145", "1", "0")}},
       {},
       {fmt::format(":{}: ", first), "atom id 145 is outside 1..144", "without gaps"}},
      {"two_types",
       {{second, atom(second, "4", "2", "0")}},
       {},
       {fmt::format(":{}: ", second), "atom id 4 has type 2",
        fmt::format("(line {}) has type 1", first), "one atom type is expected"}},
      {"tilted",
       {{ylo + 2, "0.5 0 0 xy xz yz"}},
       {},
       {fmt::format(":{}: ", ylo + 2), "tilted (triclinic) box", "tilt factors 0 0 0"}},
      {"three_d",
       {{second, atom(second, "4", "1", "3.25")}},
       {},
       {fmt::format(":{}: ", second), "a three-dimensional system", "z = 3.25",
        "every particle has the same z and vz = 0"}},
      {"not_square",
       {{ylo, "-20 21 ylo yhi"}},
       {},
       {fmt::format(":{}-{}: ", ylo - 1, ylo), "40 x 41, not square", "square periodic box"}},
      {"heavy",
       {{masses + 2, "1 2"}},
       {},
       {fmt::format(":{}: ", masses + 2), "type 1 has mass 2", "mass 1 is expected"}},
      {"short_atoms",
       {},
       {first},
       {fmt::format(":{}: ", atoms), "the Atoms section has 143 entries",
        "expected one per atom, 144"}},
      {"bad_number",
       {{first, "2 1 -15.8x 19.6 0 0 -1 0"}},
       {},
       {fmt::format(":{}: ", first), "expected the x coordinate, got '-15.8x'"}},
      {"no_velocities",
       {{velocities, "Pair Coeffs # lj/cut"}},
       {},
       {"no Velocities section", "lines 'id vx vy vz'"}},
      // an image flag past int32 names the flag (it read as an atom 1e6 box lengths away)
      {"image_flag_past_int32",
       {{first, atom(first, "2", "1", "0").substr(0, atom(first, "2", "1", "0").size() - 6) +
                    " 3000000000 0 0"}},
       {},
       {fmt::format(":{}: ", first), "atom id 2 has image flags (3000000000, 0)",
        "beyond the 32-bit range"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path p = edited(c.name + ".data", c.replace, c.erase);
    std::vector<std::string> parts = c.message;
    parts.push_back(p.string());
    expect_input_error([&] { read_lammps_data(p); }, parts);
  }
}

TEST_F(LammpsDataTest, MissingFileAndDirectory) {
  expect_input_error([&] { read_lammps_data(file("nowhere.data")); },
                     {file("nowhere.data").string() + ": file not found"});
  expect_input_error([&] { read_lammps_data(dir_); }, {dir_.string(), "directory"});
}

}  // namespace
}  // namespace granmd::test
