// The fault suite: a run killed, signalled, resumed, extended, raced by a second process, or
// short of disk space loses nothing and leaves no half-written file. Each case drives the real
// binary. Exact kill points come from the binary's fault injection (GRANMD_FAULT_AT_STEP, in
// run/run_driver.cpp); one case sends a real signal to a running process at an arbitrary moment.
//
// The reference for "nothing lost" is the same run done straight through: thermo.csv must be the
// same bytes, and the final checkpoint and every trajectory frame the same bits.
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

#include "cli_support.hpp"
#include "granmd/io/checkpoint.hpp"
#include "granmd/io/h5md.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using testing::quoted;
using testing::read_file;
using testing::write_file;

// 2000 disks, dt = 5e-4: steps -200 (elastic stage) .. 2000; checkpoints every 500 steps,
// frames at 500, 1000, 2000 (and 4000, 6000 for an extended run).
const char* kConfig = R"(
[system]
n_particles = 2000
number_density = 0.3
[friction]
mu = 0.2
[initial]
seed = 11
speed = 1.5
relax_time = 0.1
[run]
duration = 1.0
[output]
thermo_every = 0.05
trajectory_times = [0.25, 0.5, 1.0, 2.0, 3.0]
checkpoint_every = 0.25
progress = "never"
[analysis]
enabled = true
first_time = 0.1
times_per_decade = 4
)";

struct Status {
  bool exited = false;
  int code = -1;   // exit code when exited
  int signal = 0;  // terminating signal otherwise
  std::string output;
};

// Runs `command` through /bin/sh (with `exec`, so the shell is replaced by it) and waits.
Status run_shell(const std::string& command) {
  Status s;
  const std::string full = "exec " + command + " 2>&1";
  FILE* pipe = popen(full.c_str(), "r");
  if (!pipe) return s;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) s.output += buffer;
  const int status = pclose(pipe);
  s.exited = WIFEXITED(status);
  s.code = s.exited ? WEXITSTATUS(status) : -1;
  s.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return s;
}

Status granmd_env(const std::string& env, const std::string& args) {
  return run_shell((env.empty() ? "" : "env " + env + " ") + std::string(GRANMD_BINARY) + " " +
                   args);
}
Status granmd(const std::string& args) { return granmd_env("", args); }

// Starts `command` through /bin/sh without waiting; returns its pid (the shell execs it).
pid_t spawn(const std::string& command) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// A scratch directory per test and process (ctest runs tests side by side).
class Faults : public testing::ScratchDirTest {
 protected:
  Faults() : ScratchDirTest("faults", "faults.toml", kConfig) {}

  // A run of the test config into `run`, stopped by GRANMD_FAULT_AT_STEP=`at` ("N" or "N:SIG").
  Status faulted_run(const fs::path& run, const std::string& at) const {
    return granmd_env("GRANMD_FAULT_AT_STEP=" + at,
                      fmt::format("run {} --out {}", quoted(config()), quoted(run)));
  }

  // The run done straight through to `duration`.
  fs::path straight(double duration) {
    const fs::path out = dir_ / fmt::format("straight-{}", duration);
    if (!fs::exists(out / "timing.json")) {
      const Status s = granmd(fmt::format("run {} --out {} --set run.duration={}", quoted(config()),
                                          quoted(out), duration));
      EXPECT_EQ(s.code, 0) << s.output;
    }
    return out;
  }
};

