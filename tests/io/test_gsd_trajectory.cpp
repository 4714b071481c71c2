// GSD trajectories in the HOOMD schema (io/gsd_trajectory.hpp): frames written from states in a
// shuffled memory order read back in id order by read_gsd_frame, by python3-gsd (gsd.hoomd) and
// by MDAnalysis with the right box, N, positions (centred), velocities, step and time; the
// centring at the box edges; the .partial / rename crash safety; read_gsd_frame's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "granmd/io/atomic_file.hpp"
#include "granmd/io/gsd_file.hpp"
#include "granmd/io/gsd_trajectory.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

class GsdTrajectory : public IoTest {};

constexpr double kL = 37.5;
constexpr std::size_t kN = 400;

// Frame f of a test trajectory: a shuffled state at step 1000 f, t = 0.5 f, W = 3.25 f.
ParticleState test_frame(int f) {
  ParticleState s = shuffled_state(kN, kL, 100 + f);
  s.step = 1000 * f;
  s.time = 0.5 * f;
  s.dissipated = 3.25 * f;
  return s;
}

void write_test_trajectory(const fs::path& path, int frames) {
  GsdTrajectoryWriter w;
  w.open(path, kN, kL, {.version = "test", .diameter = 1.0});
  for (int f = 0; f < frames; ++f) w.append(test_frame(f));
  w.close();
}

// The nearest float32 to x, as a double.
double f32(double x) { return static_cast<double>(static_cast<float>(x)); }

TEST_F(GsdTrajectory, FramesReadBackInIdOrderToFloat32Precision) {
  const auto path = file("t.gsd");
  write_test_trajectory(path, 3);
  EXPECT_EQ(gsd_frame_count(path), 3);
  const double lf = f32(kL);
  for (int f = 0; f < 3; ++f) {
    const ParticleState in = test_frame(f);
    const IdOrdered ref = id_ordered(in);
    const ParticleState out = read_gsd_frame(path, f);
    ASSERT_EQ(out.size(), kN);
    EXPECT_EQ(out.box.length, lf);
    EXPECT_EQ(out.step, 1000 * f);
    EXPECT_EQ(out.time, 0.5 * f);  // float64 in log/granmd/time: exact
    EXPECT_EQ(out.dissipated, 3.25 * f);
    for (std::size_t k = 0; k < kN; ++k) {
      EXPECT_EQ(out.id[k], static_cast<std::int64_t>(k));
      // Stored as float32(x - L/2); read back as that + Lf/2: within a float32 ulp of L.
      const double tolerance = 4 * std::ldexp(kL, -24);
      EXPECT_NEAR(out.box.minimum_image(out.x[k] - ref.x[k]), 0.0, tolerance) << k;
      EXPECT_NEAR(out.box.minimum_image(out.y[k] - ref.y[k]), 0.0, tolerance) << k;
      // particles/image: the unwrapped position x + image L read back (to float32 precision;
      // a fold at the box edge moves one box length between the position and the image).
      const auto unwrapped = [](double x, std::int32_t image, double l) { return x + image * l; };
      EXPECT_NEAR(unwrapped(out.x[k], out.image_x[k], lf), unwrapped(ref.x[k], ref.image_x[k], kL),
                  tolerance * (1 + std::abs(ref.image_x[k])))
          << k;
      EXPECT_NEAR(unwrapped(out.y[k], out.image_y[k], lf), unwrapped(ref.y[k], ref.image_y[k], kL),
                  tolerance * (1 + std::abs(ref.image_y[k])))
          << k;
      EXPECT_EQ(out.vx[k], f32(ref.vx[k])) << k;
      EXPECT_EQ(out.vy[k], f32(ref.vy[k])) << k;
    }
  }
  const ParticleState last = read_gsd_frame(path);  // -1: the last frame
  EXPECT_EQ(last.step, 2000);
}

