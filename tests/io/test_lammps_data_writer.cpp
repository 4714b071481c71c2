// The LAMMPS data file writer (`granmd export --format lammps-data`): what it writes reads back
// through granmd's own LAMMPS data reader bit for bit (positions, velocities, image counts, ids,
// box, 2D or 3D), its lines are LAMMPS's atom_style atomic layout, and it is written atomically.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "granmd/io/lammps_data.hpp"
#include "granmd/io/lammps_data_writer.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

constexpr double kLength = 12.5;
constexpr std::size_t kN = 40;

// A 2D state in shuffled memory order with the values a text format could lose: -0, the smallest
// denormal, 1e308, 0.1 (no short binary form), a position at 0, huge image counts.
ParticleState awkward_state() {
  ParticleState s = shuffled_state(kN, kLength, 11);
  s.vx[0] = -0.0;
  s.vy[1] = std::numeric_limits<double>::denorm_min();
  s.vx[2] = 1e308;
  s.x[3] = 0.1;
  s.y[4] = 0.0;
  s.x[5] = std::nextafter(kLength, 0.0);  // the largest position inside [0, L)
  s.step = 12345;
  s.time = 6.25;
  return s;
}

ParticleState three_dimensional_state() {
  ParticleState s;
  s.dimension = 3;
  s.box = Box(kLength);
  s.resize(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    s.id[i] = static_cast<std::int64_t>((i * 7) % kN);  // 7 and 40 coprime: a permutation
    s.x[i] = kLength * static_cast<double>(i) / kN;
    s.y[i] = std::fmod(0.37 * static_cast<double>(i * i), kLength);
    s.z[i] = std::fmod(1.0 / 3.0 + 0.91 * static_cast<double>(i), kLength);
    s.vx[i] = 0.1 * static_cast<double>(i) - 2;
    s.vy[i] = 1.0 / (1.0 + static_cast<double>(i));
    s.vz[i] = -std::sqrt(static_cast<double>(i) + 0.5);
    s.image_x[i] = static_cast<std::int32_t>(i % 3) - 1;
    s.image_y[i] = 7;
    s.image_z[i] = -static_cast<std::int32_t>(i);
  }
  return s;
}

// The rows of a section, id -> the numbers after it, parsed by hand with strtod (istream's >>
// refuses the denormals this test writes).
std::map<long, std::vector<double>> rows_of(const std::vector<std::string>& lines,
                                            const std::string& section) {
  std::map<long, std::vector<double>> rows;
  std::size_t i = line_of(lines, section);  // 1-based: the index of the line after it
  for (++i; i < lines.size() && (rows.empty() || !lines[i].empty()); ++i) {
    if (lines[i].empty()) continue;
    std::istringstream words(lines[i]);
    long id = 0;
    words >> id;
    std::vector<double>& row = rows[id];
    for (std::string w; words >> w;) row.push_back(std::strtod(w.c_str(), nullptr));
  }
  return rows;
}

// `read` (id order, as read_lammps_data gives it) holds `written` bit for bit.
void expect_same_state(const ParticleState& read, const ParticleState& written) {
  ASSERT_EQ(read.size(), written.size());
  ASSERT_EQ(read.dimension, written.dimension);
  EXPECT_EQ(read.box.length, written.box.length);
  EXPECT_EQ(read.box.inv_length, written.box.inv_length);
  for (std::size_t i = 0; i < written.size(); ++i) {
    const auto k = static_cast<std::size_t>(written.id[i]);
    SCOPED_TRACE(fmt::format("id {}", k));
    EXPECT_EQ(read.id[k], static_cast<std::int64_t>(k));
    EXPECT_EQ(bits(read.x[k]), bits(written.x[i])) << read.x[k] << " vs " << written.x[i];
    EXPECT_EQ(bits(read.y[k]), bits(written.y[i]));
    EXPECT_EQ(bits(read.vx[k]), bits(written.vx[i])) << read.vx[k] << " vs " << written.vx[i];
    EXPECT_EQ(bits(read.vy[k]), bits(written.vy[i]));
    EXPECT_EQ(read.image_x[k], written.image_x[i]);
    EXPECT_EQ(read.image_y[k], written.image_y[i]);
    if (written.dimension == 3) {
      EXPECT_EQ(bits(read.z[k]), bits(written.z[i]));
      EXPECT_EQ(bits(read.vz[k]), bits(written.vz[i]));
      EXPECT_EQ(read.image_z[k], written.image_z[i]);
    }
  }
}

