// The analysis of a 3D run through the real binary: the in-situ frame analysis of spheres, the run
// reduction, `granmd analyze` (post hoc from the trajectory, an ensemble, a bare trajectory file).
// Each number checked here is recomputed in the test from the run's own 3D trajectory by an
// independent route: T and the kurtosis as plain sums over the velocities, the hardened density
// field from box counts, its C(r) by the O(M^6) direct sum (reference_correlation), the length
// L_0.25 by interpolating that curve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_support.hpp"
#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/correlation.hpp"
#include "granmd/analysis/frame_files.hpp"
#include "granmd/analysis/reference_correlation.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/io/h5md_reader.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using testing::csv_column;
using testing::quoted;
using testing::read_file;
using testing::run_command;

// 3000 spheres at n = 0.1 R1^-3 (L = 31.07), mu = 0.2, 4 tau of friction; analysis on a 12^3
// lattice (a = 2.59 R1) at t = 0, log-spaced times from 0.1 and t = 1, 4; trajectory frames at
// 0, 1 and 4 (analysis times too, so the post-hoc frames can be compared with the in-situ ones).
const char* kConfig = R"(
[system]
dimension = 3
n_particles = 3000
number_density = 0.1
[friction]
mu = 0.2
[initial]
seed = 4
relax_time = 0.1
[run]
duration = 4.0
[output]
thermo_every = 0.05
trajectory_times = [0.0, 1.0, 4.0]
checkpoint_every = 0
progress = "never"
[analysis]
enabled = true
cell_side = 2.6
first_time = 0.1
times_per_decade = 5
distribution_times = [1.0]
)";

class ThreeDimensionalAnalysis : public testing::ScratchDirTest {
 protected:
  ThreeDimensionalAnalysis() : ScratchDirTest("analysis3d", "spheres.toml", kConfig) {}
  testing::CommandResult run(const fs::path& out, const std::string& extra = "") {
    return testing::granmd_run(config(), out, extra);
  }
};

std::string csv_header(const fs::path& csv) {
  std::istringstream in(read_file(csv));
  std::string line;
  std::getline(in, line);
  return line;
}

analysis::Json summary_of(const fs::path& dir) {
  return analysis::Json::parse(read_file(dir / "summary.json"));
}

// T = <v^2>/3 and the pooled kurtosis <c^4>/<c^2>^2 over the 3N components, as plain sums.
struct Moments {
  double T = 0, kurtosis = 0;
};
Moments moments(const ParticleState& s) {
  double m2 = 0, m4 = 0;
  for (const auto* v : {&s.vx, &s.vy, &s.vz})
    for (double c : *v) {
      m2 += c * c;
      m4 += c * c * c * c;
    }
  const double n = 3.0 * static_cast<double>(s.size());
  m2 /= n;
  m4 /= n;
  return {m2, m4 / (m2 * m2)};
}

// The hardened density psi = +1 where a box holds more than N/M^3 spheres, else -1, from box
// counts (box index floor(x / a) in each direction).
std::vector<double> hardened_density(const ParticleState& s, int M) {
  const double a = s.box.length / M;
  std::vector<int> count(static_cast<std::size_t>(M) * M * M, 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    auto box = [&](double x) { return std::min(M - 1, static_cast<int>(std::floor(x / a))); };
    ++count[(static_cast<std::size_t>(box(s.z[i])) * M + box(s.y[i])) * M + box(s.x[i])];
  }
  const double mean = static_cast<double>(s.size()) / std::pow(M, 3);
  std::vector<double> psi;
  for (int c : count) psi.push_back(c > mean ? 1.0 : -1.0);
  return psi;
}

// The first r (lattice units) where g falls to `level`, linear between shells.
double first_crossing(const std::vector<double>& g, double level) {
  for (std::size_t n = 1; n < g.size(); ++n)
    if (g[n] <= level) return static_cast<double>(n - 1) + (g[n - 1] - level) / (g[n - 1] - g[n]);
  return std::nan("");
}