// The raw chunks: HOOMD's schema, positions centred in [-Lf/2, Lf/2) even for x = 0, x just
// below L (whose centred value rounds to +L/2 in float32) and x = L.
TEST_F(GsdTrajectory, ChunksFollowTheHoomdSchemaAndCentringStaysInTheBox) {
  const auto path = file("edges.gsd");
  ParticleState s = shuffled_state(4, kL, 3);
  s.x = {0.0, std::nextafter(kL, 0.0), kL, 0.5 * kL};
  s.y = {kL * 0.25, 0.0, std::nextafter(kL, 0.0), 1e-300};
  s.id = {0, 1, 2, 3};
  s.image_x = {0, 0, 0, 5};
  s.image_y = {-1, 2, 3, 4};
  {
    GsdTrajectoryWriter w;
    w.open(path, 4, kL, {.version = "test", .diameter = 1.25});
    w.append(s);
    w.close();
  }
  const gsd::GsdFileReader r(path);
  EXPECT_EQ(r.schema().name, "hoomd");
  EXPECT_EQ(r.schema().major, 1);
  EXPECT_EQ(r.schema().minor, 4);
  const auto box = r.read<float>(*r.find(0, "configuration/box"));
  EXPECT_EQ(box, (std::vector<float>{float(kL), float(kL), 0, 0, 0, 0}));
  EXPECT_EQ(r.read<std::uint8_t>(*r.find(0, "configuration/dimensions")).front(), 2);
  EXPECT_EQ(r.read<std::uint32_t>(*r.find(0, "particles/N")).front(), 4u);
  EXPECT_EQ(r.read_strings(*r.find(0, "particles/types")), std::vector<std::string>{"disk"});
  EXPECT_EQ(r.read<std::uint32_t>(*r.find(0, "particles/typeid")),
            std::vector<std::uint32_t>(4, 0));
  EXPECT_EQ(r.read<float>(*r.find(0, "particles/diameter")), std::vector<float>(4, 1.25f));
  const std::vector<float> p = r.read<float>(*r.find(0, "particles/position"));
  const float half = 0.5f * float(kL);
  for (std::size_t k = 0; k < 4; ++k) {
    for (int c = 0; c < 2; ++c) {
      EXPECT_GE(p[3 * k + c], -half) << k;
      EXPECT_LT(p[3 * k + c], half) << k;
    }
    EXPECT_EQ(p[3 * k + 2], 0.0f);
  }
  EXPECT_EQ(p[0], -half);  // x = 0
  EXPECT_EQ(p[3], -half);  // x just below L: rounds to +L/2, written as -L/2
  EXPECT_EQ(p[6], -half);  // x = L
  EXPECT_EQ(p[9], 0.0f);   // x = L/2
  // particles/image, int32 N x 3: the state's counts, plus one where the centring folded a
  // position at the upper edge to -L/2 (so that position + image L is unchanged).
  const auto image_chunk = r.find(0, "particles/image");
  ASSERT_TRUE(image_chunk.has_value());
  EXPECT_EQ(image_chunk->type, static_cast<std::uint8_t>(gsd::Type::int32));
  EXPECT_EQ(r.read<std::int32_t>(*image_chunk),
            (std::vector<std::int32_t>{0, -1, 0, 1, 2, 0, 1, 4, 0, 5, 4, 0}));
}

TEST_F(GsdTrajectory, FramesLiveInPartialUntilClose) {
  const auto path = file("traj.gsd");
  GsdTrajectoryWriter w;
  w.open(path, kN, kL, {});
  w.append(test_frame(0));
  w.append(test_frame(1));
  EXPECT_FALSE(fs::exists(path));
  ASSERT_TRUE(fs::exists(partial_path(path)));
  EXPECT_EQ(gsd_frame_count(partial_path(path)), 2);  // readable while still open
  EXPECT_EQ(read_gsd_frame(partial_path(path), 1).step, 1000);
  w.close();
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(partial_path(path)));
  EXPECT_EQ(listing(), std::vector<std::string>{"traj.gsd"});
}

