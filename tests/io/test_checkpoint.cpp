// Checkpoints must give back every double bit for bit, in memory order, and be written
// atomically; every value read back is validated (a NaN position, a short thermo log, a missing
// scalar are refused naming the file and the dataset).
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "granmd/config/config_io.hpp"
#include "granmd/io/checkpoint.hpp"
#include "granmd/io/h5md.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

constexpr double kLength = 37.5;  // box side of awkward_state

// Doubles that a careless format would change: decimal fractions, denormals, signed zero, the
// largest finite values, infinities and a NaN with a payload (the extra arrays carry them; the
// state is validated on reading and gets the finite ones).
std::vector<double> awkward_values() {
  return {0.1,
          1.0 / 3.0,
          -0.0,
          std::numeric_limits<double>::denorm_min(),
          -2.5e-310,
          1e308,
          -std::numeric_limits<double>::max(),
          std::numeric_limits<double>::infinity(),
          std::bit_cast<double>(std::uint64_t{0x7ff8000000000123}),  // quiet NaN, payload 0x123
          std::numeric_limits<double>::epsilon()};
}

// The finite awkward values (velocities and forces).
std::vector<double> awkward_finite_values() {
  return {0.1,
          1.0 / 3.0,
          -0.0,
          std::numeric_limits<double>::denorm_min(),
          -2.5e-310,
          1e308,
          -std::numeric_limits<double>::max(),
          std::numeric_limits<double>::epsilon(),
          -7.25,
          123456.789};
}

// Awkward positions that are inside the box as the run leaves them: the edges of [0, L] (L
// itself from the placement's L * u rounding up, a few ulps below 0 from Box::wrap), signed zero,
// denormals.
std::vector<double> awkward_positions() {
  return {0.1,
          1.0 / 3.0,
          -0.0,
          std::numeric_limits<double>::denorm_min(),
          -kPositionSlack * kLength,
          std::nextafter(kLength, 0.0),
          kLength,
          std::numeric_limits<double>::epsilon(),
          0.0,
          kLength - 0.1};
}

ParticleState awkward_state() {
  const std::vector<double> v = awkward_finite_values();
  const std::vector<double> p = awkward_positions();
  ParticleState s = shuffled_state(v.size(), kLength, 3);
  for (std::size_t i = 0; i < v.size(); ++i) {
    // Every array sees every awkward value, at different places.
    s.x[i] = p[i];
    s.y[i] = p[(i + 1) % p.size()];
    s.vx[i] = v[(i + 2) % v.size()];
    s.vy[i] = v[(i + 3) % v.size()];
    s.fx[i] = v[(i + 4) % v.size()];
    s.fy[i] = v[(i + 5) % v.size()];
  }
  s.step = -123456789012345;
  s.time = 0.1 + 0.2;
  s.dissipated = std::numeric_limits<double>::denorm_min();
  return s;
}

CheckpointExtra awkward_extra() {
  CheckpointExtra e;
  e.config_toml = "[system]\nn_particles = 10 # ünïcode\n\n[output]\ntrajectory_times = [0.5]\n";
  const std::vector<double> v = awkward_values();
  e.scalars = {{"thermo.next_time", 12.5}, {"frames.next_index", 3.0}, {"tiny", -0.0}};
  e.arrays = {{"analysis.times", v}, {"empty", {}}};  // NaN and inf: not state, not checked
  return e;
}

