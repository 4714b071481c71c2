// Checkpoints must give back every double bit for bit, in memory order, and be written
// atomically.
#include <gtest/gtest.h>

#include <limits>

#include "granmd/io/checkpoint.hpp"
#include "granmd/io/h5md.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

// Doubles that a careless format would change: decimal fractions, denormals, signed zero, the
// largest finite values, infinities and a NaN with a payload.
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

ParticleState awkward_state() {
  const std::vector<double> v = awkward_values();
  ParticleState s = shuffled_state(v.size(), 37.5, 3);
  for (std::size_t i = 0; i < v.size(); ++i) {
    // Every array sees every awkward value, at different places.
    s.x[i] = v[i];
    s.y[i] = v[(i + 1) % v.size()];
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
  e.arrays = {{"analysis.times", v}, {"empty", {}}};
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

}  // namespace
}  // namespace granmd::test
