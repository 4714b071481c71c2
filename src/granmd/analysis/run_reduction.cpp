// The run and ensemble reduction (run_reduction.hpp, docs/analysis.md "Run and ensemble
// reduction"). One code path: a single run is an ensemble of K = 1.
#include "granmd/analysis/run_reduction.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "granmd/analysis/ensemble.hpp"
#include "granmd/analysis/thermo_log.hpp"
#include "granmd/analysis/units.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/version.hpp"

namespace granmd::analysis {

namespace fs = std::filesystem;

namespace {

constexpr double nan = kNaN;
constexpr double kCrossoverLevel = 1.25;
const LocalExponentParams kAlphaParams{};  // w = 0.1, h = 0.02

// ------------------------------------------------------------------------------ inputs --

struct RunInput {
  fs::path dir;
  Config config;
  std::string config_toml;  // to_toml(config)
  std::vector<double> t, T, kurtosis_vx;  // thermo rows with t >= 0
  std::vector<FrameFile> frames;          // sorted by step
  fs::path frames_dir;
  bool frames_from_trajectory = false;     // analysed post hoc by this reduction
};

const char* const kReductionKeys[] = {"haff_start", "haff_end", "growth_start", "growth_end",
                                      "porod_kl_min", "porod_kmax_fraction"};
// Keys of the frame analysis itself: they can change only when the frames are analysed again,
// post hoc from the trajectory (the coarse-graining side, for one: is L set by the lattice?).
const char* const kFrameKeys[] = {"cell_side", "lattice", "cluster_cut"};

void check_overrides(const ReductionOptions& options, bool posthoc = false) {
  for (const std::string& o : options.overrides) {
    const std::string key = o.substr(0, o.find('='));
    bool ok = false;
    if (o.find('=') != std::string::npos && key.rfind("analysis.", 0) == 0) {
      for (const char* k : kReductionKeys)
        if (key == std::string("analysis.") + k) ok = true;
      for (const char* k : kFrameKeys)
        if (posthoc && key == std::string("analysis.") + k) ok = true;
    }
    if (!ok) {
      std::string list;
      for (const char* k : kReductionKeys) list += (list.empty() ? "analysis." : ", analysis.") + std::string(k);
      std::string frame_list;
      for (const char* k : kFrameKeys) frame_list += (frame_list.empty() ? "analysis." : ", analysis.") + std::string(k);
      throw InputError(fmt::format("granmd analyze --set {}: only the reduction keys can be "
                                   "changed after a run ({}), and with --from-trajectory also {}; "
                                   "expected section.key=value",
                                   o, list, frame_list));
    }
  }
}

void require_run_dir(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec))
    throw InputError(fmt::format("{}: run directory not found", dir.string()));
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("{}: not a directory (expected a granmd run directory)", dir.string()));
}

Config load_run_config(const fs::path& dir, const ReductionOptions& options) {
  const fs::path file = dir / "config.toml";
  if (!fs::exists(file))
    throw InputError(fmt::format("{}: not found (is {} a granmd run directory?)", file.string(),
                                 dir.string()));
  return load_config(file, options.overrides);
}

void load_thermo(RunInput& run) {
  const fs::path file = run.dir / "thermo.csv";
  if (!fs::exists(file)) {
    if (fs::exists(partial_path(file)))
      throw InputError(fmt::format(
          "{}: not found, but {} is: the run did not finish (continue it with granmd run "
          "--restart {})",
          file.string(), partial_path(file).filename().string(), run.dir.string()));
    throw InputError(fmt::format("{}: not found (the run's thermo log is needed for T(t))",
                                 file.string()));
  }
  const ThermoLog log = read_thermo_csv(file);
  const auto& time = log.column("time");
  const auto& temperature = log.column("temperature");
  const std::vector<double>* step = log.has("step") ? &log.column("step") : nullptr;
  const std::vector<double>* kurt = log.has("kurtosis_vx") ? &log.column("kurtosis_vx") : nullptr;
  for (std::size_t i = 0; i < log.rows(); ++i) {
    const bool keep = step ? (*step)[i] >= 0 : time[i] >= 0;
    if (!keep) continue;
    if (!run.t.empty() && !(time[i] > run.t.back()))
      throw InputError(fmt::format("{}: time {} follows {}; expected strictly increasing times",
                                   file.string(), time[i], run.t.back()));
    run.t.push_back(time[i]);
    run.T.push_back(temperature[i]);
    run.kurtosis_vx.push_back(kurt ? (*kurt)[i] : nan);
  }
  if (run.t.size() < 2)
    throw InputError(fmt::format("{}: {} rows with t >= 0; expected at least 2 (t = 0 and later)",
                                 file.string(), run.t.size()));
}

void load_frames(RunInput& run, const fs::path& frames_dir, bool allow_posthoc) {
  std::vector<fs::path> files = list_frame_files(frames_dir);
  if (files.empty() && allow_posthoc) {
    const fs::path traj = run.dir / "trajectory.h5";
    if (fs::exists(traj)) {
      files = analyse_trajectory(run.dir, frames_dir);
      run.frames_from_trajectory = true;
    } else if (fs::exists(partial_path(traj))) {
      throw InputError(fmt::format(
          "{}: no frame_*.h5 files, and {} is incomplete ({} exists): the run did not finish "
          "(continue it with granmd run --restart {})",
          frames_dir.string(), traj.string(), partial_path(traj).filename().string(),
          run.dir.string()));
    } else {
      throw InputError(fmt::format(
          "{}: no frame_*.h5 files and no {} to analyse post hoc (a run writes them with "
          "analysis.enabled = true, or frames with output.trajectory_times)",
          frames_dir.string(), traj.string()));
    }
  }
  if (files.empty())
    throw InputError(fmt::format("{}: no frame_*.h5 files (no frames to reduce)", frames_dir.string()));
  for (const fs::path& f : files) {
    FrameFile ff = read_frame_file(f);
    if (ff.step < 0) continue;
    run.frames.push_back(std::move(ff));
  }
  if (run.frames.empty())
    throw InputError(fmt::format("{}: no frame files with t >= 0", frames_dir.string()));
  const FrameResult& first = run.frames.front().frame;
  for (const FrameFile& f : run.frames) {
    if (f.frame.box_length != first.box_length || f.frame.lattice != first.lattice ||
        f.frame.particles != first.particles)
      throw InputError(fmt::format(
          "{}: L = {}, M = {}, N = {} but {} has L = {}, M = {}, N = {}; the frames of one run "
          "must share the box and the coarse-graining lattice",
          f.file.string(), f.frame.box_length, f.frame.lattice, f.frame.particles,
          run.frames.front().file.string(), first.box_length, first.lattice, first.particles));
  }
}

RunInput load_run(const fs::path& dir, const fs::path& frames_dir, bool allow_posthoc,
                  const ReductionOptions& options) {
  require_run_dir(dir);
  RunInput run;
  run.dir = dir;
  run.config = load_run_config(dir, options);
  run.config_toml = to_toml(run.config);
  run.frames_dir = frames_dir;
  load_thermo(run);
  load_frames(run, frames_dir, allow_posthoc);
  return run;
}

// "section.key" -> value, from to_toml text.
std::vector<std::pair<std::string, std::string>> toml_keys(const std::string& toml) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(toml);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    out.emplace_back(section + "." + line.substr(0, eq), line.substr(eq + 3));
  }
  return out;
}

const std::set<std::string> kIgnoredKeys = {"initial.seed", "run.threads", "run.adapt_threads",
                                            "output.progress", "output.checkpoint_every",
                                            "output.trajectory_times"};

void check_same_configuration(const std::vector<RunInput>& runs) {
  const auto ref = toml_keys(runs[0].config_toml);
  std::map<std::string, std::string> ref_map(ref.begin(), ref.end());
  for (std::size_t k = 1; k < runs.size(); ++k) {
    const auto keys = toml_keys(runs[k].config_toml);
    std::map<std::string, std::string> m(keys.begin(), keys.end());
    std::set<std::string> all;
    for (const auto& [key, v] : ref_map) all.insert(key);
    for (const auto& [key, v] : m) all.insert(key);
    // in the order of the reference file, then the rest
    std::vector<std::string> order;
    for (const auto& [key, v] : ref) order.push_back(key);
    for (const auto& key : all)
      if (!ref_map.count(key)) order.push_back(key);
    for (const auto& key : order) {
      if (kIgnoredKeys.count(key)) continue;
      const auto a = ref_map.find(key), b = m.find(key);
      const std::string va = a == ref_map.end() ? "(unset)" : a->second;
      const std::string vb = b == m.end() ? "(unset)" : b->second;
      if (va != vb)
        throw InputError(fmt::format(
            "mixed configurations: {} = {} in {} but {} in {}; an ensemble needs runs of one "
            "configuration (only initial.seed, run.threads, run.adapt_threads and output.progress, "
            "output.checkpoint_every, output.trajectory_times may differ)",
            key, va, (runs[0].dir / "config.toml").string(), vb,
            (runs[k].dir / "config.toml").string()));
    }
    if (runs[k].config.initial.seed == runs[0].config.initial.seed)
      throw InputError(fmt::format(
          "{} and {} have the same initial.seed = {}: the runs are not independent (the same "
          "run twice?)",
          runs[0].dir.string(), runs[k].dir.string(), runs[0].config.initial.seed));
    for (std::size_t j = 1; j < k; ++j)
      if (runs[k].config.initial.seed == runs[j].config.initial.seed)
        throw InputError(fmt::format(
            "{} and {} have the same initial.seed = {}: the runs are not independent (the same "
            "run twice?)",
            runs[j].dir.string(), runs[k].dir.string(), runs[k].config.initial.seed));
  }
}