void expect_same_run(const fs::path& reference, const fs::path& resumed) {
  EXPECT_TRUE(read_file(reference / "thermo.csv") == read_file(resumed / "thermo.csv"))
      << "thermo.csv differs: rows lost or changed";
  const Checkpoint a = read_checkpoint(reference / "checkpoint.h5");
  const Checkpoint b = read_checkpoint(resumed / "checkpoint.h5");
  EXPECT_EQ(a.state.step, b.state.step);
  EXPECT_EQ(a.state.x, b.state.x);
  EXPECT_EQ(a.state.vy, b.state.vy);
  EXPECT_EQ(a.state.fx, b.state.fx);
  const fs::path ta = reference / "trajectory.h5", tb = resumed / "trajectory.h5";
  ASSERT_TRUE(fs::exists(tb));
  ASSERT_EQ(h5md_frame_count(ta), h5md_frame_count(tb)) << "trajectory frames lost";
  for (int f = 0; f < h5md_frame_count(ta); ++f) {
    const ParticleState fa = read_h5md_frame(ta, f), fb = read_h5md_frame(tb, f);
    EXPECT_EQ(fa.step, fb.step);
    EXPECT_EQ(fa.x, fb.x);
    EXPECT_EQ(fa.vx, fb.vx);
    EXPECT_EQ(fa.image_x, fb.image_x);  // the counts continue across the restart
    EXPECT_EQ(fa.image_y, fb.image_y);
  }
  EXPECT_TRUE(fs::exists(resumed / "summary.json"));
}

std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) found.push_back(e.path().string());
  }
  return found;
}

// ---- kill -9 and signals ----------------------------------------------------------------------

TEST_F(Faults, KillNineAtSeveralPointsThenRestartLosesNothing) {
  const fs::path ref = straight(1.0);
  // 100: after the checkpoint of t = 0; 700: between checkpoints; 1500: right on one; 1999:
  // one step before the end, the final outputs not yet written.
  for (const int step : {100, 700, 1500, 1999}) {
    const fs::path run = dir_ / fmt::format("killed-{}", step);
    Status s = faulted_run(run, std::to_string(step));
    ASSERT_EQ(s.signal, SIGKILL) << step << "\n" << s.output;
    EXPECT_FALSE(fs::exists(run / "thermo.csv")) << "a killed run must not look finished";
    s = granmd("run --restart " + quoted(run));
    ASSERT_EQ(s.code, 0) << step << "\n" << s.output;
    expect_same_run(ref, run);
  }
}

TEST_F(Faults, KillBeforeTheFirstCheckpointIsRefusedClearly) {
  const fs::path run = dir_ / "early";
  Status s = faulted_run(run, "-150");
  ASSERT_EQ(s.signal, SIGKILL) << s.output;
  s = granmd("run --restart " + quoted(run));
  EXPECT_EQ(s.code, 2) << s.output;
  EXPECT_NE(s.output.find("no checkpoint.h5"), std::string::npos) << s.output;
  // --force may start it again.
  s = granmd(fmt::format("run {} --out {} --force", quoted(config()), quoted(run)));
  EXPECT_EQ(s.code, 0) << s.output;
}

TEST_F(Faults, SignalsWriteACheckpointAndExitWith128PlusTheSignal) {
  const fs::path ref = straight(1.0);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    const fs::path run = dir_ / fmt::format("signal-{}", sig);
    Status s = faulted_run(run, fmt::format("800:{}", sig));
    ASSERT_TRUE(s.exited) << sig << "\n" << s.output;
    EXPECT_EQ(s.code, 128 + sig) << s.output;
    EXPECT_NE(s.output.find("checkpoint"), std::string::npos) << s.output;
    EXPECT_NE(s.output.find("--restart"), std::string::npos) << s.output;
    // The checkpoint is at the step where the run stopped (800 is inside a chunk that ends at
    // the next thermo row), not at the previous periodic one (500).
    const Checkpoint c = read_checkpoint(run / "checkpoint.h5");
    EXPECT_GE(c.state.step, 800);
    EXPECT_LT(c.state.step, 1000);
    EXPECT_TRUE(temporaries(run).empty());
    s = granmd("run --restart " + quoted(run));
    ASSERT_EQ(s.code, 0) << s.output;
    expect_same_run(ref, run);
  }
}