TEST_F(ThreeDimensionalAnalysis, TheRunReducesItsFramesAndAgreesWithDirectSums) {
  const fs::path out = dir_ / "run";
  const auto r = run(out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto frames = analysis::list_frame_files(out / "analysis");
  ASSERT_GE(frames.size(), 7u);
  for (const fs::path& f : frames) EXPECT_EQ(analysis::frame_file_dimension(f), 3) << f;

  const analysis::Json s = summary_of(out);
  EXPECT_EQ(s["system"]["dimension"], 3);
  EXPECT_NEAR(s["system"]["number_density"].get<double>(), 0.1, 1e-12);  // N / L^3
  EXPECT_EQ(s["system"]["lattice_M"], 12);
  EXPECT_EQ(s["end"]["vortices"]["measured"], false);
  EXPECT_FALSE(s["end"].contains("vortex_density"));
  EXPECT_NE(s["porod"]["law"].get<std::string>().find("4 for psi, 6 for u"), std::string::npos);
  EXPECT_TRUE(s["haff"]["ok"].get<bool>()) << s["haff"].dump();
  EXPECT_NE(csv_header(out / "velocity_stats.csv").find("kurtosis_z"), std::string::npos);
  EXPECT_EQ(csv_header(out / "lengths.csv").find("vortex"), std::string::npos);

  // The frames of trajectory.h5 are the run's own state at t = 0, 1, 4.
  const auto states = read_h5md_written_frames(out / "trajectory.h5", 1 << 30);
  ASSERT_EQ(states.size(), 3u);
  const std::vector<double> t = csv_column(out / "velocity_stats.csv", "t");
  const std::vector<double> T = csv_column(out / "velocity_stats.csv", "T");
  const std::vector<double> kurt = csv_column(out / "velocity_stats.csv", "kurtosis");
  const std::vector<double> steps = csv_column(out / "lengths.csv", "step");
  const std::vector<double> L_psi = csv_column(out / "lengths.csv", "L_psi_0.25");
  for (const ParticleState& state : states) {
    SCOPED_TRACE(fmt::format("t = {}", state.time));
    ASSERT_EQ(state.dimension, 3);
    const auto at = static_cast<std::size_t>(
        std::find_if(t.begin(), t.end(),
                     [&](double x) { return std::abs(x - state.time) < 1e-9; }) -
        t.begin());
    ASSERT_LT(at, t.size());
    const Moments m = moments(state);
    EXPECT_NEAR(T[at], m.T, 1e-12 * m.T);
    EXPECT_NEAR(kurt[at], m.kurtosis, 1e-10);

    // C(r) of psi by the direct sum over all pairs of boxes, and L_0.25 read off it.
    const analysis::Lattice<3> lattice(state.box.length, 12);
    const analysis::CorrelationResult<3> ref =
        analysis::reference_correlation(lattice, hardened_density(state, 12));
    const fs::path curve =
        out / "curves" /
        fmt::format("psi_correlation_{:012d}.csv", static_cast<long long>(steps[at]));
    const std::vector<double> C = csv_column(curve, "C");
    ASSERT_EQ(C.size(), ref.c.size());
    for (std::size_t n = 0; n < C.size(); ++n) EXPECT_NEAR(C[n], ref.c[n], 1e-12) << "shell " << n;
    EXPECT_NEAR(L_psi[at], first_crossing(ref.c, 0.25) * lattice.cell_side(), 1e-10);
  }
  // The gas cools: T falls, and the cooling is in the log (sanity of the time axis).
  EXPECT_LT(T.back(), 0.9 * T.front());
}

// `granmd analyze --from-trajectory` analyses the stored 3D frames: the frame files equal the
// in-situ ones table by table, value by value.
TEST_F(ThreeDimensionalAnalysis, PostHocFramesOfSpheresEqualTheInSituFrames) {
  const fs::path out = dir_ / "run";
  ASSERT_EQ(run(out).exit_code, 0);
  const auto r = testing::granmd("analyze --from-trajectory " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto posthoc = analysis::list_frame_files(out / "analysis_posthoc" / "analysis");
  ASSERT_EQ(posthoc.size(), 3u);
  for (const fs::path& f : posthoc) {
    SCOPED_TRACE(f.filename().string());
    const analysis::FrameFile<3> a = analysis::read_frame_file<3>(f);
    const analysis::FrameFile<3> b = analysis::read_frame_file<3>(out / "analysis" / f.filename());
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.frame.psi.c_raw, b.frame.psi.c_raw);
    EXPECT_EQ(a.frame.u.s, b.frame.u.s);
    EXPECT_EQ(a.frame.velocity.f, b.frame.velocity.f);
    EXPECT_EQ(a.frame.velocity.kurtosis_z, b.frame.velocity.kurtosis_z);
    EXPECT_EQ(a.frame.clusters.clusters, b.frame.clusters.clusters);
    EXPECT_EQ(a.frame.clusters.size_count, b.frame.clusters.size_count);
  }
  const analysis::Json s = summary_of(out / "analysis_posthoc");
  EXPECT_EQ(s["system"]["dimension"], 3);
}

// Two seeds as an ensemble: T(t) is the mean of the runs' T(t), the errors are run-to-run; a 2D
// run cannot join a 3D ensemble (the message names system.dimension).
TEST_F(ThreeDimensionalAnalysis, AnEnsembleOfSphereRunsAveragesThem) {
  const fs::path a = dir_ / "a", b = dir_ / "b", ens = dir_ / "ensemble";
  ASSERT_EQ(run(a).exit_code, 0);
  ASSERT_EQ(run(b, "--set initial.seed=5").exit_code, 0);
  auto r =
      testing::granmd(fmt::format("analyze {} {} --out {}", quoted(a), quoted(b), quoted(ens)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<double> Ta = csv_column(a / "velocity_stats.csv", "T"),
                            Tb = csv_column(b / "velocity_stats.csv", "T"),
                            T = csv_column(ens / "velocity_stats.csv", "T"),
                            se = csv_column(ens / "velocity_stats.csv", "T_stderr");
  ASSERT_EQ(T.size(), Ta.size());
  for (std::size_t i = 0; i < T.size(); ++i) {
    EXPECT_NEAR(T[i], 0.5 * (Ta[i] + Tb[i]), 1e-12 * T[i]);
    EXPECT_NEAR(se[i], 0.5 * std::abs(Ta[i] - Tb[i]), 1e-9 * T[i] + 1e-15);  // s/sqrt(2), K = 2
  }
  EXPECT_EQ(summary_of(ens)["run_count"], 2);

  const fs::path flat = dir_ / "flat";
  ASSERT_EQ(run(flat, "--set system.dimension=2 --set initial.seed=6").exit_code, 0);
  r = testing::granmd(
      fmt::format("analyze {} {} --out {}", quoted(a), quoted(flat), quoted(dir_ / "mixed")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("system.dimension"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "mixed" / "summary.json"));
}

// A 3D trajectory file given alone (no run directory): its frames analysed and reduced, T(0)
// = <v^2>/3 of its first frame, no thermo series.
TEST_F(ThreeDimensionalAnalysis, ABareThreeDimensionalTrajectoryIsAnalysed) {
  const fs::path out = dir_ / "run", bare = dir_ / "bare";
  ASSERT_EQ(run(out, "--set analysis.enabled=false").exit_code, 0);
  const auto r = testing::granmd(fmt::format("analyze {} --out {} --set analysis.cell_side=2.6",
                                             quoted(out / "trajectory.h5"), quoted(bare)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const analysis::Json s = summary_of(bare);
  EXPECT_EQ(s["kind"], "trajectory");
  EXPECT_EQ(s["system"]["dimension"], 3);
  EXPECT_EQ(s["analysis_times"], 3);
  const auto states = read_h5md_written_frames(out / "trajectory.h5", 1 << 30);
  EXPECT_NEAR(s["temperature"]["T0"].get<double>(), moments(states.front()).T, 1e-12);
  EXPECT_NE(s["source"]["mass"].get<std::string>().find("<v^2>/3"), std::string::npos);
}

}  // namespace
}  // namespace granmd