void expect_same(const Checkpoint& c, const ParticleState& s, const CheckpointExtra& e) {
  expect_same_bits(c.state.x, s.x, "x");
  expect_same_bits(c.state.y, s.y, "y");
  expect_same_bits(c.state.vx, s.vx, "vx");
  expect_same_bits(c.state.vy, s.vy, "vy");
  expect_same_bits(c.state.fx, s.fx, "fx");
  expect_same_bits(c.state.fy, s.fy, "fy");
  EXPECT_EQ(c.state.id, s.id);  // memory order kept, not sorted by id
  EXPECT_EQ(c.state.image_x, s.image_x);
  EXPECT_EQ(c.state.image_y, s.image_y);
  EXPECT_EQ(c.state.step, s.step);
  EXPECT_EQ(bits(c.state.time), bits(s.time));
  EXPECT_EQ(bits(c.state.dissipated), bits(s.dissipated));
  EXPECT_EQ(bits(c.state.box.length), bits(s.box.length));
  EXPECT_EQ(bits(c.state.box.inv_length), bits(s.box.inv_length));

  EXPECT_EQ(c.extra.config_toml, e.config_toml);
  ASSERT_EQ(c.extra.scalars.size(), e.scalars.size());
  for (const auto& [key, value] : e.scalars) {
    ASSERT_TRUE(c.extra.scalars.count(key)) << key;
    EXPECT_EQ(bits(c.extra.scalars.at(key)), bits(value)) << key;
  }
  ASSERT_EQ(c.extra.arrays.size(), e.arrays.size());
  for (const auto& [key, values] : e.arrays) {
    ASSERT_TRUE(c.extra.arrays.count(key)) << key;
    expect_same_bits(c.extra.arrays.at(key), values, key);
  }
}

using CheckpointTest = IoTest;

TEST_F(CheckpointTest, RoundTripIsBitExactInMemoryOrder) {
  const ParticleState s = awkward_state();
  const CheckpointExtra e = awkward_extra();
  const fs::path path = file("checkpoint.h5");
  write_checkpoint(path, s, e);
  EXPECT_EQ(listing(), std::vector<std::string>{"checkpoint.h5"});  // no temporary left
  expect_same(read_checkpoint(path), s, e);
}

// A checkpoint written before granmd counted box crossings has no image datasets: it restarts
// them at zero. A malformed one is refused naming it.
TEST_F(CheckpointTest, ImageCountsAbsentFromAnOlderCheckpointAreZeroAndBadOnesAreRefused) {
  const ParticleState s = shuffled_state(6, 10.0, 4);
  ASSERT_TRUE(std::ranges::any_of(s.image_x, [](std::int32_t i) { return i != 0; }));
  const fs::path older = file("older.h5"), bad = file("bad.h5");
  write_checkpoint(older, s, {});
  write_checkpoint(bad, s, {});
  EXPECT_PYTHON_OK(run_python(dir_, R"PY(
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], 'a') as f:
    del f['state/image_x'], f['state/image_y']
with h5py.File(sys.argv[2], 'a') as f:
    del f['state/image_y']
    f['state/image_y'] = np.zeros(5, dtype=np.int32)
print('ok')
)PY",
                              {older.string(), bad.string()}));
  const Checkpoint c = read_checkpoint(older);
  EXPECT_EQ(c.state.image_x, std::vector<std::int32_t>(6, 0));
  EXPECT_EQ(c.state.image_y, std::vector<std::int32_t>(6, 0));
  EXPECT_EQ(c.state.x, s.x);
  expect_input_error([&] { read_checkpoint(bad); },
                     {"bad.h5", "'state/image_y'", "shape [5]", "[6]"});
}

// A 3D state keeps its third components, its z image counts and its dimension; a 2D checkpoint
// has no state/dimension (the file it always was) and reads back as 2D.
TEST_F(CheckpointTest, AThreeDimensionalStateRoundTrips) {
  ParticleState s = awkward_state();
  s.dimension = 3;
  s.z = s.y;
  std::reverse(s.z.begin(), s.z.end());
  s.vz = s.vx;
  s.fz = s.fy;
  s.image_z.assign(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i) s.image_z[i] = static_cast<std::int32_t>(i) - 4;
  const fs::path path = file("three.h5");
  write_checkpoint(path, s, awkward_extra());
  const Checkpoint c = read_checkpoint(path);
  expect_same(c, s, awkward_extra());
  EXPECT_EQ(c.state.dimension, 3);
  expect_same_bits(c.state.z, s.z, "z");
  expect_same_bits(c.state.vz, s.vz, "vz");
  expect_same_bits(c.state.fz, s.fz, "fz");
  EXPECT_EQ(c.state.image_z, s.image_z);
  const fs::path flat = file("flat.h5");
  write_checkpoint(flat, awkward_state(), awkward_extra());
  EXPECT_EQ(read_checkpoint(flat).state.dimension, 2);
  EXPECT_TRUE(read_checkpoint(flat).state.z.empty());
  s.fz.pop_back();  // a 3D state missing a component is the caller's bug
  EXPECT_THROW(write_checkpoint(file("bad3.h5"), s, {}), std::invalid_argument);
}

