// validate(): each impossible value is refused with a message naming the key; the boundary values
// that are allowed pass.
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

namespace granmd {
namespace {

struct BadCase {
  const char* name;
  const char* toml;                // a file that is valid TOML but an impossible configuration
  std::vector<const char*> parts;  // what the message must contain
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class ImpossibleValue : public ::testing::TestWithParam<BadCase> {};

TEST_P(ImpossibleValue, IsRefusedNamingTheKey) {
  const BadCase& c = GetParam();
  try {
    (void)parse_config(c.toml, "bad.toml");
    FAIL() << "accepted:\n" << c.toml;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("bad.toml"), std::string::npos) << message;
    for (const char* part : c.parts) EXPECT_NE(message.find(part), std::string::npos) << message;
  }
}

// Box side for the default N = 10000 at density 0.3: L = 182.57.
const BadCase kBadCases[] = {
    {"n_particles", "[system]\nn_particles = 1", {"system.n_particles", ">= 2", "got 1"}},
    {"density_zero", "[system]\nnumber_density = 0.0", {"system.number_density", "> 0"}},
    {"density_negative", "[system]\nnumber_density = -0.1", {"system.number_density", "-0.1"}},
    {"box_length_zero", "[system]\nbox_length = 0", {"system.box_length", "> 0"}},
    {"both_box_specs",
     "[system]\nnumber_density = 0.3\nbox_length = 200",
     {"system.number_density", "system.box_length", "both"}},
    {"density_too_high",
     "[system]\nnumber_density = 0.5",
     {"system.number_density = 0.5", "0.45", "maximum number density is 0.4735"}},
    {"box_too_small_for_placement",
     "[system]\nbox_length = 100",
     {"system.box_length = 100.0", "system.n_particles = 10000", "0.4735", "box_length >= 145.4"}},
    {"box_too_small_for_cells",
     "[system]\nn_particles = 2",
     {"system.n_particles = 2", "L >= 4.2"}},
    {"r1", "[potential]\nr1 = 0", {"potential.r1", "> 0"}},
    {"r2_below_r1", "[potential]\nr2 = 0.9", {"potential.r2 must exceed potential.r1", "got 0.9"}},
    {"r2_equal_r1", "[potential]\nr2 = 1.0", {"potential.r2 must exceed potential.r1"}},
    {"shell_too_thick", "[potential]\nr2 = 2.0", {"potential.r2", "< 2 * potential.r1", "got 2.0"}},
    {"v0", "[potential]\nv0 = 0", {"potential.v0", "> 0"}},
    {"mu", "[friction]\nmu = -0.1", {"friction.mu", ">= 0", "-0.1"}},
    {"regularization",
     "[friction]\nregularization = \"soft\"",
     {"friction.regularization", "\"cap\", \"none\", \"smooth\"", "got \"soft\""}},
    {"epsilon", "[friction]\nepsilon = 0", {"friction.epsilon", "> 0"}},
    {"dt_zero", "[integrator]\ndt = 0", {"integrator.dt", "> 0"}},
    {"dt_negative", "[integrator]\ndt = -5e-4", {"integrator.dt", "-0.0005"}},
    {"dt_inf", "[integrator]\ndt = inf", {"integrator.dt", "finite"}},
    {"skin", "[neighbor]\nskin = 0", {"neighbor.skin", "> 0"}},
    {"sort_every", "[neighbor]\nsort_every = -1", {"neighbor.sort_every", ">= 0"}},
    {"contact_skin",
     "[neighbor]\nskin = 0.3\ncontact_skin = 0.2",
     {"neighbor.contact_skin", "<= skin / 2"}},
    {"seed", "[initial]\nseed = -3", {"initial.seed", "non-negative integer"}},
    {"speed", "[initial]\nspeed = 0", {"initial.speed", "> 0"}},
    {"relax_time", "[initial]\nrelax_time = -1", {"initial.relax_time", ">= 0"}},
    {"duration", "[run]\nduration = 0", {"run.duration", ">= integrator.dt = 0.0005", "got 0.0"}},
    {"threads", "[run]\nthreads = -2", {"run.threads", ">= 0"}},
    {"thermo_every", "[output]\nthermo_every = 0", {"output.thermo_every", ">= integrator.dt"}},
    {"checkpoint_every",
     "[output]\ncheckpoint_every = -1",
     {"output.checkpoint_every", "0 (only at the end) or >= integrator.dt"}},
    {"progress",
     "[output]\nprogress = \"sometimes\"",
     {"output.progress", "\"auto\", \"always\", \"never\"", "\"sometimes\""}},
    {"trajectory_negative",
     "[output]\ntrajectory_times = [-1]",
     {"output.trajectory_times[0]", ">= 0"}},
    {"trajectory_unsorted",
     "[output]\ntrajectory_times = [50, 20]",
     {"output.trajectory_times", "sorted ascending"}},
    {"trajectory_duplicate",
     "[output]\ntrajectory_times = [50, 50]",
     {"output.trajectory_times", "without duplicates"}},
    {"trajectory_nan",
     "[output]\ntrajectory_times = [nan]",
     {"output.trajectory_times[0]", "finite"}},
    {"distribution_negative",
     "[analysis]\ndistribution_times = [-1]",
     {"analysis.distribution_times[0]", ">= 0"}},
    {"distribution_unsorted",
     "[analysis]\ndistribution_times = [2, 1]",
     {"analysis.distribution_times", "sorted"}},
    {"distribution_duplicate",
     "[analysis]\ndistribution_times = [1, 1]",
     {"analysis.distribution_times", "duplicates"}},
    {"distribution_inf",
     "[analysis]\ndistribution_times = [inf]",
     {"analysis.distribution_times[0]", "finite"}},
    {"cell_side_zero", "[analysis]\ncell_side = 0", {"analysis.cell_side", "> 0"}},
    {"cell_side_above_box",
     "[analysis]\ncell_side = 400",
     {"analysis.cell_side", "at least 2 x 2 cells"}},
    {"cell_side_below_r1", "[analysis]\ncell_side = 0.5", {"analysis.cell_side", "potential.r1"}},
    {"lattice_one", "[analysis]\nlattice = 1", {"analysis.lattice", ">= 2"}},
    {"lattice_negative", "[analysis]\nlattice = -1", {"analysis.lattice", ">= 0"}},
    {"lattice_cells_below_r1",
     "[analysis]\nlattice = 183",
     {"analysis.lattice", "<= L / potential.r1 = 182"}},
    {"times_per_decade", "[analysis]\ntimes_per_decade = 0", {"analysis.times_per_decade", ">= 1"}},
    // 3D: at most 1024^3 coarse-graining boxes (L = 1062.7 here, 1063 boxes of side 1)
    {"lattice_3d_cell_side",
     "[system]\ndimension = 3\nn_particles = 120000000\nnumber_density = "
     "0.1\n[analysis]\ncell_side = 1.0",
     {"analysis.cell_side", "at most 1024^3 boxes", "1063^3"}},
    {"lattice_3d_explicit",
     "[system]\ndimension = 3\nn_particles = 120000000\nnumber_density = 0.1\n[analysis]\nlattice "
     "= 1025",
     {"analysis.lattice", "<= 1024 in 3D"}},
    {"first_time", "[analysis]\nfirst_time = 0", {"analysis.first_time", "> 0"}},
    {"cluster_cut", "[analysis]\ncluster_cut = 0", {"analysis.cluster_cut", "> 0"}},
    // refused here, not after the run has written its files (issue 23)
    {"cluster_cut_half_box",
     "[analysis]\ncluster_cut = 100",
     {"analysis.cluster_cut", "< L/2 = 91.2"}},
    {"cluster_cut_tiny",
     "[analysis]\ncluster_cut = 5e-324",
     {"analysis.cluster_cut", ">= potential.r1 / 10"}},
    {"haff_start", "[analysis]\nhaff_start = -1", {"analysis.haff_start", ">= 0"}},
    {"haff_end_negative", "[analysis]\nhaff_end = -1", {"analysis.haff_end", ">= 0"}},
    {"haff_end_before_start",
     "[analysis]\nhaff_start = 10\nhaff_end = 5",
     {"analysis.haff_end", "> analysis.haff_start = 10.0"}},
    {"growth_start", "[analysis]\ngrowth_start = -1", {"analysis.growth_start", ">= 0"}},
    {"growth_end_before_start",
     "[analysis]\ngrowth_start = 100\ngrowth_end = 50",
     {"analysis.growth_end", "> analysis.growth_start = 100.0"}},
    {"porod_kl_min", "[analysis]\nporod_kl_min = 0", {"analysis.porod_kl_min", "> 0"}},
    {"porod_kmax_fraction",
     "[analysis]\nporod_kmax_fraction = 1.5",
     {"analysis.porod_kmax_fraction", "in (0, 1]"}},
};

INSTANTIATE_TEST_SUITE_P(Config, ImpossibleValue, ::testing::ValuesIn(kBadCases),
                         [](const auto& info) { return std::string(info.param.name); });

// The limits themselves are allowed, so the checks are not stricter than documented.
TEST(ConfigValidate, BoundaryValuesPass) {
  const char* kEdges = R"(
[system]
n_particles = 2
box_length = 6.30001
[potential]
r2 = 1.9999
[friction]
mu = 0
[neighbor]
skin = 0.1001
sort_every = 0
[initial]
relax_time = 0
seed = 0
[run]
duration = 500
threads = 0
[output]
checkpoint_every = 0
trajectory_times = [0, 500]
[analysis]
lattice = 6
distribution_times = []
times_per_decade = 1
haff_start = 0
haff_end = 0
growth_start = 0
growth_end = 0.001
porod_kmax_fraction = 1.0
)";
  EXPECT_NO_THROW(parse_config(kEdges, "edges.toml"));
}

// A box too small for the default coarse-graining lattice is fine when the analysis is off.
TEST(ConfigValidate, DerivedLatticeOnlyCheckedWhenAnalysisRuns) {
  const char* kTiny = "[system]\nn_particles = 20\n[analysis]\nenabled = false\n";
  EXPECT_NO_THROW(parse_config(kTiny, "tiny.toml"));
  EXPECT_INPUT_ERROR(parse_config(kTiny, "tiny.toml", {"analysis.enabled=true"}),
                     {"analysis.cell_side", "analysis.enabled = false"});
}

TEST(ConfigValidate, PlacementLimitIsTheAreaFractionAtR2) {
  const double r2 = 1.1;
  const double max_density = kMaxPlacementFraction * 4 / (std::numbers::pi * r2 * r2);
  Config c = default_config();
  c.system.number_density = 0.999 * max_density;
  EXPECT_NO_THROW(validate(c));
  c.system.number_density = 1.001 * max_density;
  EXPECT_INPUT_ERROR(validate(c), {"system.number_density"});
  c.potential.r2 = 1.05;  // a thinner shell allows more disks
  EXPECT_NO_THROW(validate(c));
}

TEST(ConfigValidate, CatchesNonFiniteValuesSetInCode) {
  Config c = default_config();
  c.law_parameters.set("friction.mu", std::numeric_limits<double>::quiet_NaN());
  EXPECT_INPUT_ERROR(validate(c), {"friction.mu", "finite", "nan"});
  c = default_config();
  c.system.number_density.reset();
  c.system.box_length = std::numeric_limits<double>::infinity();
  EXPECT_INPUT_ERROR(validate(c), {"system.box_length", "finite"});
  c = default_config();
  c.analysis.distribution_times = {1, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_INPUT_ERROR(validate(c), {"analysis.distribution_times[1]"});
}

TEST(ConfigValidate, SeedMustFitATomlInteger) {
  Config c = default_config();
  c.initial.seed = std::numeric_limits<std::uint64_t>::max();
  EXPECT_INPUT_ERROR(validate(c), {"initial.seed"});
  c.initial.seed = std::numeric_limits<std::int64_t>::max();
  EXPECT_NO_THROW(validate(c));
  EXPECT_EQ(parse_config(to_toml(c), "seed.toml").initial.seed, c.initial.seed);
}

TEST(ConfigValidate, BothBoxSpecsInCode) {
  Config c = default_config();
  c.system.box_length = 200;
  EXPECT_INPUT_ERROR(validate(c), {"system.number_density", "system.box_length"});
}

}  // namespace
}  // namespace granmd

