// The H5MD trajectory writer and reader on files granmd writes itself, and the layout as h5py
// sees it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <limits>

#include "granmd/io/atomic_file.hpp"
#include "granmd/io/h5md.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

constexpr double kLength = 12.5;
constexpr std::size_t kN = 40;

TrajectoryMetadata metadata() {
  TrajectoryMetadata m;
  m.config_toml = "[system]\nn_particles = 40\n# ünïcode survives\n";
  m.version = "0.1.0";
  m.git_revision = "0123456789ab";
  m.author = "tester";
  m.seed = 18446744073709551615ull;  // the full uint64 range survives
  return m;
}

// Three frames of one evolving state; the memory order is shuffled and changes between frames
// (as spatial sorting does), with awkward but finite values.
std::vector<ParticleState> three_frames() {
  std::vector<ParticleState> frames;
  ParticleState s = shuffled_state(kN, kLength, 7);
  s.vx[0] = -0.0;
  s.vy[1] = std::numeric_limits<double>::denorm_min();
  s.vx[2] = 1e308;
  s.x[3] = 0.1;
  s.y[4] = 0.0;
  for (int f = 0; f < 3; ++f) {
    s.step = 1000 * f - 500;  // negative during the elastic stage
    s.time = 0.5 * f - 0.25;
    s.dissipated = 0.1 * f;
    frames.push_back(s);
    for (std::size_t i = 0; i < kN; ++i) {
      s.x[i] = s.box.wrap(s.x[i] + 0.37 * s.vx[i] * 1e-300 + 0.01 * static_cast<double>(i));
      s.vy[i] *= -1.5;
    }
    std::rotate(s.id.begin(), s.id.begin() + 3, s.id.end());  // a different memory order
  }
  return frames;
}

void write_trajectory(const fs::path& path, const std::vector<ParticleState>& frames) {
  H5mdTrajectoryWriter writer;
  writer.open(path, kN, kLength, metadata());
  for (const auto& f : frames) writer.append(f);
  EXPECT_EQ(writer.frames(), frames.size());
  writer.close();
}

void expect_frame(const ParticleState& read, const ParticleState& written) {
  ASSERT_EQ(read.size(), written.size());
  const IdOrdered expected = id_ordered(written);
  expect_same_bits(read.x, expected.x, "x");
  expect_same_bits(read.y, expected.y, "y");
  expect_same_bits(read.vx, expected.vx, "vx");
  expect_same_bits(read.vy, expected.vy, "vy");
  EXPECT_EQ(read.image_x, expected.image_x);  // particles/all/image, id order
  EXPECT_EQ(read.image_y, expected.image_y);
  for (std::size_t k = 0; k < read.size(); ++k) EXPECT_EQ(read.id[k], static_cast<std::int64_t>(k));
  EXPECT_EQ(read.step, written.step);
  EXPECT_EQ(bits(read.time), bits(written.time));
  EXPECT_EQ(bits(read.dissipated), bits(written.dissipated));
  EXPECT_EQ(read.box.length, written.box.length);
  EXPECT_EQ(read.box.inv_length, written.box.inv_length);
}

using H5mdTest = IoTest;

TEST_F(H5mdTest, EveryFrameReadsBackBitForBitInIdOrder) {
  const auto frames = three_frames();
  const fs::path path = file("traj.h5");
  write_trajectory(path, frames);

  ASSERT_EQ(h5md_frame_count(path), 3);
  const std::vector<double> times = h5md_frame_times(path);
  ASSERT_EQ(times.size(), 3u);
  for (int f = 0; f < 3; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    EXPECT_EQ(times[f], frames[f].time);
    expect_frame(read_h5md_frame(path, f), frames[f]);
  }
  // -1 is the last frame, -3 the first, as in Python.
  expect_frame(read_h5md_frame(path), frames[2]);
  expect_frame(read_h5md_frame(path, -3), frames[0]);
}

TEST_F(H5mdTest, FrameOutOfRangeIsAnInputError) {
  const fs::path path = file("traj.h5");
  write_trajectory(path, three_frames());
  for (int f : {3, -4})
    expect_input_error([&] { read_h5md_frame(path, f); },
                       {path.string(), "frame " + std::to_string(f), "3 frame(s)"});
}