TEST_F(CheckpointTest, EmptyExtrasRoundTrip) {
  const ParticleState s = shuffled_state(5, 10.0, 11);
  const CheckpointExtra e;  // empty config, no reference positions, no observers
  const fs::path path = file("checkpoint.h5");
  write_checkpoint(path, s, e);
  expect_same(read_checkpoint(path), s, e);
}

TEST_F(CheckpointTest, OverwriteReplacesAndBadInputKeepsTheOldFile) {
  const fs::path path = file("checkpoint.h5");
  const ParticleState first = shuffled_state(5, 10.0, 1);
  write_checkpoint(path, first, {});
  const ParticleState second = shuffled_state(8, 11.0, 2);
  write_checkpoint(path, second, {});
  EXPECT_EQ(read_checkpoint(path).state.size(), 8u);

  CheckpointExtra bad;
  bad.scalars["a/b"] = 1.0;
  EXPECT_THROW(write_checkpoint(path, first, bad), std::invalid_argument);
  expect_same(read_checkpoint(path), second, {});
  EXPECT_EQ(listing(), std::vector<std::string>{"checkpoint.h5"});
}

TEST_F(CheckpointTest, ATrajectoryIsNotACheckpoint) {
  const fs::path path = file("traj.h5");
  H5mdTrajectoryWriter writer;
  writer.open(path, 5, 10.0, {});
  writer.append(shuffled_state(5, 10.0, 1));
  writer.close();
  expect_input_error([&] { read_checkpoint(path); }, {path.string(), "not a granmd checkpoint"});
}

TEST_F(CheckpointTest, DamagedCheckpointsNameFileAndDataset) {
  const fs::path path = file("checkpoint.h5");
  write_checkpoint(path, awkward_state(), awkward_extra());

  // One damaged copy <dir>/<variant>.h5 per variant, all in one Python run.
  const std::string script = R"(
import os, shutil, sys, h5py
source = sys.argv[1]
for variant in sys.argv[2:]:
    path = os.path.join(os.path.dirname(source), variant + '.h5')
    shutil.copy(source, path)
    with h5py.File(path, 'a') as f:
        if variant == 'missing_vx':
            del f['state/vx']
        elif variant == 'short_fy':
            del f['state/fy']
            f['state/fy'] = [1.0, 2.0]
        elif variant == 'duplicate_id':
            ids = f['state/id'][()]
            ids[0] = ids[1]
            f['state/id'][...] = ids
        else:
            raise SystemExit('unknown variant ' + variant)
print('ok')
)";
  struct Case {
    std::string variant;
    std::vector<std::string> message;
  };
  const std::vector<Case> cases = {{"missing_vx", {"missing dataset 'state/vx'"}},
                                   {"short_fy", {"'state/fy'", "shape [2]", "[10]"}},
                                   {"duplicate_id", {"'state/id'", "permutation"}}};
  std::vector<std::string> args{path.string()};
  for (const Case& c : cases) args.push_back(c.variant);
  EXPECT_PYTHON_OK(run_python(dir_, script, args));
  for (const Case& c : cases) {
    SCOPED_TRACE(c.variant);
    const fs::path damaged = file(c.variant + ".h5");
    std::vector<std::string> parts = c.message;
    parts.push_back(damaged.string() + ": ");
    expect_input_error([&] { read_checkpoint(damaged); }, parts);
  }

  fs::resize_file(path, fs::file_size(path) / 2);
  expect_input_error([&] { read_checkpoint(path); }, {path.string() + ": ", "truncated"});
}

