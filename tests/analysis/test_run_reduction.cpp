// The run and ensemble reduction (run_reduction.hpp) on synthetic run directories written here:
// config.toml, a thermo.csv with an exact Haff curve, and frame files made by FrameAnalysis on
// random gases, some with manufactured C(r) and S(k) of known lengths and Porod exponents.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/ensemble.hpp"
#include "granmd/analysis/frame_schema.hpp"
#include "granmd/analysis/observables.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/analysis/thermo_log.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/io/h5md.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {

namespace fs = std::filesystem;
using testing::expect_input_error;

// A fresh directory under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() /
              fmt::format("granmd_reduce_{}_{}", name, static_cast<long>(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct SyntheticRun {
  std::uint64_t seed = 1;
  double mu = 0.1;
  double duration = 100.0;
  double T0 = 0.5, tau = 20.0;
  double T_scale = 1.0;  // T(t) = T_scale * T0 / (1 + t/tau)^2
  int M = 64;            // lattice (analysis.lattice)
  double box = 128.0;    // L, a = L / M
  std::size_t particles = 1500;
  int times_per_decade = 10;
  // manufactured correlations: C/C(0) = 1 - n / (2 ell), ell = ell0 t^theta lattice units
  // (L_0.25 = 1.5 ell a exactly, also for averages of such lines), S = A k^-p; 0 keeps
  // FrameAnalysis's own C and S
  double psi_ell0 = 0.0, psi_theta = 1.0 / 3.0, u_ell0 = 0.0, u_theta = 0.25;
  double C0 = 0.9;
  std::vector<std::string> extra_config;  // "section.key=value" overrides
};

Config synthetic_config(const SyntheticRun& s) {
  std::vector<std::string> o = {
      fmt::format("system.n_particles={}", s.particles),
      fmt::format("system.box_length={}", s.box),
      fmt::format("friction.mu={}", s.mu),
      fmt::format("initial.seed={}", s.seed),
      "initial.relax_time=1.0",
      fmt::format("run.duration={}", s.duration),
      fmt::format("analysis.lattice={}", s.M),
      fmt::format("analysis.times_per_decade={}", s.times_per_decade),
      "analysis.first_time=1.0",
      "analysis.distribution_times=[50.0]",
  };
  for (const auto& e : s.extra_config) o.push_back(e);
  return parse_config("", "synthetic", o);
}

// The analysis times of a configuration (same rule as the in-situ observer), as steps.
std::vector<std::int64_t> steps_of(const Config& c) {
  std::vector<double> times = {0.0};
  for (int k = 0;; ++k) {
    const double t = c.analysis.first_time *
                     std::pow(10.0, static_cast<double>(k) / c.analysis.times_per_decade);
    if (t > c.run.duration * (1 + 1e-12)) break;
    times.push_back(t);
  }
  for (double t : c.analysis.distribution_times)
    if (t <= c.run.duration) times.push_back(t);
  times.push_back(c.run.duration);
  std::vector<std::int64_t> steps;
  for (double t : times) steps.push_back(std::llround(t / c.integrator.dt));
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  return steps;
}

double haff(const SyntheticRun& s, double t) {
  return s.T_scale * s.T0 / ((1 + t / s.tau) * (1 + t / s.tau));
}

void write_thermo(const fs::path& dir, const SyntheticRun& s, const Config& c) {
  std::ofstream out(dir / "thermo.csv");
  out << "step,time,temperature,kinetic_energy,potential_energy,total_energy,dissipated_energy,"
         "dissipated_power,pressure,momentum_x,momentum_y,contacts,kurtosis_vx\n";
  const double dt = c.integrator.dt;
  for (int i = -2; i <= static_cast<int>(std::lround(s.duration / 0.5)); ++i) {
    const std::int64_t step = std::llround(i * 0.5 / dt);
    const double t = static_cast<double>(step) * dt;
    const double T = i < 0 ? s.T_scale * s.T0 : haff(s, t);
    out << fmt::format("{},{},{},{},0,{},0,0,0,0,0,0,{}\n", step, t, T, T, T, 3.0 - 0.001 * i);
  }
}

void manufacture(CorrelationResult<2>& c, double ell, double C0, double p) {
  for (std::size_t n = 0; n < c.c_raw.size(); ++n) {
    const double g = 1.0 - static_cast<double>(n) / (2 * ell);  // linear: interpolation exact
    c.c[n] = g;
    c.c_raw[n] = C0 * g;
  }
  c.c0 = C0;
  c.lengths = correlation_lengths(c.c, c.lattice.cell_side());
  for (std::size_t i = 0; i < c.k.size(); ++i) c.s[i] = 50.0 * std::pow(c.k[i], -p);
}

// Writes a run directory: config.toml, thermo.csv, analysis/frame_<step>.h5.
Config write_run(const fs::path& dir, const SyntheticRun& s) {
  fs::create_directories(dir / "analysis");
  const Config c = synthetic_config(s);
  { std::ofstream(dir / "config.toml") << to_toml(c); }
  write_thermo(dir, s, c);
  const FrameAnalysis fa(frame_analysis_params(c));
  const std::vector<std::int64_t> steps = steps_of(c);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const double t = static_cast<double>(steps[i]) * c.integrator.dt;
    const auto g = testing::random_gas(s.particles, s.box, s.seed * 1000 + i, haff(s, t));
    FrameResult<2> r = fa.compute<2>({g.x, g.y}, {g.vx, g.vy}, s.box, c.analysis.lattice, t);
    if (s.psi_ell0 > 0 && t > 0)
      manufacture(r.psi, s.psi_ell0 * std::pow(t, s.psi_theta), s.C0, 3.0);
    if (s.u_ell0 > 0 && t > 0) manufacture(r.u, s.u_ell0 * std::pow(t, s.u_theta), s.C0, 4.0);
    write_frame_file(frame_file_path(dir / "analysis", steps[i]), r, steps[i]);
  }
  return c;
}

const Json& member(const Json& j, const std::string& path) {
  const Json* p = &j;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('/', start);
    const std::string key =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!p->is_object() || !p->contains(key)) throw std::runtime_error("summary has no " + path);
    p = &p->at(key);
    if (dot == std::string::npos) return *p;
    start = dot + 1;
  }
}
double number(const Json& j, const std::string& path) {
  const Json& v = member(j, path);
  return v.is_null() ? std::nan("") : v.get<double>();
}

