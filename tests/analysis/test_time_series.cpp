#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "granmd/analysis/time_series.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;

std::vector<double> log_grid(double t0, double t1, int n) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = t0 * std::pow(t1 / t0, i / (n - 1.0));
  return t;
}

TEST(LocalExponent, ExactPowerLaw) {
  const auto t = log_grid(0.1, 1000.0, 400);
  std::vector<double> T(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) T[i] = 2.0 * std::pow(t[i], -1.5);
  const LocalExponent a = local_exponent(t, T);
  ASSERT_GT(a.alpha.size(), 300u);
  EXPECT_EQ(a.half_points, 5);
  for (double v : a.alpha) EXPECT_NEAR(v, 1.5, 1e-9);
  EXPECT_NEAR(a.t.front(), 0.1 * std::exp(0.1), 1e-9);  // the first full window
}

TEST(LocalExponent, HaffCurveGivesTwoTOverTPlusTau) {
  const double tau = 10.0;
  auto t = log_grid(0.01, 1e4, 3000);
  t.insert(t.begin(), 0.0);  // a t = 0 sample is dropped, not an error
  std::vector<double> T(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) T[i] = 0.5 / std::pow(1.0 + t[i] / tau, 2);
  const LocalExponent a = local_exponent(t, T);
  for (std::size_t j = 0; j < a.t.size(); ++j)
    EXPECT_NEAR(a.alpha[j], 2.0 * a.t[j] / (a.t[j] + tau), 1e-3) << "t = " << a.t[j];
  // and it never falls back through 1.25: no crossover
  const Crossover c = crossover_time(a);
  EXPECT_FALSE(c.found);
  EXPECT_TRUE(std::isnan(c.t0));
  EXPECT_NEAR(c.alpha_max, 2.0, 0.01);
}

TEST(LocalExponent, PlainCentredDifferenceWithZeroWindow) {
  const auto t = log_grid(1.0, 100.0, 50);
  std::vector<double> T(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) T[i] = std::pow(t[i], -1.0);
  const LocalExponent a = local_exponent(t, T, {.window = 0.0, .step = 0.05});
  EXPECT_EQ(a.half_points, 1);
  for (double v : a.alpha) EXPECT_NEAR(v, 1.0, 1e-9);
}

// alpha(s) = 1 + 0.8 exp(-(s - 2)^2), s = ln t: rises through 1.25, peaks at 1.8, falls back.
TEST(Crossover, TakesTheDownwardCrossingAfterTheMaximum) {
  const auto t = log_grid(std::exp(-2.0), std::exp(7.0), 2000);
  std::vector<double> T(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double s = std::log(t[i]);
    T[i] = std::exp(-(s + 0.8 * std::sqrt(std::numbers::pi) / 2.0 * std::erf(s - 2.0)));
  }
  const LocalExponent a = local_exponent(t, T);
  const Crossover c = crossover_time(a);
  ASSERT_TRUE(c.found);
  const double down = std::exp(2.0 + std::sqrt(std::log(0.8 / 0.25)));
  const double up = std::exp(2.0 - std::sqrt(std::log(0.8 / 0.25)));
  EXPECT_NEAR(c.t0 / down, 1.0, 0.005);
  EXPECT_GT(c.t0, 5.0 * up);
  EXPECT_NEAR(c.alpha_max, 1.8, 0.005);
  EXPECT_NEAR(std::log(c.t_max), 2.0, 0.05);
  EXPECT_FALSE(crossover_time(a, 1.9).found);  // never reaches the level
}

TEST(Crossover, IgnoresFallsBeforeTheMaximum) {
  LocalExponent a;
  a.alpha = {0.5, 1.0, 1.3, 1.2, 1.5, 1.8, 1.6, 1.3, 1.1, 1.0};  // a dip through 1.25 early on
  for (std::size_t j = 0; j < a.alpha.size(); ++j) a.t.push_back(std::exp(0.1 * j));
  const Crossover c = crossover_time(a);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(std::log(c.t0), 0.1 * (7 + 0.25), 1e-12);  // between 1.3 and 1.1, in ln t
  EXPECT_DOUBLE_EQ(c.alpha_max, 1.8);
  EXPECT_DOUBLE_EQ(c.t_max, std::exp(0.5));
}

// Data that give no exponent give a reason; a caller's bug (lengths, parameters) throws.
TEST(LocalExponent, BadDataGiveAReasonBadParametersThrow) {
  const std::vector<double> t = {1, 2, 3, 4}, y = {1, 0.5, 0.3, 0.2}, bad_t = {1, 2, 2, 4},
                            bad_y = {1, -0.5, 0.3, 0.2}, short_y = {1, 2};
  auto reason = [](const LocalExponent& e) {
    EXPECT_FALSE(e.ok);
    EXPECT_TRUE(e.alpha.empty());
    return e.reason;
  };
  EXPECT_NE(reason(local_exponent(bad_t, y)).find("t[2] = 2 does not increase"), std::string::npos);
  EXPECT_NE(reason(local_exponent(t, bad_y)).find("y[1]"), std::string::npos);
  EXPECT_NE(reason(local_exponent(t, y, {.window = 1.0, .step = 0.02})).find("the window needs"),
            std::string::npos);
  EXPECT_TRUE(local_exponent(t, y, {.window = 0.1, .step = 0.02}).ok);
  expect_input_error([&] { local_exponent(t, short_y); }, {"y has 2", "t has 4"});
  expect_input_error([&] { local_exponent(t, y, {.window = 0.1, .step = 0.0}); }, {"step"});
  expect_input_error([&] { local_exponent(t, y, {.window = -1.0}); }, {"window = -1"});
}

}  // namespace
}  // namespace granmd::analysis