// Values that would crash or mislead the engine are refused on reading, naming the dataset and
// the particle: NaN, 1e20 and -1 in a position, inf and NaN in velocities and forces, a NaN time.
TEST_F(CheckpointTest, NonFiniteOrOutOfBoxStateIsRefused) {
  const fs::path path = file("checkpoint.h5");
  write_checkpoint(path, awkward_state(), awkward_extra());
  const std::string script = R"(
import math, os, shutil, sys, h5py
source = sys.argv[1]
for variant in sys.argv[2:]:
    path = os.path.join(os.path.dirname(source), variant + '.h5')
    shutil.copy(source, path)
    with h5py.File(path, 'a') as f:
        if variant == 'x_nan':
            f['state/x'][3] = math.nan
        elif variant == 'x_huge':
            f['state/x'][4] = 1e20
        elif variant == 'y_negative':
            f['state/y'][5] = -1.0
        elif variant == 'x_beyond_box':
            f['state/x'][6] = 37.5 * (1 + 1e-15)
        elif variant == 'vx_inf':
            f['state/vx'][7] = math.inf
        elif variant == 'fy_nan':
            f['state/fy'][8] = math.nan
        elif variant == 'time_nan':
            f['state/time'][()] = math.nan
        elif variant == 'dissipated_inf':
            f['state/dissipated'][()] = -math.inf
        else:
            raise SystemExit('unknown variant ' + variant)
print('ok')
)";
  struct Case {
    std::string variant;
    std::vector<std::string> message;
  };
  const std::vector<Case> cases = {
      {"x_nan", {"dataset 'state/x'", "particle 3", "nan", "inside the box [0, L = 37.5]"}},
      {"x_huge", {"dataset 'state/x'", "particle 4", "1e+20", "inside the box"}},
      {"y_negative", {"dataset 'state/y'", "particle 5", "-1", "inside the box"}},
      {"x_beyond_box", {"dataset 'state/x'", "particle 6", "inside the box"}},
      {"vx_inf", {"dataset 'state/vx'", "particle 7", "inf", "finite number is expected"}},
      {"fy_nan", {"dataset 'state/fy'", "particle 8", "nan", "finite number is expected"}},
      {"time_nan", {"dataset 'state/time'", "finite number is expected"}},
      {"dissipated_inf", {"dataset 'state/dissipated'", "-inf", "finite number is expected"}}};
  std::vector<std::string> args{path.string()};
  for (const Case& c : cases) args.push_back(c.variant);
  EXPECT_PYTHON_OK(run_python(dir_, script, args));
  for (const Case& c : cases) {
    SCOPED_TRACE(c.variant);
    const fs::path damaged = file(c.variant + ".h5");
    std::vector<std::string> parts = c.message;
    parts.push_back(damaged.string() + ": ");
    expect_input_error([&] { read_checkpoint(damaged); }, parts);
  }
}

// ---- check_checkpoint_for_run ---------------------------------------------------------------

// The run the checkpoints below belong to: N = 100 at density 0.3 (L = 18.257), dt = 5e-4.
Config run_config() {
  Config c = default_config();
  c.system.n_particles = 100;
  c.analysis.enabled = false;
  validate(c);
  return c;
}

const std::vector<std::string> kColumns = {"step", "time", "temperature"};
const std::vector<std::string> kScalars = {"pair_potential_energy", "pair_virial"};

// A checkpoint as the run driver writes it at step 2000 (t = 1), with 3 thermo rows.
void write_run_checkpoint(const fs::path& path, const Config& c) {
  ParticleState s = shuffled_state(100, c.box_length(), 5);
  s.step = 2000;
  s.time = static_cast<double>(s.step) * c.integrator.dt;
  CheckpointExtra e;
  e.config_toml = to_toml(c);
  e.scalars = {{"pair_potential_energy", 0.25}, {"pair_virial", -1.5}, {"other", 1.0}};
  e.arrays = {{"thermo_step", {0, 1000, 2000}},
              {"thermo_time", {0.0, 0.5, 1.0}},
              {"thermo_temperature", {0.5, 0.49, 0.48}}};
  write_checkpoint(path, s, e);
}

void check_for_run(const fs::path& path, const Config& c) {
  check_checkpoint_for_run(read_checkpoint(path), c, kColumns, kScalars, path);
}

