// `granmd run` as a user drives it: bad input gives a clear error naming the key or file and a
// non-zero exit, and leaves nothing half-written; a seed fixes the output bit for bit for 1 and
// 2 threads; 2000 steps == 1000 + restart + 1000.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "granmd/io/checkpoint.hpp"
#include "granmd/io/h5md.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using testing::fresh_dir;
using testing::granmd;
using testing::read_file;
using testing::write_file;

// 2000 disks, no elastic stage, friction on: 1000 steps per time unit 0.5.
const char* kSmall = R"(
[system]
n_particles = 2000
number_density = 0.3
[friction]
mu = 0.2
[initial]
seed = 7
speed = 1.5
relax_time = 0.1
[run]
duration = 1.0
[output]
thermo_every = 0.05
trajectory_times = [0.25, 0.5, 1.0]
checkpoint_every = 0.25
progress = "never"
[analysis]
enabled = true
first_time = 0.1
times_per_decade = 4
)";

fs::path small_config(const fs::path& dir) {
  write_file(dir / "small.toml", kSmall);
  return dir / "small.toml";
}

void expect_same_state(const fs::path& a, const fs::path& b) {
  const Checkpoint ca = read_checkpoint(a), cb = read_checkpoint(b);
  EXPECT_EQ(ca.state.step, cb.state.step);
  EXPECT_EQ(ca.state.id, cb.state.id);
  EXPECT_EQ(ca.state.x, cb.state.x);
  EXPECT_EQ(ca.state.y, cb.state.y);
  EXPECT_EQ(ca.state.vx, cb.state.vx);
  EXPECT_EQ(ca.state.vy, cb.state.vy);
  EXPECT_EQ(ca.state.fx, cb.state.fx);
  EXPECT_EQ(ca.state.dissipated, cb.state.dissipated);
}

void expect_same_frames(const fs::path& a, const fs::path& b) {
  ASSERT_EQ(h5md_frame_count(a), h5md_frame_count(b));
  for (int f = 0; f < h5md_frame_count(a); ++f) {
    const ParticleState sa = read_h5md_frame(a, f), sb = read_h5md_frame(b, f);
    EXPECT_EQ(sa.step, sb.step);
    EXPECT_EQ(sa.x, sb.x);
    EXPECT_EQ(sa.vx, sb.vx);
    EXPECT_EQ(sa.image_x, sb.image_x);
    EXPECT_EQ(sa.image_y, sb.image_y);
  }
}

// timing.json says what ran (issue 28): with run.adapt_threads = false and 2 threads every step
// ran on 2 threads (it said steps_on_one_thread_fraction = 1); below kParallelMin (4096)
// particles on 1, whatever the setting.
TEST(RunCli, TimingSaysHowManyThreadsTheStepsRanOn) {
  const fs::path dir = fresh_dir("run-timing");
  struct Case {
    int n;
    int threads;
    const char* adapt;
    int used;
    double on_one;
    bool governed;
  };
  for (const Case c :
       {Case{6000, 2, "false", 2, 0.0, false}, Case{2000, 2, "false", 1, 1.0, false},
        Case{6000, 1, "true", 1, 1.0, false}, Case{2000, 2, "true", 1, 1.0, false}}) {
    const fs::path out = dir / fmt::format("n{}-t{}-{}", c.n, c.threads, c.adapt);
    const auto r = granmd(fmt::format(
        "run {} --out {} --threads {} --set system.n_particles={} "
        "--set run.adapt_threads={} --set run.duration=0.2 --set analysis.enabled=false",
        small_config(dir).string(), out.string(), c.threads, c.n, c.adapt));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = nlohmann::json::parse(read_file(out / "timing.json"));
    SCOPED_TRACE(out.string());
    EXPECT_EQ(j["threads"].get<int>(), c.threads);
    EXPECT_EQ(j["threads_used"].get<int>(), c.used);
    EXPECT_EQ(j["threads_governed"].get<bool>(), c.governed);
    EXPECT_EQ(j["steps_on_one_thread_fraction"].get<double>(), c.on_one);
  }
}

// --threads is run.threads: a negative count is refused the same way, naming the key, before
// anything is written (--threads -1 ran on all cores, issue 23)
TEST(RunCli, ThreadsFlagIsValidatedAsRunThreads) {
  const fs::path dir = fresh_dir("run-threads-flag");
  for (const char* how : {"--threads -1", "--set run.threads=-1"}) {
    const auto r = granmd(
        fmt::format("run {} --out {} {}", small_config(dir).string(), (dir / "out").string(), how));
    EXPECT_EQ(r.exit_code, 2) << how << r.output;
    EXPECT_NE(r.output.find("run.threads"), std::string::npos) << how << r.output;
    EXPECT_FALSE(fs::exists(dir / "out" / "config.toml")) << how;
  }
}

