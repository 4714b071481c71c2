// validate()'s bounds on times and counts (docs/config.md, "Limits"): absurd values (NaN,
// infinities, counts and times beyond the limits) are refused naming the key, in files and in
// --set overrides, the limits themselves pass, and the shipped run configs and presets validate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "expect_input_error.hpp"
#include "granmd/config/config_io.hpp"

// ---- Bounds on times and counts (docs/config.md, "Limits")
// -----------------------------------------

namespace granmd {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct AbsurdCase {
  std::string name;
  std::function<void(Config&)> edit;  // applied to default_config() (dt = 5e-4)
  std::vector<std::string> parts;     // what the message must contain
};

void PrintTo(const AbsurdCase& c, std::ostream* os) { *os << c.name; }

// For a double key: 1e30, 1e16, -1, 0, nan, inf and just below dt, each with the message part
// it must give (the key, and what is expected where the value is finite).
std::vector<AbsurdCase> time_cases(const std::string& key,
                                   const std::function<double&(Config&)>& field, bool zero_allowed,
                                   bool below_dt_allowed) {
  struct V {
    const char* tag;
    double value;
    const char* expected;
  };
  std::vector<V> values = {{"1e30", 1e30, "at most 1e+15 steps"},
                           {"1e16", 1e16, "at most 1e+15 steps"},
                           {"minus1", -1.0, ""},
                           {"nan", kNaN, "finite"},
                           {"inf", kInf, "finite"}};
  if (!zero_allowed) values.push_back({"zero", 0.0, ""});
  if (!below_dt_allowed) values.push_back({"below_dt", 4.999e-4, ">= integrator.dt = 0.0005"});
  std::vector<AbsurdCase> out;
  for (const V& v : values) {
    std::vector<std::string> parts = {key};
    if (*v.expected) parts.emplace_back(v.expected);
    const double value = v.value;
    out.push_back({key + "_" + v.tag, [field, value](Config& c) { field(c) = value; }, parts});
  }
  return out;
}

std::vector<AbsurdCase> absurd_cases() {
  std::vector<AbsurdCase> all;
  auto add = [&](std::vector<AbsurdCase> cases) {
    for (auto& c : cases) all.push_back(std::move(c));
  };
  add(time_cases(
      "run.duration", [](Config& c) -> double& { return c.run.duration; }, false, false));
  add(time_cases(
      "initial.relax_time", [](Config& c) -> double& { return c.initial.relax_time; }, true, true));
  add(time_cases(
      "output.thermo_every", [](Config& c) -> double& { return c.output.thermo_every; }, false,
      false));
  add(time_cases(
      "output.checkpoint_every", [](Config& c) -> double& { return c.output.checkpoint_every; },
      true, false));
  add(time_cases(
      "analysis.first_time", [](Config& c) -> double& { return c.analysis.first_time; }, false,
      true));
  add(time_cases(
      "output.trajectory_times[1]",
      [](Config& c) -> double& {
        c.output.trajectory_times = {1.0, 2.0};
        return c.output.trajectory_times[1];
      },
      true, true));
  add(time_cases(
      "analysis.distribution_times[0]",
      [](Config& c) -> double& { return c.analysis.distribution_times[0]; }, true, true));
  // Each time fits, their sum does not: the step counter runs from -relax_time / dt.
  all.push_back({"relax_plus_duration",
                 [](Config& c) {
                   c.initial.relax_time = 4e11;
                   c.run.duration = 2e11;
                   c.output.checkpoint_every = 0;
                 },
                 {"initial.relax_time + run.duration", "at most 1e+15 steps"}});
  // Counts.
  auto count = [&](const std::string& name, std::function<void(Config&)> edit,
                   std::vector<std::string> parts) {
    all.push_back({name, std::move(edit), parts});
  };
  count("n_particles_zero", [](Config& c) { c.system.n_particles = 0; },
        {"system.n_particles", ">= 2"});
  count("n_particles_negative", [](Config& c) { c.system.n_particles = -1; },
        {"system.n_particles", ">= 2"});
  count("n_particles_above_int32", [](Config& c) { c.system.n_particles = std::int64_t{1} << 31; },
        {"system.n_particles", "<= 2147483647"});
  count("n_particles_huge", [](Config& c) { c.system.n_particles = std::int64_t{1} << 62; },
        {"system.n_particles", "<= 2147483647"});
  count("threads_negative", [](Config& c) { c.run.threads = -1; }, {"run.threads", ">= 0"});
  count("threads_huge", [](Config& c) { c.run.threads = 1 << 20; }, {"run.threads", "<= 4096"});
  count("sort_every_negative", [](Config& c) { c.neighbor.sort_every = -1; },
        {"neighbor.sort_every", ">= 0"});
  count("sort_every_huge", [](Config& c) { c.neighbor.sort_every = std::int64_t{1} << 62; },
        {"neighbor.sort_every", "<= 1e+15"});
  count("times_per_decade_zero", [](Config& c) { c.analysis.times_per_decade = 0; },
        {"analysis.times_per_decade", ">= 1"});
  count("times_per_decade_negative", [](Config& c) { c.analysis.times_per_decade = -1; },
        {"analysis.times_per_decade", ">= 1"});
  count("times_per_decade_huge", [](Config& c) { c.analysis.times_per_decade = 1 << 30; },
        {"analysis.times_per_decade", "<= 10000"});
  count("lattice_negative", [](Config& c) { c.analysis.lattice = -1; },
        {"analysis.lattice", ">= 0"});
  count("lattice_huge", [](Config& c) { c.analysis.lattice = 1 << 30; },
        {"analysis.lattice", "<="});
  // 1000 disks at density 1e-8: L = 3.2e5, 2.3e5 cells per side, beyond int32 cell numbers.
  count("box_too_large_for_cells",
        [](Config& c) {
          c.system.n_particles = 1000;
          c.system.number_density = 1e-8;
          c.analysis.enabled = false;
        },
        {"too large for the neighbour cells", "system.number_density = 1e-08", "46340"});
  return all;
}

class AbsurdValue : public ::testing::TestWithParam<AbsurdCase> {};

TEST_P(AbsurdValue, IsRefusedNamingTheKey) {
  const AbsurdCase& a = GetParam();
  Config c = default_config();
  a.edit(c);
  try {
    validate(c);
    FAIL() << "accepted: " << a.name;
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const std::string& part : a.parts)
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(Bounds, AbsurdValue, ::testing::ValuesIn(absurd_cases()),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// The limits themselves pass: one step, intervals of one step, 1e15 steps (dt a power of two,
// so that t / dt is exact), N = 1e9 at the default density (L = 57735, 41239 cells per side).
TEST(ConfigBounds, TheLimitsThemselvesPass) {
  Config c = default_config();
  c.integrator.dt = 1.0 / 1024;
  c.run.duration = c.integrator.dt;
  c.output.thermo_every = c.integrator.dt;
  c.output.checkpoint_every = c.integrator.dt;
  c.analysis.distribution_times = {};
  EXPECT_NO_THROW(validate(c));
  c.output.checkpoint_every = 0;  // off
  EXPECT_NO_THROW(validate(c));
  c.initial.relax_time = 0;
  c.run.duration = kMaxSteps * c.integrator.dt;
  c.output.thermo_every = c.run.duration;
  c.output.trajectory_times = {c.run.duration};
  c.analysis.first_time = c.run.duration;
  EXPECT_NO_THROW(validate(c));
  c.run.duration = std::nextafter(c.run.duration, kInf);
  EXPECT_INPUT_ERROR(validate(c), {"run.duration"});

  Config big = default_config();
  big.system.n_particles = 1000000000;
  EXPECT_NO_THROW(validate(big));
  big.run.threads = kMaxThreads;
  big.analysis.times_per_decade = kMaxTimesPerDecade;
  big.neighbor.sort_every = static_cast<std::int64_t>(kMaxSteps);
  EXPECT_NO_THROW(validate(big));
}

// What the file gives is what validate() sees: the bounds apply to files and --set alike.
TEST(ConfigBounds, FilesAndOverridesAreBounded) {
  EXPECT_INPUT_ERROR(parse_config("[run]\nduration = 1e30\n", "big.toml"),
                     {"big.toml", "run.duration", "1e+30"});
  EXPECT_INPUT_ERROR(parse_config("", "empty.toml", {"output.checkpoint_every=1e16"}),
                     {"--set", "output.checkpoint_every"});
  EXPECT_INPUT_ERROR(parse_config("", "empty.toml", {"initial.relax_time=1e30"}),
                     {"initial.relax_time"});
}

// ---- The shipped configurations still validate -----------------------------------------------

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ConfigBounds, ShippedRunConfigsValidate) {
  const std::filesystem::path root = GRANMD_SOURCE_DIR;
  int run_configs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(root / "configs")) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(load_config(entry.path()));
    ++run_configs;
  }
  EXPECT_GE(run_configs, 5);
}

