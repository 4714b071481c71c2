// validate(): each impossible value is refused with a message naming the key; the boundary values
// that are allowed pass.
// The bounds on times and counts and the shipped configs are in test_config_bounds.cpp.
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