TEST_F(CheckpointTest, ACheckpointOfTheRunPassesTheRunChecks) {
  const Config c = run_config();
  const fs::path path = file("checkpoint.h5");
  write_run_checkpoint(path, c);
  EXPECT_NO_THROW(check_for_run(path, c));
  // A negative step (inside the elastic stage) and an empty log are fine too.
  ParticleState s = read_checkpoint(path).state;
  s.step = -7;
  s.time = -7 * c.integrator.dt;
  write_checkpoint(path, s,
                   {"",
                    {{"pair_potential_energy", 0}, {"pair_virial", 0}},
                    {{"thermo_step", {}}, {"thermo_time", {}}, {"thermo_temperature", {}}}});
  EXPECT_NO_THROW(check_for_run(path, c));
}

TEST_F(CheckpointTest, ACheckpointOfAnotherRunIsRefusedNamingTheDataset) {
  const Config c = run_config();
  const fs::path path = file("checkpoint.h5");
  write_run_checkpoint(path, c);
  const std::string script = R"(
import math, os, shutil, sys, h5py
source = sys.argv[1]
for variant in sys.argv[2:]:
    path = os.path.join(os.path.dirname(source), variant + '.h5')
    shutil.copy(source, path)
    with h5py.File(path, 'a') as f:
        if variant == 'box_changed':
            f['state/box_length'][()] = f['state/box_length'][()] * (1 + 1e-9)
        elif variant == 'step_changed':
            f['state/step'][()] = 2001
        elif variant == 'scalar_missing':
            del f['scalars/pair_virial']
        elif variant == 'scalar_nan':
            f['scalars/pair_potential_energy'][()] = math.nan
        elif variant == 'thermo_short':
            del f['arrays/thermo_time']
            f['arrays/thermo_time'] = [0.0, 0.5]
        elif variant == 'thermo_missing':
            del f['arrays/thermo_temperature']
        elif variant == 'thermo_steps_decrease':
            f['arrays/thermo_step'][1] = 3000
        elif variant == 'thermo_step_nan':
            f['arrays/thermo_step'][2] = math.nan
        elif variant == 'thermo_after_checkpoint':
            f['arrays/thermo_step'][2] = 4000
        else:
            raise SystemExit('unknown variant ' + variant)
print('ok')
)";
  struct Case {
    std::string variant;
    std::vector<std::string> message;
  };
  const std::vector<Case> cases = {
      {"box_changed", {"dataset 'state/box_length'", "box length", "expected"}},
      {"step_changed", {"dataset 'state/time'", "state/step = 2001", "1.0005", "expected"}},
      {"scalar_missing", {"missing dataset 'scalars/pair_virial'"}},
      {"scalar_nan", {"dataset 'scalars/pair_potential_energy'", "nan", "finite"}},
      {"thermo_short",
       {"dataset 'arrays/thermo_time'", "2 rows", "3 rows (as 'arrays/thermo_step') are expected"}},
      {"thermo_missing", {"missing dataset 'arrays/thermo_temperature'"}},
      {"thermo_steps_decrease", {"dataset 'arrays/thermo_step'", "row 2", "non-decreasing"}},
      {"thermo_step_nan", {"dataset 'arrays/thermo_step'", "row 2", "finite step"}},
      {"thermo_after_checkpoint", {"dataset 'arrays/thermo_step'", "4000", "state/step = 2000"}}};
  std::vector<std::string> args{path.string()};
  for (const Case& k : cases) args.push_back(k.variant);
  EXPECT_PYTHON_OK(run_python(dir_, script, args));
  for (const Case& k : cases) {
    SCOPED_TRACE(k.variant);
    const fs::path damaged = file(k.variant + ".h5");
    std::vector<std::string> parts = k.message;
    parts.push_back(damaged.string() + ": ");
    expect_input_error([&] { check_for_run(damaged, c); }, parts);
  }

  // The same file against a configuration with another N.
  Config other = c;
  other.system.n_particles = 101;
  expect_input_error(
      [&] { check_for_run(path, other); },
      {path.string() + ": ", "dataset 'state/x'", "100 particles", "system.n_particles = 101"});
}

}  // namespace
}  // namespace granmd::test