// ---------------------------------------------------------------------------------------------

TEST(ReadHdf5, ReadsBackWhatWriteHdf5Wrote) {
  TempDir tmp("readback");
  Table a("psi/correlation", "a definition");
  a.column("r", "R1", "radius", {0.0, 1.5, 3.0})
      .column("C", "1", "corr", {1.0, std::nan(""), -0.25})
      .scalar("L_0.25", "R1", "length", 2.75)
      .attribute("note", "text");
  Table b("frame");
  b.scalar("time", "tau", "t", 50.0);
  const fs::path file = tmp.path() / "x.h5";
  write_hdf5(file, std::vector<Table>{a, b}, {{"step", "100000"}});
  const AnalysisFileContent f = read_hdf5(file);
  ASSERT_NE(f.attribute("step"), nullptr);
  EXPECT_EQ(*f.attribute("step"), "100000");
  EXPECT_EQ(*f.attribute("granmd_analysis_format"), "1");
  ASSERT_EQ(f.tables.size(), 2u);
  const Table& t = f.table("psi/correlation");
  EXPECT_EQ(t.definition, "a definition");
  ASSERT_EQ(t.attributes.size(), 1u);
  EXPECT_EQ(t.attributes[0].second, "text");
  const Column* c = t.find_column("C");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->units, "1");
  EXPECT_EQ(c->definition, "corr");
  ASSERT_EQ(c->values.size(), 3u);
  EXPECT_EQ(c->values[0], 1.0);
  EXPECT_TRUE(std::isnan(c->values[1]));
  EXPECT_EQ(f.scalar("psi/correlation", "L_0.25"), 2.75);
  EXPECT_EQ(f.scalar("frame", "time"), 50.0);
  expect_input_error([&] { (void)f.column("frame", "nope"); }, {"x.h5", "frame/nope"});
  expect_input_error([&] { (void)read_hdf5(tmp.path() / "missing.h5"); },
                     {"missing.h5", "not found"});
  // a truncated file
  const auto size = fs::file_size(file);
  fs::resize_file(file, size / 2);
  expect_input_error([&] { (void)read_hdf5(file); }, {"x.h5"});
}

