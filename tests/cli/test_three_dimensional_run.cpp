// `granmd run` with system.dimension = 3 on the real binary: spheres in a cube through the
// engine's 3D kernels, thermo.csv, the 3D H5MD trajectory and checkpoints; a run killed between
// checkpoints and restarted ends with the same thermo log, checkpoint and frames as a run done
// straight through; a bad 3D setting is refused before the run, naming the key (the analysis of
// 3D runs: test_three_dimensional_analysis.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_support.hpp"
#include "granmd/io/checkpoint.hpp"
#include "granmd/io/gsd_file.hpp"
#include "granmd/io/h5md.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using testing::granmd;
using testing::quoted;
using testing::read_file;
using testing::run_command;

// 3000 spheres at n = 0.1 R1^-3 (L = 31.1), dt = 5e-4: steps -200 .. 2000, checkpoints every
// 500 steps, frames at steps 0, 1000, 2000.
const char* kConfig = R"(
[system]
dimension = 3
n_particles = 3000
number_density = 0.1
[friction]
mu = 0.2
[initial]
seed = 4
relax_time = 0.1
[run]
duration = 1.0
[output]
thermo_every = 0.05
trajectory_times = [0.0, 0.5, 1.0]
checkpoint_every = 0.25
progress = "never"
formats = ["h5md", "gsd", "xyz"]
[analysis]
enabled = false
)";

class ThreeDimensionalRun : public testing::ScratchDirTest {
 protected:
  ThreeDimensionalRun() : ScratchDirTest("run3d", "three.toml", kConfig) {}
  testing::CommandResult run(const fs::path& out, const std::string& extra = "",
                             const std::string& env = "") {
    return testing::granmd_run(config(), out, extra, env);
  }
};