// open() with an earlier leg's frames writes them first, and only then replaces a stale .partial.
TEST_F(GsdTrajectory, InitialFramesReplaceAStalePartialWhole) {
  const auto path = file("traj.gsd");
  write_bytes(partial_path(path), "stale");
  const std::vector<ParticleState> kept{test_frame(0), test_frame(1)};
  GsdTrajectoryWriter w;
  w.open(path, kN, kL, {}, kept);
  w.append(test_frame(2));
  w.close();
  EXPECT_EQ(gsd_frame_count(path), 3);
  EXPECT_EQ(read_gsd_frame(path, 1).step, 1000);
  // The same frames written straight through are the same bytes.
  GsdTrajectoryWriter s;
  s.open(file("straight2.gsd"), kN, kL, {});
  for (int f = 0; f < 3; ++f) s.append(test_frame(f));
  s.close();
  EXPECT_EQ(read_text(path), read_text(file("straight2.gsd")));
}

TEST_F(GsdTrajectory, MisuseIsRefused) {
  GsdTrajectoryWriter w;
  EXPECT_THROW(w.append(test_frame(0)), std::logic_error);
  w.open(file("m.gsd"), kN, kL, {});
  ParticleState negative = test_frame(1);
  negative.step = -5;
  EXPECT_THROW(w.append(negative), std::invalid_argument);
  ParticleState other_box = test_frame(1);
  other_box.box = Box(kL + 1);
  EXPECT_THROW(w.append(other_box), std::invalid_argument);
  ParticleState bad_ids = test_frame(1);
  bad_ids.id[0] = bad_ids.id[1];
  EXPECT_THROW(w.append(bad_ids), std::invalid_argument);
  EXPECT_THROW(w.append(shuffled_state(kN - 1, kL, 1)), std::invalid_argument);
}

// The expected values as text for the Python checks: step time W, then x y vx vy ix iy per id.
void write_expected(const fs::path& path, int frames) {
  std::ofstream out(path);
  out << fmt::format("{} {} {}\n", kN, frames, kL);
  for (int f = 0; f < frames; ++f) {
    const ParticleState s = test_frame(f);
    const IdOrdered o = id_ordered(s);
    out << fmt::format("{} {} {}\n", s.step, s.time, s.dissipated);
    for (std::size_t k = 0; k < kN; ++k)
      out << fmt::format("{} {} {} {} {} {}\n", o.x[k], o.y[k], o.vx[k], o.vy[k], o.image_x[k],
                         o.image_y[k]);
  }
}

constexpr const char* kReadExpected = R"PY(
import sys, numpy as np, warnings
warnings.simplefilter("ignore")
def expected(path):
    lines = open(path).read().split("\n")
    n, frames, L = int(lines[0].split()[0]), int(lines[0].split()[1]), float(lines[0].split()[2])
    out, at = [], 1
    for f in range(frames):
        step, t, w = lines[at].split(); at += 1
        a = np.array([[float(v) for v in lines[at + k].split()] for k in range(n)]); at += n
        out.append((int(step), float(t), float(w), a))
    return n, L, out
n, L, frames = expected(sys.argv[2])
f32 = np.float32
)PY";