void check_same_times(const std::vector<RunInput>& runs) {
  const RunInput& a = runs[0];
  for (std::size_t k = 1; k < runs.size(); ++k) {
    const RunInput& b = runs[k];
    const std::size_t n = std::min(a.frames.size(), b.frames.size());
    for (std::size_t i = 0; i <= n; ++i) {
      if (i == n) {
        if (a.frames.size() != b.frames.size())
          throw InputError(fmt::format(
              "{} has {} analysis times but {} has {} (first unmatched: t = {}); an ensemble "
              "needs the same analysis times in every run",
              (a.dir / "analysis").string(), a.frames.size(), (b.dir / "analysis").string(),
              b.frames.size(),
              a.frames.size() > n ? a.frames[n].frame.time : b.frames[n].frame.time));
        break;
      }
      if (a.frames[i].step != b.frames[i].step)
        throw InputError(fmt::format(
            "analysis time {} is t = {} (step {}) in {} but t = {} (step {}) in {}; an ensemble "
            "needs the same analysis times in every run",
            i, a.frames[i].frame.time, a.frames[i].step, (a.dir / "analysis").string(),
            b.frames[i].frame.time, b.frames[i].step, (b.dir / "analysis").string()));
    }
    if (a.t.size() != b.t.size())
      throw InputError(fmt::format("{} has {} rows with t >= 0 but {} has {}; an ensemble needs "
                                   "the same thermo times",
                                   (a.dir / "thermo.csv").string(), a.t.size(),
                                   (b.dir / "thermo.csv").string(), b.t.size()));
    for (std::size_t i = 0; i < a.t.size(); ++i)
      if (std::abs(a.t[i] - b.t[i]) > 1e-9 * std::max(1.0, std::abs(a.t[i])))
        throw InputError(fmt::format("thermo row {} (t >= 0) is t = {} in {} but t = {} in {}", i,
                                     a.t[i], (a.dir / "thermo.csv").string(), b.t[i],
                                     (b.dir / "thermo.csv").string()));
  }
}

// ------------------------------------------------------------------------ statistics --


// Point-by-point jackknife standard error of a curve derived from the mean of the runs' curves.
std::vector<double> jackknife_curve(
    const std::vector<std::vector<double>>& runs,
    const std::function<std::vector<double>(std::span<const double>)>& f, std::size_t n) {
  std::vector<double> se(n, nan);
  const std::size_t K = runs.size();
  if (K < 2) return se;
  std::vector<std::vector<double>> fi(K);
  for (std::size_t i = 0; i < K; ++i) {
    fi[i] = f(mean_curve_without(runs, i));
    if (fi[i].size() != n) return se;
  }
  for (std::size_t j = 0; j < n; ++j) {
    double m = 0;
    for (std::size_t i = 0; i < K; ++i) m += fi[i][j];
    m /= static_cast<double>(K);
    double ss = 0;
    for (std::size_t i = 0; i < K; ++i) ss += (fi[i][j] - m) * (fi[i][j] - m);
    se[j] = std::sqrt(static_cast<double>(K - 1) / static_cast<double>(K) * ss);
  }
  return se;
}

double jackknife_se(const std::vector<std::vector<double>>& runs,
                    const std::function<double(std::span<const double>)>& f) {
  if (runs.size() < 2) return nan;
  return jackknife(runs, f).standard_error;
}

ScalarStats stats_of(const std::vector<double>& v) { return ensemble_scalar(v); }

std::vector<double> normalised(std::span<const double> raw) {
  std::vector<double> g(raw.size(), nan);
  if (!raw.empty() && raw[0] > 0.0)
    for (std::size_t i = 0; i < raw.size(); ++i) g[i] = raw[i] / raw[0];
  return g;
}

double interpolate_log(const LocalExponent& a, double t) {
  if (!(t > 0) || a.t.size() < 2) return nan;
  const double s = std::log(t);
  const double s0 = std::log(a.t.front()), s1 = std::log(a.t.back());
  if (s < s0 - 1e-12 || s > s1 + 1e-12) return nan;
  const double x = (s - s0) / a.step;
  auto j = static_cast<std::size_t>(std::clamp(std::floor(x), 0.0, static_cast<double>(a.t.size() - 2)));
  const double w = std::clamp(x - static_cast<double>(j), 0.0, 1.0);
  return a.alpha[j] * (1 - w) + a.alpha[j + 1] * w;
}

// The log-spaced analysis times of a configuration, as steps: the same rule as the in-situ
// observer (observe/in_situ_analysis.cpp, analysis_steps).
std::set<std::int64_t> log_grid_steps(const Config& c) {
  std::set<std::int64_t> steps;
  const double dt = c.integrator.dt;
  const double end = c.run.duration;
  const int per_decade = c.analysis.times_per_decade;
  for (int k = 0;; ++k) {
    const double t = c.analysis.first_time * std::pow(10.0, static_cast<double>(k) / per_decade);
    if (t > end * (1.0 + 1e-12)) break;
    steps.insert(std::llround(t / dt));
  }
  return steps;
}

// -------------------------------------------------------------------- the reduction --

struct TimePoint {
  std::int64_t step = 0;
  double t = nan;
  bool log_grid = false, distribution = false, histogram = false, growth_fit = false;
  CorrelationEnsembleResult psi, u;
  PorodFit porod_psi, porod_u;
  double porod_psi_error = nan, porod_u_error = nan;
  ScalarStats T, kurtosis, kurtosis_x, kurtosis_y, tail, chi2_per_bin, outside;
  ScalarStats vortex_density, vortex_plus, vortex_minus, vortex_skipped;
  bool clusters = false;
  ScalarStats n_clusters, largest, mean_size, weight_mean_size;
  CurveStats f_c;
  std::vector<double> c, f_mb_c;
};

struct ReduceSettings {
  double haff_start = 0, haff_end = 0, growth_start = 0, growth_end = 0;
  double porod_kl_min = 3.0, porod_kmax_fraction = 0.5;
};