namespace granmd {
namespace {

// A run extended by a restart writes the frames that lie beyond its first duration then.
TEST(Validate, TrajectoryTimesAfterTheDurationAreAccepted) {
  EXPECT_NO_THROW(
      parse_config("[run]\nduration = 10\n[output]\ntrajectory_times = [5, 20]\n", "config.toml"));
}

}  // namespace
}  // namespace granmd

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

namespace granmd {
namespace {

// output.author goes into an HDF5 attribute (64 KB at most): refused before the run writes
// anything.
TEST(Validate, AnOverlongAuthorIsRefusedNamingTheKey) {
  Config c = default_config();
  c.output.author = std::string(4096, 'a');
  EXPECT_NO_THROW(validate(c));
  c.output.author = std::string(70000, 'a');
  EXPECT_INPUT_ERROR(validate(c), {"output.author", "at most 4096 bytes", "70000 bytes"});
}

}  // namespace
}  // namespace granmd

namespace granmd {
namespace {

// A dense state given as initial.file (a 40 x 40 lattice of spacing 1.05 in L = 42: area
// fraction 0.71, beyond random placement's jamming) is not refused by the placement check,
// which only random starts use; the same density without a file is.
TEST(Validate, TheRandomPlacementCheckIsForRandomStartsOnly) {
  Config c = default_config();
  c.system.n_particles = 1600;
  c.system.number_density.reset();
  c.system.box_length = 42.0;
  EXPECT_INPUT_ERROR(validate(c), {"random placement"});
  c.initial.file = "lattice.h5";
  EXPECT_NO_THROW(validate(c));
}

}  // namespace
}  // namespace granmd