TEST_F(GsdTrajectory, Python3GsdHoomdReadsTheFrames) {
  const auto path = file("py.gsd");
  write_test_trajectory(path, 3);
  write_expected(file("expected.txt"), 3);
  const std::string script = std::string(kReadExpected) + R"PY(
import gsd.hoomd
with gsd.hoomd.open(sys.argv[1], 'rb') as t:
    assert len(t) == len(frames), len(t)
    for i, (step, time, w, a) in enumerate(frames):
        s = t[i]
        assert s.configuration.step == step, (s.configuration.step, step)
        assert s.configuration.dimensions == 2
        assert (s.configuration.box == np.array([L, L, 0, 0, 0, 0], dtype=f32)).all(), s.configuration.box
        assert s.particles.N == n
        assert list(s.particles.types) == ['disk'], s.particles.types
        assert (s.particles.typeid == 0).all() and (s.particles.diameter == 1).all()
        p, v = s.particles.position, s.particles.velocity
        assert p.dtype == np.float32 and p.shape == (n, 3)
        assert (p[:, 2] == 0).all() and (v[:, 2] == 0).all()
        assert (p[:, :2] >= -f32(L) / 2).all() and (p[:, :2] < f32(L) / 2).all()
        # Positions are x - L/2 rounded to float32 (granmd's [0, L) centred on the origin).
        assert (p[:, :2] == (a[:, :2] - L / 2).astype(f32)).all()
        assert (v[:, :2] == a[:, 2:4].astype(f32)).all()
        im = s.particles.image
        assert im.dtype == np.int32 and im.shape == (n, 3), (im.dtype, im.shape)
        assert (im[:, :2] == a[:, 4:6]).all() and (im[:, 2] == 0).all()
        assert s.log['granmd/time'][0] == time and s.log['granmd/dissipated_energy'][0] == w
print("ok")
)PY";
  const PythonResult r = run_python(dir_, script, {path.string(), file("expected.txt").string()});
  EXPECT_PYTHON_OK(r);
}

TEST_F(GsdTrajectory, MDAnalysisReadsTheFrames) {
  const auto path = file("md.gsd");
  write_test_trajectory(path, 3);
  write_expected(file("expected.txt"), 3);
  const std::string script = std::string(kReadExpected) + R"PY(
import MDAnalysis as mda
u = mda.Universe(sys.argv[1])
assert len(u.atoms) == n, len(u.atoms)
assert len(u.trajectory) == len(frames)
assert list(set(u.atoms.types)) == ['disk']
for i, (step, time, w, a) in enumerate(frames):
    ts = u.trajectory[i]
    assert ts.data['step'] == step, ts.data
    assert np.allclose(ts.dimensions, [f32(L), f32(L), 0, 90, 90, 90]), ts.dimensions
    assert (ts.positions[:, :2] == (a[:, :2] - L / 2).astype(f32)).all()
    assert (ts.positions[:, 2] == 0).all()
print("ok")
)PY";
  const PythonResult r = run_python(dir_, script, {path.string(), file("expected.txt").string()});
  EXPECT_PYTHON_OK(r);
}

// A HOOMD-schema file written by gsd.hoomd itself is read by read_gsd_frame: frame-0 fallback of
// static chunks (the box, N), centring, step. (Velocities are each frame's own:
// tests/python/test_foreign_writers.py refuses a frame that has none.)
TEST_F(GsdTrajectory, ReadsAFileWrittenByPython3Gsd) {
  const auto path = file("hoomd.gsd");
  const char* script = R"PY(
import sys, numpy as np, gsd.hoomd
with gsd.hoomd.open(sys.argv[1], 'wb') as t:
    for i in range(2):
        s = gsd.hoomd.Snapshot()
        s.configuration.step = 10 + i
        s.configuration.dimensions = 2
        s.configuration.box = [10, 10, 0, 0, 0, 0]
        s.particles.N = 3
        s.particles.position = [[-5, -5, 0], [0, 0, 0], [4.5, -0.5 - 6 * i, 0]]
        s.particles.velocity = [[1, 2 + i, 0], [3, 4, 0], [5, 6, 0]]  # each frame its own (an equal chunk is not stored)
        s.particles.image = [[1, -1, 0], [0, 0, 0], [-3, 2 + i, 0]]
        t.append(s)
)PY";
  const PythonResult py = run_python(dir_, script, {path.string()});
  ASSERT_EQ(py.status, 0) << py.output;
  const ParticleState s = read_gsd_frame(path, 1);
  EXPECT_EQ(s.step, 11);
  EXPECT_EQ(s.box.length, 10.0);
  EXPECT_EQ(s.x, (std::vector<double>{0, 5, 9.5}));
  EXPECT_EQ(s.y, (std::vector<double>{0, 5, 8.5}));
  EXPECT_EQ(s.vy, (std::vector<double>{3, 4, 6}));
  // HOOMD's image counts, plus the fold of y = -6.5 (below -L/2) into the box: 8.5, image 3 - 1.
  EXPECT_EQ(s.image_x, (std::vector<std::int32_t>{1, 0, -3}));
  EXPECT_EQ(s.image_y, (std::vector<std::int32_t>{-1, 0, 2}));
}