// A preset is not a run config but names run configs and --set overrides for them
// (python/granmd/reproduce.py): each config with the preset's overrides and each seed must pass.
TEST(ConfigBounds, ShippedPresetsGiveValidRuns) {
  const std::filesystem::path root = GRANMD_SOURCE_DIR;
  const std::regex config_line(R"re(^config\s*=\s*"([^"]+)")re");
  const std::regex seeds_line(R"re(^seeds\s*=\s*\[([^\]]*)\])re");
  const std::regex overrides_line(R"re(^overrides\s*=\s*\[(.*)\])re");
  const std::regex quoted(R"re("([^"]*)")re");
  int presets = 0;
  for (const auto& entry : std::filesystem::directory_iterator(root / "configs" / "presets")) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    ++presets;
    std::vector<std::string> overrides;
    std::istringstream lines(slurp(entry.path()));
    std::string line, config;
    int runs = 0;
    std::smatch m;
    while (std::getline(lines, line)) {
      if (std::regex_search(line, m, overrides_line)) {
        const std::string list = m[1];
        for (auto it = std::sregex_iterator(list.begin(), list.end(), quoted);
             it != std::sregex_iterator(); ++it)
          overrides.push_back((*it)[1]);
      } else if (std::regex_search(line, m, config_line)) {
        config = m[1];
      } else if (std::regex_search(line, m, seeds_line)) {
        ASSERT_FALSE(config.empty()) << "seeds before config";
        std::istringstream seeds(std::regex_replace(std::string(m[1]), std::regex(","), " "));
        for (std::string seed; seeds >> seed; ++runs) {
          std::vector<std::string> set = overrides;
          set.push_back("initial.seed=" + seed);
          EXPECT_NO_THROW(load_config(root / config, set)) << config << " seed " << seed;
        }
      }
    }
    EXPECT_GE(runs, 1);
  }
  EXPECT_GE(presets, 3);
}

}  // namespace
}  // namespace granmd
