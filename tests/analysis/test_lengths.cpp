#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "granmd/analysis/correlation.hpp"

namespace granmd::analysis {
namespace {

TEST(Lengths, ExponentialDecayGivesXiLn4) {
  for (double xi : {3.0, 5.0, 12.0}) {
    std::vector<double> g(80);
    for (std::size_t n = 0; n < g.size(); ++n) g[n] = std::exp(-static_cast<double>(n) / xi);
    const CorrelationLengths l = correlation_lengths(g, 2.0);
    ASSERT_TRUE(l.quarter.crossed);
    ASSERT_TRUE(l.half.crossed);
    EXPECT_FALSE(l.zero.crossed);  // exp never reaches 0
    EXPECT_TRUE(std::isnan(l.zero.length));
    // chord interpolation of a convex curve overshoots by at most ~ 1 / (8 xi) lattice units
    EXPECT_NEAR(l.quarter.lattice, xi * std::log(4.0), 1.0 / (8.0 * xi)) << "xi = " << xi;
    EXPECT_GE(l.quarter.lattice, xi * std::log(4.0));
    EXPECT_NEAR(l.half.lattice, xi * std::log(2.0), 1.0 / (8.0 * xi));
    EXPECT_DOUBLE_EQ(l.quarter.length, 2.0 * l.quarter.lattice);
  }
}

TEST(Lengths, CrossingInterpolatesLinearlyBetweenShells) {
  const std::vector<double> g = {1.0, 0.6, 0.3, 0.2, -0.1, -0.3};
  const CorrelationLengths l = correlation_lengths(g, 7.0);
  EXPECT_DOUBLE_EQ(l.quarter.lattice, 2.5);  // between g(2) = 0.3 and g(3) = 0.2
  EXPECT_DOUBLE_EQ(l.quarter.length, 17.5);
  EXPECT_DOUBLE_EQ(l.half.lattice, 1.0 + 0.1 / 0.3);
  EXPECT_DOUBLE_EQ(l.zero.lattice, 3.0 + 0.2 / 0.3);
  EXPECT_EQ(l.quarter.threshold, 0.25);
}

TEST(Lengths, FirstCrossingWinsAndExactHitsCount) {
  const std::vector<double> g = {1.0, 0.25, 0.8, 0.1};
  EXPECT_DOUBLE_EQ(crossing_length(g, 0.25, 1.0).lattice, 1.0);
  const std::vector<double> h = {1.0, 0.9, 0.2, 0.9, 0.1};
  EXPECT_DOUBLE_EQ(crossing_length(h, 0.5, 1.0).lattice, 1.0 + 0.4 / 0.7);
}

TEST(Lengths, NotCrossedGivesNanAndFlag) {
  const std::vector<double> g = {1.0, 0.9, 0.8, 0.7};
  const LengthScale l = crossing_length(g, 0.25, 1.0);
  EXPECT_FALSE(l.crossed);
  EXPECT_TRUE(std::isnan(l.lattice));
  EXPECT_TRUE(std::isnan(l.length));
  EXPECT_FALSE(crossing_length({}, 0.25, 1.0).crossed);
  const std::vector<double> nan_curve = {std::nan(""), 0.0};
  EXPECT_FALSE(crossing_length(nan_curve, 0.25, 1.0).crossed);
}

}  // namespace
}  // namespace granmd::analysis
