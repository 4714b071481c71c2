// H5MD files written by someone else (h5py fixtures), and broken files: an initial state must be
// read from any reasonable H5MD 1.1 file, and every bad file must give an InputError naming the
// file and the dataset.
#include <gtest/gtest.h>

#include <cmath>

#include "granmd/io/h5md.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

// Writes H5MD files with h5py (variable-length strings, float32 values, [N, 2] fixed-in-time
// elements without step/time, as a hand-made initial state would be), one <dir>/<variant>.h5
// per variant named on the command line, each with one defect or one alternative form.
const char* const kFixture = R"(
import os, sys, h5py, numpy as np
VARIANTS = {'plain', 'time_dependent', 'missing_velocity', 'missing_box', 'non_square', 'box_3d',
            'not_periodic', 'nan_position', 'far_position', 'inf_velocity', 'n_mismatch', 'positions_3d',
            'integer_positions', 'with_image', 'float_image', 'image_shape'}
def make(path, variant):
  assert variant in VARIANTS, 'unknown fixture variant ' + variant
  pos = np.array([[0.5, 1.5], [9.75, 0.25], [-0.5, 10.5], [3.1, 4.2], [20.25, -10.0]], dtype=np.float32)
  vel = np.array([[0.1, -0.2], [0.0, 1.0], [-3.5, 2.25], [1e-3, -1e-3], [7.0, 0.3]], dtype=np.float32)
  edges = np.array([10.0, 10.0])
  boundary = ['periodic', 'periodic']
  if variant == 'non_square': edges = np.array([10.0, 12.0])
  if variant == 'box_3d': edges = np.array([10.0, 10.0, 10.0])
  if variant == 'not_periodic': boundary = ['periodic', 'none']
  if variant == 'nan_position': pos[3, 1] = np.nan
  if variant == 'far_position': pos[1, 0] = 1e20
  if variant == 'inf_velocity': vel[2, 0] = np.inf
  if variant == 'n_mismatch': vel = vel[:4]
  if variant == 'positions_3d': pos = np.zeros((5, 3), dtype=np.float32)
  if variant == 'integer_positions': pos = pos.astype(np.int32)
  with h5py.File(path, 'w') as f:
      f.create_group('h5md').attrs['version'] = np.array([1, 1], dtype=np.int32)
      f['h5md'].create_group('author').attrs['name'] = 'somebody'
      f['h5md'].create_group('creator').attrs['name'] = 'h5py fixture'
      box = f.create_group('particles/all/box')
      box.attrs['dimension'] = 2
      box.attrs['boundary'] = boundary
      if variant != 'missing_box':
          box['edges'] = edges
      if variant == 'time_dependent':
          # H5MD's other forms: [frames, N, 2] values, a scalar step interval with an offset.
          frames = np.stack([pos.astype(np.float64) + k for k in range(3)])
          for name, value in (('position', frames), ('velocity', np.stack([vel] * 3))):
              e = f.create_group('particles/all/' + name)
              e['value'] = value
              e['step'] = 100
              e['step'].attrs['offset'] = 1000
              e['time'] = np.array([0.0, 0.5, 1.25])
      else:
          f['particles/all/position/value'] = pos
          if variant != 'missing_velocity':
              f['particles/all/velocity/value'] = vel
          image = np.array([[0, 0], [1, -1], [3, -4], [0, 0], [-2, 5]], dtype=np.int32)
          if variant == 'with_image': f['particles/all/image/value'] = image
          if variant == 'float_image': f['particles/all/image/value'] = image.astype(np.float64)
          if variant == 'image_shape': f['particles/all/image/value'] = image[:4]
for variant in sys.argv[2:]:
    make(os.path.join(sys.argv[1], variant + '.h5'), variant)
print('ok')
)";

const float kPos[5][2] = {
    {0.5f, 1.5f}, {9.75f, 0.25f}, {-0.5f, 10.5f}, {3.1f, 4.2f}, {20.25f, -10.0f}};