// A real SIGTERM, as a batch scheduler sends it, at whatever moment it arrives.
TEST_F(Faults, ARealSigtermAtAnArbitraryMomentResumesBitForBit) {
  const std::string longer = "--set system.n_particles=20000 --set run.duration=2.0";
  const fs::path ref = dir_ / "ref";
  Status s = granmd(fmt::format("run {} --out {} {}", quoted(config()), quoted(ref), longer));
  ASSERT_EQ(s.code, 0) << s.output;
  const fs::path run = dir_ / "term";
  const std::string log = (dir_ / "term.log").string();
  const pid_t pid = spawn(fmt::format("{} run {} --out {} {} > {} 2>&1", GRANMD_BINARY,
                                      quoted(config()), quoted(run), longer, log));
  ASSERT_GE(pid, 0);
  // Wait until it is in the friction stage, then stop it.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(run / "checkpoint.h5") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string output = read_file(log);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    GTEST_SKIP() << "the run finished before the signal arrived (a very fast machine)";
  }
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping politely\n" << output;
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << output;
  EXPECT_NE(output.find("SIGTERM"), std::string::npos) << output;
  s = granmd("run --restart " + quoted(run));
  ASSERT_EQ(s.code, 0) << s.output;
  expect_same_run(ref, run);
}

TEST_F(Faults, ExtendedRunKilledAfterNewFramesKeepsThemAll) {
  const fs::path ref = straight(4.0);
  const fs::path run = dir_ / "extended";
  Status s = granmd(fmt::format("run {} --out {}", quoted(config()), quoted(run)));
  ASSERT_EQ(s.code, 0) << s.output;
  // Extend to t = 4 (step 8000) and kill it at 6600: frames at 4000 and 6000 and the checkpoint
  // at 6500 are written, trajectory.h5 still holds the first leg's frames only.
  s = granmd_env("GRANMD_FAULT_AT_STEP=6600",
                 "run --restart " + quoted(run) + " --set run.duration=4.0");
  ASSERT_EQ(s.signal, SIGKILL) << s.output;
  ASSERT_TRUE(fs::exists(run / "trajectory.h5"));
  ASSERT_TRUE(fs::exists(run / "trajectory.h5.partial"));
  s = granmd("run --restart " + quoted(run) + " --set run.duration=4.0");
  ASSERT_EQ(s.code, 0) << s.output;
  EXPECT_EQ(s.output.find("warning"), std::string::npos) << s.output;
  expect_same_run(ref, run);
}

