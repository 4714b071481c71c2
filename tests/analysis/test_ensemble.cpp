#include <cmath>

#include <gtest/gtest.h>

#include "granmd/analysis/ensemble.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;

TEST(Ensemble, ScalarMeanAndStandardError) {
  const std::vector<double> v = {1.0, 2.0, 3.0, 4.0};
  const ScalarStats s = ensemble_scalar(v);
  EXPECT_EQ(s.runs, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std_dev, std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_NEAR(s.standard_error, std::sqrt(5.0 / 3.0) / 2.0, 1e-15);
  const std::vector<double> one = {7.0};
  const ScalarStats s1 = ensemble_scalar(one);
  EXPECT_DOUBLE_EQ(s1.mean, 7.0);
  EXPECT_TRUE(std::isnan(s1.standard_error));
  EnsembleScalar acc;
  for (double x : v) acc.accumulate(x);
  EXPECT_DOUBLE_EQ(acc.reduce().standard_error, s.standard_error);
}

TEST(Ensemble, CurvesPointByPoint) {
  const std::vector<std::vector<double>> runs = {{1, 10, 0}, {3, 10, 2}, {5, 10, 4}};
  const CurveStats c = ensemble_curves(runs);
  EXPECT_EQ(c.mean, (std::vector<double>{3, 10, 2}));
  EXPECT_DOUBLE_EQ(c.std_dev[0], 2.0);
  EXPECT_DOUBLE_EQ(c.standard_error[0], 2.0 / std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(c.standard_error[1], 0.0);
  EnsembleCurve acc;
  for (const auto& r : runs) acc.accumulate(r);
  EXPECT_EQ(acc.reduce().mean, c.mean);
  const std::vector<double> longer = {1, 2, 3, 4};
  expect_input_error([&] { acc.accumulate(longer); }, {"4 points", "first run had 3"});
}

TEST(Ensemble, RejectsEmptyAndMismatchedRuns) {
  expect_input_error([] { ensemble_scalar({}); }, {"empty run list"});
  expect_input_error([] { ensemble_curves({}); }, {"empty run list"});
  expect_input_error([] { ensemble_curves({{1, 2}, {1, 2, 3}}); }, {"run 1 has 3", "run 0 has 2"});
  expect_input_error([] { CorrelationEnsemble<2>().reduce(); }, {"empty run list"});
  expect_input_error([] { EnsembleCurve().reduce(); }, {"empty run list"});
}

TEST(Ensemble, JackknifeOfAMeanIsTheStandardError) {
  const std::vector<std::vector<double>> runs = {{1.0, 0.0}, {2.5, 1.0}, {0.5, 3.0}, {4.0, 2.0}};
  const JackknifeResult j = jackknife(runs, [](std::span<const double> m) { return m[0]; });
  EXPECT_NEAR(j.value, 2.0, 1e-15);
  EXPECT_NEAR(j.standard_error, ensemble_curves(runs).standard_error[0], 1e-14);
}

TEST(Ensemble, CorrelationAveragesFirstThenExtractsLengths) {
  const int M = 32;
  const Lattice<2> lat(M * kPaperCellSide, M);
  const FieldCorrelation<2> fc(lat);
  CorrelationEnsemble<2> ens;
  std::vector<CorrelationResult<2>> runs;
  for (int k = 0; k < 5; ++k) {
    // smooth random fields: sign of a sum of a few long waves
    Rng rng(50 + k);
    std::vector<double> f(M * M);
    double ph[4];
    for (double& p : ph) p = 2 * std::numbers::pi * rng.uniform();
    for (int iy = 0; iy < M; ++iy)
      for (int ix = 0; ix < M; ++ix) {
        const double w = 2 * std::numbers::pi / M;
        const double v = std::cos(w * ix + ph[0]) + std::cos(w * iy + ph[1]) +
                         std::cos(w * (ix + iy) + ph[2]) + std::cos(2 * w * ix + ph[3]);
        f[iy * M + ix] = v > 0.3 ? 1.0 : -1.0;
      }
    runs.push_back(fc.scalar(f));
    ens.accumulate(runs.back());
  }
  const CorrelationEnsembleResult r = ens.reduce();
  EXPECT_EQ(r.runs, 5u);
  double c0 = 0;
  for (const auto& run : runs) c0 += run.c0 / 5.0;
  EXPECT_NEAR(r.c0.mean, c0, 1e-14);
  for (std::size_t n = 0; n < r.c.size(); ++n) {
    double raw = 0;
    for (const auto& run : runs) raw += run.c_raw[n] / 5.0;
    EXPECT_NEAR(r.c[n], raw / c0, 1e-12);
  }
  ASSERT_TRUE(r.lengths.quarter.crossed);
  EXPECT_EQ(r.lengths.quarter.length, crossing_length(r.c, 0.25, lat.cell_side()).length);
  EXPECT_GT(r.quarter_stderr, 0.0);
  EXPECT_LT(r.quarter_stderr, r.lengths.quarter.length);
  EXPECT_EQ(r.s.size(), runs[0].s.size());
  // another lattice cannot join
  const int M2 = 16;
  const auto other =
      FieldCorrelation<2>(Lattice<2>(M2 * 7.0, M2)).scalar(testing::sign_field(M2 * M2, 1));
  expect_input_error([&] { ens.accumulate(other); }, {"M = 16", "same lattice"});
}

}  // namespace
}  // namespace granmd::analysis
