#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "granmd/analysis/coarse_grain.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;

TEST(Lattice, DefaultLatticeFollowsTheCellSideRule) {
  EXPECT_EQ(default_lattice(std::sqrt(250000 / 0.30)), 128);  // the paper's 912.87 box
  EXPECT_EQ(default_lattice(std::sqrt(250000 / 0.20)), 157);  // 1118.03 / 7.125 = 156.9
  EXPECT_EQ(default_lattice(100.0, 10.0), 10);
  expect_input_error([] { default_lattice(10.0); }, {"M = round", "M >= 2"});
  expect_input_error([] { default_lattice(-3.0); }, {"box_length"});
  expect_input_error([] { default_lattice(100.0, 0.0); }, {"cell_side"});
}

TEST(Lattice, RejectsBadParameters) {
  expect_input_error([] { Lattice<2>(100.0, 1); }, {"lattice size M = 1", "M >= 2"});
  expect_input_error([] { Lattice<2>(100.0, 200); }, {"M = 200", "does not fit", "L/M"});
  expect_input_error([] { Lattice<2>(0.0, 8); }, {"box_length"});
  expect_input_error([] { Lattice<2>(std::numeric_limits<double>::quiet_NaN(), 8); },
                     {"box_length"});
  const Lattice<2> l(912.87, 128);
  EXPECT_NEAR(l.cell_side(), 7.1318, 1e-4);
  EXPECT_EQ(l.max_shell(), 63);
  EXPECT_EQ(Lattice<2>(15.0, 15).max_shell(), 7);
}

TEST(CoarseGrain, CountsMeanVelocityPsiAndDirection) {
  const Lattice<2> lat(4.0, 2);  // boxes of side 2
  // box (0,0): two particles; (1,0): one moving; (0,1): empty; (1,1): one at rest.
  const std::vector<double> x = {0.5, 1.5, 3.0, std::nextafter(4.0, 0.0)};
  const std::vector<double> y = {0.5, 1.9, 0.1, std::nextafter(4.0, 0.0)};
  const std::vector<double> vx = {1.0, 1.0, 0.0, 0.0};
  const std::vector<double> vy = {0.0, 2.0, -3.0, 0.0};
  const CoarseGrid<2> g = coarse_grain<2>({x, y}, {vx, vy}, lat);
  EXPECT_EQ(g.particles, 4u);
  EXPECT_DOUBLE_EQ(g.mean_count, 1.0);
  EXPECT_EQ(g.count, (std::vector<std::int32_t>{2, 1, 0, 1}));
  EXPECT_EQ(g.psi, (std::vector<double>{1, -1, -1, -1}));  // strict ">" mean count
  EXPECT_DOUBLE_EQ(g.v[0][0], 1.0);
  EXPECT_DOUBLE_EQ(g.v[1][0], 1.0);
  EXPECT_DOUBLE_EQ(g.u[0][0], 1.0 / std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(g.u[1][0], 1.0 / std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(g.u[0][1], 0.0);
  EXPECT_DOUBLE_EQ(g.u[1][1], -1.0);
  EXPECT_EQ(g.u[0][2], 0.0);  // empty
  EXPECT_EQ(g.u[1][2], 0.0);
  EXPECT_EQ(g.u[0][3], 0.0);  // |V| = 0
  EXPECT_EQ(g.u[1][3], 0.0);
  EXPECT_EQ(g.empty_boxes, 1u);
  EXPECT_EQ(g.zero_velocity_boxes, 1u);
}

TEST(CoarseGrain, RejectsBadInput) {
  const Lattice<2> lat(10.0, 2);
  const std::vector<double> ok = {1.0, 2.0}, v = {0.0, 0.0};
  const std::vector<double> at_L = {1.0, 10.0}, negative = {-0.1, 1.0};
  const std::vector<double> nan = {std::numeric_limits<double>::quiet_NaN(), 1.0};
  const std::vector<double> short_v = {0.0};
  expect_input_error([&] { coarse_grain<2>({at_L, ok}, {v, v}, lat); }, {"x[1] = 10", "[0, L)"});
  expect_input_error([&] { coarse_grain<2>({ok, negative}, {v, v}, lat); }, {"y[0]", "[0, L)"});
  expect_input_error([&] { coarse_grain<2>({nan, ok}, {v, v}, lat); }, {"x[0]"});
  expect_input_error(
      [&] {
        coarse_grain<2>({ok, ok}, {v, short_v}, lat);
      },
      {"vy has 1 elements", "x has 2"});
  expect_input_error([&] { coarse_grain<2>({ok, ok}, {nan, v}, lat); }, {"vx[0]", "not finite"});
  expect_input_error([&] { coarse_grain<2>({ok, ok}, {v, v}, Lattice<2>{}); }, {"lattice"});
}

}  // namespace
}  // namespace granmd::analysis