TEST_F(ThreeDimensionalRun, RunsSpheresInACubeAndWritesTheThreeDimensionalTrajectory) {
  const fs::path out = dir_ / "run";
  const auto r = run(out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<ParticleState> frames =
      read_h5md_written_frames(out / "trajectory.h5", 1 << 30);
  ASSERT_EQ(frames.size(), 3u);
  const double L = std::cbrt(3000 / 0.1);
  for (const ParticleState& f : frames) {
    EXPECT_EQ(f.dimension, 3);
    ASSERT_EQ(f.z.size(), 3000u);
    EXPECT_NEAR(f.box.length, L, 1e-9 * L);
    const auto [lo, hi] = std::minmax_element(f.z.begin(), f.z.end());
    EXPECT_GE(*lo, 0.0);
    EXPECT_LT(*hi, L);
    EXPECT_GT(*hi - *lo, 0.8 * L);  // spread through the cube
  }
  // T = <v^2>/3 of the last frame is the log's temperature at that step; W grew (friction).
  const ParticleState& last = frames.back();
  double v2 = 0;
  for (std::size_t i = 0; i < last.size(); ++i)
    v2 += last.vx[i] * last.vx[i] + last.vy[i] * last.vy[i] + last.vz[i] * last.vz[i];
  const std::vector<double> T = testing::csv_column(out / "thermo.csv", "temperature");
  const std::vector<double> W = testing::csv_column(out / "thermo.csv", "dissipated_energy");
  ASSERT_FALSE(T.empty());
  EXPECT_NEAR(T.back(), v2 / (3.0 * 3000), 1e-12 * T.back());
  EXPECT_GT(W.back(), 0.0);
  const Checkpoint c = read_checkpoint(out / "checkpoint.h5");
  EXPECT_EQ(c.state.dimension, 3);
  EXPECT_EQ(c.state.step, 2000);

  // GSD in HOOMD's 3D form: dimensions 3, the cube, (x, y, z) - L/2 in float32, the z images.
  const gsd::GsdFileReader g(out / "trajectory.gsd");
  ASSERT_EQ(g.frames(), 3u);
  EXPECT_EQ(g.read<std::uint8_t>(*g.find(2, "configuration/dimensions")).front(), 3);
  const float lf = static_cast<float>(L);
  EXPECT_EQ(g.read<float>(*g.find(2, "configuration/box")),
            (std::vector<float>{lf, lf, lf, 0, 0, 0}));
  const std::vector<float> p = g.read<float>(*g.find(2, "particles/position"));
  const std::vector<std::int32_t> im = g.read<std::int32_t>(*g.find(2, "particles/image"));
  for (std::size_t k = 0; k < last.size(); ++k) {
    const double z = last.z[k] - 0.5 * L;  // last is in id order (the H5MD reader's)
    EXPECT_NEAR(p[3 * k + 2] + (im[3 * k + 2] - last.image_z[k]) * L, z, 1e-4) << k;
  }
  // Extended XYZ: the cube, periodic in z, the third components.
  const std::string xyz = read_file(out / "trajectory.xyz");
  const double side = last.box.length;
  EXPECT_NE(xyz.find(fmt::format("Lattice=\"{} 0 0 0 {} 0 0 0 {}\"", side, side, side)),
            std::string::npos);
  EXPECT_NE(xyz.find("pbc=\"T T T\""), std::string::npos);
}

TEST_F(ThreeDimensionalRun, AKilledRunRestartsBitForBit) {
  const fs::path straight = dir_ / "straight", killed = dir_ / "killed";
  ASSERT_EQ(run(straight).exit_code, 0);
  auto r = run(killed, "", "GRANMD_FAULT_AT_STEP=1300");
  ASSERT_NE(r.exit_code, 0) << r.output;
  r = granmd(fmt::format("run --restart {}", quoted(killed)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(read_file(straight / "thermo.csv") == read_file(killed / "thermo.csv"));
  for (const char* name : {"trajectory.gsd", "trajectory.xyz"})  // rebuilt from trajectory.h5
    EXPECT_TRUE(read_file(straight / name) == read_file(killed / name)) << name;
  const Checkpoint a = read_checkpoint(straight / "checkpoint.h5");
  const Checkpoint b = read_checkpoint(killed / "checkpoint.h5");
  EXPECT_EQ(a.state.x, b.state.x);
  EXPECT_EQ(a.state.z, b.state.z);
  EXPECT_EQ(a.state.vz, b.state.vz);
  EXPECT_EQ(a.state.image_z, b.state.image_z);
  const auto fa = read_h5md_written_frames(straight / "trajectory.h5", 1 << 30);
  const auto fb = read_h5md_written_frames(killed / "trajectory.h5", 1 << 30);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t k = 0; k < fa.size(); ++k) {
    EXPECT_EQ(fa[k].step, fb[k].step);
    EXPECT_EQ(fa[k].z, fb[k].z);
    EXPECT_EQ(fa[k].vz, fb[k].vz);
    EXPECT_EQ(fa[k].image_z, fb[k].image_z);
  }
}

// A granmd 3D trajectory starts a 3D run (its last frame is the new run's first); a 2D run is
// refused that file, naming both keys.
TEST_F(ThreeDimensionalRun, StartsFromAThreeDimensionalTrajectory) {
  const fs::path first = dir_ / "first", second = dir_ / "second", flat = dir_ / "flat";
  ASSERT_EQ(run(first).exit_code, 0);
  const fs::path file = first / "trajectory.h5";
  auto r =
      run(second, fmt::format("--set initial.file={} --set initial.relax_time=0", quoted(file)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto before = read_h5md_written_frames(file, 1 << 30).back();
  const auto after = read_h5md_written_frames(second / "trajectory.h5", 1 << 30).front();
  EXPECT_EQ(after.dimension, 3);
  EXPECT_EQ(after.z, before.z);
  EXPECT_EQ(after.vz, before.vz);
  EXPECT_EQ(after.image_z, before.image_z);
  r = run(flat,
          fmt::format("--set initial.file={} --set initial.relax_time=0 --set system.dimension=2",
                      quoted(file)));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const char* part : {"initial.file", "3D state", "system.dimension = 2"})
    EXPECT_NE(r.output.find(part), std::string::npos) << part << "\n" << r.output;
}

TEST_F(ThreeDimensionalRun, BadThreeDimensionalSettingsAreRefusedNamingTheKey) {
  struct Case {
    std::string set;
    std::vector<std::string> message;
  };
  const std::vector<Case> cases = {
      {"--set system.dimension=4", {"system.dimension", "4", "2", "3"}},
      {"--set system.number_density=0.7", {"system.number_density", "volume fraction", "spheres"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.set);
    const fs::path out = dir_ / "refused";
    const auto r = run(out, c.set);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    for (const std::string& part : c.message)
      EXPECT_NE(r.output.find(part), std::string::npos) << part << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out / "thermo.csv"));
  }
}

}  // namespace
}  // namespace granmd
