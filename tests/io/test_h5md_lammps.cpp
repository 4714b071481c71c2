// H5MD files laid out as LAMMPS's `dump h5md` writes them (lammps/src/H5MD/dump_h5md.cpp with
// lib/h5md/ch5md.c): h5md@version [1, 0]; particles/<group>/position, velocity (each with its
// own int32 step and float64 time), box@dimension (scalar int), box@boundary (fixed-length
// strings, one per dimension) and a time-dependent box/edges element whose step and time are
// hard links to the position's. Debian's lammps has no H5MD package, so these files are written
// with h5py, from the frames of the dump that LAMMPS did write (tests/data/lammps/gas2d.dump,
// positions in [-20, 20) as LAMMPS keeps them, atoms in id order as dump h5md sorts them).
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "granmd/io/h5md_reader.hpp"
#include "granmd/io/trajectory_source.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

const fs::path kDump = fs::path(GRANMD_SOURCE_DIR) / "tests/data/lammps/gas2d.dump";

const char* const kFixture = R"(
import os, sys, h5py, numpy as np
def frames(path):
    out, lines = [], open(path).read().split('\n')
    i = 0
    while i < len(lines):
        if lines[i].startswith('ITEM: TIME') and not lines[i].startswith('ITEM: TIMESTEP'):
            t = float(lines[i + 1])
        if lines[i].startswith('ITEM: TIMESTEP'):
            step = int(lines[i + 1])
        if lines[i].startswith('ITEM: ATOMS'):
            rows = np.array([[float(v) for v in l.split()] for l in lines[i + 1:i + 145]])
            rows = rows[np.argsort(rows[:, 0])]          # dump h5md sorts by id
            out.append((step, t, rows[:, 2:5], rows[:, 5:8]))
            i += 144
        i += 1
    return out
def make(path, variant, dump):
    d = 3 if variant in ('flat3d', 'real3d') else 2
    group = 'particles/' + ('gas' if variant == 'group_gas' else 'all')
    steps = np.array([f[0] for f in dump], dtype=np.int32)
    times = np.array([f[1] for f in dump])
    pos = np.stack([f[2][:, :d] for f in dump])
    vel = np.stack([f[3][:, :d] for f in dump])
    if variant == 'real3d':
        pos[:, :, 2] = np.linspace(-0.4, 0.4, pos.shape[1])
    edges = np.tile(np.array([40.0, 40.0, 1.0][:d]), (len(dump), 1))
    if variant == 'nonsquare':
        edges[3] = [40.0, 30.0]
    with h5py.File(path, 'w') as f:
        f.create_group('h5md').attrs['version'] = np.array([1, 0], dtype=np.int32)
        f['h5md'].create_group('author').attrs['name'] = np.bytes_('N/A')
        c = f['h5md'].create_group('creator')
        c.attrs['name'] = np.bytes_('lammps')
        c.attrs['version'] = np.bytes_('29 Sep 2021')
        p = f.create_group(group + '/position')
        p['step'] = steps
        p['time'] = times
        p['value'] = pos
        box = f.create_group(group + '/box')
        box.attrs['dimension'] = np.int32(d)
        box.attrs['boundary'] = np.array([b'periodic'] * d, dtype='S9')
        e = box.create_group('edges')
        e['step'] = p['step']                            # hard links, as ch5md makes them
        e['time'] = p['time']
        e['value'] = edges
        v = f.create_group(group + '/velocity')
        keep = slice(None, None, 2) if variant == 'vel_every2' else slice(None)
        v['step'] = steps[keep].copy()
        v['time'] = times[keep].copy()
        v['value'] = vel[keep]
dump = frames(sys.argv[2])
for variant in sys.argv[3:]:
    make(os.path.join(sys.argv[1], variant + '.h5'), variant, dump)
print('ok')
)";

class H5mdLammpsTest : public IoTest {
 protected:
  void fixtures(const std::vector<std::string>& variants) {
    std::vector<std::string> args{dir_.string(), kDump.string()};
    args.insert(args.end(), variants.begin(), variants.end());
    EXPECT_PYTHON_OK(run_python(dir_, kFixture, args));
  }
};

// H5MD records no box origin, so the positions of the box [-20, 20) are wrapped into [0, 40)
// (the dump reader, which knows xlo, moves them by -xlo instead: the same periodic configuration
// translated by L/2).
void expect_lammps_fixture_frame(const ParticleState& s, std::size_t k) {
  const auto rows = lammps_fixture_frame(k);
  ASSERT_EQ(s.size(), rows.size());
  EXPECT_EQ(s.step, static_cast<std::int64_t>(200 * k));
  EXPECT_EQ(s.time, static_cast<double>(k));
  EXPECT_EQ(s.box.length, 40.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::vector<double>& r = rows.at(static_cast<long>(i) + 1);
    EXPECT_EQ(s.x[i], s.box.wrap(r[0])) << i;
    EXPECT_EQ(s.y[i], s.box.wrap(r[1])) << i;
    EXPECT_EQ(s.vx[i], r[2]) << i;
    EXPECT_EQ(s.vy[i], r[3]) << i;
  }
}

TEST_F(H5mdLammpsTest, DumpH5mdLayoutIsReadFrameByFrame) {
  fixtures({"plain", "flat3d", "group_gas"});
  for (const char* variant : {"plain", "flat3d", "group_gas"}) {
    SCOPED_TRACE(variant);
    const fs::path p = file(std::string(variant) + ".h5");
    ASSERT_EQ(h5md_frame_count(p), 5);
    EXPECT_EQ(h5md_frame_times(p), (std::vector<double>{0, 1, 2, 3, 4}));
    for (int k : {0, 2, 4})
      expect_lammps_fixture_frame(read_h5md_frame(p, k), static_cast<std::size_t>(k));
    expect_lammps_fixture_frame(read_h5md_frame(p), 4);
    // initial.time picks the frame of that time.
    const TrajectorySource source(p);
    EXPECT_EQ(source.format(), TrajectoryFormat::h5md);
    EXPECT_EQ(source.select({-1, 3.0}, "initial.time = 3"), 3u);
  }
}

TEST_F(H5mdLammpsTest, VelocitySampledLessOftenIsMatchedByStep) {
  const fs::path p = file("vel_every2.h5");
  fixtures({"vel_every2"});
  expect_lammps_fixture_frame(read_h5md_frame(p, 2),
                              2);  // position frame 2 = velocity frame 1, step 400
  expect_input_error([&] { read_h5md_frame(p, 1); },
                     {p.string(), "frame 1 of 'particles/all/position/value' is step 200",
                      "'particles/all/velocity/value' has no frame of that step"});
}

TEST_F(H5mdLammpsTest, ThreeDimensionsAndNonSquareBoxesAreRefused) {
  fixtures({"real3d", "nonsquare"});
  expect_input_error([&] { read_h5md_frame(file("real3d.h5")); },
                     {file("real3d.h5").string(), "dataset 'particles/all/position/value', frame 4",
                      "a three-dimensional system", "the same z and vz = 0"});
  EXPECT_EQ(read_h5md_frame(file("nonsquare.h5"), 2).box.length, 40.0);  // the edges of frame 2
  expect_input_error(
      [&] { read_h5md_frame(file("nonsquare.h5"), 3); },
      {file("nonsquare.h5").string(), "'particles/all/box/edges/value' is [40, 30]", "not square"});
}

}  // namespace
}  // namespace granmd::test
