// Extended XYZ trajectories (io/xyz_trajectory.hpp): the exact text of a frame, every value
// read back bit for bit in id order, the .partial / rename crash safety, and MDAnalysis, ASE and
// a Python parser of the extended comment line (what OVITO reads) getting box, N, positions,
// velocities, step and time.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "granmd/io/atomic_file.hpp"
#include "granmd/io/xyz_trajectory.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

class XyzTrajectory : public IoTest {};

constexpr double kL = 31.25;
constexpr std::size_t kN = 300;

ParticleState test_frame(int f) {
  ParticleState s = shuffled_state(kN, kL, 200 + f);
  s.step = 2000 * f - 100;  // a negative step (elastic stage) is fine in XYZ
  s.time = 0.1 * f - 0.005;
  s.dissipated = 1.0 / 3.0 * f;
  return s;
}

void write_test_trajectory(const fs::path& path, int frames) {
  XyzTrajectoryWriter w;
  w.open(path, kN, kL, {});
  for (int f = 0; f < frames; ++f) w.append(test_frame(f));
  w.close();
}

TEST_F(XyzTrajectory, FrameTextIsExtendedXyz) {
  const auto path = file("small.xyz");
  ParticleState s;
  s.box = Box(10.0);
  s.resize(2);
  s.x = {9.5, 0.1};
  s.y = {1.0, 2.0};
  s.vx = {-0.5, 3.0};
  s.vy = {0.25, -1e-300};
  s.id = {1, 0};  // memory order differs from id order
  s.step = 40;
  s.time = 0.02;
  s.dissipated = 1.5;
  XyzTrajectoryWriter w;
  w.open(path, 2, 10.0, {});
  w.append(s);
  w.close();
  EXPECT_EQ(
      read_text(path),
      "2\n"
      "Lattice=\"10 0 0 0 10 0 0 0 1\" Properties=species:S:1:pos:R:3:velo:R:3:momenta:R:3:id:I:1 "
      "Time=0.02 Step=40 dissipated_energy=1.5 pbc=\"T T F\"\n"
      "X 0.1 2 0 3 -1e-300 0 3 -1e-300 0 0\n"
      "X 9.5 1 0 -0.5 0.25 0 -0.5 0.25 0 1\n");
}

TEST_F(XyzTrajectory, EveryValueReadsBackExactlyInIdOrder) {
  const auto path = file("t.xyz");
  write_test_trajectory(path, 3);
  std::ifstream in(path);
  for (int f = 0; f < 3; ++f) {
    const ParticleState s = test_frame(f);
    const IdOrdered o = id_ordered(s);
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(line, std::to_string(kN));
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_NE(line.find(fmt::format("Time={} Step={} ", s.time, s.step)), std::string::npos)
        << line;
    for (std::size_t k = 0; k < kN; ++k) {
      ASSERT_TRUE(std::getline(in, line));
      std::istringstream row(line);
      std::string species, x, y, z, vx, vy, vz, px, py, pz;
      long long id = -1;
      row >> species >> x >> y >> z >> vx >> vy >> vz >> px >> py >> pz >> id;
      EXPECT_EQ(px, vx);  // momenta = m v, m = 1
      EXPECT_EQ(py, vy);
      EXPECT_EQ(pz, "0");
      EXPECT_EQ(species, "X");
      EXPECT_EQ(id, static_cast<long long>(k));
      EXPECT_EQ(bits(std::strtod(x.c_str(), nullptr)), bits(o.x[k])) << line;
      EXPECT_EQ(bits(std::strtod(y.c_str(), nullptr)), bits(o.y[k])) << line;
      EXPECT_EQ(bits(std::strtod(vx.c_str(), nullptr)), bits(o.vx[k])) << line;
      EXPECT_EQ(bits(std::strtod(vy.c_str(), nullptr)), bits(o.vy[k])) << line;
      EXPECT_EQ(z, "0");
      EXPECT_EQ(vz, "0");
    }
  }
  std::string rest;
  EXPECT_FALSE(std::getline(in, rest)) << "nothing after the last frame";
}

TEST_F(XyzTrajectory, FramesLiveInPartialUntilCloseAndInitialFramesComeFirst) {
  const auto path = file("traj.xyz");
  write_bytes(partial_path(path), "stale");
  const std::vector<ParticleState> kept{test_frame(0)};
  XyzTrajectoryWriter w;
  w.open(path, kN, kL, {}, kept);
  w.append(test_frame(1));
  EXPECT_FALSE(fs::exists(path));
  ASSERT_TRUE(fs::exists(partial_path(path)));
  w.append(test_frame(2));
  w.close();
  EXPECT_EQ(listing(), std::vector<std::string>{"traj.xyz"});
  write_test_trajectory(file("straight.xyz"), 3);
  EXPECT_EQ(read_text(path), read_text(file("straight.xyz")));
}