// A HOOMD-schema file with one chunk replaced, for the reader's errors.
fs::path write_variant(const fs::path& path, const std::string& skip, const std::string& schema,
                       std::vector<float> box, std::uint8_t dimensions, float z) {
  gsd::GsdFileWriter w(path, "test", {schema, 1, 4});
  const std::uint32_t n = 2;
  if (skip != "box") w.write_chunk<float>("configuration/box", box, 6, 1);
  w.write_chunk<std::uint8_t>("configuration/dimensions", std::span(&dimensions, 1), 1, 1);
  w.write_chunk<std::uint32_t>("particles/N", std::span(&n, 1), 1, 1);
  const std::vector<float> p{0, 0, z, 1, 1, 0};
  if (skip != "position") w.write_chunk<float>("particles/position", p, 2, 3);
  if (skip == "short")
    w.write_chunk<float>("particles/velocity", std::vector<float>{0, 0, 0}, 1, 3);
  w.end_frame();
  w.close();
  return path;
}

TEST_F(GsdTrajectory, ReadErrorsNameTheFileTheChunkAndTheFrame) {
  const std::vector<float> square{10, 10, 0, 0, 0, 0};
  expect_input_error(
      [&] { read_gsd_frame(write_variant(file("a.gsd"), "", "other", square, 2, 0)); },
      {"a.gsd", "schema 'other'", "hoomd"});
  expect_input_error(
      [&] {
        read_gsd_frame(write_variant(file("b.gsd"), "", "hoomd", {10, 10, 12, 0, 0, 0}, 3, 0.5f));
      },
      {"b.gsd", "a three-dimensional system", "chunk 'configuration/box' of frame 0",
       "10 x 10 x 12, not a cube"});
  expect_input_error(
      [&] {
        read_gsd_frame(write_variant(file("c.gsd"), "", "hoomd", {10, 12, 0, 0, 0, 0}, 2, 0));
      },
      {"c.gsd", "chunk 'configuration/box' of frame 0", "not square"});
  expect_input_error(
      [&] {
        read_gsd_frame(write_variant(file("d.gsd"), "", "hoomd", {10, 10, 0, 0.5, 0, 0}, 2, 0));
      },
      {"d.gsd", "configuration/box", "tilts"});
  expect_input_error(
      [&] { read_gsd_frame(write_variant(file("e.gsd"), "position", "hoomd", square, 2, 0)); },
      {"e.gsd", "particles/position", "required"});
  expect_input_error(
      [&] { read_gsd_frame(write_variant(file("f.gsd"), "", "hoomd", square, 2, 0.5f)); },
      {"f.gsd", "chunk 'particles/position' of frame 0", "z = 0.5"});
  expect_input_error(
      [&] { read_gsd_frame(write_variant(file("g.gsd"), "short", "hoomd", square, 2, 0)); },
      {"g.gsd", "chunk 'particles/velocity' of frame 0", "is 1 x 3; 2 x 3 is expected"});
  expect_input_error(
      [&] { read_gsd_frame(write_variant(file("h.gsd"), "box", "hoomd", square, 2, 0)); },
      {"h.gsd", "configuration/box", "required"});
  expect_input_error(
      [&] { read_gsd_frame(write_variant(file("i.gsd"), "", "hoomd", square, 2, 0), 3); },
      {"i.gsd", "frame 3 requested", "1 frame(s)"});
  expect_input_error([&] { read_gsd_frame(file("none.gsd")); }, {"none.gsd", "file not found"});
}

}  // namespace
}  // namespace granmd::test