const float kVel[5][2] = {
    {0.1f, -0.2f}, {0.0f, 1.0f}, {-3.5f, 2.25f}, {1e-3f, -1e-3f}, {7.0f, 0.3f}};

class H5mdForeignTest : public IoTest {
 protected:
  // Writes the fixture files of `variants` in one Python run (Python starts slowly).
  void fixtures(const std::vector<std::string>& variants) {
    std::vector<std::string> args{dir_.string()};
    args.insert(args.end(), variants.begin(), variants.end());
    EXPECT_PYTHON_OK(run_python(dir_, kFixture, args));
  }
  fs::path fixture(const std::string& variant) {
    fixtures({variant});
    return file(variant + ".h5");
  }
};

TEST_F(H5mdForeignTest, FixedInTimeFloat32FileIsAnInitialState) {
  const fs::path path = fixture("plain");
  ASSERT_EQ(h5md_frame_count(path), 1);
  const ParticleState s = read_h5md_frame(path);
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s.box.length, 10.0);
  EXPECT_EQ(s.step, 0);
  EXPECT_EQ(s.time, 0.0);
  EXPECT_EQ(s.dissipated, 0.0);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(s.id[k], static_cast<std::int64_t>(k));
    // float32 -> double is exact; positions are wrapped into [0, L).
    EXPECT_EQ(s.x[k], s.box.wrap(static_cast<double>(kPos[k][0]))) << k;
    EXPECT_EQ(s.y[k], s.box.wrap(static_cast<double>(kPos[k][1]))) << k;
    EXPECT_EQ(s.vx[k], static_cast<double>(kVel[k][0])) << k;
    EXPECT_EQ(s.vy[k], static_cast<double>(kVel[k][1])) << k;
    EXPECT_GE(s.x[k], 0.0);
    EXPECT_LT(s.x[k], 10.0);
    EXPECT_GE(s.y[k], 0.0);
    EXPECT_LT(s.y[k], 10.0);
    EXPECT_EQ(s.fx[k], 0.0);
    EXPECT_EQ(s.fy[k], 0.0);
  }
  EXPECT_EQ(s.x[2], 9.5);   // -0.5
  EXPECT_EQ(s.y[2], 0.5);   // 10.5
  EXPECT_EQ(s.x[4], 0.25);  // 20.25
  EXPECT_EQ(s.y[4], 0.0);   // -10
}

// H5MD's image element: position + image * L is kept, so a fold of a position outside the box
// moves one box length from the position to the image count.
TEST_F(H5mdForeignTest, ImageCountsAreReadAndKeepTheUnwrappedPosition) {
  const ParticleState s = read_h5md_frame(fixture("with_image"));
  EXPECT_EQ(s.image_x, (std::vector<std::int32_t>{0, 1, 2, 0, 0}));    // -0.5 -> 9.5: 3 - 1
  EXPECT_EQ(s.image_y, (std::vector<std::int32_t>{0, -1, -3, 0, 4}));  // 10.5 -> 0.5: -4 + 1
  for (std::size_t k = 0; k < 5; ++k) {
    const std::int32_t file_x[5] = {0, 1, 3, 0, -2}, file_y[5] = {0, -1, -4, 0, 5};
    EXPECT_EQ(s.x[k] + s.image_x[k] * 10.0, static_cast<double>(kPos[k][0]) + file_x[k] * 10.0)
        << k;
    EXPECT_EQ(s.y[k] + s.image_y[k] * 10.0, static_cast<double>(kPos[k][1]) + file_y[k] * 10.0)
        << k;
  }
  const ParticleState plain = read_h5md_frame(fixture("plain"));          // no image element
  EXPECT_EQ(plain.image_x, (std::vector<std::int32_t>{0, 0, -1, 0, 2}));  // the folds alone
}

