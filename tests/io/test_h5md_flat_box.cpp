// The H5MD writer's flavour for readers without a 2D box (`granmd export --format h5md --h5md-box
// 3d`, TrajectoryMetadata::flat_z_edge): a 2D system in a box [L, L, 1] with z = 0, which granmd
// reads back as the same 2D state bit for bit and h5py sees as MDAnalysis needs it (tests/interop/
// opens it with MDAnalysis itself).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "granmd/io/h5md.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

constexpr double kLength = 12.5;
constexpr std::size_t kN = 40;

std::vector<ParticleState> frames() {
  std::vector<ParticleState> out;
  ParticleState s = shuffled_state(kN, kLength, 5);
  s.vx[0] = -0.0;
  for (int f = 0; f < 3; ++f) {
    s.step = 100 * f;
    s.time = 0.25 * f;
    s.dissipated = 0.5 * f;
    out.push_back(s);
    for (std::size_t i = 0; i < kN; ++i) s.y[i] = s.box.wrap(s.y[i] + 0.3);
    std::rotate(s.id.begin(), s.id.begin() + 5, s.id.end());
  }
  return out;
}

fs::path write_flat(const fs::path& path, const std::vector<ParticleState>& states) {
  TrajectoryMetadata m;
  m.version = "9.9";
  m.flat_z_edge = 1.0;
  H5mdTrajectoryWriter w;
  w.open(path, kN, kLength, m);
  for (const ParticleState& s : states) w.append(s);
  w.close();
  return path;
}

using H5mdFlatBoxTest = IoTest;

TEST_F(H5mdFlatBoxTest, ReadsBackAsTheSame2dStates) {
  const auto states = frames();
  const fs::path path = write_flat(file("flat.h5"), states);
  ASSERT_EQ(h5md_frame_count(path), 3);
  for (int f = 0; f < 3; ++f) {
    SCOPED_TRACE(fmt::format("frame {}", f));
    const ParticleState read = read_h5md_frame(path, f);
    EXPECT_EQ(read.dimension, 2);
    EXPECT_EQ(read.box.length, kLength);
    EXPECT_EQ(read.step, states[f].step);
    EXPECT_EQ(bits(read.time), bits(states[f].time));
    const IdOrdered expected = id_ordered(states[f]);
    expect_same_bits(read.x, expected.x, "x");
    expect_same_bits(read.y, expected.y, "y");
    expect_same_bits(read.vx, expected.vx, "vx");
    expect_same_bits(read.vy, expected.vy, "vy");
    EXPECT_EQ(read.image_x, expected.image_x);
    EXPECT_EQ(read.image_y, expected.image_y);
  }
}

TEST_F(H5mdFlatBoxTest, LayoutAsMdanalysisNeedsIt) {
  const auto states = frames();
  const fs::path path = write_flat(file("flat.h5"), states);
  const std::int64_t id = states[1].id[0];
  const std::string script = R"(
import sys, h5py, numpy as np
path, n, L, row, x, y = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
text = lambda v: v.decode() if isinstance(v, bytes) else str(v)
with h5py.File(path, 'r') as f:
    assert text(f['h5md/creator'].attrs['name']) == 'granmd export --h5md-box 3d'
    box = f['particles/all/box']
    assert int(box.attrs['dimension']) == 3
    assert [text(b) for b in box.attrs['boundary']] == ['periodic', 'periodic', 'none']
    # MDAnalysis reads box/edges/value[frame] only: a time-dependent element
    e = box['edges']
    assert e['value'].shape == (3, 3), e['value'].shape
    assert (e['value'][()] == [[L, L, 1.0]] * 3).all()
    assert list(e['step'][()]) == [0, 100, 200] and list(e['time'][()]) == [0.0, 0.25, 0.5]
    for name in ('position', 'velocity', 'image'):
        v = f['particles/all/' + name + '/value']
        assert v.shape == (3, n, 3), v.shape
        assert (v[:, :, 2] == 0).all(), name
    assert list(f['particles/all/position/value'][1, row, :2]) == [x, y]
    # unit strings MDAnalysis does not know (R1, tau) make it raise: none where it looks
    for ds in ('position/value', 'velocity/value', 'position/time', 'box/edges/value'):
        assert 'unit' not in f['particles/all/' + ds].attrs, ds
    assert text(f['observables/dissipated_energy/value'].attrs['unit']) == 'eps'
    assert 'system' in f['h5md/modules/units'].attrs
print('ok')
)";
  const PythonResult r =
      run_python(dir_, script,
                 {path.string(), std::to_string(kN), fmt::format("{}", kLength), std::to_string(id),
                  fmt::format("{}", states[1].x[0]), fmt::format("{}", states[1].y[0])});
  EXPECT_PYTHON_OK(r);
}

TEST_F(H5mdFlatBoxTest, OnlyFor2dSystems) {
  TrajectoryMetadata m;
  m.dimension = 3;
  m.flat_z_edge = 1.0;
  H5mdTrajectoryWriter w;
  EXPECT_THROW(w.open(file("x.h5"), kN, kLength, m), std::invalid_argument);
  m.dimension = 2;
  m.flat_z_edge = -1.0;
  EXPECT_THROW(w.open(file("x.h5"), kN, kLength, m), std::invalid_argument);
  EXPECT_TRUE(listing().empty());
}

}  // namespace
}  // namespace granmd::test