TEST_F(H5mdTest, LayoutAsSeenByH5py) {
  const auto frames = three_frames();
  const fs::path path = file("traj.h5");
  write_trajectory(path, frames);
  // Row k is particle id k: the particle at memory index 0 of frame 1 must be found in row id.
  const std::int64_t id = frames[1].id[0];
  ASSERT_NE(id, 0);

  const std::string script = R"(
import sys, h5py, numpy as np
path, n, L = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
row, x, y = int(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
steps = [int(s) for s in sys.argv[7].split(',')]
times = [float(s) for s in sys.argv[8].split(',')]
def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)
with h5py.File(path, 'r') as f:
    h5md = f['h5md']
    assert list(h5md.attrs['version']) == [1, 1], h5md.attrs['version']
    assert h5md.attrs['version'].dtype.kind == 'i'
    assert text(f['h5md/author'].attrs['name']) == 'tester'
    assert text(f['h5md/creator'].attrs['name']) == 'granmd'
    assert text(f['h5md/creator'].attrs['version']) == '0.1.0'

    box = f['particles/all/box']
    assert int(box.attrs['dimension']) == 2
    assert [text(b) for b in box.attrs['boundary']] == ['periodic', 'periodic']
    assert box['edges'].dtype == np.float64 and box['edges'].shape == (2,)
    assert list(box['edges'][()]) == [L, L]

    for name in ('position', 'velocity'):
        e = f['particles/all/' + name]
        assert set(e.keys()) == {'step', 'time', 'value'}, e.keys()
        assert e['value'].dtype == np.float64
        assert e['value'].shape == (3, n, 2), e['value'].shape
        assert e['value'].maxshape == (None, n, 2)
        assert e['value'].chunks == (1, n, 2), e['value'].chunks
        assert e['step'].dtype == np.int64 and e['step'].maxshape == (None,)
        assert e['time'].dtype == np.float64 and e['time'].maxshape == (None,)
        assert list(e['step'][()]) == steps, list(e['step'][()])
        assert list(e['time'][()]) == times
    assert list(f['particles/all/position/value'][1, row]) == [x, y]

    w = f['observables/dissipated_energy']
    assert w['value'].shape == (3,) and w['value'].dtype == np.float64
    assert list(w['step'][()]) == steps and list(w['time'][()]) == times
    assert list(w['value'][()]) == [0.0, 0.1, 0.2]

    p = f['parameters']
    assert f['parameters/config_toml'][()].decode() == '[system]\nn_particles = 40\n# ünïcode survives\n'
    assert int(p.attrs['seed']) == 18446744073709551615, p.attrs['seed']
    assert text(p.attrs['version']) == '0.1.0'
    assert text(p.attrs['git_revision']) == '0123456789ab'
print('ok')
)";
  std::string steps, times;  // "s0,s1,s2", doubles in their shortest round-trip form
  for (const auto& f : frames) {
    steps += fmt::format("{}{}", steps.empty() ? "" : ",", f.step);
    times += fmt::format("{}{}", times.empty() ? "" : ",", f.time);
  }
  const PythonResult r = run_python(
      dir_, script,
      {path.string(), std::to_string(kN), fmt::format("{}", kLength), std::to_string(id),
       fmt::format("{}", frames[1].x[0]), fmt::format("{}", frames[1].y[0]), steps, times});
  EXPECT_PYTHON_OK(r);
}

TEST_F(H5mdTest, WritesToPartialUntilClosed) {
  const auto frames = three_frames();
  const fs::path path = file("traj.h5");
  H5mdTrajectoryWriter writer;
  writer.open(path, kN, kLength, metadata());
  writer.append(frames[0]);
  writer.append(frames[1]);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::exists(partial_path(path)));

  // The appended frames are already on disk (flushed) while the writer still holds the file:
  // another process sees them. The writer holds an HDF5 file lock, hence the variable.
  const std::string script = R"(
import sys, h5py
with h5py.File(sys.argv[1], 'r') as f:
    assert f['particles/all/position/value'].shape[0] == 2, f['particles/all/position/value'].shape
    assert list(f['particles/all/position/step'][()]) == [-500, 500]
print('ok')
)";
  EXPECT_PYTHON_OK(
      run_python(dir_, script, {partial_path(path).string()}, "HDF5_USE_FILE_LOCKING=FALSE"));

  writer.append(frames[2]);
  writer.close();
  EXPECT_FALSE(writer.is_open());
  EXPECT_EQ(listing(), std::vector<std::string>{"traj.h5"});
  EXPECT_EQ(h5md_frame_count(path), 3);
  writer.close();  // closing twice is harmless
}

TEST_F(H5mdTest, AWriterThatIsNotClosedLeavesAReadablePartial) {
  const auto frames = three_frames();
  const fs::path path = file("traj.h5");
  {
    H5mdTrajectoryWriter writer;
    writer.open(path, kN, kLength, metadata());
    writer.append(frames[0]);
    writer.append(frames[1]);
  }  // as when a run dies with an exception
  EXPECT_FALSE(fs::exists(path));
  ASSERT_EQ(h5md_frame_count(partial_path(path)), 2);
  expect_frame(read_h5md_frame(partial_path(path)), frames[1]);
}

TEST_F(H5mdTest, MisuseIsRejected) {
  const fs::path path = file("traj.h5");
  H5mdTrajectoryWriter writer;
  EXPECT_THROW(writer.append(three_frames()[0]), std::logic_error);
  EXPECT_THROW(writer.open(path, 0, kLength, metadata()), std::invalid_argument);
  writer.open(path, kN, kLength, metadata());
  EXPECT_THROW(writer.open(path, kN, kLength, metadata()), std::logic_error);

  ParticleState wrong_size = shuffled_state(kN + 1, kLength, 1);
  EXPECT_THROW(writer.append(wrong_size), std::invalid_argument);
  ParticleState wrong_box = shuffled_state(kN, kLength + 1, 1);
  EXPECT_THROW(writer.append(wrong_box), std::invalid_argument);
  ParticleState duplicate_id = shuffled_state(kN, kLength, 1);
  duplicate_id.id[0] = duplicate_id.id[1];
  EXPECT_THROW(writer.append(duplicate_id), std::invalid_argument);
  EXPECT_EQ(writer.frames(), 0u);
  writer.close();
  EXPECT_EQ(h5md_frame_count(path), 0);
  EXPECT_TRUE(h5md_frame_times(path).empty());
  expect_input_error([&] { read_h5md_frame(path); }, {path.string(), "holds no frames"});
}

TEST_F(H5mdTest, UnwritableDestinationThrowsAndLeavesNothing) {
  const fs::path path = file("missing-dir") / "traj.h5";
  H5mdTrajectoryWriter writer;
  try {
    writer.open(path, kN, kLength, metadata());
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("traj.h5.partial"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(writer.is_open());
  EXPECT_TRUE(listing().empty());
}

}  // namespace
}  // namespace granmd::test