TEST_F(H5mdForeignTest, TimeDependentFileWithScalarStepInterval) {
  const fs::path path = fixture("time_dependent");
  ASSERT_EQ(h5md_frame_count(path), 3);
  EXPECT_EQ(h5md_frame_times(path), (std::vector<double>{0.0, 0.5, 1.25}));
  const ParticleState s = read_h5md_frame(path, 2);
  EXPECT_EQ(s.step, 1200);  // offset + 2 * interval
  EXPECT_EQ(s.time, 1.25);
  EXPECT_EQ(s.x[0], 2.5);
  EXPECT_EQ(s.y[3], static_cast<double>(4.2f) + 2.0);
  EXPECT_EQ(s.vy[1], 1.0);
}

const std::string kExpected =
    "(an H5MD 1.1 file with particles/all/{box,position,velocity} is expected)";

TEST_F(H5mdForeignTest, MissingVelocityNamesFileAndDataset) {
  const fs::path path = fixture("missing_velocity");
  try {
    read_h5md_frame(path);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path.string() + ": missing dataset 'particles/all/velocity/value' " + kExpected);
  }
}

TEST_F(H5mdForeignTest, BadFilesNameFileAndDataset) {
  struct Case {
    std::string variant;
    std::vector<std::string> message;
  };
  const std::vector<Case> cases = {
      {"missing_box", {"missing dataset 'particles/all/box/edges'", kExpected}},
      {"non_square", {"'particles/all/box/edges'", "[10, 12]", "not square"}},
      {"box_3d", {"'particles/all/box/edges'", "shape [3]", "two-dimensional box"}},
      {"not_periodic", {"'boundary'", "particles/all/box", "\"none\"", "periodic"}},
      {"n_mismatch",
       {"'particles/all/position/value' has 5 particles", "'particles/all/velocity/value' has 4"}},
      {"nan_position", {"'particles/all/position/value'", "particle 3", "not finite"}},
      {"far_position", {"'particles/all/position/value'", "particle 1", "1e6 box lengths"}},
      {"inf_velocity", {"'particles/all/velocity/value'", "particle 2", "not finite"}},
      {"positions_3d", {"'particles/all/position/value'", "shape [5, 3]"}},
      {"integer_positions", {"'particles/all/position/value'", "float32 or float64"}},
      {"float_image", {"'particles/all/image/value'", "does not hold integers"}},
      {"image_shape",
       {"'particles/all/image/value'", "shape [4, 2]", "'particles/all/position/value' ([5, 2])"}},
  };
  std::vector<std::string> variants;
  for (const Case& c : cases) variants.push_back(c.variant);
  fixtures(variants);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.variant);
    const fs::path path = file(c.variant + ".h5");
    std::vector<std::string> parts = c.message;
    parts.push_back(path.string() + ": ");
    expect_input_error([&] { read_h5md_frame(path); }, parts);
  }
}

TEST_F(H5mdForeignTest, MissingFile) {
  const fs::path path = file("nowhere.h5");
  expect_input_error([&] { read_h5md_frame(path); }, {path.string() + ": file not found"});
  expect_input_error([&] { h5md_frame_count(path); }, {path.string() + ": file not found"});
}

TEST_F(H5mdForeignTest, NonHdf5File) {
  const fs::path path = file("state.h5");
  write_bytes(path, "x,y,vx,vy\n1,2,3,4\n");
  expect_input_error([&] { read_h5md_frame(path); }, {path.string() + ": not an HDF5 file"});
  expect_input_error([&] { read_h5md_frame(dir_); }, {dir_.string(), "directory"});
}

TEST_F(H5mdForeignTest, TruncatedFile) {
  const fs::path path = fixture("time_dependent");
  const auto size = fs::file_size(path);
  fs::resize_file(path, size / 2);
  expect_input_error([&] { read_h5md_frame(path); }, {path.string() + ": ", "truncated"});
  // Cut inside the header too: then it is not recognisable as HDF5 at all, or truncated.
  fs::resize_file(path, 100);
  expect_input_error([&] { read_h5md_frame(path); }, {path.string() + ": "});
}

}  // namespace
}  // namespace granmd::test
