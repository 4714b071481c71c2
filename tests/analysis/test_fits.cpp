#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "granmd/analysis/fits.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;

TEST(PowerLawFit, RecoversAnExactExponent) {
  std::vector<double> x, y;
  for (int i = 1; i <= 60; ++i) {
    x.push_back(10.0 * i);
    y.push_back(3.0 * std::pow(10.0 * i, 1.0 / 3.0));
  }
  const PowerLawFit f = power_law_fit(x, y, 100.0, 400.0);
  EXPECT_TRUE(f.ok);
  EXPECT_EQ(f.points, 31u);  // 100, 110, ..., 400
  EXPECT_NEAR(f.exponent, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(f.amplitude, 3.0, 1e-10);
  EXPECT_LT(f.exponent_stderr, 1e-10);
}

TEST(PowerLawFit, NoisyExponentWithinItsError) {
  Rng rng(77);
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) {
    const double t = 50.0 * std::pow(20.0, i / 39.0);
    x.push_back(t);
    y.push_back(std::pow(t, 0.31) * (1.0 + 0.02 * testing::gaussian(rng)));
  }
  x.push_back(60.0);
  y.push_back(std::nan(""));  // a length that was not crossed: skipped, counted
  const PowerLawFit f = power_law_fit(x, y, 50.0, 1000.0);
  EXPECT_EQ(f.skipped, 1u);
  EXPECT_GT(f.exponent_stderr, 0.0);
  EXPECT_LT(std::abs(f.exponent - 0.31), 3.0 * f.exponent_stderr);
}

// What the data decide is a result with its reason; a caller's bug (mismatched lengths) throws.
TEST(PowerLawFit, BadWindowsGiveAReason) {
  const std::vector<double> x = {1, 2, 3, 4}, y = {1, 2, 3, 4}, y3 = {1, 2, 3};
  PowerLawFit f = power_law_fit(x, y, 3.0, 2.0);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("window [3, 2]"), std::string::npos) << f.reason;
  f = power_law_fit(x, y, 2.5, 10.0);
  EXPECT_FALSE(f.ok);
  EXPECT_TRUE(std::isnan(f.exponent));
  EXPECT_NE(f.reason.find("2 usable samples"), std::string::npos) << f.reason;
  EXPECT_NE(f.reason.find("at least 3"), std::string::npos) << f.reason;
  EXPECT_TRUE(power_law_fit(x, y, 0.5, 10.0).ok);
  EXPECT_TRUE(power_law_fit(x, y, 0.5, 10.0).reason.empty());
  expect_input_error([&] { power_law_fit(x, y3, 0.0, 10.0); }, {"y has 3"});
}

TEST(HaffFit, ExactCurve) {
  std::vector<double> t, T;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(5.0 * i);
    T.push_back(0.5 / std::pow(1.0 + t.back() / 40.0, 2));
  }
  const HaffFit f = haff_fit(t, T, 0.0, 500.0);
  EXPECT_TRUE(f.converged);
  EXPECT_NEAR(f.tau / 40.0, 1.0, 1e-8);
  EXPECT_NEAR(f.T0 / 0.5, 1.0, 1e-8);
  EXPECT_EQ(f.points, 101u);
}

TEST(HaffFit, NoisyTauWithinThreeStandardErrors) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    std::vector<double> t, T;
    for (int i = 0; i < 200; ++i) {
      t.push_back(2.5 * i);
      T.push_back(0.5 / std::pow(1.0 + t.back() / 40.0, 2) * (1.0 + 0.01 * testing::gaussian(rng)));
    }
    const HaffFit f = haff_fit(t, T, 0.0, 500.0);
    EXPECT_TRUE(f.converged);
    EXPECT_GT(f.tau_stderr, 0.0);
    EXPECT_LT(f.tau_stderr, 2.0);
    EXPECT_LT(std::abs(f.tau - 40.0), 3.0 * f.tau_stderr) << "seed " << seed;
    EXPECT_LT(std::abs(f.T0 - 0.5), 3.0 * f.T0_stderr) << "seed " << seed;
    EXPECT_NEAR(f.residual_rms, 0.01, 0.002);
  }
}

TEST(HaffFit, StandardErrorsMatchTheScatterOverRealisations) {
  Rng rng(99);
  std::vector<double> taus, T0s;
  double se_tau = 0, se_T0 = 0;
  const int runs = 300;
  for (int k = 0; k < runs; ++k) {
    std::vector<double> t, T;
    for (int i = 0; i < 100; ++i) {
      t.push_back(5.0 * i);
      T.push_back(0.5 / std::pow(1.0 + t.back() / 40.0, 2) *
                  std::exp(0.01 * testing::gaussian(rng)));
    }
    const HaffFit f = haff_fit(t, T, 0.0, 500.0);
    taus.push_back(f.tau);
    T0s.push_back(f.T0);
    se_tau += f.tau_stderr / runs;
    se_T0 += f.T0_stderr / runs;
  }
  auto sd = [](const std::vector<double>& v) {
    double m = 0, s = 0;
    for (double x : v) m += x / v.size();
    for (double x : v) s += (x - m) * (x - m) / (v.size() - 1);
    return std::sqrt(s);
  };
  EXPECT_NEAR(sd(taus) / se_tau, 1.0, 0.12);
  EXPECT_NEAR(sd(T0s) / se_T0, 1.0, 0.12);
}

