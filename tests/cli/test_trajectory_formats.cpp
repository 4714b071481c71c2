// output.formats and `granmd export` on the real binary: a run writing trajectory.h5, .gsd and
// .xyz holds the same frames in all three; a run killed and restarted (and extended) ends with
// the same bytes in every format as one run straight through, no frame lost or doubled; export
// writes the run's own files again, atomically, and refuses bad input with exit code 2.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_support.hpp"
#include "granmd/io/gsd_trajectory.hpp"
#include "granmd/io/h5md.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::granmd;
using testing::quoted;
using testing::read_file;
using testing::run_command;
using testing::write_file;

// 2000 disks, dt = 5e-4: steps -200 .. 2000 (4000 when extended); checkpoints every 500 steps,
// frames at steps 0, 500, 1000, 2000 (and 3000, 4000 when extended).
const char* kConfig = R"(
[system]
n_particles = 2000
[friction]
mu = 0.2
[initial]
seed = 5
relax_time = 0.1
[run]
duration = 1.0
[output]
thermo_every = 0.05
trajectory_times = [0.0, 0.25, 0.5, 1.0, 1.5, 2.0]
checkpoint_every = 0.25
progress = "never"
formats = ["h5md", "gsd", "xyz"]
author = "Format Tester"
[analysis]
enabled = false
)";

class TrajectoryFormats : public testing::ScratchDirTest {
 protected:
  TrajectoryFormats() : ScratchDirTest("formats", "formats.toml", kConfig) {}
  CommandResult run(const fs::path& out, const std::string& extra = "",
                    const std::string& env = "") {
    return testing::granmd_run(config(), out, extra, env);
  }
};

