// Input from others (issue 14): `granmd run` started from the LAMMPS-written fixtures
// (tests/data/lammps: a data file and a text dump), and `granmd analyze FILE --out DIR` on a
// bare trajectory: granmd's own trajectory.h5 (its frame analysis must equal the run's in-situ
// frames bit for bit) and the LAMMPS dump, with what needs thermo.csv skipped and said so.
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/io/gsd_trajectory.hpp"
#include "granmd/io/h5md_reader.hpp"
#include "granmd/io/lammps_data.hpp"
#include "granmd/io/lammps_dump.hpp"
#include "tiny_run.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::quoted;

const fs::path kData = fs::path(GRANMD_SOURCE_DIR) / "tests/data/lammps/gas2d.data";
const fs::path kDump = fs::path(GRANMD_SOURCE_DIR) / "tests/data/lammps/gas2d.dump";

CommandResult granmd_cmd(const std::string& args) {
  return testing::run_command(fmt::format("OMP_NUM_THREADS=1 {} {}", GRANMD_BINARY, args));
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(testing::read_file(p)); }

// A run of 20 steps from `file`, no elastic stage, its first trajectory frame the initial state.
std::string config_from(const fs::path& file, const std::string& extra = "") {
  return fmt::format(R"([initial]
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
                     file.string(), extra);
}

void expect_same_state(const ParticleState& a, const ParticleState& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.box.length, b.box.length);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.x[i], b.x[i]) << i;
    EXPECT_EQ(a.y[i], b.y[i]) << i;
    EXPECT_EQ(a.vx[i], b.vx[i]) << i;
    EXPECT_EQ(a.vy[i], b.vy[i]) << i;
  }
}

bool same_double(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}

// Two frame files hold the same tables, bit for bit.
void expect_same_frame_files(const fs::path& a, const fs::path& b) {
  const analysis::AnalysisFileContent fa = analysis::read_hdf5(a), fb = analysis::read_hdf5(b);
  EXPECT_EQ(fa.attributes, fb.attributes);
  ASSERT_EQ(fa.tables.size(), fb.tables.size());
  for (const analysis::Table& ta : fa.tables) {
    const analysis::Table* tb = fb.find(ta.name);
    ASSERT_NE(tb, nullptr) << ta.name;
    ASSERT_EQ(ta.columns.size(), tb->columns.size()) << ta.name;
    for (const auto& c : ta.columns) {
      const analysis::Column* cb = tb->find_column(c.name);
      ASSERT_NE(cb, nullptr) << ta.name << "/" << c.name;
      ASSERT_EQ(c.values.size(), cb->values.size()) << ta.name << "/" << c.name;
      for (std::size_t i = 0; i < c.values.size(); ++i)
        EXPECT_TRUE(same_double(c.values[i], cb->values[i]))
            << ta.name << "/" << c.name << "[" << i << "]";
    }
    for (const auto& s : ta.scalars) {
      const analysis::Scalar* sb = tb->find_scalar(s.name);
      ASSERT_NE(sb, nullptr) << ta.name << "/" << s.name;
      EXPECT_TRUE(same_double(s.value, sb->value)) << ta.name << "/" << s.name;
    }
  }
}

class ForeignCli : public ::testing::Test {
 protected:
  static fs::path root() {
    return fs::temp_directory_path() /
           fmt::format("granmd_foreign_cli_{}", static_cast<long>(::getpid()));
  }
  static void SetUpTestSuite() {
    fs::remove_all(root());
    fs::create_directories(root());
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root(), ec);
  }
  static fs::path write_config(const std::string& name, const std::string& text) {
    const fs::path p = root() / name;
    testing::write_file(p, text);
    return p;
  }
};