std::string join_fields(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

class Reducer {
 public:
  Reducer(const std::vector<RunInput>& runs, fs::path out_dir, std::string kind)
      : runs_(runs), out_(std::move(out_dir)), kind_(std::move(kind)), K_(runs.size()) {
    const AnalysisConfig& a = runs[0].config.analysis;
    set_.haff_start = a.haff_start;
    set_.haff_end = a.haff_end;
    set_.growth_start = a.growth_start;
    set_.growth_end = a.growth_end;
    set_.porod_kl_min = a.porod_kl_min;
    set_.porod_kmax_fraction = a.porod_kmax_fraction;
  }

  RunReduction run(double read_seconds) {
    const auto start = std::chrono::steady_clock::now();
    temperature();
    frames();
    growth();
    porod();
    summary();
    const auto mid = std::chrono::steady_clock::now();
    write();
    res_.read_seconds = read_seconds;
    res_.reduce_seconds = std::chrono::duration<double>(mid - start).count();
    res_.write_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - mid).count();
    return std::move(res_);
  }

 private:
  std::string stderr_method() const {
    return K_ > 1 ? fmt::format("jackknife over the {} runs", K_) : "least-squares fit (one run)";
  }

  // ---- T(t), alpha, t0, Haff ---------------------------------------------------------
  void temperature() {
    t_ = runs_[0].t;
    for (const auto& r : runs_) {
      T_runs_.push_back(r.T);
      kurt_runs_.push_back(r.kurtosis_vx);
    }
    const CurveStats T = ensemble_curves(T_runs_);
    T_mean_ = T.mean;
    T_se_ = T.standard_error;
    const CurveStats kv = ensemble_curves(kurt_runs_);
    kurt_mean_ = kv.mean;
    kurt_se_ = kv.standard_error;
    res_.T0 = T_mean_[0];
    T0_se_ = T_se_[0];
    auto ratio = [](std::span<const double> m) {
      std::vector<double> r(m.size());
      for (std::size_t i = 0; i < m.size(); ++i) r[i] = m[i] / m[0];
      return r;
    };
    T_ratio_ = ratio(T_mean_);
    T_ratio_se_ = jackknife_curve(T_runs_, ratio, t_.size());

    // local exponent on the mean T
    auto exponent_of = [&](std::span<const double> T) { return local_exponent(t_, T, kAlphaParams); };
    try {
      alpha_ = exponent_of(T_mean_);
      alpha_ok_ = true;
    } catch (const InputError& e) {
      alpha_reason_ = e.what();
    }
    CrossoverSummary& cs = res_.crossover;
    if (alpha_ok_) {
      alpha_se_ = jackknife_curve(
          T_runs_, [&](std::span<const double> m) {
            try { return exponent_of(m).alpha; } catch (const InputError&) { return std::vector<double>{}; }
          }, alpha_.alpha.size());
      cs.crossover = crossover_time(alpha_, kCrossoverLevel);
      cs.found = cs.crossover.found;
      if (!cs.found) {
        if (cs.crossover.alpha_max < kCrossoverLevel)
          cs.reason = fmt::format("alpha never reaches {} (its maximum is {:.4g} at t = {:.4g})",
                                  kCrossoverLevel, cs.crossover.alpha_max, cs.crossover.t_max);
        else
          cs.reason = fmt::format(
              "alpha does not fall back below {} after its maximum {:.4g} at t = {:.4g} before "
              "the end of the series (t = {:.4g})",
              kCrossoverLevel, cs.crossover.alpha_max, cs.crossover.t_max, alpha_.t.back());
      }
      cs.t0_error = jackknife_se(T_runs_, [&](std::span<const double> m) {
        try {
          const Crossover c = crossover_time(exponent_of(m), kCrossoverLevel);
          return c.found ? c.t0 : nan;
        } catch (const InputError&) { return nan; }
      });
      cs.alpha_max_error = jackknife_se(T_runs_, [&](std::span<const double> m) {
        try {
          return crossover_time(exponent_of(m), kCrossoverLevel).alpha_max;
        } catch (const InputError&) { return nan; }
      });
      if (!alpha_.alpha.empty()) {
        cs.alpha_end = alpha_.alpha.back();
        cs.t_alpha_end = alpha_.t.back();
        if (alpha_se_.size() == alpha_.alpha.size()) cs.alpha_end_error = alpha_se_.back();
      }
    } else {
      cs.reason = "no local exponent: " + alpha_reason_;
    }

    // Haff fit
    HaffSummary& h = res_.haff;
    h.window_start = set_.haff_start;
    if (set_.haff_end > 0) {
      h.window_end = set_.haff_end;
      h.window_rule = fmt::format("[analysis.haff_start, analysis.haff_end] = [{}, {}] (set)",
                                  set_.haff_start, set_.haff_end);
    } else if (alpha_ok_ && std::isfinite(cs.crossover.t_max)) {
      h.window_end = 0.5 * cs.crossover.t_max;
      h.window_rule = fmt::format(
          "auto: from analysis.haff_start = {} to half the time of the maximum of alpha "
          "(alpha_max = {:.4g} at t = {:.4g})",
          set_.haff_start, cs.crossover.alpha_max, cs.crossover.t_max);
    } else {
      h.window_end = t_.back();
      h.window_rule = fmt::format("auto: alpha not available, from analysis.haff_start = {} to "
                                  "the end of the run", set_.haff_start);
    }
    const double a = h.window_start, b = h.window_end;
    auto tau_of = [&](std::span<const double> T) {
      try { return haff_fit(t_, T, a, b).tau; } catch (const InputError&) { return nan; }
    };
    auto T0_of = [&](std::span<const double> T) {
      try { return haff_fit(t_, T, a, b).T0; } catch (const InputError&) { return nan; }
    };
    try {
      h.fit = haff_fit(t_, T_mean_, a, b);
      h.ok = std::isfinite(h.fit.tau);
      if (!h.ok) h.reason = "the fit gave no finite tau";
      else if (!h.fit.converged) h.reason = "the Levenberg-Marquardt iteration did not converge";
    } catch (const InputError& e) {
      h.reason = e.what();
    }
    if (h.ok) {
      h.tau_error = K_ > 1 ? jackknife_se(T_runs_, tau_of) : h.fit.tau_stderr;
      h.T0_error = K_ > 1 ? jackknife_se(T_runs_, T0_of) : h.fit.T0_stderr;
    }
  }

  // ---- frames ------------------------------------------------------------------------
  void frames() {
    const Config& c = runs_[0].config;
    const std::set<std::int64_t> log_steps = log_grid_steps(c);
    std::set<std::int64_t> dist_steps;
    for (double t : c.analysis.distribution_times)
      if (t <= c.run.duration) dist_steps.insert(std::llround(t / c.integrator.dt));
    const std::size_t n = runs_[0].frames.size();
    const FrameResult& f0 = runs_[0].frames[0].frame;
    box_ = f0.box_length;
    M_ = f0.lattice;
    N_ = f0.particles;
    cell_ = box_ / M_;
    for (std::size_t i = 0; i < n; ++i) {
      TimePoint p;
      p.step = runs_[0].frames[i].step;
      p.t = runs_[0].frames[i].frame.time;
      p.log_grid = log_steps.count(p.step) > 0;
      p.distribution = dist_steps.count(p.step) > 0;
      p.histogram = p.distribution || i == 0 || i + 1 == n;
      CorrelationEnsemble cp, cu;
      std::vector<double> T, ku, kx, ky, tw, chi, out, vd, vp, vm, vs, nc, lg, ms, wm;
      std::vector<std::vector<double>> hist;
      bool clusters = true;
      for (const auto& r : runs_) {
        const FrameResult& f = r.frames[i].frame;
        cp.accumulate(f.psi);
        cu.accumulate(f.u);
        T.push_back(f.velocity.temperature);
        ku.push_back(f.velocity.kurtosis);
        kx.push_back(f.velocity.kurtosis_x);
        ky.push_back(f.velocity.kurtosis_y);
        tw.push_back(f.velocity.tail_weight);
        out.push_back(f.velocity.outside_fraction);
        chi.push_back(f.velocity.chi2_bins > 0 ? f.velocity.chi2 / static_cast<double>(f.velocity.chi2_bins) : nan);
        vd.push_back(f.vortices.density_plus + f.vortices.density_minus);
        vp.push_back(static_cast<double>(f.vortices.plus));
        vm.push_back(static_cast<double>(f.vortices.minus));
        vs.push_back(static_cast<double>(f.vortices.skipped));
        if (f.clusters.particles == 0) clusters = false;
        nc.push_back(static_cast<double>(f.clusters.clusters));
        lg.push_back(static_cast<double>(f.clusters.largest));
        ms.push_back(f.clusters.mean_size);
        wm.push_back(f.clusters.weight_mean_size);
        if (p.histogram) {
          if (!hist.empty() && f.velocity.f.size() != hist[0].size())
            throw InputError(fmt::format("{}: the velocity histogram has {} bins but {} has {}",
                                         r.frames[i].file.string(), f.velocity.f.size(),
                                         runs_[0].frames[i].file.string(), hist[0].size()));
          hist.push_back(f.velocity.f);
        }
      }
      p.psi = cp.reduce();
      p.u = cu.reduce();
      p.T = stats_of(T);
      p.kurtosis = stats_of(ku);
      p.kurtosis_x = stats_of(kx);
      p.kurtosis_y = stats_of(ky);
      p.tail = stats_of(tw);
      p.outside = stats_of(out);
      p.chi2_per_bin = stats_of(chi);
      p.vortex_density = stats_of(vd);
      p.vortex_plus = stats_of(vp);
      p.vortex_minus = stats_of(vm);
      p.vortex_skipped = stats_of(vs);
      p.clusters = clusters;
      if (clusters) {
        p.n_clusters = stats_of(nc);
        p.largest = stats_of(lg);
        p.mean_size = stats_of(ms);
        p.weight_mean_size = stats_of(wm);
      }
      if (p.histogram) {
        p.f_c = ensemble_curves(hist);
        p.c = runs_[0].frames[i].frame.velocity.c;
        p.f_mb_c = runs_[0].frames[i].frame.velocity.f_mb;
      }
      // Porod fit per time, on the averaged S, window from the averaged C's L_0.25
      p.porod_psi = porod_on(p.psi);
      p.porod_u = porod_on(p.u);
      p.porod_psi_error = porod_error(i, true, p.porod_psi);
      p.porod_u_error = porod_error(i, false, p.porod_u);
      points_.push_back(std::move(p));
    }
    // clusters only if every time has them
    clusters_ = std::all_of(points_.begin(), points_.end(), [](const TimePoint& p) { return p.clusters; });
    for (const auto& p : points_) {
      res_.times.push_back(p.t);
      res_.L_psi.push_back(p.psi.lengths.quarter.length);
      res_.L_u.push_back(p.u.lengths.quarter.length);
    }
  }

  PorodFit porod_on(const CorrelationEnsembleResult& e) const {
    if (!e.lengths.quarter.crossed || e.k.empty()) return PorodFit{};
    return porod_fit(e.k, e.s, e.lengths.quarter.length, set_.porod_kl_min, set_.porod_kmax_fraction);
  }

  const CorrelationResult& field_of(const FrameResult& f, bool psi) const { return psi ? f.psi : f.u; }

  // Jackknife of the Porod exponent at frame i (K > 1), else the fit's standard error.
  double porod_error(std::size_t i, bool psi, const PorodFit& fit) const {
    if (!fit.ok) return nan;
    if (K_ < 2) return fit.p_stderr;
    std::vector<std::vector<double>> blocks;
    for (const auto& r : runs_) {
      const CorrelationResult& c = field_of(r.frames[i].frame, psi);
      std::vector<double> b = c.c_raw;
      b.insert(b.end(), c.s.begin(), c.s.end());
      blocks.push_back(std::move(b));
    }
    const std::size_t nc = field_of(runs_[0].frames[i].frame, psi).c_raw.size();
    const std::vector<double>& k = field_of(runs_[0].frames[i].frame, psi).k;
    return jackknife_se(blocks, [&](std::span<const double> m) {
      const LengthScale L = crossing_length(normalised(m.subspan(0, nc)), 0.25, cell_);
      if (!L.crossed) return nan;
      const PorodFit p = porod_fit(k, m.subspan(nc), L.length, set_.porod_kl_min,
                                   set_.porod_kmax_fraction);
      return p.ok ? p.p : nan;
    });
  }

  // ---- growth exponents --------------------------------------------------------------
  struct GrowthEntry {
    std::string name;  // psi_0.25, ...
    bool psi;
    double threshold;
    GrowthSummary g;
  };

  void growth() {
    const double t_last = points_.back().t;
    const CrossoverSummary& cs = res_.crossover;
    std::string start_rule, end_rule;
    if (set_.growth_start > 0) {
      res_.growth_start = set_.growth_start;
      start_rule = fmt::format("analysis.growth_start = {} (set)", set_.growth_start);
    } else if (cs.found) {
      res_.growth_start = std::max(cs.crossover.t0, t_last / 10);
      start_rule = fmt::format("auto: max(t0, t_last/10) = max({:.4g}, {:.4g})", cs.crossover.t0, t_last / 10);
    } else {
      res_.growth_start = t_last / 10;
      start_rule = fmt::format("auto: t_last/10 = {:.4g} (no t0)", t_last / 10);
    }
    if (set_.growth_end > 0) {
      res_.growth_end = set_.growth_end;
      end_rule = fmt::format("analysis.growth_end = {} (set)", set_.growth_end);
    } else {
      res_.growth_end = t_last;
      end_rule = fmt::format("auto: the last analysis time t_last = {:.4g}", t_last);
    }
    res_.growth_rule = "start " + start_rule + "; end " + end_rule +
                       "; only the log-spaced analysis times (analysis.first_time, "
                       "analysis.times_per_decade) inside the window";
    const double a = res_.growth_start, b = res_.growth_end;
    std::vector<std::size_t> used;
    for (std::size_t i = 0; i < points_.size(); ++i)
      if (points_[i].log_grid && points_[i].t > 0 && points_[i].t >= a && points_[i].t <= b) {
        used.push_back(i);
        points_[i].growth_fit = true;
      }
    std::vector<double> tu;
    for (std::size_t i : used) tu.push_back(points_[i].t);
    const std::pair<const char*, double> thresholds[] = {{"0.25", 0.25}, {"0.5", 0.5}, {"zero", 0.0}};
    for (bool psi : {true, false})
      for (const auto& [tag, thr] : thresholds) {
        GrowthEntry e{std::string(psi ? "psi_" : "u_") + tag, psi, thr, {}};
        std::vector<double> L;
        for (std::size_t i : used) {
          const CorrelationEnsembleResult& c = psi ? points_[i].psi : points_[i].u;
          L.push_back(thr == 0.25 ? c.lengths.quarter.length
                                  : thr == 0.5 ? c.lengths.half.length : c.lengths.zero.length);
        }
        if (!(a < b)) {
          e.g.reason = fmt::format("empty window [{:.4g}, {:.4g}]", a, b);
        } else {
          try {
            e.g.fit = power_law_fit(tu, L, a, b);
            e.g.ok = e.g.fit.ok;
          } catch (const InputError& err) {
            e.g.reason = fmt::format("{} ({} log-spaced analysis times in the window)", err.what(), used.size());
          }
        }
        if (e.g.ok) {
          std::size_t below = 0;
          for (double l : L)
            if (std::isfinite(l) && l < cell_) ++below;
          if (below > 0)
            e.g.warning = fmt::format(
                "{} of the {} fitted lengths are below one box side a = {:.4g} R1: there they come "
                "from the interpolation inside the first shell and do not resolve the domains",
                below, L.size(), cell_);
          if (K_ > 1) {
            std::vector<std::vector<double>> blocks;
            for (const auto& r : runs_) {
              std::vector<double> bl;
              for (std::size_t i : used) {
                const auto& raw = field_of(r.frames[i].frame, psi).c_raw;
                bl.insert(bl.end(), raw.begin(), raw.end());
              }
              blocks.push_back(std::move(bl));
            }
            const std::size_t nc = field_of(runs_[0].frames[0].frame, psi).c_raw.size();
            const double cell = cell_;
            const double thr_v = thr;
            e.g.theta_error = jackknife_se(blocks, [&, nc, cell, thr_v](std::span<const double> m) {
              std::vector<double> Lk;
              for (std::size_t j = 0; j < used.size(); ++j)
                Lk.push_back(crossing_length(normalised(m.subspan(j * nc, nc)), thr_v, cell).length);
              try {
                return power_law_fit(tu, Lk, a, b).exponent;
              } catch (const InputError&) { return nan; }
            });
          } else {
            e.g.theta_error = e.g.fit.exponent_stderr;
          }
        }
        growth_.push_back(std::move(e));
      }
    res_.theta_psi = growth_[0].g;
    res_.theta_u = growth_[3].g;
  }

  // ---- Porod at the last time, and over the late window ---------------------------------
  void porod() {
    const std::size_t last = points_.size() - 1;
    for (bool psi : {true, false}) {
      PorodSummary s;
      const TimePoint& p = points_[last];
      s.time = p.t;
      s.fit = psi ? p.porod_psi : p.porod_u;
      s.ok = s.fit.ok;
      s.p_error = psi ? p.porod_psi_error : p.porod_u_error;
      const CorrelationEnsembleResult& c = psi ? p.psi : p.u;
      if (!s.ok) {
        const double k_min = set_.porod_kl_min / c.lengths.quarter.length;
        const double k_max = set_.porod_kmax_fraction * (c.k.empty() ? nan : c.k.back());
        if (!c.lengths.quarter.crossed)
          s.reason = "C/C(0) never falls to 0.25 at the last time (no L for the window)";
        else if (!(k_min < k_max))
          s.reason = fmt::format(
              "empty window: kl_min / L_0.25 = {:.4g} exceeds kmax_fraction * k_max = {:.4g} 1/R1 "
              "(the domains, L_0.25 = {:.3g} R1, are too small for a Porod tail on this lattice)",
              k_min, k_max, c.lengths.quarter.length);
        else
          s.reason = fmt::format("fewer than 3 k shells in the window [{:.4g}, {:.4g}] 1/R1", k_min, k_max);
      }
      std::vector<double> late;
      for (const auto& q : points_)
        if (q.growth_fit) {
          const PorodFit& f = psi ? q.porod_psi : q.porod_u;
          if (f.ok) late.push_back(f.p);
        }
      s.late_points = late.size();
      if (!late.empty()) {
        const ScalarStats st = ensemble_scalar(late);
        s.late_mean = st.mean;
        s.late_error = st.standard_error;
      }
      (psi ? res_.porod_psi : res_.porod_u) = s;
    }
  }

  // ---- summary.json ------------------------------------------------------------------
  static Json num(double v) { return Json(v); }
  static Json window(double a, double b) { return Json(std::vector<double>{a, b}); }

  void summary() {
    Json j = Json::object();
    const Config& c = runs_[0].config;
    j["kind"] = kind_;
    j["granmd_version"] = std::string(kVersion);
    j["git_revision"] = std::string(kGitRevision);
    j["format"] = "granmd-reduction 1";
    Json runs = Json::array();
    for (const auto& r : runs_) {
      Json o = Json::object();
      o["dir"] = r.dir.string();
      o["seed"] = static_cast<unsigned long long>(r.config.initial.seed);
      o["frames_dir"] = r.frames_dir.string();
      o["frames_from_trajectory"] = r.frames_from_trajectory;
      runs.push_back(o);
    }
    j["run_count"] = K_;
    j["runs"] = runs;
    j["errors"] = K_ > 1 ? fmt::format("standard errors over the K = {} runs: run-to-run for averaged "
                                       "quantities, jackknife for derived ones (L, tau, t0, theta, p)", K_)
                         : "one run: run-to-run errors are null; fitted numbers carry the fit's "
                           "standard error";
    Json sys = Json::object();
    sys["N"] = N_;
    sys["box_length"] = box_;
    sys["number_density"] = static_cast<double>(N_) / (box_ * box_);
    sys["mu"] = c.friction.mu;
    sys["dt"] = c.integrator.dt;
    sys["duration"] = c.run.duration;
    sys["lattice_M"] = M_;
    sys["cell_side"] = cell_;
    j["system"] = sys;
    j["analysis_times"] = points_.size();
    j["thermo_rows"] = t_.size();

    Json temp = Json::object();
    temp["T0"] = res_.T0;
    temp["T0_stderr"] = T0_se_;
    temp["T0_definition"] = "T = <v^2>/2 from thermo.csv at t = 0 (first row with t >= 0), averaged over runs";
    j["temperature"] = temp;

    const HaffSummary& h = res_.haff;
    Json haff = Json::object();
    haff["ok"] = h.ok;
    if (!h.reason.empty()) haff["reason"] = h.reason;
    haff["law"] = "T(t) = T0 / (1 + t/tau)^2, least squares on ln T";
    haff["tau"] = h.fit.tau;
    haff["tau_stderr"] = h.tau_error;
    haff["tau_fit_stderr"] = h.fit.tau_stderr;
    haff["T0"] = h.fit.T0;
    haff["T0_stderr"] = h.T0_error;
    haff["T0_fit_stderr"] = h.fit.T0_stderr;
    haff["window"] = window(h.window_start, h.window_end);
    haff["window_rule"] = h.window_rule;
    haff["points"] = h.fit.points;
    haff["residual_rms_lnT"] = h.fit.residual_rms;
    haff["stderr_method"] = stderr_method();
    j["haff"] = haff;

    const CrossoverSummary& cs = res_.crossover;
    Json co = Json::object();
    co["found"] = cs.found;
    if (!cs.reason.empty()) co["reason"] = cs.reason;
    co["t0"] = cs.found ? cs.crossover.t0 : nan;
    co["t0_stderr"] = cs.t0_error;
    co["level"] = kCrossoverLevel;
    co["rule"] = "t0: first time after the global maximum of alpha(t) = -dlnT/dlnt where alpha falls "
                 "through 1.25 (the crossing on the way down), alpha from the run-averaged T(t), "
                 "least-squares slope over +-0.1 in ln t on a 0.02 grid, t0 interpolated in ln t";
    co["alpha_max"] = cs.crossover.alpha_max;
    co["alpha_max_stderr"] = cs.alpha_max_error;
    co["t_alpha_max"] = cs.crossover.t_max;
    co["alpha_end"] = cs.alpha_end;
    co["alpha_end_stderr"] = cs.alpha_end_error;
    co["t_alpha_end"] = cs.t_alpha_end;
    co["alpha_end_definition"] = "alpha at the last point of its ln t grid (the late-time exponent)";
    co["stderr_method"] = K_ > 1 ? stderr_method() : "none (one run)";
    j["crossover"] = co;

    Json gr = Json::object();
    gr["law"] = "L(t) = A t^theta, least squares of ln L on ln t";
    gr["window"] = window(res_.growth_start, res_.growth_end);
    gr["window_rule"] = res_.growth_rule;
    gr["stderr_method"] = stderr_method();
    gr["note"] = "fit errors treat the times as independent; the L(t) of one run are correlated, so "
                 "the fit error understates the uncertainty; the jackknife over runs does not";
    for (const auto& e : growth_) {
      Json o = Json::object();
      o["ok"] = e.g.ok;
      if (!e.g.reason.empty()) o["reason"] = e.g.reason;
      if (!e.g.warning.empty()) o["warning"] = e.g.warning;
      o["theta"] = e.g.fit.exponent;
      o["theta_stderr"] = e.g.theta_error;
      o["theta_fit_stderr"] = e.g.fit.exponent_stderr;
      o["amplitude"] = e.g.fit.amplitude;
      o["points"] = e.g.fit.points;
      o["skipped"] = e.g.fit.skipped;
      o["length"] = e.threshold == 0.25 ? "L at C/C(0) = 0.25 (the paper's L)"
                    : e.threshold == 0.5 ? "L at C/C(0) = 0.5" : "first zero of C/C(0)";
      gr[e.name] = o;
    }
    j["growth"] = gr;

    Json po = Json::object();
    po["law"] = "S(k) ~ k^-p, least squares of ln S on ln k (expected p = 3 for psi, 4 for u)";
    po["rule"] = fmt::format(
        "p is fitted at the last analysis time on the (run-averaged) S(k), k in [kl_min / L_0.25, "
        "kmax_fraction * k_max] with analysis.porod_kl_min = {}, analysis.porod_kmax_fraction = "
        "{}, L_0.25 from the (run-averaged) C; late_window_mean is the mean of the per-time p "
        "(porod.csv) over the log-spaced times of the growth window, its stderr the standard "
        "deviation of those over sqrt(count) (neighbouring times are correlated)",
        set_.porod_kl_min, set_.porod_kmax_fraction);
    po["stderr_method"] = stderr_method();
    for (bool psi : {true, false}) {
      const PorodSummary& s = psi ? res_.porod_psi : res_.porod_u;
      Json o = Json::object();
      o["ok"] = s.ok;
      if (!s.reason.empty()) o["reason"] = s.reason;
      o["p"] = s.fit.p;
      o["p_stderr"] = s.p_error;
      o["p_fit_stderr"] = s.fit.p_stderr;
      o["time"] = s.time;
      o["k_window"] = window(s.fit.k_min, s.fit.k_max);
      o["points"] = s.fit.points;
      o["late_window_mean"] = s.late_mean;
      o["late_window_stderr"] = s.late_error;
      o["late_window_points"] = s.late_points;
      po[psi ? "psi" : "u"] = o;
    }
    j["porod"] = po;

    Json vel = Json::array();
    for (const auto& p : points_) {
      if (!p.distribution) continue;
      Json o = Json::object();
      o["time"] = p.t;
      o["step"] = static_cast<long long>(p.step);
      o["T"] = p.T.mean;
      o["T_stderr"] = p.T.standard_error;
      o["kurtosis"] = p.kurtosis.mean;
      o["kurtosis_stderr"] = p.kurtosis.standard_error;
      o["kurtosis_x"] = p.kurtosis_x.mean;
      o["kurtosis_y"] = p.kurtosis_y.mean;
      o["tail_weight"] = p.tail.mean;
      o["tail_weight_stderr"] = p.tail.standard_error;
      o["chi2_per_bin"] = p.chi2_per_bin.mean;
      vel.push_back(o);
    }
    Json vd = Json::object();
    vd["definition"] = "velocity components vx, vy pooled; kurtosis <c^4>/<c^2>^2 (3 for MB), "
                       "tail_weight P(|v_i| > 3 sqrt(T)) (0.0027 for MB); mean over runs";
    std::vector<double> dist;
    for (const auto& p : points_)
      if (p.distribution) dist.push_back(p.t);
    vd["distribution_times"] = dist;
    vd["at"] = vel;
    j["velocity"] = vd;

    const TimePoint& e = points_.back();
    Json end = Json::object();
    end["time"] = e.t;
    end["L_psi"] = e.psi.lengths.quarter.length;
    end["L_psi_stderr"] = e.psi.quarter_stderr;
    end["L_u"] = e.u.lengths.quarter.length;
    end["L_u_stderr"] = e.u.quarter_stderr;
    end["vortex_density"] = e.vortex_density.mean;
    end["vortex_density_stderr"] = e.vortex_density.standard_error;
    end["vortex_density_definition"] = "(plus + minus) / L^2, winding +-1 plaquettes of u per R1^2";
    end["vortices_plus"] = e.vortex_plus.mean;
    end["vortices_minus"] = e.vortex_minus.mean;
    end["plaquettes_skipped"] = e.vortex_skipped.mean;
    if (clusters_) {
      Json cl = Json::object();
      cl["cut"] = runs_[0].frames.back().frame.clusters.cut;
      cl["clusters"] = e.n_clusters.mean;
      cl["clusters_stderr"] = e.n_clusters.standard_error;
      cl["largest"] = e.largest.mean;
      cl["largest_stderr"] = e.largest.standard_error;
      cl["mean_size"] = e.mean_size.mean;
      cl["mean_size_stderr"] = e.mean_size.standard_error;
      cl["weight_mean_size"] = e.weight_mean_size.mean;
      cl["weight_mean_size_stderr"] = e.weight_mean_size.standard_error;
      end["clusters"] = cl;
    }
    j["end"] = end;

    Json files = Json::object();
    files["hdf5"] = "analysis.h5";
    Json csv = Json::array();
    for (const char* f : {"temperature.csv", "local_exponent.csv", "lengths.csv", "porod.csv",
                          "velocity_stats.csv", "runs.csv"})
      csv.push_back(f);
    if (clusters_) {
      csv.push_back("clusters.csv");
      csv.push_back("cluster_sizes.csv");
    }
    files["csv"] = csv;
    files["curves"] = "curves/{psi,u}_{correlation,structure_factor}_<step>.csv at every analysis "
                      "time, curves/velocity_<step>.csv at t = 0, the distribution times and the end";
    j["files"] = files;
    res_.summary = std::move(j);
  }

  // ---- tables and files --------------------------------------------------------------
  static std::vector<double> means(const std::vector<TimePoint>& pts, ScalarStats TimePoint::*m, bool se) {
    std::vector<double> v;
    for (const auto& p : pts) v.push_back(se ? (p.*m).standard_error : (p.*m).mean);
    return v;
  }

  void write() {
    std::vector<Table> tables;
    std::vector<std::pair<Table, std::string>> csvs;  // table, file relative to out_
    const std::string se_def = K_ > 1 ? fmt::format("run-to-run standard error over K = {} runs", K_)
                                      : "run-to-run standard error (NaN: one run)";
    const std::string jk_def = K_ > 1 ? fmt::format("jackknife standard error over K = {} runs", K_)
                                      : "jackknife standard error (NaN: one run)";
    const double t0 = res_.crossover.found ? res_.crossover.crossover.t0 : nan;

    // temperature
    {
      Table tt("temperature", "granular temperature T(t) = <v^2>/2 from thermo.csv (rows with t >= 0), averaged over the runs");
      std::vector<double> alpha_i, alpha_se_i, tt0;
      LocalExponent se_curve = alpha_;
      if (alpha_ok_) se_curve.alpha = alpha_se_;
      for (double t : t_) {
        alpha_i.push_back(alpha_ok_ ? interpolate_log(alpha_, t) : nan);
        alpha_se_i.push_back(alpha_ok_ ? interpolate_log(se_curve, t) : nan);
        tt0.push_back(t / t0);
      }
      tt.column("t", units::kTime, "time since friction was switched on", t_)
          .column("t_over_t0", units::kDimensionless, "t / t0 (NaN if t0 was not found)", tt0)
          .column("T", units::kTemperature, "mean over runs of T(t)", T_mean_)
          .column("T_stderr", units::kTemperature, se_def, T_se_)
          .column("T_over_T0", units::kDimensionless, "T(t) / T(0), the paper's reduced temperature (ratio of the run means)", T_ratio_)
          .column("T_over_T0_stderr", units::kDimensionless, jk_def, T_ratio_se_)
          .column("alpha", units::kDimensionless, "local exponent -dlnT/dlnt (local_exponent.csv) interpolated linearly in ln t; NaN outside its grid", alpha_i)
          .column("alpha_stderr", units::kDimensionless, jk_def + ", interpolated", alpha_se_i)
          .column("kurtosis_vx", units::kDimensionless, "<vx^4>/<vx^2>^2 from thermo.csv, mean over runs", kurt_mean_)
          .column("kurtosis_vx_stderr", units::kDimensionless, se_def, kurt_se_)
          .scalar("T0", units::kTemperature, "T at t = 0", res_.T0)
          .scalar("t0", units::kTime, "crossover time (alpha = 1.25 on the way down); NaN if not found", t0)
          .scalar("tau", units::kTime, "Haff time of the fit T0/(1+t/tau)^2", res_.haff.fit.tau);
      tables.push_back(tt);
      csvs.emplace_back(tt, "temperature.csv");
    }
    // local exponent
    {
      Table ta("local_exponent",
               "alpha(t) = -d ln T / d ln t of the run-averaged T(t): ln T resampled on a uniform ln t "
               "grid of step 0.02, least-squares slope over a centred window of +-0.1 in ln t");
      ta.column("t", units::kTime, "grid time", alpha_ok_ ? alpha_.t : std::vector<double>{})
          .column("alpha", units::kDimensionless, "local exponent", alpha_ok_ ? alpha_.alpha : std::vector<double>{})
          .column("alpha_stderr", units::kDimensionless, jk_def, alpha_ok_ ? alpha_se_ : std::vector<double>{})
          .scalar("window", units::kDimensionless, "half width of the window in ln t", kAlphaParams.window)
          .scalar("step", units::kDimensionless, "grid step in ln t", kAlphaParams.step)
          .scalar("alpha_max", units::kDimensionless, "global maximum of alpha", res_.crossover.crossover.alpha_max)
          .scalar("t_alpha_max", units::kTime, "where alpha is largest", res_.crossover.crossover.t_max)
          .scalar("t0", units::kTime, "alpha = 1.25 after the maximum; NaN if not found", t0)
          .scalar("t0_stderr", units::kTime, jk_def, res_.crossover.t0_error);
      if (!alpha_ok_) ta.attribute("reason", alpha_reason_);
      tables.push_back(ta);
      csvs.emplace_back(ta, "local_exponent.csv");
    }
    // lengths
    {
      Table tl("lengths",
               "correlation lengths of the hardened density field psi and the velocity direction "
               "field u at every analysis time, read off C/C(0) averaged over the runs "
               "(C_raw averaged, divided by the mean C(0)); linear interpolation between unit shells");
      std::vector<double> step, t, lg, gf;
      for (const auto& p : points_) {
        step.push_back(static_cast<double>(p.step));
        t.push_back(p.t);
        lg.push_back(p.log_grid ? 1.0 : 0.0);
        gf.push_back(p.growth_fit ? 1.0 : 0.0);
      }
      tl.column("step", units::kDimensionless, "step of the analysis time", step)
          .column("t", units::kTime, "analysis time", t)
          .column("log_grid", units::kDimensionless, "1 if t is one of the log-spaced analysis times", lg)
          .column("growth_fit", units::kDimensionless, "1 if t is used by the growth-exponent fits", gf);
      for (bool psi : {true, false}) {
        const std::string f = psi ? "psi" : "u";
        const std::pair<const char*, int> tags[] = {{"0.25", 0}, {"0.5", 1}, {"zero", 2}};
        for (const auto& [tag, which] : tags) {
          std::vector<double> L, se;
          for (const auto& p : points_) {
            const CorrelationEnsembleResult& c = psi ? p.psi : p.u;
            const LengthScale& l = which == 0 ? c.lengths.quarter : which == 1 ? c.lengths.half : c.lengths.zero;
            L.push_back(l.length);
            se.push_back(which == 0 ? c.quarter_stderr : which == 1 ? c.half_stderr : c.zero_stderr);
          }
          const std::string what = which == 2 ? "first zero of C/C(0)" : std::string("C/C(0) = ") + tag;
          tl.column("L_" + f + "_" + tag, units::kLength, "length of " + f + " at " + what + "; NaN if not crossed", L)
              .column("L_" + f + "_" + tag + "_stderr", units::kLength, jk_def, se);
        }
        std::vector<double> c0, c0se;
        for (const auto& p : points_) {
          const CorrelationEnsembleResult& c = psi ? p.psi : p.u;
          c0.push_back(c.c0.mean);
          c0se.push_back(c.c0.standard_error);
        }
        tl.column("C0_" + f, units::kDimensionless, "C(0) of " + f + " (variance), mean over runs", c0)
            .column("C0_" + f + "_stderr", units::kDimensionless, se_def, c0se);
      }
      tl.column("vortex_density", units::kAreaDensity, "(plus + minus) / L^2: plaquettes of u with winding +-1 per area, mean over runs",
                means(points_, &TimePoint::vortex_density, false))
          .column("vortex_density_stderr", units::kAreaDensity, se_def, means(points_, &TimePoint::vortex_density, true))
          .column("vortices_plus", units::kDimensionless, "plaquettes with winding +1, mean over runs", means(points_, &TimePoint::vortex_plus, false))
          .column("vortices_minus", units::kDimensionless, "plaquettes with winding -1, mean over runs", means(points_, &TimePoint::vortex_minus, false))
          .column("plaquettes_skipped", units::kDimensionless, "plaquettes touching an empty box, mean over runs", means(points_, &TimePoint::vortex_skipped, false))
          .scalar("M", units::kDimensionless, "boxes per side of the coarse-graining lattice", M_)
          .scalar("cell_side", units::kLength, "box side a = L/M", cell_)
          .scalar("box_length", units::kLength, "box side L", box_);
      tables.push_back(tl);
      csvs.emplace_back(tl, "lengths.csv");
    }
    // porod per time
    {
      Table tp("porod",
               fmt::format("Porod exponent p of S(k) ~ k^-p at every analysis time, fitted on the "
                           "run-averaged S over k in [kl_min / L_0.25, kmax_fraction * k_max], "
                           "kl_min = {}, kmax_fraction = {}; NaN where fewer than 3 shells are in "
                           "the window", set_.porod_kl_min, set_.porod_kmax_fraction));
      std::vector<double> step, t;
      for (const auto& p : points_) { step.push_back(static_cast<double>(p.step)); t.push_back(p.t); }
      tp.column("step", units::kDimensionless, "step", step).column("t", units::kTime, "analysis time", t);
      for (bool psi : {true, false}) {
        const std::string f = psi ? "psi" : "u";
        std::vector<double> pp, se, kmin, kmax, npts;
        for (const auto& p : points_) {
          const PorodFit& fit = psi ? p.porod_psi : p.porod_u;
          pp.push_back(fit.p);
          se.push_back(psi ? p.porod_psi_error : p.porod_u_error);
          kmin.push_back(fit.k_min);
          kmax.push_back(fit.k_max);
          npts.push_back(static_cast<double>(fit.points));
        }
        tp.column("p_" + f, units::kDimensionless, "Porod exponent of " + f + " (expected " + (psi ? "3" : "4") + ")", pp)
            .column("p_" + f + "_stderr", units::kDimensionless, K_ > 1 ? jk_def : "fit standard error (one run)", se)
            .column("k_min_" + f, units::kWavenumber, "window start", kmin)
            .column("k_max_" + f, units::kWavenumber, "window end", kmax)
            .column("points_" + f, units::kDimensionless, "k shells in the window", npts);
      }
      tables.push_back(tp);
      csvs.emplace_back(tp, "porod.csv");
    }
    // velocity stats per time
    {
      Table tv("velocity_stats", "velocity distribution statistics at every analysis time (components pooled), mean over runs");
      std::vector<double> step, t, dist;
      for (const auto& p : points_) {
        step.push_back(static_cast<double>(p.step));
        t.push_back(p.t);
        dist.push_back(p.distribution ? 1.0 : 0.0);
      }
      tv.column("step", units::kDimensionless, "step", step)
          .column("t", units::kTime, "analysis time", t)
          .column("distribution_time", units::kDimensionless, "1 if t is one of analysis.distribution_times", dist)
          .column("T", units::kTemperature, "<v^2>/2", means(points_, &TimePoint::T, false))
          .column("T_stderr", units::kTemperature, se_def, means(points_, &TimePoint::T, true))
          .column("kurtosis", units::kDimensionless, "<c^4>/<c^2>^2, x and y pooled (3 for MB)", means(points_, &TimePoint::kurtosis, false))
          .column("kurtosis_stderr", units::kDimensionless, se_def, means(points_, &TimePoint::kurtosis, true))
          .column("kurtosis_x", units::kDimensionless, "<vx^4>/<vx^2>^2", means(points_, &TimePoint::kurtosis_x, false))
          .column("kurtosis_y", units::kDimensionless, "<vy^4>/<vy^2>^2", means(points_, &TimePoint::kurtosis_y, false))
          .column("tail_weight", units::kDimensionless, "P(|v_i| > 3 sqrt(T)) (0.0027 for MB)", means(points_, &TimePoint::tail, false))
          .column("tail_weight_stderr", units::kDimensionless, se_def, means(points_, &TimePoint::tail, true))
          .column("chi2_per_bin", units::kDimensionless, "Pearson chi^2 against MB per bin (bins with >= 10 expected)", means(points_, &TimePoint::chi2_per_bin, false))
          .column("chi2_per_bin_stderr", units::kDimensionless, se_def, means(points_, &TimePoint::chi2_per_bin, true));
      tables.push_back(tv);
      csvs.emplace_back(tv, "velocity_stats.csv");
    }
    // clusters
    if (clusters_) {
      Table tc("clusters", fmt::format("friends-of-friends clusters (cut = {} R1) at every analysis time, mean over runs",
                                       runs_[0].frames[0].frame.clusters.cut));
      std::vector<double> step, t;
      for (const auto& p : points_) { step.push_back(static_cast<double>(p.step)); t.push_back(p.t); }
      tc.column("step", units::kDimensionless, "step", step)
          .column("t", units::kTime, "analysis time", t)
          .column("clusters", units::kDimensionless, "number of clusters (singletons included)", means(points_, &TimePoint::n_clusters, false))
          .column("clusters_stderr", units::kDimensionless, se_def, means(points_, &TimePoint::n_clusters, true))
          .column("largest", units::kParticles, "largest cluster", means(points_, &TimePoint::largest, false))
          .column("largest_stderr", units::kParticles, se_def, means(points_, &TimePoint::largest, true))
          .column("mean_size", units::kParticles, "N / clusters", means(points_, &TimePoint::mean_size, false))
          .column("mean_size_stderr", units::kParticles, se_def, means(points_, &TimePoint::mean_size, true))
          .column("weight_mean_size", units::kParticles, "sum s^2 n_s / N", means(points_, &TimePoint::weight_mean_size, false))
          .column("weight_mean_size_stderr", units::kParticles, se_def, means(points_, &TimePoint::weight_mean_size, true));
      tables.push_back(tc);
      csvs.emplace_back(tc, "clusters.csv");
      // size distribution at the end
      std::size_t smax = 0;
      for (const auto& r : runs_) smax = std::max(smax, r.frames.back().frame.clusters.size_count.size());
      std::vector<std::vector<double>> counts;
      for (const auto& r : runs_) {
        std::vector<double> v(smax, 0.0);
        const auto& sc = r.frames.back().frame.clusters.size_count;
        for (std::size_t s = 0; s < sc.size(); ++s) v[s] = static_cast<double>(sc[s]);
        counts.push_back(std::move(v));
      }
      const CurveStats cs = ensemble_curves(counts);
      std::vector<double> size, mean, se;
      for (std::size_t s = 1; s < smax; ++s)
        if (cs.mean[s] > 0) {
          size.push_back(static_cast<double>(s));
          mean.push_back(cs.mean[s]);
          se.push_back(cs.standard_error[s]);
        }
      Table ts("cluster_sizes", "cluster size distribution at the last analysis time: number of clusters of each size, mean over runs (sizes present in some run)");
      ts.column("size", units::kParticles, "cluster size s", size)
          .column("count", units::kDimensionless, "clusters of size s, mean over runs", mean)
          .column("count_stderr", units::kDimensionless, se_def, se)
          .scalar("time", units::kTime, "the last analysis time", points_.back().t);
      tables.push_back(ts);
      csvs.emplace_back(ts, "cluster_sizes.csv");
    }
    // runs
    {
      Table tr("runs", "the runs reduced here");
      std::vector<double> idx, seed, posthoc;
      for (std::size_t k = 0; k < K_; ++k) {
        idx.push_back(static_cast<double>(k));
        seed.push_back(static_cast<double>(runs_[k].config.initial.seed));
        posthoc.push_back(runs_[k].frames_from_trajectory ? 1.0 : 0.0);
        tr.attribute(fmt::format("dir_{}", k), runs_[k].dir.string());
        tr.attribute(fmt::format("seed_{}", k), std::to_string(runs_[k].config.initial.seed));
      }
      tr.column("run", units::kDimensionless, "run index k (attribute dir_k is its directory)", idx)
          .column("seed", units::kDimensionless, "initial.seed of the run (exact value in attribute seed_k)", seed)
          .column("frames_from_trajectory", units::kDimensionless, "1 if the frames were analysed post hoc from trajectory.h5", posthoc);
      tables.push_back(tr);
      csvs.emplace_back(tr, "runs.csv");
    }
    // fits (scalars)
    {
      const HaffSummary& h = res_.haff;
      Table th("fits/haff", "Haff fit T(t) = T0/(1+t/tau)^2 of the run-averaged T(t), least squares on ln T");
      th.scalar("tau", units::kTime, "Haff time", h.fit.tau)
          .scalar("tau_stderr", units::kTime, K_ > 1 ? jk_def : "fit standard error", h.tau_error)
          .scalar("tau_fit_stderr", units::kTime, "fit standard error", h.fit.tau_stderr)
          .scalar("T0", units::kTemperature, "fitted T(0)", h.fit.T0)
          .scalar("T0_stderr", units::kTemperature, K_ > 1 ? jk_def : "fit standard error", h.T0_error)
          .scalar("t_min", units::kTime, "window start", h.window_start)
          .scalar("t_max", units::kTime, "window end", h.window_end)
          .scalar("points", units::kDimensionless, "thermo rows in the window", static_cast<double>(h.fit.points))
          .scalar("residual_rms", units::kDimensionless, "rms residual in ln T", h.fit.residual_rms)
          .scalar("ok", units::kDimensionless, "1 if the fit succeeded", h.ok ? 1.0 : 0.0)
          .attribute("window_rule", h.window_rule);
      if (!h.reason.empty()) th.attribute("reason", h.reason);
      tables.push_back(th);
      const CrossoverSummary& cs = res_.crossover;
      Table tc("fits/crossover", "crossover time t0: alpha = 1.25 on the way down, after the maximum of alpha");
      tc.scalar("t0", units::kTime, "crossover time; NaN if not found", t0)
          .scalar("t0_stderr", units::kTime, jk_def, cs.t0_error)
          .scalar("level", units::kDimensionless, "alpha level", kCrossoverLevel)
          .scalar("alpha_max", units::kDimensionless, "maximum of alpha", cs.crossover.alpha_max)
          .scalar("t_alpha_max", units::kTime, "where alpha is largest", cs.crossover.t_max)
          .scalar("found", units::kDimensionless, "1 if t0 was found", cs.found ? 1.0 : 0.0);
      if (!cs.reason.empty()) tc.attribute("reason", cs.reason);
      tables.push_back(tc);
      for (const auto& e : growth_) {
        Table tg("fits/growth/" + e.name, "growth exponent: L(t) = A t^theta, least squares of ln L on ln t over the log-spaced analysis times in the window");
        tg.scalar("theta", units::kDimensionless, "growth exponent", e.g.fit.exponent)
            .scalar("theta_stderr", units::kDimensionless, K_ > 1 ? jk_def : "fit standard error", e.g.theta_error)
            .scalar("theta_fit_stderr", units::kDimensionless, "fit standard error", e.g.fit.exponent_stderr)
            .scalar("amplitude", units::kLength, "A", e.g.fit.amplitude)
            .scalar("t_min", units::kTime, "window start", res_.growth_start)
            .scalar("t_max", units::kTime, "window end", res_.growth_end)
            .scalar("points", units::kDimensionless, "times used", static_cast<double>(e.g.fit.points))
            .scalar("ok", units::kDimensionless, "1 if the fit succeeded", e.g.ok ? 1.0 : 0.0)
            .attribute("window_rule", res_.growth_rule);
        if (!e.g.reason.empty()) tg.attribute("reason", e.g.reason);
        if (!e.g.warning.empty()) tg.attribute("warning", e.g.warning);
        tables.push_back(tg);
      }
      for (bool psi : {true, false}) {
        const PorodSummary& s = psi ? res_.porod_psi : res_.porod_u;
        Table tp(std::string("fits/porod/") + (psi ? "psi" : "u"),
                 "Porod exponent at the last analysis time, on the (run-averaged) S(k)");
        tp.scalar("p", units::kDimensionless, "S ~ k^-p", s.fit.p)
            .scalar("p_stderr", units::kDimensionless, K_ > 1 ? jk_def : "fit standard error", s.p_error)
            .scalar("p_fit_stderr", units::kDimensionless, "fit standard error", s.fit.p_stderr)
            .scalar("time", units::kTime, "the time of the fit", s.time)
            .scalar("k_min", units::kWavenumber, "window start kl_min / L_0.25", s.fit.k_min)
            .scalar("k_max", units::kWavenumber, "window end kmax_fraction * k_max", s.fit.k_max)
            .scalar("points", units::kDimensionless, "k shells used", static_cast<double>(s.fit.points))
            .scalar("late_window_mean", units::kDimensionless, "mean of the per-time p over the growth window", s.late_mean)
            .scalar("late_window_stderr", units::kDimensionless, "standard deviation / sqrt(count) of those", s.late_error)
            .scalar("late_window_points", units::kDimensionless, "times with a Porod fit in the growth window", static_cast<double>(s.late_points))
            .scalar("ok", units::kDimensionless, "1 if the fit succeeded", s.ok ? 1.0 : 0.0);
        if (!s.reason.empty()) tp.attribute("reason", s.reason);
        tables.push_back(tp);
      }
    }
    // per-time curves
    std::vector<std::pair<Table, std::string>> curve_csvs;
    for (const auto& p : points_) {
      const std::string step = fmt::format("{:012d}", p.step);
      const std::string prefix = "frames/" + step + "/";
      for (bool psi : {true, false}) {
        const std::string f = psi ? "psi" : "u";
        const CorrelationEnsembleResult& c = psi ? p.psi : p.u;
        const double L = c.lengths.quarter.length, Llat = c.lengths.quarter.lattice;
        std::vector<double> rL, kL, SL;
        for (double r : c.r) rL.push_back(r / L);
        for (double k : c.k) kL.push_back(k * L);
        for (double s : c.s) SL.push_back(s / (Llat * Llat));
        Table tc(prefix + f + "/correlation",
                 "C(r)/C(0) of " + f + ", C_raw averaged over the runs and divided by its r = 0 value; unit shells");
        tc.column("r_lattice", units::kLatticeLength, "shell centre n", c.r_lattice)
            .column("r", units::kLength, "shell centre n a", c.r)
            .column("C", units::kDimensionless, "C(r)/C(0)", c.c)
            .column("C_stderr", units::kDimensionless, "run-to-run standard error of the per-run C/C(0)" + std::string(K_ > 1 ? "" : " (NaN: one run)"), c.c_stderr)
            .column("C_raw", units::kDimensionless, "un-normalised C(r), mean over runs", c.c_raw)
            .column("r_over_L", units::kDimensionless, "r / L_0.25 (scaling variable)", rL)
            .scalar("time", units::kTime, "analysis time", p.t)
            .scalar("L_0.25", units::kLength, "C/C(0) = 0.25", c.lengths.quarter.length)
            .scalar("L_0.25_stderr", units::kLength, jk_def, c.quarter_stderr);
        tables.push_back(tc);
        curve_csvs.emplace_back(tc, "curves/" + f + "_correlation_" + step + ".csv");
        const PorodFit& pf = psi ? p.porod_psi : p.porod_u;
        Table ts(prefix + f + "/structure_factor",
                 "S(k) of " + f + " per lattice site, mean over runs; shells of width 2 pi / L");
        ts.column("k", units::kWavenumber, "shell centre 2 pi n / L", c.k)
            .column("S", units::kLatticeSites, "S(k), mean over runs (multiply by a^2 for R1^2)", c.s)
            .column("S_stderr", units::kLatticeSites, se_def, c.s_stderr)
            .column("kL", units::kDimensionless, "k L_0.25 (scaling variable)", kL)
            .column("S_over_L2", units::kDimensionless, "S / (L_0.25 / a)^2: the scaling form S/L^d with L in lattice units", SL)
            .scalar("time", units::kTime, "analysis time", p.t)
            .scalar("L_0.25", units::kLength, "C/C(0) = 0.25", L)
            .scalar("porod_p", units::kDimensionless, "Porod exponent", pf.p)
            .scalar("porod_p_stderr", units::kDimensionless, K_ > 1 ? jk_def : "fit standard error", psi ? p.porod_psi_error : p.porod_u_error);
        tables.push_back(ts);
        curve_csvs.emplace_back(ts, "curves/" + f + "_structure_factor_" + step + ".csv");
      }
      if (p.histogram) {
        const double sT = std::sqrt(p.T.mean);
        std::vector<double> v, fv, fvse, fmbv;
        for (std::size_t b = 0; b < p.c.size(); ++b) {
          v.push_back(p.c[b] * sT);
          fv.push_back(p.f_c.mean[b] / sT);
          fvse.push_back(p.f_c.standard_error[b] / sT);
          fmbv.push_back(p.f_mb_c[b] / sT);
        }
        Table th(prefix + "velocity",
                 "distribution of the velocity components (vx, vy pooled) as a density in c = v_i / "
                 "sqrt(T), each run scaled by its own T, mean over runs; the v columns are the same "
                 "density in velocity units with T the mean over runs");
        th.column("c", units::kDimensionless, "bin centre in units of sqrt(T)", p.c)
            .column("f_c", units::kDimensionless, "density of c, mean over runs", p.f_c.mean)
            .column("f_c_stderr", units::kDimensionless, se_def, p.f_c.standard_error)
            .column("f_MB_c", units::kDimensionless, "Maxwell-Boltzmann exp(-c^2/2)/sqrt(2 pi)", p.f_mb_c)
            .column("v", units::kVelocity, "c sqrt(T)", v)
            .column("f_v", units::kInverseVelocity, "f_c / sqrt(T)", fv)
            .column("f_v_stderr", units::kInverseVelocity, se_def, fvse)
            .column("f_MB_v", units::kInverseVelocity, "Maxwell-Boltzmann density at T", fmbv)
            .scalar("time", units::kTime, "analysis time", p.t)
            .scalar("T", units::kTemperature, "mean over runs", p.T.mean)
            .scalar("kurtosis", units::kDimensionless, "mean over runs", p.kurtosis.mean)
            .scalar("kurtosis_stderr", units::kDimensionless, se_def, p.kurtosis.standard_error)
            .scalar("tail_weight", units::kDimensionless, "P(|v_i| > 3 sqrt(T)), mean over runs", p.tail.mean)
            .scalar("tail_weight_stderr", units::kDimensionless, se_def, p.tail.standard_error)
            .scalar("distribution_time", units::kDimensionless, "1 if one of analysis.distribution_times", p.distribution ? 1.0 : 0.0);
        tables.push_back(th);
        curve_csvs.emplace_back(th, "curves/velocity_" + step + ".csv");
      }
    }

    fs::create_directories(out_ / "curves");
    // Every output is written before any is replaced (CommitGroup): a failure (a full disk)
    // leaves the previous reduction whole.
    CommitGroup outputs;
    for (const auto& [t, name] : csvs) write_csv(out_ / name, t);
    for (const auto& [t, name] : curve_csvs) write_csv(out_ / name, t);
    Attributes attrs = {{"granmd_version", kVersion},
                        {"git_revision", kGitRevision},
                        {"kind", kind_},
                        {"runs", std::to_string(K_)},
                        {"config_toml", runs_[0].config_toml},
                        {"units", units::kStatement},
                        {"definition",
                         "granmd run/ensemble reduction (docs/analysis.md): curves averaged over "
                         "the runs, fitted numbers in fits/, per-time curves in frames/<step>/; "
                         "summary.json holds the fitted numbers"}};
    std::vector<std::string> dirs, seeds;
    for (const auto& r : runs_) {
      dirs.push_back(r.dir.string());
      seeds.push_back(std::to_string(r.config.initial.seed));
    }
    attrs.emplace_back("run_dirs", join_fields(dirs, "\n"));
    attrs.emplace_back("seeds", join_fields(seeds, ","));
    write_hdf5(out_ / "analysis.h5", tables, attrs);
    write_json(out_ / "summary.json", res_.summary);
    const std::vector<fs::path> written = outputs.targets();
    outputs.commit();
    remove_stale_curves(written);
    res_.runs = K_;
    res_.out_dir = out_;
  }

  // curves/ files of an earlier reduction that this one did not write (other analysis times).
  void remove_stale_curves(const std::vector<fs::path>& written) const {
    std::error_code ec;
    std::vector<fs::path> stale;
    for (const auto& entry : fs::directory_iterator(out_ / "curves", ec)) {
      if (std::find(written.begin(), written.end(), entry.path()) == written.end())
        stale.push_back(entry.path());
    }
    for (const fs::path& p : stale) fs::remove(p, ec);
  }

  const std::vector<RunInput>& runs_;
  fs::path out_;
  std::string kind_;
  std::size_t K_;
  ReduceSettings set_;
  RunReduction res_;
  // temperature
  std::vector<double> t_;
  std::vector<std::vector<double>> T_runs_, kurt_runs_;
  std::vector<double> T_mean_, T_se_, kurt_mean_, kurt_se_, T_ratio_, T_ratio_se_;
  double T0_se_ = nan;
  LocalExponent alpha_;
  std::vector<double> alpha_se_;
  bool alpha_ok_ = false;
  std::string alpha_reason_;
  // frames
  std::vector<TimePoint> points_;
  bool clusters_ = false;
  double box_ = nan, cell_ = nan;
  int M_ = 0;
  std::size_t N_ = 0;
  std::vector<GrowthEntry> growth_;
};

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

