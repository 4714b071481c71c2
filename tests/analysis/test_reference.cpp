// The FFT path against the O(M^4) direct sums (reference_correlation.hpp).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "granmd/analysis/reference_correlation.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {

void expect_close(const std::vector<double>& a, const std::vector<double>& b, double tol,
                  const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR(a[i], b[i], tol * std::max(1.0, std::abs(b[i]))) << what << "[" << i << "]";
}

void expect_same(const CorrelationResult<2>& fast, const CorrelationResult<2>& ref) {
  constexpr double tol = 1e-12;
  EXPECT_EQ(fast.components, ref.components);
  expect_close(fast.mean, ref.mean, tol, "mean");
  EXPECT_NEAR(fast.c0, ref.c0, tol);
  expect_close(fast.c_map, ref.c_map, tol, "c_map");
  expect_close(fast.s_map, ref.s_map, tol, "s_map");
  expect_close(fast.c_raw, ref.c_raw, tol, "c_raw");
  expect_close(fast.c, ref.c, tol, "c");
  expect_close(fast.s, ref.s, tol, "s");
  expect_close(fast.r, ref.r, tol, "r");
  expect_close(fast.k, ref.k, tol, "k");
  EXPECT_EQ(fast.r_count, ref.r_count);
  EXPECT_EQ(fast.k_count, ref.k_count);
  EXPECT_EQ(fast.lengths.quarter.crossed, ref.lengths.quarter.crossed);
  if (ref.lengths.quarter.crossed) {
    EXPECT_NEAR(fast.lengths.quarter.lattice, ref.lengths.quarter.lattice, 1e-10);
  }
}

class FftMatchesDirectSum : public ::testing::TestWithParam<int> {};

TEST_P(FftMatchesDirectSum, ScalarGaussianField) {
  const int M = GetParam();
  const Lattice<2> lat(M * kPaperCellSide, M);
  const auto a = testing::gaussian_field(M * M, 100 + M);
  expect_same(FieldCorrelation<2>(lat, {.keep_maps = true}).scalar(a),
              reference_correlation(lat, a));
}

TEST_P(FftMatchesDirectSum, ScalarSignField) {
  const int M = GetParam();
  const Lattice<2> lat(M * kPaperCellSide, M);
  const auto a = testing::sign_field(M * M, 200 + M, 0.3);
  expect_same(FieldCorrelation<2>(lat, {.keep_maps = true}).scalar(a),
              reference_correlation(lat, a));
}

TEST_P(FftMatchesDirectSum, UnitVectorFieldWithEmptyBoxes) {
  const int M = GetParam();
  const Lattice<2> lat(M * kPaperCellSide, M);
  Rng rng(300 + M);
  std::vector<double> ux(M * M), uy(M * M);
  for (int i = 0; i < M * M; ++i) {
    if (rng.uniform() < 0.15) continue;  // u = 0 in an "empty box"
    const double th = 2.0 * std::numbers::pi * rng.uniform();
    ux[i] = std::cos(th);
    uy[i] = std::sin(th);
  }
  const CorrelationResult<2> fast = FieldCorrelation<2>(lat, {.keep_maps = true}).vector(ux, uy);
  expect_same(fast, reference_correlation(lat, ux, uy));
  EXPECT_EQ(fast.components, 2);
}

INSTANTIATE_TEST_SUITE_P(Lattices, FftMatchesDirectSum, ::testing::Values(8, 12, 9));

}  // namespace
}  // namespace granmd::analysis