TEST_F(ForeignCli, LammpsDataFileStartsARun) {
  const fs::path cfg = write_config("data.toml", config_from(kData));
  const fs::path out = root() / "from_data";
  const CommandResult r = granmd_cmd(fmt::format("run {} --out {}", quoted(cfg), quoted(out)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // N and the box come from the file and the resolved configuration says so.
  const std::string config = testing::read_file(out / "config.toml");
  EXPECT_NE(config.find("n_particles = 144"), std::string::npos) << config;
  EXPECT_NE(config.find("box_length = 40.0"), std::string::npos) << config;
  const ParticleState first = read_h5md_frame(out / "trajectory.h5", 0);
  EXPECT_EQ(first.step, 0);
  expect_same_state(first, read_lammps_data(kData));
}

// A FIFO blocks in open until a writer comes and /dev/zero never ends: both hung `granmd run`
// (issue 23). Only regular files are read: exit 2 at once, naming the file, nothing written.
TEST_F(ForeignCli, SpecialFilesAreRefusedAtOnce) {
  const fs::path fifo = root() / "state.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const fs::path& special : {fifo, fs::path("/dev/zero")}) {
    for (const std::string format : {"", "format = \"lammps-data\"\n"}) {
      const fs::path cfg = write_config("special.toml", config_from(special, format));
      const fs::path out = root() / "from_special";
      const CommandResult r =
          testing::run_command(fmt::format("OMP_NUM_THREADS=1 timeout 20 {} run {} --out {}",
                                           GRANMD_BINARY, quoted(cfg), quoted(out)));
      EXPECT_EQ(r.exit_code, 2) << special << " " << format << r.output;  // not 124: no hang
      EXPECT_NE(r.output.find(special.string() + ": not a regular file"), std::string::npos)
          << r.output;
      EXPECT_FALSE(fs::exists(out / "config.toml"))
          << "nothing is written before the input is read";
    }
    const CommandResult a = testing::run_command(
        fmt::format("OMP_NUM_THREADS=1 timeout 20 {} analyze {} --out {}", GRANMD_BINARY,
                    quoted(special), quoted(root() / "analyze_special")));
    EXPECT_EQ(a.exit_code, 2) << a.output;
  }
}

TEST_F(ForeignCli, LammpsDumpFrameChosenByTimeOrIndexStartsARun) {
  const auto index = index_lammps_dump(kDump);
  const fs::path by_time = write_config("dump_time.toml", config_from(kDump, "time = 3.0"));
  CommandResult r =
      granmd_cmd(fmt::format("run {} --out {}", quoted(by_time), quoted(root() / "dump_t")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_state(read_h5md_frame(root() / "dump_t" / "trajectory.h5", 0),
                    read_lammps_dump_frame(kDump, index[3]));
  const fs::path by_index =
      write_config("dump_frame.toml", config_from(kDump, "frame = 1\nformat = \"lammps-dump\""));
  r = granmd_cmd(fmt::format("run {} --out {}", quoted(by_index), quoted(root() / "dump_f")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_state(read_h5md_frame(root() / "dump_f" / "trajectory.h5", 0),
                    read_lammps_dump_frame(kDump, index[1]));
  // Both keys, a frame that is not there, a time that is not there: exit 2, naming them.
  r = granmd_cmd(fmt::format("run {} --out {} --set initial.frame=2", quoted(by_time),
                             quoted(root() / "bad")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("initial.frame = 2 and initial.time = 3.0 are both set"),
            std::string::npos)
      << r.output;
  r = granmd_cmd(fmt::format("run {} --out {} --set initial.frame=7", quoted(by_index),
                             quoted(root() / "bad")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("frame 7 requested (initial.frame = 7), but the file has 5 frame(s)"),
            std::string::npos)
      << r.output;
  r = granmd_cmd(fmt::format("run {} --out {} --set initial.time=3.5", quoted(by_time),
                             quoted(root() / "bad")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(kDump.string() + ": no frame at time 3.5"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(root() / "bad" / "config.toml"))
      << "a run that cannot start wrote its directory";
}

TEST_F(ForeignCli, GsdWrittenByHoomdsLibraryStartsARun) {
  // two frames written by python3-gsd the way HOOMD-blue writes them: positions centred in
  // [-L/2, L/2), float32, no granmd log chunks (so steps, not times)
  const fs::path gsd_file = root() / "hoomd.gsd";
  const fs::path script = root() / "write_gsd.py";
  testing::write_file(script, fmt::format(R"(import numpy as np, gsd.hoomd
L, n = 24.0, 100
g = np.arange(10) * 2.4 - L / 2 + 0.3
x, y = np.meshgrid(g, g)
Frame = getattr(gsd.hoomd, "Frame", None) or gsd.hoomd.Snapshot  # gsd >= 3 / Debian 12 gsd 2.7
with gsd.hoomd.open(name={}, mode="wb") as f:
    for step in (0, 500):
        s = Frame()
        s.configuration.step = step
        s.configuration.dimensions = 2
        s.configuration.box = [L, L, 0, 0, 0, 0]
        s.particles.N = n
        s.particles.types = ["A"]
        pos = np.zeros((n, 3), np.float32)
        pos[:, 0] = x.ravel() + 0.01 * step / 500
        pos[:, 1] = y.ravel()
        s.particles.position = pos
        vel = np.zeros((n, 3), np.float32)
        vel[:, 0] = np.linspace(-1, 1, n) * (1 + step / 500)  # each frame its own (gsd omits a chunk equal to frame 0's)
        s.particles.velocity = vel
        f.append(s)
)",
                                          quoted(gsd_file)));
  ASSERT_EQ(testing::run_command(fmt::format("{} {}", GRANMD_PYTHON, quoted(script))).exit_code, 0);
  const fs::path cfg = write_config("gsd.toml", config_from(gsd_file, "frame = 1"));
  CommandResult r =
      granmd_cmd(fmt::format("run {} --out {}", quoted(cfg), quoted(root() / "from_gsd")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const ParticleState first = read_h5md_frame(root() / "from_gsd" / "trajectory.h5", 0);
  ASSERT_EQ(first.size(), 100u);
  EXPECT_EQ(first.box.length, 24.0);
  expect_same_state(first, read_gsd_frame(gsd_file, 1));
  EXPECT_NEAR(first.x[0], 0.31, 2e-6);  // -L/2 + 0.31 as float32, shifted by L/2 into [0, L)
  EXPECT_FLOAT_EQ(first.vx[99], 2.0f);
  // the file records steps only: a time cannot pick a frame, and the message says why
  r = granmd_cmd(fmt::format("run {} --out {} --set initial.time=1",
                             quoted(write_config("gsd_t.toml", config_from(gsd_file))),
                             quoted(root() / "bad_gsd")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("records no times"), std::string::npos) << r.output;
  // granmd analyze on the same file: its frames' times are their steps (it refused the file:
  // "frame 1 is step 500 at t = 0, after step 0 at t = 0", issue 23)
  r = granmd_cmd(
      fmt::format("analyze {} --out {}", quoted(gsd_file), quoted(root() / "gsd_analysis")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json summary = read_json(root() / "gsd_analysis" / "summary.json");
  EXPECT_EQ(summary["end"]["time"].get<double>(), 500.0) << summary.dump(1);
}

TEST_F(ForeignCli, AnalyzeOwnTrajectoryFileEqualsTheRunsFrames) {
  const fs::path cfg = write_config("tiny.toml", testing::kTinyRunConfig);
  const fs::path run = root() / "tiny";
  CommandResult r = granmd_cmd(fmt::format("run {} --out {}", quoted(cfg), quoted(run)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path bare = root() / "tiny_bare";
  r = granmd_cmd(fmt::format("analyze {} --out {}", quoted(run / "trajectory.h5"), quoted(bare)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The frames of trajectory.h5 (t = 0, 1, 10, 12) analysed as the run analysed them in situ.
  const auto files = analysis::list_frame_files(bare / "analysis");
  ASSERT_EQ(files.size(), 4u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    ASSERT_TRUE(fs::exists(run / "analysis" / f.filename()));
    expect_same_frame_files(run / "analysis" / f.filename(), f);
  }
  // What needs thermo.csv is skipped, in the log and in summary.json; T(t) is the frames'.
  EXPECT_NE(r.output.find("note: skipped (no thermo.csv: bare trajectory)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("R1 = 1 length unit of the file (assumed"), std::string::npos)
      << r.output;
  const nlohmann::json s = read_json(bare / "summary.json");
  EXPECT_EQ(s["kind"], "trajectory");
  EXPECT_EQ(s["source"]["format"], "h5md");
  EXPECT_EQ(s["skipped"]["haff"],
            "no thermo.csv: bare trajectory (Haff's fit is made on the thermo series)");
  EXPECT_TRUE(s["skipped"].contains("crossover"));
  EXPECT_FALSE(s["haff"]["ok"].get<bool>());
  EXPECT_EQ(s["system"]["N"], 3000);
  const analysis::AnalysisFileContent h5 = analysis::read_hdf5(bare / "analysis.h5");
  EXPECT_EQ(h5.column("temperature", "t"), (std::vector<double>{0.0, 1.0, 10.0, 12.0}));
  EXPECT_EQ(h5.column("temperature", "T").front(),
            analysis::read_hdf5(run / "analysis" / files.front().filename())
                .scalar("velocity/stats", "T"));
  EXPECT_EQ(h5.column("lengths", "growth_fit").size(), 4u);
  EXPECT_NE(h5.find("temperature")->definition.find("no thermo.csv"), std::string::npos);
}

TEST_F(ForeignCli, AnalyzeLammpsDump) {
  const fs::path out = root() / "dump_bare";
  CommandResult r = granmd_cmd(fmt::format("analyze {} --out {}", quoted(kDump), quoted(out)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(analysis::list_frame_files(out / "analysis").size(), 5u);
  nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s["source"]["format"], "lammps-dump");
  EXPECT_EQ(s["system"]["box_length"], 40.0);
  EXPECT_EQ(s["system"]["N"], 144);
  EXPECT_TRUE(s["system"]["mu"].is_null());
  EXPECT_TRUE(s["skipped"].contains("haff"));
  EXPECT_EQ(s["analysis_times"], 5);
  // In units of a disk diameter of 2 file units: the box is 20 R1.
  r = granmd_cmd(fmt::format("analyze {} --out {} --set potential.r1=2 --set analysis.cell_side=5",
                             quoted(kDump), quoted(out)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  s = read_json(out / "summary.json");
  EXPECT_EQ(s["system"]["box_length"], 20.0);
  EXPECT_EQ(s["system"]["lattice_M"], 4);
  EXPECT_NE(s["source"]["length_unit"].get<std::string>().find("R1 = 2 length units of the file"),
            std::string::npos);
  // Keys of a simulation mean nothing for a file; a file needs --out; an ensemble takes
  // directories.
  r = granmd_cmd(
      fmt::format("analyze {} --out {} --set friction.mu=0.2", quoted(kDump), quoted(out)));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--set friction.mu=0.2: a trajectory file takes only"), std::string::npos)
      << r.output;
  r = granmd_cmd(fmt::format("analyze {}", quoted(kDump)));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("give --out DIR"), std::string::npos) << r.output;
  r = granmd_cmd(fmt::format("analyze {} {} --out {}", quoted(kDump), quoted(kData), quoted(out)));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is a file; an ensemble is made of run directories"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace granmd
