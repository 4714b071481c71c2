// `granmd run` started from three-dimensional files of another writer: the LAMMPS-written 3D data
// file and dump (tests/io/data/lammps3d) start a 3D run with system.dimension = 3, its first
// trajectory frame the file's state (parsed here by hand); a file of the other dimension is
// refused before anything is written, naming initial.file and system.dimension; `granmd analyze`
// reads the dump as a bare 3D trajectory.
#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_support.hpp"
#include "granmd/analysis/analysis_file.hpp"
#include "granmd/core/particle_state.hpp"
#include "granmd/io/h5md_reader.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::quoted;

const fs::path kDir = fs::path(GRANMD_SOURCE_DIR) / "tests/io/data/lammps3d";
const fs::path kData = kDir / "gas3d.data";
const fs::path kDump = kDir / "gas3d.dump";
const fs::path kData2d = fs::path(GRANMD_SOURCE_DIR) / "tests/data/lammps/gas2d.data";

// The box of in.gas3d (`region box block -5 7 -6 6 -2 10`) and its 27 atoms.
constexpr double kL = 12.0;
constexpr std::array<double, 3> kLo{-5.0, -6.0, -2.0};
constexpr std::size_t kAtoms = 27;

CommandResult granmd_cmd(const std::string& args) {
  return testing::run_command(fmt::format("OMP_NUM_THREADS=1 {} {}", GRANMD_BINARY, args));
}

// A run of 20 steps from `file`, no elastic stage, its first trajectory frame the initial state.
std::string config_from(const fs::path& file, int dimension, const std::string& initial = "") {
  return fmt::format(R"([system]
dimension = {}
[initial]
file = "{}"
relax_time = 0.0
{}
[run]
duration = 0.01
[output]
trajectory_times = [0.0, 0.01]
progress = "never"
checkpoint_every = 0.0
[analysis]
enabled = false
)",
                     dimension, file.string(), initial);
}

// One particle as the file has it: x y z, vx vy vz, ix iy iz (0 where the file has none).
struct Row {
  std::array<double, 3> r, v;
  std::array<int, 3> image{0, 0, 0};
};

// The data file's Atoms (id type x y z ix iy iz) and Velocities (id vx vy vz), by id.
std::map<long, Row> data_rows(const fs::path& p) {
  std::map<long, Row> rows;
  std::istringstream in(testing::read_file(p));
  std::string section;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    if (std::isupper(static_cast<unsigned char>(line[0]))) {
      section = line.substr(0, line.find(' '));
      continue;
    }
    std::istringstream w(line);
    long id = 0;
    w >> id;
    if (section == "Atoms") {
      int type = 0;
      Row& row = rows[id];
      w >> type >> row.r[0] >> row.r[1] >> row.r[2] >> row.image[0] >> row.image[1] >> row.image[2];
    } else if (section == "Velocities") {
      Row& row = rows[id];
      w >> row.v[0] >> row.v[1] >> row.v[2];
    }
  }
  return rows;
}

// Frame `frame` of the dump (id type x y z vx vy vz ix iy iz), by id.
std::map<long, Row> dump_rows(const fs::path& p, std::size_t frame) {
  std::map<long, Row> rows;
  std::istringstream in(testing::read_file(p));
  std::size_t seen = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("ITEM: ATOMS", 0) != 0) continue;
    for (std::size_t a = 0; a < kAtoms && std::getline(in, line); ++a) {
      if (seen != frame) continue;
      std::istringstream w(line);
      long id = 0;
      int type = 0;
      Row row;
      w >> id >> type >> row.r[0] >> row.r[1] >> row.r[2] >> row.v[0] >> row.v[1] >> row.v[2] >>
          row.image[0] >> row.image[1] >> row.image[2];
      rows[id] = row;
    }
    ++seen;
  }
  return rows;
}

// The state a run started from `rows` writes as its first frame: LAMMPS id k + 1 is particle k,
// each coordinate moved by the box origin (the fixture's positions are inside the box).
void expect_started_from(const ParticleState& f, const std::map<long, Row>& rows) {
  EXPECT_EQ(f.dimension, 3);
  EXPECT_EQ(f.step, 0);
  EXPECT_EQ(f.box.length, kL);
  ASSERT_EQ(f.size(), kAtoms);
  ASSERT_EQ(rows.size(), kAtoms);
  ASSERT_EQ(f.z.size(), kAtoms);
  for (std::size_t k = 0; k < kAtoms; ++k) {
    SCOPED_TRACE(k);
    const Row& row = rows.at(static_cast<long>(k) + 1);
    EXPECT_EQ(f.x[k], row.r[0] - kLo[0]);
    EXPECT_EQ(f.y[k], row.r[1] - kLo[1]);
    EXPECT_EQ(f.z[k], row.r[2] - kLo[2]);
    EXPECT_EQ(f.vx[k], row.v[0]);
    EXPECT_EQ(f.vy[k], row.v[1]);
    EXPECT_EQ(f.vz[k], row.v[2]);
    EXPECT_EQ(f.image_x[k], row.image[0]);
    EXPECT_EQ(f.image_y[k], row.image[1]);
    EXPECT_EQ(f.image_z[k], row.image[2]);
  }
}

