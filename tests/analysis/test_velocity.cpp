#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "granmd/analysis/velocity_distribution.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;

double integral(const std::vector<double>& f, double width) {
  double s = 0;
  for (double v : f) s += v * width;
  return s;
}

TEST(VelocityDistribution, GaussianSamplesAreMaxwellBoltzmann) {
  const std::size_t n = 500000;  // 1e6 pooled components
  const double T = 0.37;
  Rng rng(2024);
  std::vector<double> vx(n), vy(n);
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] = std::sqrt(T) * testing::gaussian(rng);
    vy[i] = std::sqrt(T) * testing::gaussian(rng);
  }
  const VelocityStats s = velocity_distribution(vx, vy);
  EXPECT_EQ(s.samples, 2 * n);
  EXPECT_NEAR(s.temperature / T, 1.0, 0.005);
  EXPECT_NEAR(s.kurtosis, 3.0, 0.02);
  EXPECT_NEAR(s.kurtosis_x, 3.0, 0.03);
  EXPECT_NEAR(s.kurtosis_y, 3.0, 0.03);
  EXPECT_NEAR(s.tail_weight, 0.0027, 4.0 * std::sqrt(0.0027 / (2.0 * n)));
  // histograms are densities: they integrate to 1 (minus what lies outside +-6 sqrt(T))
  EXPECT_NEAR(integral(s.f, s.bin_width) + s.outside_fraction, 1.0, 1e-12);
  EXPECT_NEAR(integral(s.f, s.bin_width), 1.0, 1e-5);
  EXPECT_NEAR(integral(s.f_raw, s.raw_bin_width), 1.0, 1e-5);
  EXPECT_NEAR(s.raw_bin_width, s.bin_width * std::sqrt(s.temperature), 1e-12);
  // chi^2 per bin against the exact MB bin probabilities
  ASSERT_GT(s.chi2_bins, 80u);
  const double per_bin = s.chi2 / static_cast<double>(s.chi2_bins);
  EXPECT_GT(per_bin, 0.6);
  EXPECT_LT(per_bin, 1.5);
  // the MB curves are the unit Gaussian (scaled) and the Gaussian of variance T (raw)
  for (std::size_t b = 0; b < s.c.size(); ++b) {
    EXPECT_NEAR(s.f_mb[b], std::exp(-0.5 * s.c[b] * s.c[b]) / std::sqrt(2 * std::numbers::pi),
                1e-15);
    EXPECT_NEAR(s.f_mb_raw[b] * std::sqrt(s.temperature), s.f_mb[b], 1e-12);
  }
}

TEST(VelocityDistribution, EqualSpeedsInRandomDirections) {
  const std::size_t n = 200000;
  Rng rng(5);
  std::vector<double> vx(n), vy(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double th = 2.0 * std::numbers::pi * rng.uniform();
    vx[i] = std::cos(th);
    vy[i] = std::sin(th);
  }
  const VelocityStats s = velocity_distribution(vx, vy);
  EXPECT_NEAR(s.temperature, 0.5, 1e-12);  // v0 = 1: T = v0^2 / 2
  EXPECT_NEAR(s.kurtosis, 1.5, 0.01);
  EXPECT_EQ(s.tail_weight, 0.0);  // |v_i| <= v0 = sqrt(2 T) < 3 sqrt(T)
  EXPECT_NEAR(integral(s.f, s.bin_width), 1.0, 1e-12);
}

TEST(VelocityDistribution, FramesAreScaledByTheirOwnTemperature) {
  VelocityDistribution<2> d;
  const auto cold = testing::random_gas(100000, 10.0, 1, 0.01);
  const auto hot = testing::random_gas(100000, 10.0, 2, 4.0);
  d.accumulate(cold.vx, cold.vy);
  d.accumulate(hot.vx, hot.vy);
  const VelocityStats s = d.reduce();
  EXPECT_EQ(s.frames, 2u);
  EXPECT_EQ(s.samples, 400000u);
  EXPECT_NEAR(s.kurtosis, 3.0, 0.03);  // pooled raw velocities would give ~5.9
  EXPECT_NEAR(s.temperature, 0.5 * (0.01 + 4.0), 0.02);
  EXPECT_NEAR(integral(s.f, s.bin_width), 1.0, 1e-5);
}

TEST(VelocityDistribution, RejectsBadParameters) {
  expect_input_error([] { VelocityDistribution<2>({.bins = 1}); }, {"bins = 1"});
  expect_input_error([] { VelocityDistribution<2>({.bins = 10, .range = 0.0}); }, {"range = 0"});
  VelocityDistribution<2> d;
  const std::vector<double> a = {1.0, 2.0}, b = {1.0}, e;
  expect_input_error([&] { d.accumulate(a, b); }, {"vy has 1", "vx has 2"});
  expect_input_error([&] { d.accumulate(e, e); }, {"empty"});
  const std::vector<double> nan = {std::nan(""), 0.0};
  expect_input_error([&] { d.accumulate(nan, a); }, {"vx[0]"});
}

}  // namespace
}  // namespace granmd::analysis