RunReduction reduce_runs(const std::vector<RunInput>& runs, const fs::path& out_dir,
                         const std::string& kind, Clock::time_point started) {
  return Reducer(runs, out_dir, kind).run(since(started));
}

}  // namespace

std::vector<std::string> reduction_outputs() {
  return {"analysis.h5",        "summary.json",      "temperature.csv", "local_exponent.csv",
          "lengths.csv",        "porod.csv",         "velocity_stats.csv", "clusters.csv",
          "cluster_sizes.csv",  "runs.csv",          "curves",          "analysis_posthoc"};
}

RunReduction reduce_run_directory(const fs::path& run_dir, const ReductionOptions& options) {
  const auto started = Clock::now();
  check_overrides(options);
  std::vector<RunInput> runs;
  runs.push_back(load_run(run_dir, run_dir / "analysis", true, options));
  return reduce_runs(runs, run_dir, "run", started);
}

RunReduction reduce_run_from_trajectory(const fs::path& run_dir, const fs::path& out_dir,
                                        const ReductionOptions& options) {
  const auto started = Clock::now();
  check_overrides(options, /*posthoc=*/true);
  require_run_dir(run_dir);
  const fs::path frames_dir = out_dir / "analysis";
  analyse_trajectory(run_dir, frames_dir, options.overrides);
  std::vector<RunInput> runs;
  runs.push_back(load_run(run_dir, frames_dir, false, options));
  runs.back().frames_from_trajectory = true;
  return reduce_runs(runs, out_dir, "run", started);
}

RunReduction reduce_ensemble(const std::vector<fs::path>& run_dirs, const fs::path& out_dir,
                             const ReductionOptions& options) {
  const auto started = Clock::now();
  if (run_dirs.empty())
    throw InputError("reduce_ensemble: empty run list; give at least one run directory");
  check_overrides(options);
  for (const fs::path& d : run_dirs) {
    std::error_code ec;
    if (fs::exists(out_dir, ec) && fs::exists(d, ec) && fs::equivalent(out_dir, d, ec))
      throw InputError(fmt::format("--out {} is one of the runs; the ensemble's outputs would "
                                   "overwrite that run's own reduction (choose another directory)",
                                   out_dir.string()));
  }
  std::vector<RunInput> runs;
  for (const fs::path& d : run_dirs) runs.push_back(load_run(d, d / "analysis", true, options));
  check_same_configuration(runs);
  check_same_times(runs);
  return reduce_runs(runs, out_dir, "ensemble", started);
}

}  // namespace granmd::analysis
