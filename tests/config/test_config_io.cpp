// Reading, overriding and writing configurations (config_io.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "expect_input_error.hpp"
#include "granmd/config/config_io.hpp"

namespace granmd {
namespace {

// Every key set to a value different from its default (checked by EveryKeyDiffersFromDefault), so
// that the round trip exercises every field and a key dropped by to_toml or by the reader shows.
constexpr const char* kFullFile = R"(
[system]
n_particles = 2500
box_length = 120.5

[potential]
law = "hertz"
r1 = 1.05
r2 = 1.2
v0 = 12.5
k_n = 3000.0

[friction]
mu = 0.25
regularization = "smooth"
epsilon = 2.5e-3

[dissipation]
law = "kuwabara-kono"
restitution = 0.5
damping = 7.5

[integrator]
dt = 2.5e-4

[neighbor]
skin = 0.4
contact_skin = 0.07
sort_every = 1000

[initial]
seed = 987654321012
speed = 1.5
relax_time = 20
file = "runs/a \"quoted\" path\\state\t1.h5"
format = "lammps-dump"
frame = -3

[run]
duration = 300.0
threads = 4
adapt_threads = false

[output]
thermo_every = 0.25
trajectory_times = [0, 10.5, 300]
checkpoint_every = 0.0
progress = "never"
formats = ["h5md", "gsd", "xyz"]
author = "A. N. Author"

[analysis]
enabled = false
cell_side = 6.5
lattice = 16
distribution_times = [1.0, 2.0]
times_per_decade = 10
first_time = 0.5
cluster_cut = 1.25
haff_start = 1.0
haff_end = 30.0
growth_start = 50.0
growth_end = 250.0
porod_kl_min = 2.5
porod_kmax_fraction = 0.4
)";

// "section.key" -> value text, from to_toml output.
std::map<std::string, std::string> key_values(const std::string& toml) {
  std::map<std::string, std::string> out;
  std::istringstream in(toml);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.size() - 2);
      continue;
    }
    const auto eq = line.find(" = ");
    out[section + "." + line.substr(0, eq)] = line.substr(eq + 3);
  }
  return out;
}

TEST(ConfigIo, EmptyFileGivesDefaults) {
  const Config c = parse_config("", "empty.toml");
  EXPECT_EQ(c, default_config());
  EXPECT_EQ(c.system.n_particles, 10000);
  ASSERT_TRUE(c.system.number_density.has_value());
  EXPECT_EQ(*c.system.number_density, 0.30);
  EXPECT_FALSE(c.system.box_length.has_value());
  EXPECT_EQ(c.integrator.dt, 5e-4);
  EXPECT_EQ(c.law_word("friction.regularization"), "cap");
  EXPECT_EQ(c.analysis.distribution_times, (std::vector<double>{50, 150, 300, 500}));
  EXPECT_NO_THROW(validate(default_config()));
}

TEST(ConfigIo, MissingKeysKeepDefaults) {
  const Config c = parse_config("[friction]\nmu = 0.2\n", "part.toml");
  Config expected = default_config();
  expected.law_parameters.set("friction.mu", 0.2);
  EXPECT_EQ(c, expected);
}