// Killed inside an append: the values of a frame are written, its step is not. The resume takes
// the complete frames and redoes the rest.
TEST_F(Faults, KilledInsideATrajectoryAppendResumes) {
  const fs::path ref = straight(1.0);
  const fs::path run = dir_ / "append";
  Status s = faulted_run(run, "1200");
  ASSERT_EQ(s.signal, SIGKILL) << s.output;
  const fs::path partial = run / "trajectory.h5.partial";
  {  // one more position and velocity frame than steps, as a kill between the writes leaves
    const hid_t f = H5Fopen(partial.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    for (const char* name : {"particles/all/position/value", "particles/all/velocity/value",
                             "particles/all/image/value"}) {
      const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
      ASSERT_GE(d, 0);
      const hid_t space = H5Dget_space(d);
      hsize_t dims[3];
      H5Sget_simple_extent_dims(space, dims, nullptr);
      H5Sclose(space);
      dims[0] += 1;
      EXPECT_GE(H5Dset_extent(d, dims), 0);
      H5Dclose(d);
    }
    EXPECT_GE(H5Fclose(f), 0);
  }
  s = granmd("run --restart " + quoted(run));
  ASSERT_EQ(s.code, 0) << s.output;
  expect_same_run(ref, run);
}

TEST_F(Faults, StaleTemporariesOfAKilledWriterAreRemoved) {
  const fs::path run = dir_ / "stale";
  Status s = faulted_run(run, "700");
  ASSERT_EQ(s.signal, SIGKILL) << s.output;
  // What a writer killed before its rename leaves.
  write_file(run / "checkpoint.h5.tmp.99999", "half a checkpoint");
  write_file(run / "analysis" / "frame_000000000700.h5.tmp.99999", "half a frame");
  s = granmd("run --restart " + quoted(run));
  ASSERT_EQ(s.code, 0) << s.output;
  EXPECT_TRUE(temporaries(run).empty());
}

// Edited or damaged checkpoints: refused with the file and the dataset named (exit 2), never a
// crash or a silent garbage row; the directory stays restartable once the file is good again.
TEST_F(Faults, EditedOrCorruptedCheckpointsAreRefusedNamingTheDataset) {
  const fs::path ref = straight(1.0);
  const fs::path run = dir_ / "edited";
  Status s = faulted_run(run, "1200");
  ASSERT_EQ(s.signal, SIGKILL) << s.output;
  const fs::path ckpt = run / "checkpoint.h5", good = dir_ / "good.h5";
  fs::copy_file(ckpt, good);
  auto edit = [&](const std::function<void(hid_t)>& change) {
    fs::copy_file(good, ckpt, fs::copy_options::overwrite_existing);
    const hid_t f = H5Fopen(ckpt.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    change(f);
    H5Fclose(f);
  };
  const std::vector<std::pair<std::string, std::function<void(hid_t)>>> cases = {
      {"scalars/pair_virial", [](hid_t f) { H5Ldelete(f, "scalars/pair_virial", H5P_DEFAULT); }},
      {"state/x",
       [](hid_t f) {  // a NaN position (it used to index the cell list out of range)
         const hid_t d = H5Dopen2(f, "state/x", H5P_DEFAULT);
         const hid_t space = H5Dget_space(d);
         const hsize_t one = 1, at = 7;
         H5Sselect_elements(space, H5S_SELECT_SET, 1, &at);
         const hid_t mem = H5Screate_simple(1, &one, nullptr);
         const double nan = std::nan("");
         H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, &nan);
         H5Sclose(mem);
         H5Sclose(space);
         H5Dclose(d);
       }},
      {"arrays/thermo_time",
       [](hid_t f) {  // a short thermo column (it used to be read past its end)
         H5Ldelete(f, "arrays/thermo_time", H5P_DEFAULT);
         const hsize_t n = 3;
         const double t[3] = {0, 1, 2};
         const hid_t space = H5Screate_simple(1, &n, nullptr);
         const hid_t d = H5Dcreate2(f, "arrays/thermo_time", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                    H5P_DEFAULT, H5P_DEFAULT);
         H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t);
         H5Dclose(d);
         H5Sclose(space);
       }},
  };
  for (const auto& [dataset, change] : cases) {
    edit(change);
    s = granmd("run --restart " + quoted(run));
    EXPECT_EQ(s.code, 2) << dataset << "\n" << s.output;
    EXPECT_NE(s.output.find(ckpt.string()), std::string::npos) << s.output;
    EXPECT_NE(s.output.find(dataset), std::string::npos) << s.output;
  }
  // A truncated file (a disk that lost its tail).
  fs::copy_file(good, ckpt, fs::copy_options::overwrite_existing);
  fs::resize_file(ckpt, fs::file_size(ckpt) / 2);
  s = granmd("run --restart " + quoted(run));
  EXPECT_EQ(s.code, 2) << s.output;
  EXPECT_NE(s.output.find(ckpt.string()), std::string::npos) << s.output;
  // The good checkpoint back: the run continues to the same bits.
  fs::copy_file(good, ckpt, fs::copy_options::overwrite_existing);
  s = granmd("run --restart " + quoted(run));
  ASSERT_EQ(s.code, 0) << s.output;
  expect_same_run(ref, run);
}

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

// ---- a full disk
// ---------------------------------------------------------------------------------