// The frames of an extended XYZ file: per frame (step, time, x, y, vx, vy by id).
struct XyzFrame {
  long long step = 0;
  double time = 0;
  std::vector<double> x, y, vx, vy;
};
std::vector<XyzFrame> read_xyz(const fs::path& path) {
  std::ifstream in(path);
  std::vector<XyzFrame> frames;
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t n = std::stoul(line);
    XyzFrame f;
    std::getline(in, line);
    f.time = std::strtod(line.substr(line.find("Time=") + 5).c_str(), nullptr);
    f.step = std::strtoll(line.substr(line.find("Step=") + 5).c_str(), nullptr, 10);
    for (std::size_t k = 0; k < n; ++k) {
      std::getline(in, line);
      std::istringstream row(line);
      std::string species;
      double x, y, z, vx, vy;
      row >> species >> x >> y >> z >> vx >> vy;
      f.x.push_back(x), f.y.push_back(y), f.vx.push_back(vx), f.vy.push_back(vy);
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

// The three files of a run hold the same frames: XYZ bit for bit, GSD to float32.
void expect_same_frames(const fs::path& run) {
  const fs::path h5 = run / "trajectory.h5", gsd = run / "trajectory.gsd",
                 xyz = run / "trajectory.xyz";
  ASSERT_TRUE(fs::exists(h5) && fs::exists(gsd) && fs::exists(xyz)) << run;
  const int frames = h5md_frame_count(h5);
  ASSERT_EQ(gsd_frame_count(gsd), frames);
  const std::vector<XyzFrame> text = read_xyz(xyz);
  ASSERT_EQ(static_cast<int>(text.size()), frames);
  for (int f = 0; f < frames; ++f) {
    const ParticleState a = read_h5md_frame(h5, f), g = read_gsd_frame(gsd, f);
    EXPECT_EQ(g.step, a.step) << f;
    EXPECT_EQ(g.time, a.time) << f;
    EXPECT_EQ(g.dissipated, a.dissipated) << f;
    EXPECT_EQ(text[f].step, a.step) << f;
    EXPECT_EQ(text[f].time, a.time) << f;
    EXPECT_EQ(text[f].x, a.x) << f;
    EXPECT_EQ(text[f].vy, a.vy) << f;
    ASSERT_EQ(g.size(), a.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_NEAR(g.box.minimum_image(g.x[k] - a.x[k]), 0.0, 1e-5) << f << " " << k;
      EXPECT_EQ(g.vx[k], static_cast<double>(static_cast<float>(a.vx[k]))) << f << " " << k;
      // The image counts of both files give the same unwrapped position (a float32 fold at the
      // box edge moves one box length from the position to the count).
      EXPECT_NEAR(g.x[k] + g.image_x[k] * g.box.length, a.x[k] + a.image_x[k] * a.box.length, 1e-4)
          << f << " " << k;
      EXPECT_NEAR(g.y[k] + g.image_y[k] * g.box.length, a.y[k] + a.image_y[k] * a.box.length, 1e-4)
          << f << " " << k;
    }
  }
  // Disks near the edges cross it by t = 1: the counts are exercised, not all zero.
  const ParticleState last = read_h5md_frame(h5, frames - 1);
  EXPECT_TRUE(std::ranges::any_of(last.image_x, [](std::int32_t i) { return i != 0; }));
  EXPECT_TRUE(std::ranges::any_of(last.image_y, [](std::int32_t i) { return i != 0; }));
}

std::vector<std::int64_t> steps_of(const fs::path& h5) {
  std::vector<std::int64_t> steps;
  for (int f = 0; f < h5md_frame_count(h5); ++f) steps.push_back(read_h5md_frame(h5, f).step);
  return steps;
}

TEST_F(TrajectoryFormats, ARunWritesTheSameFramesInEveryFormat) {
  const fs::path out = dir_ / "run";
  const CommandResult r = run(out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(steps_of(out / "trajectory.h5"), (std::vector<std::int64_t>{0, 500, 1000, 2000}));
  expect_same_frames(out);
  EXPECT_FALSE(fs::exists(out / "trajectory.gsd.partial"));
  EXPECT_FALSE(fs::exists(out / "trajectory.xyz.partial"));
}

// Killed between checkpoints and on one, restarted, then extended by a second restart: every
// format ends as the same bytes as the run straight through to the same duration.
TEST_F(TrajectoryFormats, KilledAndRestartedRunsKeepTheSameFramesInEveryFormat) {
  const fs::path ref1 = dir_ / "straight1", ref2 = dir_ / "straight2";
  ASSERT_EQ(run(ref1).exit_code, 0);
  ASSERT_EQ(run(ref2, "--set run.duration=2.0").exit_code, 0);
  for (const int step : {700, 1000}) {
    const fs::path out = dir_ / fmt::format("killed-{}", step);
    CommandResult r = run(out, "", fmt::format("GRANMD_FAULT_AT_STEP={}", step));
    ASSERT_NE(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(out / "trajectory.gsd.partial"));
    EXPECT_FALSE(fs::exists(out / "trajectory.gsd"));
    r = granmd(fmt::format("run --restart {}", quoted(out)));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* name : {"trajectory.gsd", "trajectory.xyz"})
      EXPECT_TRUE(read_file(out / name) == read_file(ref1 / name))
          << step << ": " << name << " differs";
    EXPECT_EQ(steps_of(out / "trajectory.h5"), steps_of(ref1 / "trajectory.h5"));
    expect_same_frames(out);
    // Extended, killed once more on the way, restarted.
    r = run_command(
        fmt::format("env GRANMD_FAULT_AT_STEP=3300 {} run --restart {} --set run.duration=2.0",
                    GRANMD_BINARY, quoted(out)));
    ASSERT_NE(r.exit_code, 0) << r.output;
    r = granmd(fmt::format(
        "run --restart {} --set run.duration=2.0 --set 'output.author=\"Someone Else\"'",
        quoted(out)));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(read_file(out / "trajectory.gsd") == read_file(ref2 / "trajectory.gsd")) << step;
    EXPECT_TRUE(read_file(out / "trajectory.xyz") == read_file(ref2 / "trajectory.xyz")) << step;
    EXPECT_EQ(steps_of(out / "trajectory.h5"),
              (std::vector<std::int64_t>{0, 500, 1000, 2000, 3000, 4000}));
    expect_same_frames(out);
    EXPECT_NE(read_file(out / "trajectory.h5").find("Someone Else"), std::string::npos)
        << "output.author may change on a restart";
  }
}

TEST_F(TrajectoryFormats, ExportWritesTheRunsOwnFilesAgain) {
  const fs::path out = dir_ / "run";
  ASSERT_EQ(run(out).exit_code, 0);
  for (const char* format : {"gsd", "xyz"}) {
    const fs::path target = dir_ / fmt::format("exported.{}", format);
    const CommandResult r =
        granmd(fmt::format("export {} --format {} --out {}", quoted(out), format, quoted(target)));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(read_file(target) == read_file(out / fmt::format("trajectory.{}", format)))
        << format;
  }
  // A file as input: the output defaults to its name with the format's extension.
  fs::copy_file(out / "trajectory.h5", dir_ / "copy.h5");
  CommandResult r =
      granmd(fmt::format("export {} --format gsd --frames 0,-1", quoted(dir_ / "copy.h5")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(gsd_frame_count(dir_ / "copy.gsd"), 2);
  EXPECT_EQ(read_gsd_frame(dir_ / "copy.gsd", 0).step, 0);
  EXPECT_EQ(read_gsd_frame(dir_ / "copy.gsd", 1).step, 2000);
  // An existing output is replaced whole.
  r = granmd(fmt::format("export {} --format gsd --frames 2 --out {}", quoted(out),
                         quoted(dir_ / "copy.gsd")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(gsd_frame_count(dir_ / "copy.gsd"), 1);
  EXPECT_EQ(read_gsd_frame(dir_ / "copy.gsd", 0).step, 1000);
}

TEST_F(TrajectoryFormats, ExportErrorsAreClearAndLeaveNothingHalfWritten) {
  const fs::path out = dir_ / "run";
  ASSERT_EQ(run(out).exit_code, 0);
  write_file(dir_ / "keep.gsd", "an older output");
  const auto expect_error = [&](const std::string& args, const std::vector<std::string>& parts) {
    const CommandResult r = granmd(fmt::format("export {}", args));
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    for (const std::string& p : parts)
      EXPECT_NE(r.output.find(p), std::string::npos) << p << " not in\n" << r.output;
  };
  expect_error(fmt::format("{} --format gsd", quoted(dir_ / "nothing")),
               {"nothing", "no such run directory or file"});
  expect_error(fmt::format("{} --format pdb", quoted(out)), {"pdb", "gsd", "xyz"});
  write_file(dir_ / "garbage.h5", "not hdf5 at all");
  expect_error(fmt::format("{} --format xyz --out {}", quoted(dir_ / "garbage.h5"),
                           quoted(dir_ / "keep.gsd")),
               {"garbage.h5", "not an HDF5 file"});
  expect_error(
      fmt::format("{} --format gsd --frames 0,9 --out {}", quoted(out), quoted(dir_ / "keep.gsd")),
      {"--frames", "frame 9", "4 frame(s)"});
  expect_error(
      fmt::format("{} --format gsd --frames 1,x --out {}", quoted(out), quoted(dir_ / "keep.gsd")),
      {"'x' is not a frame index"});
  expect_error(fmt::format("{} --format gsd", quoted(dir_)), {"no trajectory.h5"});
  EXPECT_EQ(read_file(dir_ / "keep.gsd"), "an older output");
  EXPECT_FALSE(fs::exists(dir_ / "keep.gsd.partial"));
  // An unfinished run names its .partial.
  fs::rename(out / "trajectory.h5", out / "trajectory.h5.partial");
  expect_error(fmt::format("{} --format gsd", quoted(out)),
               {"has not finished", "trajectory.h5.partial"});
  // A frame with a negative step (an elastic-stage frame of another H5MD writer) cannot go into
  // GSD, whose step is unsigned, and the message says so; XYZ takes it.
  const fs::path negative = dir_ / "negative.h5";
  const CommandResult py = run_command(fmt::format(R"({} -c "
import h5py, numpy as np
with h5py.File('{}', 'w') as f:
    f['particles/all/box/edges'] = np.array([10.0, 10.0])
    f['particles/all/position/value'] = np.full((2, 3, 2), 1.0)
    f['particles/all/position/step'] = np.array([-10, 20])
    f['particles/all/velocity/value'] = np.zeros((2, 3, 2))
")",
                                                   GRANMD_PYTHON, negative.string()));
  ASSERT_EQ(py.exit_code, 0) << py.output;
  expect_error(fmt::format("{} --format gsd", quoted(negative)),
               {"negative.h5", "frame 0 has step -10", "unsigned"});
  EXPECT_FALSE(fs::exists(dir_ / "negative.gsd"));
  EXPECT_FALSE(fs::exists(dir_ / "negative.gsd.partial"));
  const CommandResult xyz = granmd(fmt::format("export {} --format xyz", quoted(negative)));
  EXPECT_EQ(xyz.exit_code, 0) << xyz.output;
  EXPECT_NE(read_file(dir_ / "negative.xyz").find("Step=-10 "), std::string::npos);
}

TEST_F(TrajectoryFormats, AnUnknownFormatInTheConfigIsRefusedBeforeTheRun) {
  const CommandResult r = run(dir_ / "bad", "--set 'output.formats=[\"h5md\", \"pdb\"]'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const char* part : {"output.formats[1]", "\"pdb\"", "\"h5md\"", "\"gsd\"", "\"xyz\""})
    EXPECT_NE(r.output.find(part), std::string::npos) << part << " not in\n" << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "config.toml"));
}

}  // namespace
}  // namespace granmd