using LammpsDataWriterTest = IoTest;

TEST_F(LammpsDataWriterTest, A2dStateReadsBackBitForBit) {
  const ParticleState s = awkward_state();
  const fs::path path = file("state.data");
  write_lammps_data(path, s, "9.9", "run/trajectory.h5 frame 3");
  const ParticleState read = read_lammps_data(path);
  EXPECT_EQ(read.dimension, 2);  // z = 0, vz = 0 in a thin z box: LAMMPS's `dimension 2`
  expect_same_state(read, s);
}

TEST_F(LammpsDataWriterTest, A3dStateReadsBackBitForBit) {
  const ParticleState s = three_dimensional_state();
  const fs::path path = file("state.data");
  write_lammps_data(path, s, "9.9", "x");
  expect_same_state(read_lammps_data(path), s);
}

TEST_F(LammpsDataWriterTest, TheLinesAreLammpsAtomStyleAtomic) {
  const ParticleState s = awkward_state();
  const fs::path path = file("state.data");
  write_lammps_data(path, s, "9.9", "run/trajectory.h5 frame 3");
  const std::vector<std::string> lines = lines_of(path);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(
      lines[0].rfind(
          "LAMMPS data file from granmd 9.9: run/trajectory.h5 frame 3, step 12345, t = 6.25 tau",
          0),
      0u)
      << lines[0];
  for (const std::string& expected :
       {fmt::format("{} atoms", kN), std::string("1 atom types"),
        fmt::format("0 {} xlo xhi", kLength), fmt::format("0 {} ylo yhi", kLength),
        std::string("-0.5 0.5 zlo zhi"), std::string("Masses"), std::string("1 1"),
        std::string("Atoms # atomic"), std::string("Velocities")})
    EXPECT_NE(std::find(lines.begin(), lines.end(), expected), lines.end()) << expected;
  // Rows by hand (io_test_support's parser, not the reader): LAMMPS id = granmd id + 1, in id
  // order, "id type x y z ix iy iz" and "id vx vy vz".
  const auto atoms = rows_of(lines, "Atoms");
  const auto velocities = rows_of(lines, "Velocities");
  ASSERT_EQ(atoms.size(), kN);
  ASSERT_EQ(velocities.size(), kN);
  const std::size_t first_atom = line_of(lines, "Atoms") + 2;
  for (std::size_t i = 0; i < kN; ++i) {
    const long lammps_id = static_cast<long>(s.id[i]) + 1;
    EXPECT_EQ(lines.at(first_atom - 1 + static_cast<std::size_t>(s.id[i]))
                  .rfind(fmt::format("{} 1 ", lammps_id), 0),
              0u);
    const std::vector<double>& a = atoms.at(lammps_id);
    ASSERT_EQ(a.size(), 7u);
    EXPECT_EQ(a[0], 1.0);  // the one type
    EXPECT_EQ(bits(a[1]), bits(s.x[i]));
    EXPECT_EQ(bits(a[2]), bits(s.y[i]));
    EXPECT_EQ(a[3], 0.0);
    EXPECT_EQ(a[4], s.image_x[i]);
    EXPECT_EQ(a[5], s.image_y[i]);
    EXPECT_EQ(a[6], 0.0);
    const std::vector<double>& v = velocities.at(lammps_id);
    ASSERT_EQ(v.size(), 3u);
    EXPECT_EQ(bits(v[0]), bits(s.vx[i]));
    EXPECT_EQ(bits(v[1]), bits(s.vy[i]));
    EXPECT_EQ(v[2], 0.0);
  }
}

TEST_F(LammpsDataWriterTest, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  const fs::path path = file("state.data");
  write_bytes(path, "old content\n");
  ParticleState bad = awkward_state();
  bad.id[1] = bad.id[0];  // not a permutation
  EXPECT_THROW(write_lammps_data(path, bad, "9.9", "x"), std::invalid_argument);
  EXPECT_EQ(read_text(path), "old content\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"state.data"});
  EXPECT_THROW(write_lammps_data(file("missing/state.data"), awkward_state(), "9.9", "x"),
               std::system_error);
  EXPECT_EQ(listing(), std::vector<std::string>{"state.data"});
  // A good write replaces it whole.
  write_lammps_data(path, awkward_state(), "9.9", "x");
  expect_same_state(read_lammps_data(path), awkward_state());
  EXPECT_EQ(listing(), std::vector<std::string>{"state.data"});
}

}  // namespace
}  // namespace granmd::test