// A directory where writes fail: a tmpfs of `tmpfs_kib` KiB when the tests may mount one (root),
// else RLIMIT_FSIZE for the command (every file it writes limited to `file_kib` KiB; SIGXFSZ
// ignored so that write(2) fails with EFBIG instead of killing the process).
class SmallDisk {
 public:
  SmallDisk(const fs::path& dir, int tmpfs_kib, int file_kib) : dir_(dir), kib_(file_kib) {
    const int kib = tmpfs_kib;
    fs::create_directories(dir);
    const std::string opts = fmt::format("size={}k", kib);
    // GRANMD_TEST_NO_TMPFS=1 takes the RLIMIT_FSIZE path even as root (to test that path).
    const char* no_tmpfs = std::getenv("GRANMD_TEST_NO_TMPFS");
    mounted_ = ::geteuid() == 0 && !(no_tmpfs && *no_tmpfs == '1') &&
               ::mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  // The command line that runs `args` with the limit.
  std::string wrap(const std::string& args) const {
    if (mounted_) return std::string(GRANMD_BINARY) + " " + args;
    return fmt::format("bash -c \"trap '' XFSZ; ulimit -f {}; exec {} {}\"", kib_, GRANMD_BINARY,
                       args);
  }
  // Fills the tmpfs so that only `kib` KiB are left (nothing to do with RLIMIT_FSIZE).
  void leave_free(int kib) const {
    if (!mounted_) return;
    std::error_code ec;
    const auto space = fs::space(dir_, ec);
    const std::uintmax_t keep = static_cast<std::uintmax_t>(kib) * 1024;
    if (space.available <= keep) return;
    std::ofstream fill(dir_ / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (std::uintmax_t n = 0; n + keep < space.available; n += block.size()) fill << block;
  }
  bool mounted() const { return mounted_; }

 private:
  fs::path dir_;
  int kib_;
  bool mounted_ = false;
};

TEST_F(Faults, AnalyzeOnAFullDiskLeavesTheOldReductionUntouched) {
  // The run is made where there is room, then copied onto the small disk.
  const fs::path source = straight(1.0);
  SmallDisk disk(dir_ / "disk", 2048, 120);
  const fs::path run = dir_ / "disk" / "run";
  fs::copy(source, run, fs::copy_options::recursive);
  disk.leave_free(120);  // analysis.h5 alone is ~270 KiB
  std::map<std::string, std::string> before;
  for (const char* f : {"analysis.h5", "summary.json", "lengths.csv", "temperature.csv"})
    before[f] = read_file(run / f);
  const Status s = run_shell(disk.wrap("analyze " + quoted(run)));
  ASSERT_TRUE(s.exited) << "crashed (signal " << s.signal << ")\n" << s.output;
  EXPECT_EQ(s.code, 1) << s.output;
  EXPECT_TRUE(s.output.find("No space left on device") != std::string::npos ||
              s.output.find("File too large") != std::string::npos)
      << s.output;
  for (const auto& [f, text] : before)
    EXPECT_TRUE(read_file(run / f) == text) << f << " was changed";
  EXPECT_TRUE(temporaries(run).empty());
}

TEST_F(Faults, ARunOnAFullDiskStopsCleanlyAndKeepsItsLastCheckpoint) {
  SmallDisk disk(dir_ / "disk", 700, 100);  // the checkpoint is ~130 KiB
  const fs::path run = dir_ / "disk" / "run";
  const Status s =
      run_shell(disk.wrap(fmt::format("run {} --out {}", quoted(config()), quoted(run))));
  ASSERT_TRUE(s.exited) << "crashed (signal " << s.signal << ")\n" << s.output;
  EXPECT_EQ(s.code, 1) << s.output;
  EXPECT_NE(s.output.find(run.string()), std::string::npos) << "the message names the file\n"
                                                            << s.output;
  EXPECT_FALSE(fs::exists(run / "thermo.csv")) << "a failed run must not look finished";
  EXPECT_TRUE(temporaries(run).empty());
  if (fs::exists(run / "checkpoint.h5")) {
    EXPECT_NO_THROW(read_checkpoint(run / "checkpoint.h5"));
  }
}

}  // namespace
}  // namespace granmd