TEST(FrameFile, RoundTripsTheFrameResult) {
  TempDir tmp("framefile");
  const auto g = testing::random_gas(3000, 100.0, 3);
  const FrameResult<2> r = FrameAnalysis().compute<2>({g.x, g.y}, {g.vx, g.vy}, 100.0, 0, 12.5);
  const fs::path file = frame_file_path(tmp.path(), 25000);
  EXPECT_EQ(file.filename(), "frame_000000025000.h5");
  write_frame_file(file, r, 25000);
  const FrameFile<2> back = read_frame_file<2>(file);
  EXPECT_EQ(back.step, 25000);
  const FrameResult<2>& b = back.frame;
  EXPECT_EQ(b.time, 12.5);
  EXPECT_EQ(b.lattice, r.lattice);
  EXPECT_EQ(b.particles, 3000u);
  EXPECT_EQ(b.psi.c_raw, r.psi.c_raw);
  EXPECT_EQ(b.psi.c, r.psi.c);
  EXPECT_EQ(b.psi.r_count, r.psi.r_count);
  EXPECT_EQ(b.u.s, r.u.s);
  EXPECT_EQ(b.u.k_count, r.u.k_count);
  EXPECT_EQ(b.u.mean, r.u.mean);
  EXPECT_EQ(b.psi.c0, r.psi.c0);
  EXPECT_EQ(b.psi.lengths.quarter.length, r.psi.lengths.quarter.length);
  EXPECT_EQ(b.u.lengths.half.lattice, r.u.lengths.half.lattice);
  EXPECT_EQ(b.velocity.kurtosis, r.velocity.kurtosis);
  EXPECT_EQ(b.velocity.f, r.velocity.f);
  EXPECT_EQ(b.vortices.plus, r.vortices.plus);
  EXPECT_EQ(b.vortices.density_minus, r.vortices.density_minus);
  EXPECT_EQ(b.clusters.size_count, r.clusters.size_count);
  EXPECT_EQ(b.clusters.weight_mean_size, r.clusters.weight_mean_size);
  // Every number the descriptors name comes back: the frame's (stored and derived) and each
  // field's, per component; what the reader infers (crossed, threshold, ok) too.
  auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  for (const FrameNumber<2>& n : kFrameNumbers<2>)
    EXPECT_TRUE(same(n.get(b), n.get(r))) << n.table << "/" << n.name;
  for (const auto& [got, got_porod, want, want_porod] :
       {std::tuple{&b.psi, &b.psi_porod, &r.psi, &r.psi_porod},
        std::tuple{&b.u, &b.u_porod, &r.u, &r.u_porod}}) {
    for (const FieldNumber<2>& n : kFieldNumbers<2>)
      for (int d = 0; d < (n.per_component ? want->components : 1); ++d)
        EXPECT_TRUE(same(n.get(*got, *got_porod, d), n.get(*want, *want_porod, d))) << n.name << d;
    for (const LengthDescription& l : kLengths) {
      EXPECT_EQ((got->lengths.*l.scale).crossed, (want->lengths.*l.scale).crossed) << l.tag;
      EXPECT_TRUE(same((got->lengths.*l.scale).threshold, (want->lengths.*l.scale).threshold));
    }
    EXPECT_EQ(got_porod->ok, want_porod->ok);
  }
  EXPECT_EQ(b.u.mean.size(), 2u);
  EXPECT_EQ(b.psi.mean.size(), 1u);
  // listing ignores temporary and foreign files, sorts by step
  write_frame_file(frame_file_path(tmp.path(), 2000), r, 2000);
  std::ofstream(tmp.path() / "frame_000000002000.h5.tmp.1.2") << "x";
  std::ofstream(tmp.path() / "notes.txt") << "x";
  const auto files = list_frame_files(tmp.path());
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "frame_000000002000.h5");
  EXPECT_EQ(files[1].filename(), "frame_000000025000.h5");
}

TEST(ThermoLog, ReadsColumnsAndNamesBadLines) {
  TempDir tmp("thermo");
  const fs::path file = tmp.path() / "thermo.csv";
  std::ofstream(file) << "step,time,temperature\n-2,-1,0.5\n0,0,0.5\n2,1,nan\n";
  const ThermoLog log = read_thermo_csv(file);
  EXPECT_EQ(log.rows(), 3u);
  EXPECT_EQ(log.column("time")[2], 1.0);
  EXPECT_TRUE(std::isnan(log.column("temperature")[2]));
  expect_input_error([&] { (void)log.column("pressure"); },
                     {"thermo.csv", "pressure", "temperature"});
  std::ofstream(file) << "step,time,temperature\n0,0,0.5\n2,1";
  expect_input_error([&] { (void)read_thermo_csv(file); }, {"thermo.csv:3", "truncated"});
  std::ofstream(file) << "step,time,temperature\n0,0,abc\n";
  expect_input_error([&] { (void)read_thermo_csv(file); }, {"thermo.csv:2", "temperature", "abc"});
}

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
