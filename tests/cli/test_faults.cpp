// The fault suite, kills and signals: a run killed (kill -9 at several points, before the first
// checkpoint, inside a trajectory append), signalled (a checkpoint and exit 128 + the signal; a
// real SIGTERM at an arbitrary moment), extended, or resumed from an edited checkpoint loses
// nothing and leaves no half-written file. Each case drives the real binary. Exact kill points
// come from the binary's fault injection (GRANMD_FAULT_AT_STEP, in run/run_driver.cpp).
//
// The reference for "nothing lost" is the same run done straight through: thermo.csv must be the
// same bytes, and the final checkpoint and every trajectory frame the same bits.
// Refusals (one process per directory, input refused before anything is touched) are in
// test_faults_refusals.cpp, a full disk in test_faults_full_disk.cpp; shared: faults_support.hpp.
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

}  // namespace
}  // namespace granmd
