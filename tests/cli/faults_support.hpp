#pragma once
// Shared by the fault suite (test_faults.cpp, test_faults_refusals.cpp,
// test_faults_full_disk.cpp): the test config, the real binary run through /bin/sh and waited for
// or spawned, the Faults fixture (one class, so gtest sees one test suite across the files), and
// the checks that a resumed run is the straight one and that no temporary is left.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_support.hpp"
#include "granmd/io/checkpoint.hpp"
#include "granmd/io/h5md.hpp"

namespace granmd::faults {

namespace fs = std::filesystem;
using testing::quoted;
using testing::read_file;
using testing::write_file;

// 2000 disks, dt = 5e-4: steps -200 (elastic stage) .. 2000; checkpoints every 500 steps,
// frames at 500, 1000, 2000 (and 4000, 6000 for an extended run).
inline const char* kConfig = R"(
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
inline Status run_shell(const std::string& command) {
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

inline Status granmd_env(const std::string& env, const std::string& args) {
  return run_shell((env.empty() ? "" : "env " + env + " ") + std::string(GRANMD_BINARY) + " " +
                   args);
}
inline Status granmd(const std::string& args) { return granmd_env("", args); }

// Starts `command` through /bin/sh without waiting; returns its pid (the shell execs it).
inline pid_t spawn(const std::string& command) {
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

inline void expect_same_run(const fs::path& reference, const fs::path& resumed) {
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

inline std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) found.push_back(e.path().string());
  }
  return found;
}

}  // namespace granmd::faults