// A run directory whose name is not UTF-8 (bytes from another encoding): the run completes and
// run.json holds the name with U+FFFD (it exited 1 "invalid UTF-8 byte" after writing config.toml)
TEST(RunCli, ADirectoryNameThatIsNotUtf8IsNoError) {
  const fs::path dir = fresh_dir("run-utf8");
  const fs::path out = dir / std::string("r\xff");
  const auto r =
      granmd(fmt::format("run {} --out '{}' --set run.duration=0.1 --set analysis.enabled=false",
                         small_config(dir).string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(read_file(out / "run.json"));
  EXPECT_NE(j["command_line"].get<std::string>().find("r\xef\xbf\xbd"), std::string::npos)
      << j.dump();
  EXPECT_TRUE(fs::exists(out / "timing.json"));
}

TEST(RunCli, WritesTheRunDirectory) {
  const fs::path dir = fresh_dir("run-layout");
  const auto r = granmd("run " + small_config(dir).string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f :
       {"config.toml", "run.json", "thermo.csv", "trajectory.h5", "checkpoint.h5", "timing.json"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  }
  EXPECT_NE(r.output.find("Timing breakdown"), std::string::npos);
  EXPECT_NE(r.output.find("particle-steps/s"), std::string::npos);
  const std::string json = read_file(dir / "out" / "run.json");
  EXPECT_NE(json.find("\"seed\": 7"), std::string::npos) << json;
  EXPECT_NE(json.find("git_revision"), std::string::npos);
  // The resolved config reads back and records every section.
  const std::string toml = read_file(dir / "out" / "config.toml");
  for (const char* s : {"[system]", "[potential]", "[friction]", "[integrator]", "[neighbor]",
                        "[initial]", "[run]", "[output]", "[analysis]"}) {
    EXPECT_NE(toml.find(s), std::string::npos) << s;
  }
  // The thermo log starts in the elastic stage (t < 0) and has a header.
  const std::string thermo = read_file(dir / "out" / "thermo.csv");
  EXPECT_EQ(thermo.rfind("step,time,temperature", 0), 0u) << thermo.substr(0, 80);
  EXPECT_EQ(h5md_frame_count(dir / "out" / "trajectory.h5"), 3);
  // Progress is quiet when stderr is not a terminal (auto) or "never".
  EXPECT_EQ(r.output.find("ETA"), std::string::npos);
}

TEST(RunCli, SameSeedSameBitsForOneAndTwoThreads) {
  const fs::path dir = fresh_dir("run-threads");
  const fs::path cfg = small_config(dir);
  // Large enough that the parallel loops really split (> 4096 particles).
  for (int t : {1, 2}) {
    // adapt_threads = false: really 2 threads throughout, whatever the load of the test machine
    const auto r = granmd("run " + cfg.string() + " --set system.n_particles=9000 --threads " +
                          std::to_string(t) + " --set run.adapt_threads=false --out " +
                          (dir / std::to_string(t)).string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_EQ(read_file(dir / "1" / "thermo.csv"), read_file(dir / "2" / "thermo.csv"));
  expect_same_state(dir / "1" / "checkpoint.h5", dir / "2" / "checkpoint.h5");
  expect_same_frames(dir / "1" / "trajectory.h5", dir / "2" / "trajectory.h5");
}

TEST(RunCli, RestartContinuesBitForBit) {
  const fs::path dir = fresh_dir("run-restart");
  const fs::path cfg = small_config(dir);
  // 2000 steps straight (dt = 5e-4, duration 1.0) ...
  auto r = granmd("run " + cfg.string() + " --out " + (dir / "straight").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // ... against 1000 steps, then a restart for the other 1000.
  r = granmd("run " + cfg.string() + " --set run.duration=0.5 --out " + (dir / "split").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = granmd("run --restart " + (dir / "split").string() + " --set run.duration=1.0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_state(dir / "straight" / "checkpoint.h5", dir / "split" / "checkpoint.h5");
  EXPECT_EQ(read_file(dir / "straight" / "thermo.csv"), read_file(dir / "split" / "thermo.csv"));
  expect_same_frames(dir / "straight" / "trajectory.h5", dir / "split" / "trajectory.h5");
}

TEST(RunCli, RestartFromAnOlderCheckpointRenamesItsThermoColumns) {
  // granmd 0.1 stored the budget KE + PE + W as thermo column "total_energy" and had no
  // "etotal": a checkpoint of that layout (made here from a current one with h5py) continues to
  // the same thermo.csv as a straight run.
  const fs::path dir = fresh_dir("run-restart-old-thermo");
  const fs::path cfg = small_config(dir);
  auto r = granmd("run " + cfg.string() + " --out " + (dir / "straight").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = granmd("run " + cfg.string() + " --set run.duration=0.5 --out " + (dir / "split").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path script = dir / "downgrade.py";
  write_file(script, R"(import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    a = f["arrays"]
    a.move("thermo_energy_budget", "thermo_total_energy")
    del a["thermo_etotal"]
)");
  r = testing::run_command(std::string(GRANMD_PYTHON) + " " + script.string() + " " +
                           (dir / "split" / "checkpoint.h5").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = granmd("run --restart " + (dir / "split").string() + " --set run.duration=1.0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string thermo = read_file(dir / "split" / "thermo.csv");
  EXPECT_EQ(thermo, read_file(dir / "straight" / "thermo.csv"));
  EXPECT_EQ(thermo.substr(0, thermo.find('\n')),
            "step,time,temperature,kinetic_energy,potential_energy,etotal,dissipated_energy,"
            "energy_budget,dissipated_power,pressure,momentum_x,momentum_y,contacts,kurtosis_vx");
}

TEST(RunCli, RestartRefusesAChangedPhysicsKey) {
  const fs::path dir = fresh_dir("run-restart-changed");
  auto r = granmd("run " + small_config(dir).string() + " --set run.duration=0.2 --out " +
                  (dir / "a").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = granmd("run --restart " + (dir / "a").string() + " --set friction.mu=0.5");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("differs from the checkpoint"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("friction.mu (0.2 there, 0.5 now)"), std::string::npos) << r.output;
  // a key the table lets a restart change (how chatty, how often to checkpoint) is accepted
  r = granmd(
      "run --restart " + (dir / "a").string() +
      " --set output.progress=never --set output.checkpoint_every=0.1 --set run.duration=0.3");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

struct BadInput {
  const char* name;
  const char* set;       // an override that breaks the config
  const char* expected;  // must appear in the message
};

class RunCliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(RunCliBadInput, ClearErrorNonZeroExitNothingWritten) {
  const BadInput& bad = GetParam();
  const fs::path dir = fresh_dir(std::string("bad-") + bad.name);
  const fs::path out = dir / "out";
  const auto r = granmd("run " + small_config(dir).string() + " --set '" + bad.set + "' --out " +
                        out.string());
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(bad.expected), std::string::npos) << r.output;
  EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << "something was written to " << out;
}

INSTANTIATE_TEST_SUITE_P(
    Keys, RunCliBadInput,
    ::testing::Values(BadInput{"unknown", "friction.muu=0.1", "friction.muu"},
                      BadInput{"type", "integrator.dt=\"abc\"", "integrator.dt"},
                      BadInput{"r2", "potential.r2=0.9", "potential.r2"},
                      BadInput{"shell", "potential.r2=2.5", "potential.r2"},
                      BadInput{"dt", "integrator.dt=0", "integrator.dt"},
                      BadInput{"mu", "friction.mu=-0.1", "friction.mu"},
                      BadInput{"density", "system.number_density=0.6", "system.number_density"},
                      BadInput{"law", "friction.regularization=sometimes",
                               "friction.regularization"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(RunCli, MissingConfigFileIsNamed) {
  const auto r = granmd("run /nonexistent/granmd.toml --out /tmp/granmd-tests/never");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent/granmd.toml"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists("/tmp/granmd-tests/never"));
}

TEST(RunCli, ExistingRunDirectoryIsNotOverwritten) {
  const fs::path dir = fresh_dir("run-exists");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  write_file(out / "precious.txt", "keep me");
  const auto r = granmd("run " + small_config(dir).string() + " --out " + out.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--restart"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(out / "precious.txt"), "keep me");
}

TEST(RunCli, MissingInitialStateFileIsNamed) {
  const fs::path dir = fresh_dir("run-initial-missing");
  const auto r =
      granmd("run " + small_config(dir).string() +
             " --set initial.file=/nonexistent/state.h5 --out " + (dir / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent/state.h5"), std::string::npos) << r.output;
}

TEST(RunCli, StartsFromAnH5mdFileWrittenByH5py) {
  const fs::path dir = fresh_dir("run-initial-h5py");
  const fs::path state = dir / "state.h5";
  // A square lattice of 1600 disks, spacing 1.5 (no contacts), random velocities.
  const std::string script =
      "import h5py, numpy as np\n"
      "n = 40; a = 1.5; L = n * a\n"
      "g = (np.arange(n) + 0.5) * a\n"
      "X, Y = np.meshgrid(g, g)\n"
      "pos = np.stack([X.ravel(), Y.ravel()], axis=1)\n"
      "rng = np.random.default_rng(1)\n"
      "vel = rng.normal(0, 0.7, pos.shape); vel -= vel.mean(axis=0)\n"
      "with h5py.File('" +
      state.string() +
      "', 'w') as f:\n"
      "    b = f.create_group('particles/all/box')\n"
      "    b.attrs['dimension'] = 2\n"
      "    b.attrs['boundary'] = ['periodic', 'periodic']\n"
      "    b.create_dataset('edges', data=[L, L])\n"
      "    f.create_dataset('particles/all/position/value', data=pos)\n"
      "    f.create_dataset('particles/all/velocity/value', data=vel)\n";
  write_file(dir / "make_state.py", script);
  ASSERT_EQ(
      std::system((std::string(GRANMD_PYTHON) + " " + (dir / "make_state.py").string()).c_str()),
      0);
  const auto r =
      granmd("run " + small_config(dir).string() + " --set initial.file=" + state.string() +
             " --set initial.relax_time=0 --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string toml = read_file(dir / "out" / "config.toml");
  EXPECT_NE(toml.find("n_particles = 1600"), std::string::npos) << toml;
  EXPECT_NE(toml.find("box_length = 60"), std::string::npos) << toml;
}

}  // namespace
}  // namespace granmd