TEST(HaffFit, BadInputGivesAReason) {
  const std::vector<double> t = {0, 1, 2, 3}, T = {1, 0.5, 0.0, 0.2}, T3 = {1, 0.5, 0.2};
  HaffFit f = haff_fit(t, T, 0.0, 3.0);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("T[2]"), std::string::npos) << f.reason;
  f = haff_fit(t, T, 0.0, 1.5);
  EXPECT_FALSE(f.ok);
  EXPECT_TRUE(std::isnan(f.tau));
  EXPECT_NE(f.reason.find("2 samples"), std::string::npos) << f.reason;
  f = haff_fit(t, T, 2.0, 1.0);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("window"), std::string::npos) << f.reason;
  expect_input_error([&] { haff_fit(t, T3, 0.0, 3.0); }, {"T has 3"});
}

// The free-exponent fit against curves of known p: Haff's p = 2, the viscoelastic (Hertz +
// Kuwabara-Kono) p = 5/3, and p = 1.5; the window reaches a few tau as in the paper runs.
TEST(HaffExponentFit, RecoversTheExponentOfExactCurves) {
  for (const double p : {2.0, 5.0 / 3.0, 1.5}) {
    std::vector<double> t, T;
    for (int i = 0; i <= 60; ++i) {
      t.push_back(0.5 * i);
      T.push_back(0.48 / std::pow(1.0 + t.back() / 11.25, p));
    }
    const HaffExponentFit f = haff_exponent_fit(t, T, 0.0, 30.0);
    ASSERT_TRUE(f.ok) << f.reason;
    EXPECT_NEAR(f.p, p, 1e-7) << "p = " << p;
    EXPECT_NEAR(f.tau / 11.25, 1.0, 1e-7) << "p = " << p;
    EXPECT_NEAR(f.T0 / 0.48, 1.0, 1e-9) << "p = " << p;
    EXPECT_EQ(f.points, 61u);
    // the p = 2 fit on the same curve is what the old rule accepted: small rms, wrong law
    if (p != 2.0) {
      const HaffFit h = haff_fit(t, T, 0.0, 30.0);
      EXPECT_LT(h.residual_rms, 0.03) << "p = " << p;
    }
  }
}

TEST(HaffExponentFit, StandardErrorOfPMatchesTheScatterOverRealisations) {
  Rng rng(5);
  std::vector<double> ps;
  double se = 0;
  const int runs = 200;
  for (int k = 0; k < runs; ++k) {
    std::vector<double> t, T;
    for (int i = 0; i <= 120; ++i) {
      t.push_back(0.5 * i);
      T.push_back(0.5 / std::pow(1.0 + t.back() / 10.0, 1.85) *
                  std::exp(0.01 * testing::gaussian(rng)));
    }
    const HaffExponentFit f = haff_exponent_fit(t, T, 0.0, 60.0);
    ASSERT_TRUE(f.ok) << f.reason;
    ps.push_back(f.p);
    se += f.p_stderr / runs;
  }
  double m = 0, v = 0;
  for (double x : ps) m += x / runs;
  for (double x : ps) v += (x - m) * (x - m) / (runs - 1);
  EXPECT_NEAR(m, 1.85, 3 * std::sqrt(v / runs));
  EXPECT_NEAR(std::sqrt(v) / se, 1.0, 0.15);
}

TEST(HaffExponentFit, AWindowFarBelowTauCannotSeparatePAndTau) {
  // t << tau: T ~ T0 (1 - p t / tau), only p / tau is determined
  std::vector<double> t, T;
  for (int i = 0; i <= 20; ++i) {
    t.push_back(0.01 * i);
    T.push_back(0.5 / std::pow(1.0 + t.back() / 1000.0, 2.0));
  }
  const HaffExponentFit f = haff_exponent_fit(t, T, 0.0, 0.2);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("not separately determined"), std::string::npos) << f.reason;
  const std::vector<double> t3 = {0, 1, 2}, T3 = {1, 0.5, 0.3};
  EXPECT_NE(haff_exponent_fit(t3, T3, 0.0, 3.0).reason.find("expected at least 4"),
            std::string::npos);
}

TEST(PorodFit, RecoversTheTailExponent) {
  const double Lbox = 912.87;
  std::vector<double> k, S;
  for (int n = 1; n <= 63; ++n) {
    k.push_back(2.0 * std::numbers::pi * n / Lbox);
    S.push_back(5.0 * std::pow(k.back(), -3.0));
  }
  const PorodFit p = porod_fit(k, S, 25.0);
  ASSERT_TRUE(p.ok);
  EXPECT_NEAR(p.p, 3.0, 1e-10);
  EXPECT_DOUBLE_EQ(p.k_min, 3.0 / 25.0);
  EXPECT_DOUBLE_EQ(p.k_max, 0.5 * k.back());
  std::size_t inside = 0;
  for (double v : k) inside += (v >= p.k_min && v <= p.k_max);
  EXPECT_EQ(p.points, inside);
  const PorodFit none = porod_fit(k, S, 2.0);  // window starts above its end
  EXPECT_FALSE(none.ok);
  EXPECT_TRUE(std::isnan(none.p));
}

}  // namespace
}  // namespace granmd::analysis