TEST(ConfigIo, FullFileIsReadIntoEveryField) {
  const Config c = parse_config(kFullFile, "full.toml");
  EXPECT_EQ(c.system.n_particles, 2500);
  EXPECT_FALSE(c.system.number_density.has_value());
  EXPECT_EQ(c.system.box_length, 120.5);
  EXPECT_EQ(c.potential.r1, 1.05);
  EXPECT_EQ(c.potential.r2, 1.2);
  EXPECT_EQ(c.law_number("potential.v0"), 12.5);
  EXPECT_EQ(c.potential.law, "hertz");
  EXPECT_EQ(c.law_number("potential.k_n"), 3000.0);
  EXPECT_EQ(c.law_number("friction.mu"), 0.25);
  EXPECT_EQ(c.law_word("friction.regularization"), "smooth");
  EXPECT_EQ(c.law_number("friction.epsilon"), 2.5e-3);
  EXPECT_EQ(c.dissipation.normal, "kuwabara-kono");  // dissipation.law, mapped onto the slots
  EXPECT_EQ(c.dissipation.tangential, "none");
  EXPECT_FALSE(c.dissipation.law.has_value());
  EXPECT_EQ(c.law_number("dissipation.restitution"), 0.5);
  EXPECT_EQ(c.law_number("dissipation.damping"), 7.5);
  EXPECT_EQ(c.integrator.dt, 2.5e-4);
  EXPECT_EQ(c.neighbor.skin, 0.4);
  EXPECT_EQ(c.neighbor.sort_every, 1000);
  EXPECT_EQ(c.neighbor.contact_skin, 0.07);
  EXPECT_EQ(c.initial.seed, 987654321012u);
  EXPECT_EQ(c.initial.speed, 1.5);
  EXPECT_EQ(c.initial.relax_time, 20.0);  // an integer where a double is expected
  EXPECT_EQ(c.initial.file, "runs/a \"quoted\" path\\state\t1.h5");
  EXPECT_EQ(c.run.duration, 300.0);
  EXPECT_EQ(c.run.threads, 4);
  EXPECT_EQ(c.output.thermo_every, 0.25);
  EXPECT_EQ(c.output.trajectory_times, (std::vector<double>{0, 10.5, 300}));
  EXPECT_EQ(c.output.checkpoint_every, 0.0);
  EXPECT_EQ(c.output.progress, "never");
  EXPECT_EQ(c.output.formats, (std::vector<std::string>{"h5md", "gsd", "xyz"}));
  EXPECT_EQ(c.output.author, "A. N. Author");
  EXPECT_FALSE(c.analysis.enabled);
  EXPECT_EQ(c.analysis.cell_side, 6.5);
  EXPECT_EQ(c.analysis.lattice, 16);
  EXPECT_EQ(c.analysis.distribution_times, (std::vector<double>{1, 2}));
  EXPECT_EQ(c.analysis.times_per_decade, 10);
  EXPECT_EQ(c.analysis.first_time, 0.5);
  EXPECT_EQ(c.analysis.cluster_cut, 1.25);
  EXPECT_EQ(c.analysis.haff_start, 1.0);
  EXPECT_EQ(c.analysis.haff_end, 30.0);
  EXPECT_EQ(c.analysis.growth_start, 50.0);
  EXPECT_EQ(c.analysis.growth_end, 250.0);
  EXPECT_EQ(c.analysis.porod_kl_min, 2.5);
  EXPECT_EQ(c.analysis.porod_kmax_fraction, 0.4);
}

TEST(ConfigIo, DimensionRoundTrips) {
  const Config c =
      parse_config("[system]\ndimension = 3\n[analysis]\nenabled = false\n", "three.toml");
  EXPECT_EQ(c.system.dimension, 3);
  EXPECT_EQ(parse_config(to_toml(c), "again.toml").system.dimension, 3);
  EXPECT_NEAR(c.box_length(), std::cbrt(10000 / 0.3), 1e-12);  // L = (N / sigma)^(1/3)
  EXPECT_EQ(default_config().system.dimension, 2);
}

TEST(ConfigIo, EveryKeyDiffersFromDefault) {
  const auto full = key_values(to_toml(parse_config(kFullFile, "full.toml")));
  const auto defaults = key_values(to_toml(default_config()));
  // Every key but the unset one of number_density/box_length and the older dissipation.law,
  // which a resolved configuration never holds.
  EXPECT_EQ(defaults.size(), 47u);
  for (const auto& [key, value] : defaults) {
    // system.dimension = 3 excludes keys the full file sets (initial.file, the in-situ
    // analysis): its round trip is DimensionRoundTrips.
    if (key == "system.dimension") continue;
    EXPECT_NE(full.count(key) ? full.at(key) : "(unset)", value) << key;
  }
}

TEST(ConfigIo, FullFileRoundTrips) {
  const Config c = parse_config(kFullFile, "full.toml");
  const std::string text = to_toml(c);
  const Config back = parse_config(text, "written.toml");
  EXPECT_EQ(back, c) << text;
  EXPECT_EQ(to_toml(back), text);
}

TEST(ConfigIo, DefaultsRoundTrip) {
  const Config c = default_config();
  EXPECT_EQ(parse_config(to_toml(c), "written.toml"), c);
}

TEST(ConfigIo, AwkwardDoublesRoundTripBitForBit) {
  Config c = default_config();
  c.integrator.dt = 1e-3 / 3;
  c.law_parameters.set("friction.mu", 0.1 + 0.2);    // 0.30000000000000004
  c.law_parameters.set("potential.v0", 1e20);        // exponent form
  c.initial.speed = 2.0;                             // integral value, written as a float
  c.law_parameters.set("friction.epsilon", 5e-324);  // smallest subnormal
  c.run.duration = 1e11;  // within the step limit (validate.cpp), still in exponent form
  c.output.trajectory_times = {1.0 / 7, 2.0 / 7};
  c.initial.file = std::string("ctrl\x01\x7f and unicode \xc3\xa9");
  const Config back = parse_config(to_toml(c), "written.toml");
  EXPECT_EQ(back, c) << to_toml(c);
}

