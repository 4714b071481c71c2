// Kill-at-random tests of the commands that write (issue 23, "What to build"): `granmd run`, `run
// --restart`, `export` and `reproduce` are killed (SIGKILL) or asked to stop (SIGTERM) at random
// moments; the directory must then hold the old result or the new one, never a mix, and the next
// command (a restart where there is a checkpoint, else the same command again) must succeed
// and give what an uninterrupted command gives. (`analyze`: test_kill_reduction.cpp and
// test_kill_posthoc.cpp.) The signals go to the command's whole process group (timeout(1)
// without --foreground), as a batch system's would.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_support.hpp"
#include "tiny_run.hpp"

namespace granmd::testing {
namespace {

namespace fs = std::filesystem;

double seconds_of(const std::function<void()>& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// `command` under timeout(1): signal `sig` after `after` seconds.
CommandResult killed(const std::string& sig, double after, const std::string& command) {
  return run_command(fmt::format("timeout -s {} {:.3f} {}", sig, after, command));
}

// A file's text with `dir`'s path taken out (summary.json and runs.csv name their directories).
std::string comparable(const fs::path& file, const fs::path& dir) {
  std::string text = read_file(file);
  for (std::size_t at; (at = text.find(dir.string())) != std::string::npos;)
    text.replace(at, dir.string().size(), "DIR");
  return text;
}

// The tiny run with a checkpoint every 2 time units, so that a kill finds one to continue from.
std::string checkpointed_config() {
  std::string text = kTinyRunConfig;
  const std::string from = "checkpoint_every = 0.0", to = "checkpoint_every = 2.0";
  text.replace(text.find(from), from.size(), to);
  return text;
}

// The run's final outputs (its own and its reduction's) that a complete run has.
const std::vector<std::string> kRunOutputs = {"thermo.csv",   "trajectory.h5",
                                              "summary.json", "temperature.csv",
                                              "lengths.csv",  "velocity_stats.csv"};

// Every final output of `dir` is absent or whole: equal to the straight run's (text files
// compared; trajectory.h5 only present). A kill must never leave a final file half-written or
// the reduction of another moment.
void expect_absent_or_whole(const fs::path& dir, const fs::path& straight,
                            const std::string& what) {
  for (const std::string& name : kRunOutputs) {
    if (!fs::exists(dir / name) || name == "trajectory.h5") continue;
    EXPECT_EQ(comparable(dir / name, dir), comparable(straight / name, straight))
        << what << ": " << name;
  }
  if (fs::exists(dir / "summary.json")) {
    for (const std::string& name : kRunOutputs)
      EXPECT_TRUE(fs::exists(dir / name)) << what << ": summary.json without " << name;
  }
}

// What a user does next: continue from the checkpoint if there is one, else start again.
CommandResult next_command(const fs::path& config, const fs::path& dir) {
  if (fs::exists(dir / "checkpoint.h5"))
    return granmd(fmt::format("run --restart {}", quoted(dir)));
  return granmd_run(config, dir, "--force");
}

void expect_same_run(const fs::path& dir, const fs::path& straight, const std::string& what) {
  for (const std::string& name : kRunOutputs) {
    ASSERT_TRUE(fs::exists(dir / name)) << what << ": no " << name;
    if (name != "trajectory.h5") {
      EXPECT_EQ(comparable(dir / name, dir), comparable(straight / name, straight))
          << what << ": " << name;
    }
  }
}

TEST(KillCommands, RunAndRestartKilledAtRandomContinueToTheStraightRun) {
  const fs::path root = fresh_dir("kill_run");
  const fs::path config = root / "tiny.toml";
  write_file(config, checkpointed_config());
  double seconds = 0;
  seconds = seconds_of([&] { ASSERT_EQ(granmd_run(config, root / "straight").exit_code, 0); });
  std::mt19937 rng(2026122301);
  std::uniform_real_distribution<double> when(0.05, 1.1 * seconds);
  for (int trial = 0; trial < 6; ++trial) {
    const fs::path t = root / fmt::format("run{}", trial);
    const std::string sig = trial % 3 == 2 ? "TERM" : "KILL";
    const CommandResult r =
        killed(sig, when(rng),
               fmt::format("{} run {} --out {}", GRANMD_BINARY, quoted(config), quoted(t)));
    const std::string what = fmt::format("run, trial {} ({}, rc {})", trial, sig, r.exit_code);
    expect_absent_or_whole(t, root / "straight", what);
    // `run --restart` killed in turn, where there is a checkpoint to continue from
    if (fs::exists(t / "checkpoint.h5")) {
      const CommandResult k = killed(sig == "KILL" ? "TERM" : "KILL", when(rng),
                                     fmt::format("{} run --restart {}", GRANMD_BINARY, quoted(t)));
      expect_absent_or_whole(t, root / "straight",
                             what + ", then restart (rc " + std::to_string(k.exit_code) + ")");
    }
    const CommandResult next = next_command(config, t);
    ASSERT_EQ(next.exit_code, 0) << what << ": the next command failed: " << next.output;
    expect_same_run(t, root / "straight", what);
  }
  fs::remove_all(root);
}

TEST(KillCommands, ExportKilledAtRandomLeavesNoOutputOrAWholeOne) {
  const fs::path root = fresh_dir("kill_export");
  const fs::path config = root / "frames.toml";
  // 41 frames of 10000 disks: the XYZ export takes ~1 s, so that the kills fall inside it
  std::string times;
  for (int k = 0; k <= 40; ++k) times += fmt::format("{}{}", k ? ", " : "", 0.05 * k);
  write_file(
      config,
      fmt::format("[system]\nn_particles = 10000\n[initial]\nrelax_time = 0.0\nseed = 3\n"
                  "[run]\nduration = 2.0\n[output]\nthermo_every = 0.5\ntrajectory_times = [{}]\n"
                  "checkpoint_every = 0.0\nprogress = \"never\"\n[analysis]\nenabled = false\n",
                  times));
  ASSERT_EQ(granmd_run(config, root / "run").exit_code, 0);
  const fs::path run = root / "run";
  const std::string cmd = fmt::format("{} export {} --format xyz", GRANMD_BINARY, quoted(run));
  double seconds = 0;
  seconds = seconds_of([&] { ASSERT_EQ(run_command(cmd).exit_code, 0); });
  const std::string whole = read_file(run / "trajectory.xyz");
  fs::remove(run / "trajectory.xyz");
  std::mt19937 rng(2026122302);
  std::uniform_real_distribution<double> when(0.02, 1.1 * seconds);
  int interrupted = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const std::string sig = trial % 4 == 3 ? "TERM" : "KILL";
    const CommandResult r = killed(sig, when(rng), cmd);
    const std::string what = fmt::format("trial {} ({}, rc {})", trial, sig, r.exit_code);
    if (fs::exists(run / "trajectory.xyz")) {
      EXPECT_TRUE(read_file(run / "trajectory.xyz") == whole)
          << what << ": a partial trajectory.xyz";
    } else {
      ++interrupted;
    }
    // the next command in the run (here an export of the other format) clears what was left
    ASSERT_EQ(granmd(fmt::format("export {} --format gsd", quoted(run))).exit_code, 0) << what;
    for (const auto& e : fs::directory_iterator(run)) {
      const std::string name = e.path().filename().string();
      EXPECT_EQ(name.find(".partial"), std::string::npos) << what << ": left " << name;
      EXPECT_EQ(name.find(".tmp."), std::string::npos) << what << ": left " << name;
    }
    fs::remove(run / "trajectory.xyz");
  }
  EXPECT_GT(interrupted, 0) << "no kill fell inside the export";
  ASSERT_EQ(run_command(cmd).exit_code, 0);
  EXPECT_TRUE(read_file(run / "trajectory.xyz") == whole);
  fs::remove_all(root);
}

TEST(KillCommands, ReproduceKilledAtRandomFinishesWithTheStraightResults) {
  const fs::path root = fresh_dir("kill_reproduce");
  const fs::path preset = root / "tiny.toml";
  write_file(preset, fmt::format(R"(name = "tiny"
primary = "s"
overrides = ["system.n_particles=3000", "initial.relax_time=2", "run.duration=12",
             "output.trajectory_times=[1,12]", "analysis.distribution_times=[12]",
             "output.checkpoint_every=2", "output.progress=never"]
[plot]
times = [12]
[[sets]]
name = "s"
config = "{}/configs/demo.toml"
seeds = [1]
)",
                                 GRANMD_SOURCE_DIR));
  const auto reproduce = [&](const fs::path& runs) {
    return fmt::format("{} reproduce {} --runs-dir {} --no-figures --progress-every 0",
                       GRANMD_BINARY, quoted(preset), quoted(runs));
  };
  double seconds = 0;
  seconds = seconds_of([&] { ASSERT_EQ(run_command(reproduce(root / "straight")).exit_code, 0); });
  const fs::path straight = root / "straight" / "tiny";
  const std::vector<fs::path> results = {"s/seed1/thermo.csv", "s/seed1/summary.json",
                                         "s/ensemble/summary.json", "s/ensemble/temperature.csv"};
  std::mt19937 rng(2026122303);
  std::uniform_real_distribution<double> when(0.2, 1.1 * seconds);
  for (int trial = 0; trial < 4; ++trial) {
    const fs::path runs = root / fmt::format("r{}", trial);
    const std::string sig = trial % 2 ? "TERM" : "KILL";
    const CommandResult r = killed(sig, when(rng), reproduce(runs));
    const std::string what = fmt::format("trial {} ({}, rc {})", trial, sig, r.exit_code);
    for (const fs::path& f : results)
      if (fs::exists(runs / "tiny" / f)) {
        EXPECT_EQ(comparable(runs / "tiny" / f, runs), comparable(straight / f, root / "straight"))
            << what << ": " << f << " is not the straight one";
      }
    const CommandResult next = run_command(reproduce(runs));
    ASSERT_EQ(next.exit_code, 0) << what << ": the next reproduce failed: " << next.output;
    for (const fs::path& f : results)
      EXPECT_EQ(comparable(runs / "tiny" / f, runs), comparable(straight / f, root / "straight"))
          << what << ": " << f;
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace granmd::testing