class Foreign3dInput : public testing::ScratchDirTest {
 protected:
  Foreign3dInput() : ScratchDirTest("foreign3d", "unused.toml", "") {}
  fs::path write_config(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    testing::write_file(p, text);
    return p;
  }
};

TEST_F(Foreign3dInput, ALammps3dDataFileStartsA3dRun) {
  const fs::path out = dir_ / "run";
  const fs::path cfg = write_config("data3d.toml", config_from(kData, 3));
  const CommandResult r = granmd_cmd(fmt::format("run {} --out {}", quoted(cfg), quoted(out)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<ParticleState> frames =
      read_h5md_written_frames(out / "trajectory.h5", 1 << 30);
  ASSERT_EQ(frames.size(), 2u);
  expect_started_from(frames.front(), data_rows(kData));
  // The run moved the spheres in z too (the 3D engine ran).
  EXPECT_EQ(frames.back().dimension, 3);
  EXPECT_EQ(frames.back().step, 20);
  EXPECT_NE(frames.back().z, frames.front().z);
  // The resolved config says what the file defined.
  const std::string config = testing::read_file(out / "config.toml");
  EXPECT_NE(config.find("n_particles = 27"), std::string::npos) << config;
  EXPECT_NE(config.find("dimension = 3"), std::string::npos) << config;
}

TEST_F(Foreign3dInput, ALammps3dDumpFrameChosenByTimeStartsA3dRun) {
  const fs::path out = dir_ / "run";
  const fs::path cfg = write_config("dump3d.toml", config_from(kDump, 3, "time = 5.0"));
  const CommandResult r = granmd_cmd(fmt::format("run {} --out {}", quoted(cfg), quoted(out)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<ParticleState> frames =
      read_h5md_written_frames(out / "trajectory.h5", 1 << 30);
  ASSERT_FALSE(frames.empty());
  expect_started_from(frames.front(), dump_rows(kDump, 1));  // t = 5: step 1000, the second frame
}

TEST_F(Foreign3dInput, AFileOfTheOtherDimensionIsRefusedNamingBothKeys) {
  struct Case {
    fs::path file;
    int dimension;
    std::string holds;
  };
  for (const Case& c : {Case{kData, 2, "holds a 3D state"}, Case{kData2d, 3, "holds a 2D state"}}) {
    SCOPED_TRACE(c.file.string());
    const fs::path out = dir_ / fmt::format("run{}", c.dimension);
    const fs::path cfg =
        write_config(fmt::format("d{}.toml", c.dimension), config_from(c.file, c.dimension));
    const CommandResult r = granmd_cmd(fmt::format("run {} --out {}", quoted(cfg), quoted(out)));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(fmt::format("initial.file = \"{}\"", c.file.string())),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find(c.holds), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(fmt::format("system.dimension = {}", c.dimension)), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(out));  // refused before the run directory is made
  }
}

// `granmd analyze` on the LAMMPS 3D dump alone: a bare 3D trajectory, every frame analysed on the
// M^3 lattice and reduced; T at each frame = <v^2>/3 of the dump's velocities (summed here).
TEST_F(Foreign3dInput, AnalyzeReadsTheLammps3dDumpAsA3dTrajectory) {
  const fs::path out = dir_ / "bare";
  const CommandResult r = granmd_cmd(
      fmt::format("analyze {} --out {} --set analysis.cell_side=3", quoted(kDump), quoted(out)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const analysis::Json s = analysis::Json::parse(testing::read_file(out / "summary.json"));
  EXPECT_EQ(s["kind"], "trajectory");
  EXPECT_EQ(s["system"]["dimension"], 3);
  EXPECT_EQ(s["system"]["N"], kAtoms);
  EXPECT_EQ(s["system"]["box_length"], kL);
  EXPECT_EQ(s["system"]["lattice_M"], 4);
  EXPECT_EQ(s["end"]["vortices"]["measured"], false);
  double sum = 0;
  for (const auto& [id, row] : dump_rows(kDump, 0))
    for (double c : row.v) sum += c * c;
  EXPECT_NEAR(s["temperature"]["T0"].get<double>(), sum / (3.0 * kAtoms), 1e-12);
}

}  // namespace
}  // namespace granmd
