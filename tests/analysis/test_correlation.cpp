#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "granmd/analysis/correlation.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;

std::vector<double> stripes(int M, int period) {
  std::vector<double> f(static_cast<std::size_t>(M) * M);
  for (int iy = 0; iy < M; ++iy)
    for (int ix = 0; ix < M; ++ix) f[iy * M + ix] = (ix % period) < period / 2 ? 1.0 : -1.0;
  return f;
}

CorrelationResult<2> with_maps(const Lattice<2>& lat, std::span<const double> a) {
  return FieldCorrelation<2>(lat, {.keep_maps = true}).scalar(a);
}

TEST(Correlation, StripesGiveTheTriangleWave) {
  const int M = 32, P = 8;
  const auto f = stripes(M, P);
  const CorrelationResult<2> c = with_maps(Lattice<2>(M * 1.0, M), f);
  EXPECT_NEAR(c.mean[0], 0.0, 1e-15);
  EXPECT_NEAR(c.c0, 1.0, 1e-12);
  // Along x, C(dx) = 1 - 4 |dx| / P for |dx| <= P/2, periodic in P; along y it stays 1.
  for (int dx = 0; dx < M; ++dx) {
    const int m = dx % P, d = std::min(m, P - m);
    EXPECT_NEAR(c.c_map[dx] / c.c0, 1.0 - 4.0 * d / P, 1e-12) << "dx = " << dx;
  }
  EXPECT_NEAR(c.c_map[P / 2] / c.c0, -1.0, 1e-12);
  EXPECT_NEAR(c.c_map[P / 4] / c.c0, 0.0, 1e-12);
  for (int dy = 0; dy < M; ++dy) EXPECT_NEAR(c.c_map[dy * M] / c.c0, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.c[0], 1.0);
}

TEST(Correlation, StripeLengthIsProportionalToTheStripeWidth) {
  const int M = 128;
  const Lattice<2> lat(M * kPaperCellSide, M);
  double prev = 0.0;
  for (int P : {8, 16, 32}) {
    const CorrelationResult<2> c = FieldCorrelation<2>(lat).scalar(stripes(M, P));
    ASSERT_TRUE(c.lengths.quarter.crossed);
    ASSERT_TRUE(c.lengths.zero.crossed);
    const double L = c.lengths.quarter.lattice;
    // the angular average of the triangle wave: g(r) ~ 1 - 8 r / (pi P) for r < P/2
    EXPECT_NEAR(L / P, 0.75 * std::numbers::pi / 8.0, 0.03) << "P = " << P;
    if (prev > 0.0) { EXPECT_NEAR(L / prev, 2.0, 0.08) << "P = " << P; }
    prev = L;
    EXPECT_NEAR(c.lengths.quarter.length, L * lat.cell_side(), 1e-12);
  }
}

TEST(Correlation, CheckerboardAnticorrelatesNearestNeighbours) {
  const int M = 16;
  std::vector<double> f(M * M);
  for (int iy = 0; iy < M; ++iy)
    for (int ix = 0; ix < M; ++ix) f[iy * M + ix] = (ix + iy) % 2 ? -1.0 : 1.0;
  const CorrelationResult<2> c = with_maps(Lattice<2>(M * 2.0, M), f);
  EXPECT_NEAR(c.c0, 1.0, 1e-12);
  EXPECT_NEAR(c.c_map[1] / c.c0, -1.0, 1e-12);      // (1, 0)
  EXPECT_NEAR(c.c_map[M] / c.c0, -1.0, 1e-12);      // (0, 1)
  EXPECT_NEAR(c.c_map[M - 1] / c.c0, -1.0, 1e-12);  // (-1, 0)
  EXPECT_NEAR(c.c_map[M + 1] / c.c0, 1.0, 1e-12);   // (1, 1)
  // shell 1 holds 4 axis (-1) and 4 diagonal (+1) neighbours
  EXPECT_EQ(c.r_count[1], 8u);
  EXPECT_NEAR(c.c[1], 0.0, 1e-12);
  // all the power sits at the zone corner q = (M/2, M/2), outside the reported shells
  EXPECT_NEAR(c.s_map[(M / 2) * M + M / 2], M * M * c.c0, 1e-9);
  for (double s : c.s) EXPECT_NEAR(s, 0.0, 1e-12);
}

TEST(Correlation, RandomSignFieldIsUncorrelated) {
  const int M = 64;
  const auto f = testing::sign_field(M * M, 7);
  const CorrelationResult<2> c = FieldCorrelation<2>(Lattice<2>(M * kPaperCellSide, M)).scalar(f);
  EXPECT_DOUBLE_EQ(c.c[0], 1.0);
  for (std::size_t n = 1; n < c.c.size(); ++n) EXPECT_LT(std::abs(c.c[n]), 3.0 / M) << "n = " << n;
  // white noise: S(k) = C(0) on average (over the wavevectors of the shells)
  double sum_s = 0.0, count = 0.0;
  for (std::size_t n = 0; n < c.s.size(); ++n) {
    sum_s += c.s[n] * c.k_count[n];
    count += c.k_count[n];
  }
  EXPECT_NEAR(sum_s / count / c.c0, 1.0, 0.08);
  EXPECT_TRUE(c.lengths.half.crossed);  // g drops to ~0 right after r = 0
  EXPECT_LT(c.lengths.quarter.lattice, 1.0);
}