TEST(ConfigIo, ToTomlWritesFloatsAsFloats) {
  const std::string text = to_toml(default_config());
  EXPECT_NE(text.find("r1 = 1.0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("dt = 0.0005\n"), std::string::npos) << text;
  EXPECT_NE(text.find("n_particles = 10000\n"), std::string::npos) << text;
  EXPECT_NE(text.find("number_density = 0.3\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("box_length ="), std::string::npos) << text;
}

// ---- Overrides ------------------------------------------------------------------------------

TEST(ConfigOverride, EachType) {
  Config c = default_config();
  apply_override(c, "integrator.dt=1e-3");
  EXPECT_EQ(c.integrator.dt, 1e-3);
  apply_override(c, "potential.v0=20");  // integer for a double
  EXPECT_EQ(c.law_number("potential.v0"), 20.0);
  apply_override(c, "system.n_particles=500");
  EXPECT_EQ(c.system.n_particles, 500);
  apply_override(c, "initial.seed=42");
  EXPECT_EQ(c.initial.seed, 42u);
  apply_override(c, "output.progress=\"never\"");
  EXPECT_EQ(c.output.progress, "never");
  apply_override(c, "friction.regularization=none");  // bare word: not TOML, taken as a string
  EXPECT_EQ(c.law_word("friction.regularization"), "none");
  apply_override(c, "initial.file=runs/x/state.h5");
  EXPECT_EQ(c.initial.file, "runs/x/state.h5");
  apply_override(c, "output.trajectory_times=[10, 20.5]");
  EXPECT_EQ(c.output.trajectory_times, (std::vector<double>{10, 20.5}));
  apply_override(c, "analysis.enabled=false");
  EXPECT_FALSE(c.analysis.enabled);
  apply_override(c, " run.threads = 3 ");  // spaces around the key and the value
  EXPECT_EQ(c.run.threads, 3);
}

TEST(ConfigOverride, AppliedAfterTheFileAndValidated) {
  const Config c = parse_config("[friction]\nmu = 0.2\n", "f.toml", {"friction.mu=0.3"});
  EXPECT_EQ(c.law_number("friction.mu"), 0.3);
  EXPECT_INPUT_ERROR(parse_config("", "f.toml", {"friction.mu=-1"}), {"friction.mu", "--set"});
}

TEST(ConfigOverride, BoxSpecificationReplacesTheFiles) {
  const Config a =
      parse_config("[system]\nnumber_density = 0.2\n", "f.toml", {"system.box_length=300"});
  EXPECT_FALSE(a.system.number_density.has_value());
  EXPECT_EQ(a.system.box_length, 300.0);
  const Config b =
      parse_config("[system]\nbox_length = 300\n", "f.toml", {"system.number_density=0.2"});
  EXPECT_EQ(b.system.number_density, 0.2);
  EXPECT_FALSE(b.system.box_length.has_value());
  EXPECT_INPUT_ERROR(
      parse_config("", "f.toml", {"system.number_density=0.2", "system.box_length=300"}),
      {"--set", "system.number_density", "system.box_length"});
}

TEST(ConfigOverride, ErrorsSayTheyCameFromSet) {
  Config c = default_config();
  const Config before = c;
  EXPECT_INPUT_ERROR(apply_override(c, "friction.muu=1"),
                     {"--set", "unknown key 'friction.muu'", "mu, regularization, epsilon"});
  EXPECT_INPUT_ERROR(apply_override(c, "frction.mu=1"), {"--set", "unknown section 'frction'"});
  EXPECT_INPUT_ERROR(apply_override(c, "integrator.dt=abc"),
                     {"--set", "'integrator.dt' must be a number, got string \"abc\""});
  EXPECT_INPUT_ERROR(apply_override(c, "system.n_particles=1.5"), {"--set", "system.n_particles"});
  EXPECT_INPUT_ERROR(apply_override(c, "output.trajectory_times=[1, \"x\"]"),
                     {"--set", "output.trajectory_times[1]"});
  EXPECT_INPUT_ERROR(apply_override(c, "integrator.dt=inf"), {"--set", "integrator.dt", "finite"});
  EXPECT_INPUT_ERROR(apply_override(c, "integrator.dt"), {"--set", "section.key=value"});
  EXPECT_INPUT_ERROR(apply_override(c, "dt=1"), {"--set", "section.key=value"});
  EXPECT_EQ(c, before);  // a failed override changes nothing
}

// ---- Bad files ------------------------------------------------------------------------------

TEST(ConfigIo, UnknownSectionOrKey) {
  EXPECT_INPUT_ERROR(parse_config("[frction]\nmu = 0.1\n", "config.toml"),
                     {"config.toml", "unknown section 'frction'", "friction"});
  EXPECT_INPUT_ERROR(parse_config("[friction]\nmuu = 0.1\n", "config.toml"),
                     {"config.toml: unknown key 'friction.muu' (known keys in [friction]: mu, "
                      "regularization, epsilon)"});
  EXPECT_INPUT_ERROR(parse_config("dt = 1\n", "config.toml"), {"config.toml", "'dt'", "section"});
  EXPECT_INPUT_ERROR(parse_config("[friction.sub]\nx = 1\n", "config.toml"), {"friction.sub"});
  EXPECT_INPUT_ERROR(parse_config("system = 3\n", "config.toml"), {"'system' must be a table"});
}

TEST(ConfigIo, WrongTypes) {
  EXPECT_INPUT_ERROR(parse_config("[integrator]\ndt = \"abc\"\n", "config.toml"),
                     {"config.toml: 'integrator.dt' must be a number, got string \"abc\""});
  EXPECT_INPUT_ERROR(parse_config("[system]\nn_particles = 1.5\n", "config.toml"),
                     {"'system.n_particles' must be an integer, got float 1.5"});
  EXPECT_INPUT_ERROR(parse_config("[initial]\nseed = -1\n", "config.toml"),
                     {"'initial.seed' must be a non-negative integer"});
  EXPECT_INPUT_ERROR(parse_config("[initial]\nseed = 1.0\n", "config.toml"), {"initial.seed"});
  EXPECT_INPUT_ERROR(parse_config("[run]\nthreads = 3000000000\n", "config.toml"),
                     {"'run.threads' must be an integer between"});
  EXPECT_INPUT_ERROR(parse_config("[friction]\nregularization = 1\n", "config.toml"),
                     {"'friction.regularization' must be a string, got integer 1"});
  EXPECT_INPUT_ERROR(parse_config("[analysis]\nenabled = 1\n", "config.toml"),
                     {"'analysis.enabled' must be a boolean"});
  EXPECT_INPUT_ERROR(parse_config("[output]\ntrajectory_times = 50\n", "config.toml"),
                     {"'output.trajectory_times' must be an array of numbers"});
  EXPECT_INPUT_ERROR(parse_config("[output]\ntrajectory_times = [50, \"x\"]\n", "config.toml"),
                     {"'output.trajectory_times[1]' must be a number"});
  EXPECT_INPUT_ERROR(parse_config("[integrator]\ndt = nan\n", "config.toml"),
                     {"'integrator.dt' must be a finite number, got float nan"});
  EXPECT_INPUT_ERROR(parse_config("[run]\nduration = inf\n", "config.toml"), {"run.duration"});
  EXPECT_INPUT_ERROR(parse_config("[analysis]\ndistribution_times = [1, -inf]\n", "config.toml"),
                     {"analysis.distribution_times[1]"});
}

TEST(ConfigIo, TomlSyntaxErrorNamesFileAndLine) {
  EXPECT_INPUT_ERROR(parse_config("[friction]\nmu = = 1\n", "config.toml"), {"config.toml:2:"});
  EXPECT_INPUT_ERROR(parse_config("[friction]\nmu = 1\nmu = 2\n", "config.toml"), {"config.toml"});
}

TEST(ConfigIo, LoadConfigReadsFileAndNamesMissingOne) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("granmd_config_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "run.toml";
  std::ofstream(file) << "[friction]\nmu = 0.2\n";
  const Config c = load_config(file, {"integrator.dt=1e-4"});
  EXPECT_EQ(c.law_number("friction.mu"), 0.2);
  EXPECT_EQ(c.integrator.dt, 1e-4);
  std::ofstream(file) << "[friction]\nmuu = 0.2\n";
  EXPECT_INPUT_ERROR(load_config(file), {file.string(), "friction.muu"});
  EXPECT_INPUT_ERROR(load_config(dir / "missing.toml"), {"missing.toml", "no such file"});
  EXPECT_INPUT_ERROR(load_config(dir), {dir.string(), "not a regular file"});
  std::filesystem::remove_all(dir);
}

// ---- Derived quantities ---------------------------------------------------------------------

TEST(ConfigBoxLength, FromDensityOrGiven) {
  const Config by_density =
      parse_config("[system]\nn_particles = 250000\nnumber_density = 0.3\n", "d.toml");
  EXPECT_DOUBLE_EQ(by_density.box_length(), std::sqrt(250000 / 0.3));
  const Config by_length =
      parse_config("[system]\nn_particles = 2500\nbox_length = 100\n", "l.toml");
  EXPECT_EQ(by_length.box_length(), 100.0);
  Config neither;  // hand-built: the default density
  neither.system.n_particles = 3000;
  EXPECT_DOUBLE_EQ(neither.box_length(), 100.0);
  EXPECT_NO_THROW(validate(neither));
}

}  // namespace
}  // namespace granmd