TEST_F(XyzTrajectory, MisuseIsRefused) {
  XyzTrajectoryWriter w;
  EXPECT_THROW(w.append(test_frame(0)), std::logic_error);
  w.open(file("m.xyz"), kN, kL, {});
  ParticleState bad_ids = test_frame(1);
  bad_ids.id[3] = bad_ids.id[4];
  EXPECT_THROW(w.append(bad_ids), std::invalid_argument);
  ParticleState other_box = test_frame(1);
  other_box.box = Box(kL * 2);
  EXPECT_THROW(w.append(other_box), std::invalid_argument);
  EXPECT_THROW(XyzTrajectoryWriter().open(dir_ / "no" / "dir.xyz", kN, kL, {}), std::system_error);
}

// MDAnalysis reads the positions (it reads the first four columns of any XYZ); the extended
// comment line, parsed as ASE and OVITO parse it (key=value, quoted values), gives the box,
// the columns, Time and Step, and the velocities.
TEST_F(XyzTrajectory, MDAnalysisAndAnExtendedXyzParserReadTheFrames) {
  const auto path = file("md.xyz");
  write_test_trajectory(path, 3);
  std::ofstream expected(file("expected.txt"));
  for (int f = 0; f < 3; ++f) {
    const ParticleState s = test_frame(f);
    const IdOrdered o = id_ordered(s);
    expected << fmt::format("{} {}\n", s.step, s.time);
    for (std::size_t k = 0; k < kN; ++k)
      expected << fmt::format("{} {} {} {}\n", o.x[k], o.y[k], o.vx[k], o.vy[k]);
  }
  expected.close();
  const std::string script = fmt::format("L, n = {}, {}\n", kL, kN) + R"PY(
import sys, shlex, numpy as np, warnings
warnings.simplefilter("ignore")
lines = open(sys.argv[2]).read().split("\n")
frames, at = [], 0
for f in range(3):
    step, t = lines[at].split(); at += 1
    frames.append((int(step), float(t), np.array([[float(v) for v in lines[at + k].split()] for k in range(n)])))
    at += n

import MDAnalysis as mda
u = mda.Universe(sys.argv[1], format="XYZ")
assert len(u.atoms) == n and len(u.trajectory) == 3, (len(u.atoms), len(u.trajectory))
for i, (step, t, a) in enumerate(frames):
    p = u.trajectory[i].positions
    assert np.allclose(p[:, :2], a[:, :2], rtol=0, atol=1e-5 * L), i   # MDAnalysis keeps float32
    assert (p[:, 2] == 0).all()

text = open(sys.argv[1]).read().split("\n")
at = 0
for i, (step, t, a) in enumerate(frames):
    assert int(text[at]) == n; at += 1
    info = dict(kv.split("=", 1) for kv in shlex.split(text[at])); at += 1
    lattice = np.array(info["Lattice"].split(), dtype=float).reshape(3, 3)
    assert (lattice == np.diag([L, L, 1.0])).all(), lattice
    assert info["pbc"] == "T T F"
    assert info["Properties"] == "species:S:1:pos:R:3:velo:R:3:momenta:R:3:id:I:1"
    assert int(info["Step"]) == step and float(info["Time"]) == t, info
    rows = [r.split() for r in text[at:at + n]]; at += n
    assert all(r[0] == "X" for r in rows)
    cols = np.array([[float(v) for v in r[1:]] for r in rows])
    assert (cols[:, [0, 1, 3, 4]] == a).all()          # exact: shortest round-trip text
    assert (cols[:, [6, 7]] == a[:, 2:]).all()          # momenta = m v, m = 1
    assert (cols[:, 9] == np.arange(n)).all()
    assert (cols[:, 0:2] >= 0).all() and (cols[:, 0:2] < L).all()

# ASE (python3-ase), the reader OVITO's and ASE's users have: cell, pbc, positions, velocities,
# ids and the frame's Step and Time, all as written
import ase.io
atoms = ase.io.read(sys.argv[1], index=":")
assert len(atoms) == 3
for (step, t, a), at_ in zip(frames, atoms):
    assert len(at_) == n
    assert (at_.cell.array == np.diag([L, L, 1.0])).all() and list(at_.pbc) == [True, True, False]
    assert (at_.positions[:, :2] == a[:, :2]).all() and (at_.positions[:, 2] == 0).all()
    assert (at_.arrays["velo"][:, :2] == a[:, 2:]).all()
    # ASE's own velocities and kinetic energy (momenta / masses, X has mass 1)
    assert (at_.get_velocities()[:, :2] == a[:, 2:]).all() and (at_.get_velocities()[:, 2] == 0).all()
    assert abs(at_.get_kinetic_energy() - 0.5 * (a[:, 2:] ** 2).sum()) <= 1e-12 * max(1.0, (a[:, 2:] ** 2).sum())
    assert (at_.arrays["id"] == np.arange(n)).all()
    assert at_.info["Step"] == step and at_.info["Time"] == t, at_.info
print("ok")
)PY";
  const PythonResult r = run_python(dir_, script, {path.string(), file("expected.txt").string()});
  EXPECT_PYTHON_OK(r);
}

}  // namespace
}  // namespace granmd::test