TEST(Correlation, SingleDiskDomain) {
  const int M = 64, R = 8;
  std::vector<double> f(M * M, -1.0);
  double area = 0;
  for (int iy = 0; iy < M; ++iy)
    for (int ix = 0; ix < M; ++ix)
      if ((ix - 32) * (ix - 32) + (iy - 32) * (iy - 32) <= R * R) {
        f[iy * M + ix] = 1.0;
        ++area;
      }
  const double a = area / (M * M);
  const CorrelationResult<2> c = FieldCorrelation<2>(Lattice<2>(M * 1.0, M)).scalar(f);
  EXPECT_NEAR(c.c0, 4.0 * a * (1.0 - a), 1e-12);  // 1 - <psi>^2
  EXPECT_NEAR(c.mean[0], 2.0 * a - 1.0, 1e-14);
  // beyond the diameter the disk no longer overlaps its translate: g = -a / (1 - a) exactly
  for (int n = 2 * R + 1; n <= c.lattice.max_shell(); ++n)
    EXPECT_NEAR(c.c[n], -a / (1.0 - a), 1e-12) << "n = " << n;
  for (int n = 1; n <= 2 * R; ++n) EXPECT_LT(c.c[n], c.c[n - 1]) << "n = " << n;
  // continuum: g(r) = (O(r)/A - a)/(1 - a), O/A = (2/pi)(acos(x) - x sqrt(1 - x^2)), x = r/2R
  auto g = [&](double r) {
    const double x = r / (2.0 * R);
    const double o = 2.0 / std::numbers::pi * (std::acos(x) - x * std::sqrt(1 - x * x));
    return (o - a) / (1 - a);
  };
  double lo = 0, hi = 2 * R;
  for (int i = 0; i < 60; ++i) (g(0.5 * (lo + hi)) > 0.25 ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(c.lengths.quarter.lattice, lo, 0.5);
}

TEST(Correlation, ParsevalHoldsExactly) {
  for (int M : {16, 15}) {
    const Lattice<2> lat(M * 2.0, M);
    const auto a = testing::gaussian_field(M * M, 11 + M);
    const auto b = testing::gaussian_field(M * M, 12 + M, -1.0);
    auto variance = [](const std::vector<double>& f) {
      double m = 0, v = 0;
      for (double x : f) m += x / f.size();
      for (double x : f) v += (x - m) * (x - m) / f.size();
      return v;
    };
    const FieldCorrelation<2> fc(lat, {.keep_maps = true});
    const CorrelationResult<2> cs = fc.scalar(a);
    const CorrelationResult<2> cv = fc.vector(a, b);
    double sum_s = 0, sum_v = 0;
    for (double s : cs.s_map) sum_s += s;
    for (double s : cv.s_map) sum_v += s;
    EXPECT_NEAR(sum_s / (M * M * variance(a)), 1.0, 1e-10) << "M = " << M;
    EXPECT_NEAR(sum_v / (M * M * (variance(a) + variance(b))), 1.0, 1e-10) << "M = " << M;
    EXPECT_NEAR(cs.c0 / variance(a), 1.0, 1e-12);
    EXPECT_NEAR(cs.s_map[0], 0.0, 1e-20 + 1e-12 * M * M);  // k = 0 removed with the mean
  }
}

TEST(Correlation, ShellsAndWavevectorsAreConsistent) {
  const int M = 20;
  const Lattice<2> lat(M * kPaperCellSide, M);
  const CorrelationResult<2> c = FieldCorrelation<2>(lat).scalar(testing::gaussian_field(M * M, 3));
  ASSERT_EQ(c.r.size(), static_cast<std::size_t>(lat.max_shell() + 1));
  ASSERT_EQ(c.k.size(), static_cast<std::size_t>(lat.max_shell()));
  EXPECT_EQ(c.r_count[0], 1u);
  EXPECT_EQ(c.r_count[1], 8u);
  EXPECT_EQ(c.r_count[2], 12u);  // |r| in [1.5, 2.5): (2,0)x4, (2,1)x8
  for (std::size_t n = 1; n < c.r_count.size(); ++n) EXPECT_EQ(c.k_count[n - 1], c.r_count[n]);
  for (std::size_t n = 1; n < c.r.size(); ++n) {
    EXPECT_DOUBLE_EQ(c.r[n], n * lat.cell_side());
    EXPECT_DOUBLE_EQ(c.k[n - 1], 2.0 * std::numbers::pi * n / lat.box_length());
  }
}

TEST(Correlation, ConstantFieldHasNoNormalisation) {
  const int M = 8;
  const std::vector<double> f(M * M, -1.0);
  const CorrelationResult<2> c = FieldCorrelation<2>(Lattice<2>(8.0, M)).scalar(f);
  EXPECT_EQ(c.c0, 0.0);
  EXPECT_TRUE(std::isnan(c.c[0]));
  EXPECT_FALSE(c.lengths.quarter.crossed);
  EXPECT_TRUE(std::isnan(c.lengths.quarter.length));
}

TEST(Correlation, RejectsBadFields) {
  const Lattice<2> lat(16.0, 4);
  const FieldCorrelation<2> fc(lat);
  const std::vector<double> small(15, 1.0), ok(16, 1.0);
  expect_input_error([&] { fc.scalar(small); }, {"15 values", "M^2 = 16"});
  expect_input_error([&] { fc.vector(ok, small); }, {"component 1"});
  expect_input_error([&] { fc.compute({}); }, {"components is empty"});
  expect_input_error([&] { FieldCorrelation<2>{Lattice<2>{}}; }, {"M = 0"});
}

}  // namespace
}  // namespace granmd::analysis
