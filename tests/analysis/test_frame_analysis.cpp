#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/frame_analysis.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;

TEST(FrameAnalysis, ComputesEverythingConsistently) {
  const double L = std::sqrt(20000 / 0.30);  // 258.2: M = round(L / 7.125) = 36
  const auto g = testing::random_gas(20000, L, 9);
  const FrameAnalysis fa({.keep_grid = true});
  const FrameResult<2> r = fa.compute<2>({g.x, g.y}, {g.vx, g.vy}, L, 0, 50.0);
  EXPECT_EQ(r.lattice, 36);
  EXPECT_EQ(r.time, 50.0);
  EXPECT_EQ(r.particles, 20000u);
  EXPECT_DOUBLE_EQ(r.psi.c[0], 1.0);
  EXPECT_DOUBLE_EQ(r.u.c[0], 1.0);
  EXPECT_EQ(r.u.components, 2);
  EXPECT_EQ(r.velocity.samples, 40000u);
  EXPECT_NEAR(r.velocity.temperature, 0.5, 0.02);
  EXPECT_EQ(r.clusters.particles, 20000u);
  EXPECT_EQ(r.vortices.plaquettes, 36u * 36u);
  // the same numbers as the separate calls
  const Lattice<2> lat(L, 36);
  const CoarseGrid<2> grid = coarse_grain<2>({g.x, g.y}, {g.vx, g.vy}, lat);
  EXPECT_EQ(r.grid.psi, grid.psi);
  const CorrelationResult<2> psi = FieldCorrelation<2>(lat).scalar(grid.psi);
  EXPECT_EQ(r.psi.c, psi.c);
  EXPECT_EQ(r.psi.s, psi.s);
  EXPECT_EQ(r.clusters.size_count, find_clusters(g.x, g.y, L).size_count);
  // an uncorrelated gas: lengths below one box
  ASSERT_TRUE(r.psi.lengths.quarter.crossed);
  EXPECT_LT(r.psi.lengths.quarter.lattice, 1.0);
  // deterministic: a second call gives the same bits
  const FrameResult<2> r2 = fa.compute<2>({g.x, g.y}, {g.vx, g.vy}, L, 0, 50.0);
  EXPECT_EQ(std::memcmp(r.u.c.data(), r2.u.c.data(), r.u.c.size() * sizeof(double)), 0);
  EXPECT_EQ(r.velocity.kurtosis, r2.velocity.kurtosis);
  // an explicit M
  EXPECT_EQ(fa.compute<2>({g.x, g.y}, {g.vx, g.vy}, L, 20, 50.0).lattice, 20);
}

TEST(FrameAnalysis, TablesAreWritable) {
  const double L = 100.0;
  const auto g = testing::random_gas(3000, L, 4);
  const FrameResult<2> r = FrameAnalysis().compute<2>({g.x, g.y}, {g.vx, g.vy}, L, 0, 150.0);
  const std::vector<Table> tables = frame_tables(r, "t=150/");
  std::vector<std::string> names;
  for (const auto& t : tables) names.push_back(t.name);
  for (const char* want :
       {"t=150/frame", "t=150/psi/correlation", "t=150/psi/structure_factor", "t=150/u/correlation",
        "t=150/u/structure_factor", "t=150/velocity/histogram", "t=150/velocity/stats",
        "t=150/vortices", "t=150/clusters"})
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
  EXPECT_EQ(tables[1].find_scalar("L_0.25")->value, r.psi.lengths.quarter.length);
  const auto dir =
      std::filesystem::temp_directory_path() / ("granmd_frame_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_hdf5(dir / "frame.h5", tables, {{"source", "test"}});
  for (const auto& t : tables) write_csv(dir / "table.csv", t);
  EXPECT_EQ(read_hdf5(dir / "frame.h5").scalar("t=150/psi/correlation", "L_0.25"),
            r.psi.lengths.quarter.length);
  std::filesystem::remove_all(dir);
}

TEST(FrameAnalysis, RejectsBadInput) {
  const auto g = testing::random_gas(100, 50.0, 1);
  const FrameAnalysis fa;
  expect_input_error([&] { fa.compute<2>({g.x, g.y}, {g.vx, g.vy}, 50.0, 1, 0.0); }, {"M = 1"});
  expect_input_error(
      [&] {
        fa.compute<2>({g.x, g.y}, {g.vx, g.vy}, 50.0, 100, 0.0);
      },
      {"does not fit"});
  expect_input_error([&] { fa.compute<2>({g.x, g.y}, {g.vx, g.vy}, 20.0, 0, 0.0); }, {"[0, L)"});
  const std::vector<double> short_y(g.y.begin(), g.y.end() - 1);
  expect_input_error(
      [&] {
        fa.compute<2>({g.x, short_y}, {g.vx, g.vy}, 50.0, 0, 0.0);
      },
      {"y has 99"});
  expect_input_error([] { FrameAnalysis({.cluster_cut = -1.0}); }, {"cluster_cut"});
}

}  // namespace
}  // namespace granmd::analysis
