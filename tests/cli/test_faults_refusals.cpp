// The fault suite, refusals: one process per run directory (a second one is refused, two started
// together never mix their files), and input that is refused before anything is touched (--force
// validates the whole new run before removing the old, restart refuses a config and an out
// directory, analyze writes only into its own list), with the exit codes of the table. Each case
// drives the real binary.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <thread>

#include <fmt/format.h>

#include "faults_support.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using namespace faults;  // the suite's helpers and its fixture, from faults_support.hpp

// ---- one process per directory ------------------------------------------------------------------

// A holder that stops itself (SIGSTOP) at a known step, inside its run, with the lock held.
struct StoppedRun {
  pid_t pid = -1;
  StoppedRun(const fs::path& config, const fs::path& out, const fs::path& log) {
    pid = spawn(fmt::format("env GRANMD_FAULT_AT_STEP=600:{} {} run {} --out {} > {} 2>&1", SIGSTOP,
                            GRANMD_BINARY, quoted(config), quoted(out), quoted(log)));
    int status = 0;
    waitpid(pid, &status, WUNTRACED);
    stopped = WIFSTOPPED(status);
  }
  int resume_and_wait() {
    kill(pid, SIGCONT);
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  bool stopped = false;
};

TEST_F(Faults, ASecondProcessOnARunDirectoryIsRefused) {
  const fs::path ref = straight(1.0);
  const fs::path run = dir_ / "busy";
  StoppedRun holder(config(), run, dir_ / "holder.log");
  ASSERT_TRUE(holder.stopped);
  // Another run into the same directory, with or without --force; a restart; an analysis.
  for (const std::string& args :
       {fmt::format("run {} --out {}", quoted(config()), quoted(run)),
        fmt::format("run {} --out {} --force", quoted(config()), quoted(run)),
        "run --restart " + quoted(run), "analyze " + quoted(run)}) {
    const Status s = granmd(args);
    EXPECT_EQ(s.code, 2) << args << "\n" << s.output;
    EXPECT_NE(s.output.find("in use by pid " + std::to_string(holder.pid)), std::string::npos)
        << args << "\n"
        << s.output;
  }
  EXPECT_EQ(holder.resume_and_wait(), 0) << read_file(dir_ / "holder.log");
  // The holder's run is whole and is the run it would have been.
  expect_same_run(ref, run);
  EXPECT_EQ(read_file(ref / "config.toml"), read_file(run / "config.toml"));
}

TEST_F(Faults, TwoRunsStartedTogetherNeverMixTheirFiles) {
  const fs::path run = dir_ / "race";
  const std::string a = fmt::format("{} run {} --out {} --set initial.seed=1", GRANMD_BINARY,
                                    quoted(config()), quoted(run));
  const std::string b = fmt::format("{} run {} --out {} --set initial.seed=2", GRANMD_BINARY,
                                    quoted(config()), quoted(run));
  const Status s = run_shell(fmt::format("sh -c \"({}) > {} 2>&1 & ({}) > {} 2>&1 & wait\"", a,
                                         quoted(dir_ / "a.log"), b, quoted(dir_ / "b.log")));
  ASSERT_EQ(s.code, 0) << s.output;
  const std::string la = read_file(dir_ / "a.log"), lb = read_file(dir_ / "b.log");
  const bool a_done = la.find("run finished") != std::string::npos;
  const bool b_done = lb.find("run finished") != std::string::npos;
  // Exactly one wins (or, if the first finished before the second looked, the second is
  // refused because the directory is not empty); the loser says why.
  EXPECT_NE(a_done, b_done) << la << "\n----\n" << lb;
  const std::string& loser = a_done ? lb : la;
  // "in use by pid N", or "in use by another process" when the winner holds the lock but has not
  // yet written its pid into it
  EXPECT_TRUE(loser.find("is in use by") != std::string::npos ||
              loser.find("not empty") != std::string::npos)
      << loser;
  // Every file of the directory is the winner's.
  const std::string seed = a_done ? "seed = 1" : "seed = 2";
  EXPECT_NE(read_file(run / "config.toml").find(seed), std::string::npos);
  EXPECT_EQ(read_checkpoint(run / "checkpoint.h5").extra.config_toml,
            read_file(run / "config.toml"));
}

// ---- input that is refused before anything is touched -------------------------------------------

TEST_F(Faults, ForceValidatesTheWholeNewRunBeforeRemovingTheOld) {
  const fs::path run = straight(1.0);
  const std::string before = read_file(run / "thermo.csv");
  const std::string summary = read_file(run / "summary.json");
  fs::path overlapping = dir_ / "overlap.h5";
  {  // an initial state with two disks 0.5 apart: bad input, not a breakdown of the run
    ParticleState s = read_h5md_frame(run / "trajectory.h5", 0);
    s.x[1] = s.x[0] + 0.5;
    s.y[1] = s.y[0];
    H5mdTrajectoryWriter w;
    w.open(overlapping, s.size(), s.box.length, {});
    w.append(s);
    w.close();
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--set initial.file=" + quoted(dir_ / "missing.h5"), "missing.h5"},
      {"--set friction.mu=-1", "friction.mu"},
      {"--set initial.file=" + quoted(overlapping), "initial.file"},
  };
  for (const auto& [set, named] : cases) {
    const Status s =
        granmd(fmt::format("run {} --out {} --force {}", quoted(config()), quoted(run), set));
    EXPECT_EQ(s.code, 2) << set << "\n" << s.output;
    EXPECT_NE(s.output.find(named), std::string::npos) << s.output;
    EXPECT_TRUE(read_file(run / "thermo.csv") == before) << "--force removed the old run: " << set;
    EXPECT_TRUE(read_file(run / "summary.json") == summary);
  }
}

TEST_F(Faults, RestartRefusesAConfigAndAnOutDirectory) {
  const fs::path run = straight(1.0);
  Status s = granmd(fmt::format("run {} --restart {}", quoted(config()), quoted(run)));
  EXPECT_EQ(s.code, 2) << s.output;
  EXPECT_NE(s.output.find("CONFIG"), std::string::npos) << s.output;
  s = granmd(fmt::format("run --restart {} --out {}", quoted(run), quoted(dir_ / "elsewhere")));
  EXPECT_EQ(s.code, 2) << s.output;
  EXPECT_NE(s.output.find("--out"), std::string::npos) << s.output;
  EXPECT_FALSE(fs::exists(dir_ / "elsewhere"));
}

TEST_F(Faults, AnalyzeNeverWritesIntoARunOutsideItsList) {
  const fs::path a = straight(1.0);
  const fs::path b = dir_ / "b";
  const fs::path c = dir_ / "c";
  for (const auto& [dir, seed] : {std::pair{b, 2}, std::pair{c, 3}}) {
    const Status s = granmd(
        fmt::format("run {} --out {} --set initial.seed={}", quoted(config()), quoted(dir), seed));
    ASSERT_EQ(s.code, 0) << s.output;
  }
  const std::string summary_c = read_file(c / "summary.json");
  const Status s = granmd(fmt::format("analyze {} {} --out {}", quoted(a), quoted(b), quoted(c)));
  EXPECT_EQ(s.code, 2) << s.output;
  EXPECT_NE(s.output.find(c.string()), std::string::npos) << s.output;
  EXPECT_TRUE(read_file(c / "summary.json") == summary_c) << "c's reduction was overwritten";
}

TEST_F(Faults, ExitCodesFollowTheTable) {
  // Command-line parse errors are bad input: 2 (CLI11 would say 104-109).
  EXPECT_EQ(granmd("run --no-such-option").code, 2);
  EXPECT_EQ(granmd("run --threads").code, 2);
  EXPECT_EQ(granmd("frobnicate").code, 2);
  EXPECT_EQ(granmd("--help").code, 0);
  // A bad key: 2.
  EXPECT_EQ(granmd(fmt::format("run {} --out {} --set run.duration=-1", quoted(config()),
                               quoted(dir_ / "x")))
                .code,
            2);
  // A physical breakdown during the run: 3 (a time step far too large for the impact speed).
  const Status s =
      granmd(fmt::format("run {} --out {} --set integrator.dt=0.05 --set "
                         "initial.speed=30",
                         quoted(config()), quoted(dir_ / "broken")));
  EXPECT_EQ(s.code, 3) << s.output;
}

}  // namespace
}  // namespace granmd
