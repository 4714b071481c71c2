// `granmd export --format lammps-data` and `--format h5md --h5md-box 3d` on the real binary: a
// frame of a run as a LAMMPS data file that granmd's own LAMMPS reader gives back bit for bit, the
// H5MD flavour with a 3D box read back as the run's own 2D frames, and the errors (exit code 2,
// nothing written). OVITO and MDAnalysis open both in tests/interop/.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "cli_support.hpp"
#include "granmd/io/h5md.hpp"
#include "granmd/io/lammps_data.hpp"
#include "granmd/io/trajectory_formats.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::granmd;
using testing::quoted;
using testing::read_file;
using testing::write_file;

// 1000 disks, frames at t = 0, 0.5, 1 (steps 0, 1000, 2000 at dt = 5e-4).
const char* kConfig = R"(
[system]
n_particles = 1000
[friction]
mu = 0.2
[initial]
seed = 3
relax_time = 0.1
[run]
duration = 1.0
[output]
thermo_every = 0.1
trajectory_times = [0.0, 0.5, 1.0]
checkpoint_every = 0.0
progress = "never"
[analysis]
enabled = false
)";

class ExportFormats : public testing::ScratchDirTest {
 protected:
  ExportFormats() : ScratchDirTest("export", "export.toml", kConfig) {}
  void SetUp() override {
    ScratchDirTest::SetUp();
    run_ = dir_ / "run";
    const CommandResult r = testing::granmd_run(config(), run_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  fs::path run_;
};

// Same state, bit for bit: ids, positions, velocities, image counts, box, dimension.
void expect_same_state(const ParticleState& a, const ParticleState& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.dimension, b.dimension);
  EXPECT_EQ(a.box.length, b.box.length);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a.id[k], b.id[k]);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.x[k]), std::bit_cast<std::uint64_t>(b.x[k])) << k;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.y[k]), std::bit_cast<std::uint64_t>(b.y[k])) << k;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.vx[k]), std::bit_cast<std::uint64_t>(b.vx[k])) << k;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.vy[k]), std::bit_cast<std::uint64_t>(b.vy[k])) << k;
    EXPECT_EQ(a.image_x[k], b.image_x[k]) << k;
    EXPECT_EQ(a.image_y[k], b.image_y[k]) << k;
  }
}

TEST_F(ExportFormats, ALammpsDataFileOfAFrameReadsBackBitForBit) {
  const fs::path trajectory = run_ / "trajectory.h5";
  // Default: the last frame, named after its step, in the run directory.
  CommandResult r = granmd(fmt::format("export {} --format lammps-data", quoted(run_)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const ParticleState last = read_h5md_frame(trajectory, -1);
  ASSERT_EQ(last.step, 2000);
  const fs::path data = run_ / "state_2000.data";
  ASSERT_TRUE(fs::exists(data)) << r.output;
  expect_same_state(read_lammps_data(data), last);
  EXPECT_NE(read_file(data).find("Atoms # atomic"), std::string::npos);
  // --frame K picks another one; the image counts are exercised (disks crossed the edges by t = 1).
  r = granmd(fmt::format("export {} --format lammps-data --frame 1 --out {}", quoted(run_),
                         quoted(dir_ / "f1.data")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_state(read_lammps_data(dir_ / "f1.data"), read_h5md_frame(trajectory, 1));
  EXPECT_TRUE(std::ranges::any_of(last.image_x, [](std::int32_t i) { return i != 0; }));
  // Continuing from it: the file is a valid initial.file (granmd's LAMMPS reader, as LAMMPS's
  // read_data).
  r = testing::granmd_run(
      config(), dir_ / "continued",
      fmt::format(
          "--set initial.file={} --set run.duration=0.01 --set 'output.trajectory_times=[0.0]'",
          quoted(data)));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(ExportFormats, TheH5mdFlavourWithA3dBoxHoldsTheRunsFrames) {
  const fs::path trajectory = run_ / "trajectory.h5";
  const CommandResult r =
      granmd(fmt::format("export {} --format h5md --h5md-box 3d", quoted(run_)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path flat = run_ / "trajectory_3d.h5";
  ASSERT_EQ(h5md_frame_count(flat), 3);
  for (int f = 0; f < 3; ++f) {
    const ParticleState a = read_h5md_frame(flat, f), b = read_h5md_frame(trajectory, f);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.time, b.time);
    EXPECT_EQ(a.dissipated, b.dissipated);
    expect_same_state(a, b);
  }
}

TEST_F(ExportFormats, TheH5mdDefaultIsGranmdsLayoutForASubsetOfFrames) {
  const fs::path trajectory = run_ / "trajectory.h5";
  const CommandResult r =
      granmd(fmt::format("export {} --format h5md --frames 0,-1", quoted(run_)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path copy = run_ / "trajectory_2d.h5";
  ASSERT_EQ(h5md_frame_count(copy), 2);
  for (const auto& [k, f] : {std::pair{0, 0}, std::pair{1, 2}}) {
    const ParticleState a = read_h5md_frame(copy, k), b = read_h5md_frame(trajectory, f);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.time, b.time);
    expect_same_state(a, b);
  }
}

TEST_F(ExportFormats, ErrorsAreClearAndWriteNothing) {
  write_file(dir_ / "keep.data", "an older output");
  const auto expect_error = [&](const std::string& args, const std::vector<std::string>& parts) {
    const CommandResult r = granmd(fmt::format("export {} {}", quoted(run_), args));
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    for (const std::string& p : parts)
      EXPECT_NE(r.output.find(p), std::string::npos) << p << " not in\n" << r.output;
  };
  expect_error(
      fmt::format("--format lammps-data --frames 0,1 --out {}", quoted(dir_ / "keep.data")),
      {"one state", "--frame K"});
  expect_error(fmt::format("--format lammps-data --frame 7 --out {}", quoted(dir_ / "keep.data")),
               {"frame 7", "3 frame(s)"});
  expect_error("--format gsd --h5md-box 3d", {"--h5md-box 3d", "only for --format h5md"});
  expect_error("--format h5md --h5md-box 4d", {"--h5md-box 4d", "2d", "3d"});
  expect_error("--format pdb", {"pdb", "gsd", "xyz", "h5md", "lammps-data"});
  // The list is the registry's: every format with a writer, with its title; a format granmd only
  // reads (a LAMMPS dump) is not one export writes.
  std::vector<std::string> writable;
  for (const TrajectoryFormatFacts& f : kTrajectoryFormatFacts)
    if (export_writes(f)) writable.push_back(fmt::format("{} ({}: ", f.name, f.title));
  ASSERT_EQ(writable.size(), 4u);
  expect_error("--format pdb", writable);
  expect_error("--format lammps-dump", {"--format lammps-dump: unknown format"});
  expect_error(fmt::format("--format h5md --out {}", quoted(run_ / "trajectory.h5")),
               {"that is the input file"});
  EXPECT_EQ(read_file(dir_ / "keep.data"), "an older output");
  EXPECT_FALSE(fs::exists(run_ / "trajectory.gsd"));
  EXPECT_FALSE(fs::exists(run_ / "trajectory_4d.h5"));
}

}  // namespace
}  // namespace granmd
