// The ensemble reduction (reduce_ensemble in run_reduction.hpp) on K synthetic run directories
// (synthetic_runs.hpp): means, run-to-run and jackknife standard errors of known per-run inputs,
// and the refusal of mixed configurations, repeated seeds, missing times and empty lists.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/ensemble.hpp"
#include "granmd/analysis/frame_schema.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "synthetic_runs.hpp"

namespace granmd::analysis {
namespace {

namespace fs = std::filesystem;
// SyntheticRun, write_run, haff, member and number (synthetic_runs.hpp); TempDir and
// expect_input_error (helpers.hpp)
using namespace testing;

// K = 3 runs with known per-run inputs: means, run-to-run and jackknife standard errors.
TEST(EnsembleReduction, MeansAndStandardErrorsOfKnownInputs) {
  TempDir tmp("ensemble");
  const double scales[3] = {0.9, 1.0, 1.3};
  const double ells[3] = {1.0, 1.2, 1.5};
  std::vector<fs::path> dirs;
  for (int k = 0; k < 3; ++k) {
    SyntheticRun s;
    s.seed = 11 + k;
    s.T_scale = scales[k];
    s.psi_ell0 = ells[k];
    s.u_ell0 = 1.5;
    dirs.push_back(tmp.path() / fmt::format("run{}", k));
    write_run(dirs.back(), s);
  }
  const fs::path out = tmp.path() / "ens";
  const RunReduction r = reduce_ensemble(dirs, out);
  EXPECT_EQ(r.runs, 3u);
  const ScalarStats sc = ensemble_scalar(std::vector<double>(scales, scales + 3));
  const AnalysisFileContent h5 = read_hdf5(out / "analysis.h5");
  EXPECT_EQ(*h5.attribute("kind"), "ensemble");
  EXPECT_EQ(*h5.attribute("seeds"), "11,12,13");
  const auto& t = h5.column("temperature", "t");
  const auto& T = h5.column("temperature", "T");
  const auto& Tse = h5.column("temperature", "T_stderr");
  for (std::size_t i = 0; i < t.size(); i += 17) {
    const double h = haff(SyntheticRun{}, t[i]);
    EXPECT_NEAR(T[i], sc.mean * h, 1e-14);
    EXPECT_NEAR(Tse[i], sc.standard_error * h, 1e-14);
  }
  // tau does not depend on the amplitude: every leave-one-out fit gives 20, jackknife error 0;
  // T0 is linear in the amplitude: its jackknife error is the standard error of the mean
  EXPECT_NEAR(r.haff.fit.tau, 20.0, 1e-6);
  EXPECT_LT(r.haff.tau_error, 1e-6);
  // alpha does not depend on the amplitude either: jackknife errors of its max and end vanish
  EXPECT_LT(r.crossover.alpha_max_error, 1e-9);
  EXPECT_LT(r.crossover.alpha_end_error, 1e-9);
  EXPECT_NEAR(r.haff.fit.T0, 0.5 * sc.mean, 1e-8);
  EXPECT_NEAR(r.haff.T0_error, 0.5 * sc.standard_error, 1e-7);
  // C averaged before L: the mean of lines of slopes 1/(2 ell_k) is the line of the mean slope,
  // L_0.25 = 1.5 a / mean(1/ell_k) t^(1/3); the same exponent for every leave-one-out mean
  const double a = 2.0;
  const double inv = (1 / ells[0] + 1 / ells[1] + 1 / ells[2]) / 3;
  for (std::size_t i = 0; i < r.times.size(); ++i)
    if (r.times[i] > 0) {
      EXPECT_NEAR(r.L_psi[i], 1.5 * a / inv * std::pow(r.times[i], 1.0 / 3.0), 1e-9);
    }
  const auto& Lse = h5.column("lengths", "L_psi_0.25_stderr");
  {
    std::vector<double> loo;
    for (int k = 0; k < 3; ++k) {
      double m = 0;
      for (int j = 0; j < 3; ++j)
        if (j != k) m += 1 / ells[j] / 2;
      loo.push_back(1.5 * a / m * std::pow(100.0, 1.0 / 3.0));
    }
    const double lm = (loo[0] + loo[1] + loo[2]) / 3;
    double ss = 0;
    for (double v : loo) ss += (v - lm) * (v - lm);
    EXPECT_NEAR(Lse.back(), std::sqrt(2.0 / 3.0 * ss), 1e-9);
  }
  ASSERT_TRUE(r.theta_psi.ok);
  EXPECT_NEAR(r.theta_psi.fit.exponent, 1.0 / 3.0, 1e-9);
  EXPECT_LT(r.theta_psi.theta_error, 1e-9);
  // the averaged C at the last time, and its run-to-run standard error
  const auto& C = h5.column("frames/000000200000/psi/correlation", "C");
  const auto& Cse = h5.column("frames/000000200000/psi/correlation", "C_stderr");
  const double ell_last[3] = {ells[0] * std::pow(100.0, 1.0 / 3),
                              ells[1] * std::pow(100.0, 1.0 / 3),
                              ells[2] * std::pow(100.0, 1.0 / 3)};
  for (std::size_t n = 0; n < 6; ++n) {
    std::vector<double> g;
    for (double e : ell_last) g.push_back(1 - n / (2 * e));
    const ScalarStats gs = ensemble_scalar(g);
    EXPECT_NEAR(C[n], gs.mean, 1e-14);
    if (n > 0) { EXPECT_NEAR(Cse[n], gs.standard_error, 1e-14); }
  }
  // vortex density: mean and standard error of the runs' frame values
  std::vector<double> vd;
  for (const auto& d : dirs) {
    const FrameFile<2> f = read_frame_file<2>(frame_file_path(d / "analysis", 200000));
    vd.push_back(f.frame.vortices.density_plus + f.frame.vortices.density_minus);
  }
  const ScalarStats vs = ensemble_scalar(vd);
  EXPECT_NEAR(number(r.summary, "end/vortex_density"), vs.mean, 1e-15);
  EXPECT_NEAR(number(r.summary, "end/vortex_density_stderr"), vs.standard_error, 1e-15);
  EXPECT_EQ(member(r.summary, "runs").size(), 3u);
  EXPECT_EQ(member(r.summary, "runs").at(2).at("seed").get<double>(), 13.0);
  EXPECT_TRUE(fs::exists(out / "runs.csv"));
  EXPECT_TRUE(fs::exists(out / "curves/velocity_000000100000.csv"));
  const auto& fse = h5.column("frames/000000100000/velocity", "f_c_stderr");
  EXPECT_TRUE(std::isfinite(fse[60]));
}

TEST(EnsembleReduction, RefusesMixedConfigurationsTimesAndEmptyLists) {
  TempDir tmp("mixed");
  SyntheticRun a, b, c;
  a.duration = b.duration = c.duration = 10.0;
  a.times_per_decade = b.times_per_decade = c.times_per_decade = 2;
  a.seed = 1;
  b.seed = 2;
  b.mu = 0.2;
  c.seed = 3;
  c.extra_config = {"output.progress=never", "run.threads=2"};  // ignored keys
  write_run(tmp.path() / "a", a);
  write_run(tmp.path() / "b", b);
  write_run(tmp.path() / "c", c);
  const fs::path out = tmp.path() / "out";
  expect_input_error(
      [&] {
        reduce_ensemble({tmp.path() / "a", tmp.path() / "b"}, out);
      },
      {"friction.mu", "0.1", "0.2", (tmp.path() / "a").string(), (tmp.path() / "b").string()});
  EXPECT_NO_THROW(reduce_ensemble({tmp.path() / "a", tmp.path() / "c"}, out));
  expect_input_error(
      [&] {
        reduce_ensemble({tmp.path() / "a", tmp.path() / "a"}, out);
      },
      {"initial.seed = 1", "not independent"});
  expect_input_error([&] { reduce_ensemble({}, out); }, {"empty run list"});
  expect_input_error(
      [&] {
        reduce_ensemble({tmp.path() / "a", tmp.path() / "c"}, tmp.path() / "c");
      },
      {"is one of the runs"});
  // the same configuration but a missing analysis time
  fs::remove(frame_file_path(tmp.path() / "c" / "analysis", 2000));
  expect_input_error(
      [&] {
        reduce_ensemble({tmp.path() / "a", tmp.path() / "c"}, out);
      },
      {"analysis times", (tmp.path() / "c" / "analysis").string()});
}

}  // namespace
}  // namespace granmd::analysis
