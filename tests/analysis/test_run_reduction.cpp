// The run reduction (run_reduction.hpp) on synthetic run directories (synthetic_runs.hpp): an
// exact Haff curve and manufactured lengths and Porod exponents recovered exactly, fit windows from
// the config and overrides, frame curves carried through, errors naming the file, the post-hoc
// path from a trajectory, and sixty frames at M = 128.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/frame_schema.hpp"
#include "granmd/analysis/observables.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/io/h5md.hpp"
#include "helpers.hpp"
#include "synthetic_runs.hpp"

namespace granmd::analysis {
namespace {

namespace fs = std::filesystem;
using testing::expect_input_error;
using testing::haff;
using testing::member;
using testing::number;
using testing::SyntheticRun;
using testing::TempDir;
using testing::write_run;

// An exact Haff curve and manufactured L(t) ~ t^theta, S ~ k^-p: every fitted number is exact.
TEST(RunReduction, RecoversTauThetaAndPorodOfManufacturedRun) {
  TempDir tmp("exact");
  SyntheticRun s;
  s.psi_ell0 = 1.2;
  s.u_ell0 = 1.5;
  write_run(tmp.path(), s);
  const RunReduction r = reduce_run_directory(tmp.path());
  EXPECT_EQ(r.runs, 1u);
  EXPECT_EQ(r.T0, 0.5);
  ASSERT_TRUE(r.haff.ok) << r.haff.reason;
  EXPECT_NEAR(r.haff.fit.tau, 20.0, 1e-6);
  EXPECT_NEAR(r.haff.fit.T0, 0.5, 1e-8);
  // auto window: [0, half the time of the maximum of alpha]; a pure Haff alpha rises to the end
  EXPECT_EQ(r.haff.window_start, 0.0);
  EXPECT_NEAR(r.haff.window_end, 0.5 * r.crossover.crossover.t_max, 1e-12);
  EXPECT_GT(r.haff.window_end, 40.0);
  // a pure Haff curve has no t0 (alpha -> 2 never falls back through 1.25)
  EXPECT_FALSE(r.crossover.found);
  EXPECT_NE(r.crossover.reason.find("does not fall back"), std::string::npos) << r.crossover.reason;
  // the late exponent is Haff's 2t/(t+tau) at the end of the alpha grid
  ASSERT_TRUE(std::isfinite(r.crossover.t_alpha_end));
  EXPECT_NEAR(r.crossover.alpha_end, 2 * r.crossover.t_alpha_end / (r.crossover.t_alpha_end + 20.0),
              2e-3);
  // growth window: t0 not found -> [t_last / 10, t_last]
  EXPECT_EQ(r.growth_start, 10.0);
  EXPECT_EQ(r.growth_end, 100.0);
  ASSERT_TRUE(r.theta_psi.ok) << r.theta_psi.reason;
  EXPECT_NEAR(r.theta_psi.fit.exponent, 1.0 / 3.0, 1e-9);
  EXPECT_EQ(r.theta_psi.fit.points, 11u);  // 10^(k/10) for k = 10..20
  EXPECT_NEAR(r.theta_u.fit.exponent, 0.25, 1e-9);
  EXPECT_LT(r.theta_u.theta_error, 1e-9);  // one run: the fit error, zero for an exact law
  // L_0.25 = 1.5 ell a at every time
  const double a = 128.0 / 64;
  for (std::size_t i = 0; i < r.times.size(); ++i)
    if (r.times[i] > 0) {
      EXPECT_NEAR(r.L_psi[i], 1.5 * 1.2 * std::pow(r.times[i], 1.0 / 3.0) * a, 1e-9) << r.times[i];
    }
  ASSERT_TRUE(r.porod_psi.ok) << r.porod_psi.reason;
  EXPECT_NEAR(r.porod_psi.fit.p, 3.0, 1e-9);
  EXPECT_NEAR(r.porod_u.fit.p, 4.0, 1e-9);
  EXPECT_EQ(r.porod_psi.time, 100.0);
  EXPECT_NEAR(r.porod_psi.late_mean, 3.0, 1e-9);

  // the files
  for (const std::string& f : reduction_outputs())
    if (f != "analysis_posthoc") { EXPECT_TRUE(fs::exists(tmp.path() / f)) << f; }
  for (const char* f :
       {"curves/psi_correlation_000000200000.csv", "curves/u_structure_factor_000000000000.csv",
        "curves/velocity_000000100000.csv", "curves/velocity_000000000000.csv",
        "curves/velocity_000000200000.csv"})
    EXPECT_TRUE(fs::exists(tmp.path() / f)) << f;
  EXPECT_FALSE(
      fs::exists(tmp.path() / "curves/velocity_000000002000.csv"));  // not a distribution time
  const AnalysisFileContent h5 = read_hdf5(tmp.path() / "analysis.h5");
  EXPECT_EQ(*h5.attribute("kind"), "run");
  const auto& T = h5.column("temperature", "T");
  const auto& t = h5.column("temperature", "t");
  const auto& ratio = h5.column("temperature", "T_over_T0");
  ASSERT_EQ(t.size(), 201u);  // rows with t >= 0 only
  EXPECT_EQ(t[0], 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(T[i], haff(s, t[i]), 1e-15);
    EXPECT_NEAR(ratio[i], 1.0 / ((1 + t[i] / 20) * (1 + t[i] / 20)), 1e-14);
  }
  // alpha = 2t/(t+tau) for Haff, interpolated on the thermo times inside its grid
  const auto& alpha = h5.column("temperature", "alpha");
  EXPECT_NEAR(alpha[100], 2 * 50.0 / 70.0, 2e-3);
  EXPECT_TRUE(std::isnan(alpha[0]));
  EXPECT_NEAR(h5.scalar("fits/haff", "tau"), r.haff.fit.tau, 0);
  EXPECT_NEAR(h5.scalar("fits/growth/psi_0.25", "theta"), 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(h5.scalar("fits/porod/u", "p"), 4.0, 1e-9);
  const auto& lg = h5.column("lengths", "log_grid");
  const auto& gf = h5.column("lengths", "growth_fit");
  const auto& lt = h5.column("lengths", "t");
  for (std::size_t i = 0; i < lt.size(); ++i) {
    if (lt[i] == 50.0) {
      EXPECT_EQ(lg[i], 0.0);  // a distribution time, not log-spaced
    }
    if (lt[i] == 10.0) { EXPECT_EQ(gf[i], 1.0); }
    if (lt[i] < 10.0) { EXPECT_EQ(gf[i], 0.0); }
  }
  const Table& curve = h5.table("frames/000000200000/psi/structure_factor");
  EXPECT_NE(curve.find_column("kL"), nullptr);
  EXPECT_NEAR(h5.scalar("frames/000000200000/psi/correlation", "L_0.25"), r.L_psi.back(), 0);
  // summary.json content = r.summary
  EXPECT_NEAR(number(r.summary, "haff/tau"), r.haff.fit.tau, 0);
  EXPECT_EQ(member(r.summary, "crossover/found").get<bool>(), false);
  EXPECT_NEAR(number(r.summary, "growth/u_0.25/theta"), 0.25, 1e-9);
  EXPECT_EQ(member(r.summary, "runs").size(), 1u);
  std::ifstream json(tmp.path() / "summary.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_EQ(text.str(), r.summary.dump(2) + "\n");  // NaN is written null
  // the CSV is the table
  std::ifstream csv(tmp.path() / "lengths.csv");
  std::string line, header;
  while (std::getline(csv, line))
    if (!line.empty() && line[0] != '#') {
      header = line;
      break;
    }
  EXPECT_EQ(header.rfind("step,t,log_grid,growth_fit,L_psi_0.25,L_psi_0.25_stderr,", 0), 0u)
      << header;
}

TEST(RunReduction, WindowsFromConfigAndOverrides) {
  TempDir tmp("windows");
  SyntheticRun s;
  s.psi_ell0 = 1.2;
  s.u_ell0 = 1.5;
  s.extra_config = {"analysis.haff_start=2.0", "analysis.haff_end=30.0"};
  write_run(tmp.path(), s);
  RunReduction r = reduce_run_directory(tmp.path());
  EXPECT_EQ(r.haff.window_start, 2.0);
  EXPECT_EQ(r.haff.window_end, 30.0);
  EXPECT_EQ(r.haff.fit.points, 57u);  // t = 2, 2.5, ..., 30
  EXPECT_NEAR(r.haff.fit.tau, 20.0, 1e-6);
  r = reduce_run_directory(tmp.path(), {{"analysis.growth_start=20", "analysis.growth_end=80"}});
  EXPECT_EQ(r.growth_start, 20.0);
  EXPECT_EQ(r.growth_end, 80.0);
  EXPECT_EQ(r.theta_psi.fit.points, 6u);  // 10^(k/10) in [20, 80]: k = 14..19
  EXPECT_NEAR(r.theta_psi.fit.exponent, 1.0 / 3.0, 1e-9);
  expect_input_error([&] { reduce_run_directory(tmp.path(), {{"analysis.cell_side=3"}}); },
                     {"analysis.cell_side=3", "analysis.growth_start"});
  expect_input_error([&] { reduce_run_directory(tmp.path(), {{"analysis.porod_kl_min=-1"}}); },
                     {"analysis.porod_kl_min"});
}

// Frames straight from FrameAnalysis: the single-run reduction reproduces the frame's numbers.
TEST(RunReduction, SingleRunCurvesAreTheFrameCurves) {
  TempDir tmp("single");
  SyntheticRun s;
  s.duration = 20.0;
  s.times_per_decade = 4;
  write_run(tmp.path(), s);
  (void)reduce_run_directory(tmp.path());
  const AnalysisFileContent h5 = read_hdf5(tmp.path() / "analysis.h5");
  const auto files = list_frame_files(tmp.path() / "analysis");
  const auto& Lpsi = h5.column("lengths", "L_psi_0.25");
  const auto& Lu = h5.column("lengths", "L_u_zero");
  const auto& vd = h5.column("lengths", "vortex_density");
  const auto& kurt = h5.column("velocity_stats", "kurtosis");
  const auto& largest = h5.column("clusters", "largest");
  ASSERT_EQ(Lpsi.size(), files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    const FrameFile<2> f = read_frame_file<2>(files[i]);
    EXPECT_NEAR(Lpsi[i], f.frame.psi.lengths.quarter.length, 1e-12);
    if (std::isfinite(f.frame.u.lengths.zero.length)) {
      EXPECT_NEAR(Lu[i], f.frame.u.lengths.zero.length, 1e-12);
    }
    EXPECT_EQ(vd[i], f.frame.vortices.density_plus + f.frame.vortices.density_minus);
    EXPECT_EQ(kurt[i], f.frame.velocity.kurtosis);
    EXPECT_EQ(largest[i], static_cast<double>(f.frame.clusters.largest));
    const std::string step = fmt::format("{:012d}", f.step);
    const auto& C = h5.column("frames/" + step + "/u/correlation", "C");
    for (std::size_t n = 0; n < C.size(); ++n) EXPECT_NEAR(C[n], f.frame.u.c[n], 1e-13);
    EXPECT_EQ(h5.column("frames/" + step + "/psi/structure_factor", "S"), f.frame.psi.s);
    if (i + 1 == files.size()) {
      // One definition per number: a velocity statistic or a cluster number reads the same in
      // the frame file and in the reduction's per-time table (the kurtosis once had two).
      const AnalysisFileContent frame = read_hdf5(files[i]);
      std::size_t compared = 0;
      for (const auto& [stored, reduced] :
           {std::pair{"velocity/stats", "velocity_stats"}, std::pair{"clusters", "clusters"}})
        for (const Scalar& sc : frame.table(stored).scalars)
          if (const Column* c = h5.table(reduced).find_column(sc.name)) {
            EXPECT_EQ(c->definition, sc.definition) << stored << "/" << sc.name;
            ++compared;
          }
      EXPECT_EQ(compared, 9u);  // T, kurtosis, kurtosis_x, _y, tail_weight; 4 cluster numbers
    }
    EXPECT_TRUE(std::isnan(h5.column("frames/" + step + "/psi/structure_factor", "S_stderr")[0]));
  }
}

TEST(RunReduction, ErrorsNameTheFile) {
  TempDir tmp("errors");
  SyntheticRun s;
  s.duration = 10.0;
  s.times_per_decade = 2;
  const fs::path run = tmp.path() / "run";
  write_run(run, s);
  expect_input_error([&] { reduce_run_directory(tmp.path() / "nope"); },
                     {(tmp.path() / "nope").string(), "no such file or directory"});
  // no thermo.csv (the run died: only the .partial is there)
  fs::rename(run / "thermo.csv", run / "thermo.csv.partial");
  expect_input_error([&] { reduce_run_directory(run); }, {"thermo.csv", "did not finish"});
  fs::remove(run / "thermo.csv.partial");
  expect_input_error([&] { reduce_run_directory(run); },
                     {(run / "thermo.csv").string(), "not found"});
  write_run(run, s);
  // a truncated frame file
  const fs::path frame = frame_file_path(run / "analysis", 2000);
  fs::resize_file(frame, fs::file_size(frame) / 3);
  expect_input_error([&] { reduce_run_directory(run); }, {frame.string()});
  // no frames and no trajectory
  fs::remove_all(run / "analysis");
  expect_input_error([&] { reduce_run_directory(run); }, {"no frame_*.h5", "trajectory.h5"});
  // no config.toml
  fs::remove(run / "config.toml");
  expect_input_error([&] { reduce_run_directory(run); }, {(run / "config.toml").string()});
  // the post-hoc path without a trajectory
  write_run(run, s);
  expect_input_error([&] { reduce_run_from_trajectory(run, run / "analysis_posthoc"); },
                     {(run / "trajectory.h5").string(), "not found"});
}

// A run with a trajectory and no frame files: the frames are analysed post hoc, with the same
// numbers as FrameAnalysis on the same arrays (the in-situ path); a lattice that does not fit is
// an error naming the key.
TEST(RunReduction, PostHocFromTrajectory) {
  TempDir tmp("posthoc");
  SyntheticRun s;
  s.duration = 10.0;
  s.times_per_decade = 2;
  const fs::path run = tmp.path() / "run";
  const Config c = write_run(run, s);
  fs::remove_all(run / "analysis");
  const std::int64_t steps[] = {0, 2000, 20000};
  std::vector<ParticleState> states;
  {
    H5mdTrajectoryWriter w;
    w.open(run / "trajectory.h5", s.particles, s.box,
           {to_toml(c), "test", "none", "", s.seed, 1.0});
    for (std::int64_t step : steps) {
      const auto g = testing::random_gas(s.particles, s.box, 77 + step, 0.3);
      ParticleState st;
      st.box = Box(s.box);
      st.step = step;
      st.time = static_cast<double>(step) * c.integrator.dt;
      st.resize(s.particles);
      st.x = g.x;
      st.y = g.y;
      st.vx = g.vx;
      st.vy = g.vy;
      for (std::size_t i = 0; i < s.particles; ++i) st.id[i] = static_cast<std::int64_t>(i);
      w.append(st);
      states.push_back(st);
    }
    w.close();
  }
  const RunReduction r = reduce_run_directory(run);
  EXPECT_EQ(r.times, (std::vector<double>{0.0, 1.0, 10.0}));
  const FrameAnalysis fa(frame_analysis_params(c));
  for (const ParticleState& st : states) {
    const FrameResult<2> direct =
        fa.compute<2>({st.x, st.y}, {st.vx, st.vy}, s.box, c.analysis.lattice, st.time);
    const FrameFile<2> f = read_frame_file<2>(frame_file_path(run / "analysis", st.step));
    EXPECT_EQ(f.frame.psi.c_raw, direct.psi.c_raw);
    EXPECT_EQ(f.frame.u.s, direct.u.s);
    EXPECT_EQ(f.frame.velocity.kurtosis, direct.velocity.kurtosis);
    EXPECT_EQ(f.frame.clusters.size_count, direct.clusters.size_count);
    EXPECT_EQ(f.frame.vortices.plus, direct.vortices.plus);
  }
  // --from-trajectory writes into its own folder
  const RunReduction p = reduce_run_from_trajectory(run, run / "analysis_posthoc");
  EXPECT_EQ(list_frame_files(run / "analysis_posthoc" / "analysis").size(), 3u);
  EXPECT_TRUE(fs::exists(run / "analysis_posthoc" / "summary.json"));
  EXPECT_EQ(p.L_psi, r.L_psi);
  // cells narrower than a disk: refused, naming the keys and the file
  Config bad = c;
  bad.analysis.enabled = false;
  bad.analysis.lattice = 0;
  bad.analysis.cell_side = 0.5;
  std::ofstream(run / "config.toml") << to_toml(bad);
  expect_input_error([&] { reduce_run_from_trajectory(run, run / "analysis_posthoc"); },
                     {"trajectory.h5", "analysis.cell_side = 0.5", "does not fit"});
}

// 60 analysis times on a 128 x 128 lattice: every time is reduced, with a length at each.
// (Its cost is a benchmark matter: docs/benchmarks.md, not asserted here.)
TEST(RunReduction, SixtyFramesAtM128AreAllReduced) {
  TempDir tmp("m128");
  SyntheticRun s;
  s.M = 128;
  s.box = 256.0;
  s.particles = 1000;
  s.duration = 500.0;
  s.times_per_decade = 21;  // 1 .. 500: 57 times, + 0, 50 and the end
  write_run(tmp.path(), s);
  const std::size_t frames = list_frame_files(tmp.path() / "analysis").size();
  EXPECT_GE(frames, 59u);
  const RunReduction r = reduce_run_directory(tmp.path());
  EXPECT_EQ(r.times.size(), frames);
  EXPECT_TRUE(r.theta_psi.ok) << r.theta_psi.reason;
}

}  // namespace
}  // namespace granmd::analysis
