// The tables of a reduction (reduction_state.hpp): analysis.h5 holds them all, each with units
// and definitions (units.hpp); most are also written as CSV files (run_layout.hpp). The per-time
// tables walk the observables' descriptions (observables.hpp).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granmd/analysis/reduction_state.hpp"
#include "granmd/core/units.hpp"

namespace granmd::analysis::reduction {

namespace {

// The value of alpha at time t, interpolated linearly in ln t on alpha's grid; NaN outside it.
double interpolate_log(const LocalExponent& a, double t) {
  if (!(t > 0) || a.t.size() < 2) return nan;
  const double s = std::log(t);
  const double s0 = std::log(a.t.front()), s1 = std::log(a.t.back());
  if (s < s0 - 1e-12 || s > s1 + 1e-12) return nan;
  const double x = (s - s0) / a.step;
  auto j =
      static_cast<std::size_t>(std::clamp(std::floor(x), 0.0, static_cast<double>(a.t.size() - 2)));
  const double w = std::clamp(x - static_cast<double>(j), 0.0, 1.0);
  return a.alpha[j] * (1 - w) + a.alpha[j + 1] * w;
}

// One value per analysis time.
template <int D, class F>
std::vector<double> per_time(const Reduction<D>& r, F&& value) {
  std::vector<double> v;
  for (const auto& p : r.points) v.push_back(value(p));
  return v;
}

template <int D>
std::vector<double> steps(const Reduction<D>& r) {
  return per_time(r, [](const auto& p) { return static_cast<double>(p.step); });
}
template <int D>
std::vector<double> times(const Reduction<D>& r) {
  return per_time(r, [](const auto& p) { return p.t; });
}

// The columns of a list of frame scalars (mean over runs, and its run-to-run error where the
// description asks for one); `stats` picks the list's statistics from a time point.
template <int D, std::size_t N, class Stats>
void scalar_columns(Table& t, const Reduction<D>& r, const std::array<FrameNumber<D>, N>& list,
                    Stats&& stats, std::string_view reduced = {}) {
  for (std::size_t s = 0; s < N; ++s) {
    const FrameNumber<D>& d = list[s];
    const std::string name(d.reduced_name());
    t.column(name, std::string(d.units), std::string(d.definition) + std::string(reduced),
             per_time(r, [&](const auto& p) { return stats(p)[s].mean; }));
    if (d.table_stderr)
      t.column(name + "_stderr", std::string(d.units), r.run_to_run(),
               per_time(r, [&](const auto& p) { return stats(p)[s].standard_error; }));
  }
}

template <int D>
Table temperature_table(const Reduction<D>& r) {
  const Temperature& T = r.temperature;
  const bool bare = r.runs[0].bare;
  Table tt("temperature",
           bare ? fmt::format("granular temperature T(t) = {} from the velocities of the "
                              "trajectory's frames (a bare trajectory: no thermo.csv, so alpha, t0 "
                              "and tau are skipped)",
                              DimensionWords<D>::temperature)
                : fmt::format("granular temperature T(t) = {} from thermo.csv (rows with t >= 0), "
                              "averaged over the runs",
                              DimensionWords<D>::temperature));
  std::vector<double> alpha_i, alpha_se_i, tt0;
  LocalExponent se_curve = T.alpha;
  if (T.alpha.ok) se_curve.alpha = T.alpha_stderr;
  for (double t : T.t) {
    alpha_i.push_back(T.alpha.ok ? interpolate_log(T.alpha, t) : nan);
    alpha_se_i.push_back(T.alpha.ok ? interpolate_log(se_curve, t) : nan);
    tt0.push_back(t / r.t0());
  }
  tt.column("t", units::kTime, "time since friction was switched on", T.t)
      .column("t_over_t0", units::kDimensionless, "t / t0 (NaN if t0 was not found)", tt0)
      .column("T", units::kTemperature, "mean over runs of T(t)", T.T_mean)
      .column("T_stderr", units::kTemperature, r.run_to_run(), T.T_stderr)
      .column("T_over_T0", units::kDimensionless,
              "T(t) / T(0), the paper's reduced temperature (ratio of the run means)", T.T_ratio)
      .column("T_over_T0_stderr", units::kDimensionless, r.jackknifed(), T.T_ratio_stderr)
      .column("alpha", units::kDimensionless,
              "local exponent -dlnT/dlnt (local_exponent.csv) interpolated linearly in ln t; NaN "
              "outside its grid",
              alpha_i)
      .column("alpha_stderr", units::kDimensionless, r.jackknifed() + ", interpolated", alpha_se_i)
      .column("kurtosis_vx", units::kDimensionless,
              bare ? "<vx^4>/<vx^2>^2 of the frame's velocities"
                   : "<vx^4>/<vx^2>^2 from thermo.csv, mean over runs",
              T.kurtosis_mean)
      .column("kurtosis_vx_stderr", units::kDimensionless, r.run_to_run(), T.kurtosis_stderr)
      .scalar("T0", units::kTemperature, "T at t = 0", r.result.T0)
      .scalar("t0", units::kTime, "crossover time (alpha = 1.25 on the way down); NaN if not found",
              r.t0())
      .scalar("tau", units::kTime, "Haff time of the fit T0/(1+t/tau)^2", r.result.haff.fit.tau);
  return tt;
}

template <int D>
Table local_exponent_table(const Reduction<D>& r) {
  const Temperature& T = r.temperature;
  const CrossoverSummary& cs = r.result.crossover;
  Table ta("local_exponent",
           "alpha(t) = -d ln T / d ln t of the run-averaged T(t): ln T resampled on a uniform ln t "
           "grid of step 0.02, least-squares slope over a centred window of +-0.1 in ln t");
  const std::vector<double> none;
  ta.column("t", units::kTime, "grid time", T.alpha.ok ? T.alpha.t : none)
      .column("alpha", units::kDimensionless, "local exponent", T.alpha.ok ? T.alpha.alpha : none)
      .column("alpha_stderr", units::kDimensionless, r.jackknifed(),
              T.alpha.ok ? T.alpha_stderr : none)
      .scalar("window", units::kDimensionless, "half width of the window in ln t",
              kAlphaParams.window)
      .scalar("step", units::kDimensionless, "grid step in ln t", kAlphaParams.step)
      .scalar("alpha_max", units::kDimensionless, "global maximum of alpha", cs.crossover.alpha_max)
      .scalar("t_alpha_max", units::kTime, "where alpha is largest", cs.crossover.t_max)
      .scalar("t0", units::kTime, "alpha = 1.25 after the maximum; NaN if not found", r.t0())
      .scalar("t0_stderr", units::kTime, r.jackknifed(), cs.t0_error);
  if (!T.alpha.ok) ta.attribute("reason", T.alpha.reason);
  return ta;
}

template <int D>
Table lengths_table(const Reduction<D>& r) {
  Table tl("lengths",
           "correlation lengths of the hardened density field psi and the velocity direction "
           "field u at every analysis time, read off C/C(0) averaged over the runs "
           "(C_raw averaged, divided by the mean C(0)); linear interpolation between unit shells");
  tl.column("step", units::kDimensionless, "step of the analysis time", steps(r))
      .column("t", units::kTime, "analysis time", times(r))
      .column("log_grid", units::kDimensionless,
              r.runs[0].bare ? "1 for every frame of a bare trajectory (each may be fitted)"
                             : "1 if t is one of the log-spaced analysis times",
              per_time(r, [](const auto& p) { return p.log_grid ? 1.0 : 0.0; }))
      .column("growth_fit", units::kDimensionless, "1 if t is used by the growth-exponent fits",
              per_time(r, [](const auto& p) { return p.growth_fit ? 1.0 : 0.0; }));
  for (std::size_t f = 0; f < kFields<D>.size(); ++f) {
    const std::string name(kFields<D>[f].name);
    for (const LengthDescription& ld : kLengths) {
      const std::string column = "L_" + name + "_" + std::string(ld.tag);
      tl.column(column, units::kLength,
                "length of " + name + " at " + std::string(ld.crossing) + "; NaN if not crossed",
                per_time(r, [&](const auto& p) { return (p.field[f].c.lengths.*ld.scale).length; }))
          .column(column + "_stderr", units::kLength, r.jackknifed(),
                  per_time(r, [&](const auto& p) { return p.field[f].c.*ld.standard_error; }));
    }
    tl.column("C0_" + name, units::kDimensionless,
              "C(0) of " + name + " (variance), mean over runs",
              per_time(r, [&](const auto& p) { return p.field[f].c.c0.mean; }))
        .column("C0_" + name + "_stderr", units::kDimensionless, r.run_to_run(),
                per_time(r, [&](const auto& p) { return p.field[f].c.c0.standard_error; }));
  }
  // the table's definition does not say "mean over runs" (its lengths are jackknifed), so the
  // vortex columns do
  scalar_columns(
      tl, r, kVortexScalars<D>, [](const auto& p) -> const auto& { return p.vortices; },
      ", mean over runs");
  tl.scalar("M", units::kDimensionless, "boxes per side of the coarse-graining lattice", r.M)
      .scalar("cell_side", units::kLength, "box side a = L/M", r.cell)
      .scalar("box_length", units::kLength, "box side L", r.box);
  return tl;
}

template <int D>
Table porod_table(const Reduction<D>& r) {
  Table tp("porod",
           fmt::format("Porod exponent p of S(k) ~ k^-p at every analysis time, fitted on the "
                       "run-averaged S over k in [kl_min / L_0.25, kmax_fraction * k_max], "
                       "kl_min = {}, kmax_fraction = {}; NaN where fewer than 3 shells are in "
                       "the window",
                       r.settings.porod_kl_min, r.settings.porod_kmax_fraction));
  tp.column("step", units::kDimensionless, "step", steps(r))
      .column("t", units::kTime, "analysis time", times(r));
  for (std::size_t f = 0; f < kFields<D>.size(); ++f) {
    const std::string name(kFields<D>[f].name);
    auto fit = [f](const auto& p) -> const PorodFit& { return p.field[f].porod; };
    tp.column("p_" + name, units::kDimensionless,
              fmt::format("Porod exponent of {} (expected {})", name, kFields<D>[f].expected_porod),
              per_time(r, [&](const auto& p) { return fit(p).p; }))
        .column("p_" + name + "_stderr", units::kDimensionless,
                r.K > 1 ? r.jackknifed() : "fit standard error (one run)",
                per_time(r, [&](const auto& p) { return p.field[f].porod_error; }))
        .column("k_min_" + name, units::kWavenumber, "window start",
                per_time(r, [&](const auto& p) { return fit(p).k_min; }))
        .column("k_max_" + name, units::kWavenumber, "window end",
                per_time(r, [&](const auto& p) { return fit(p).k_max; }))
        .column("points_" + name, units::kDimensionless, "k shells in the window",
                per_time(r, [&](const auto& p) { return static_cast<double>(fit(p).points); }));
  }
  return tp;
}

template <int D>
Table velocity_stats_table(const Reduction<D>& r) {
  Table tv("velocity_stats",
           "velocity distribution statistics at every analysis time (components pooled), mean over "
           "runs");
  tv.column("step", units::kDimensionless, "step", steps(r))
      .column("t", units::kTime, "analysis time", times(r))
      .column("distribution_time", units::kDimensionless,
              "1 if t is one of analysis.distribution_times",
              per_time(r, [](const auto& p) { return p.distribution ? 1.0 : 0.0; }));
  scalar_columns(
      tv, r, kVelocityScalars<D>, [](const auto& p) -> const auto& { return p.velocity; });
  return tv;
}

template <int D>
Table clusters_table(const Reduction<D>& r) {
  Table tc("clusters",
           fmt::format(
               "friends-of-friends clusters (cut = {} R1) at every analysis time, mean over runs",
               r.runs[0].frames[0].frame.clusters.cut));
  tc.column("step", units::kDimensionless, "step", steps(r))
      .column("t", units::kTime, "analysis time", times(r));
  scalar_columns(
      tc, r, kClusterScalars<D>, [](const auto& p) -> const auto& { return p.cluster; });
  return tc;
}

// The size distribution at the last time: clusters of each size present in some run.
template <int D>
Table cluster_sizes_table(const Reduction<D>& r) {
  std::size_t smax = 0;
  for (const auto& run : r.runs)
    smax = std::max(smax, run.frames.back().frame.clusters.size_count.size());
  std::vector<std::vector<double>> counts;
  for (const auto& run : r.runs) {
    std::vector<double> v(smax, 0.0);
    const auto& sc = run.frames.back().frame.clusters.size_count;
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
  Table ts("cluster_sizes",
           "cluster size distribution at the last analysis time: number of clusters of each size, "
           "mean over runs (sizes present in some run)");
  ts.column("size", units::kParticles, "cluster size s", size)
      .column("count", units::kDimensionless, "clusters of size s, mean over runs", mean)
      .column("count_stderr", units::kDimensionless, r.run_to_run(), se)
      .scalar("time", units::kTime, "the last analysis time", r.points.back().t);
  return ts;
}

template <int D>
Table runs_table(const Reduction<D>& r) {
  Table tr("runs", "the runs reduced here");
  std::vector<double> idx, seed, posthoc;
  for (std::size_t k = 0; k < r.K; ++k) {
    idx.push_back(static_cast<double>(k));
    seed.push_back(static_cast<double>(r.runs[k].config.initial.seed));
    posthoc.push_back(r.runs[k].frames_from_trajectory ? 1.0 : 0.0);
    tr.attribute(fmt::format("dir_{}", k), r.runs[k].dir.string());
    tr.attribute(fmt::format("seed_{}", k), std::to_string(r.runs[k].config.initial.seed));
  }
  tr.column("run", units::kDimensionless, "run index k (attribute dir_k is its directory)", idx)
      .column("seed", units::kDimensionless,
              "initial.seed of the run (exact value in attribute seed_k)", seed)
      .column("frames_from_trajectory", units::kDimensionless,
              "1 if the frames were analysed post hoc from trajectory.h5", posthoc);
  return tr;
}

template <int D>
void fit_tables(const Reduction<D>& r, std::vector<Table>& tables) {
  const HaffSummary& h = r.result.haff;
  Table th("fits/haff",
           "Haff fit T(t) = T0/(1+t/tau)^2 of the run-averaged T(t), least squares on ln T");
  th.scalar("tau", units::kTime, "Haff time", h.fit.tau)
      .scalar("tau_stderr", units::kTime, r.fit_or_jackknife(), h.tau_error)
      .scalar("tau_fit_stderr", units::kTime, "fit standard error", h.fit.tau_stderr)
      .scalar("T0", units::kTemperature, "fitted T(0)", h.fit.T0)
      .scalar("T0_stderr", units::kTemperature, r.fit_or_jackknife(), h.T0_error)
      .scalar("t_min", units::kTime, "window start", h.window_start)
      .scalar("t_max", units::kTime, "window end", h.window_end)
      .scalar("points", units::kDimensionless, "thermo rows in the window",
              static_cast<double>(h.fit.points))
      .scalar("residual_rms", units::kDimensionless, "rms residual in ln T", h.fit.residual_rms)
      .scalar("ok", units::kDimensionless, "1 if the fit succeeded", h.ok ? 1.0 : 0.0)
      .attribute("window_rule", h.window_rule);
  if (!h.reason.empty()) th.attribute("reason", h.reason);
  tables.push_back(th);
  const CrossoverSummary& cs = r.result.crossover;
  Table tc("fits/crossover",
           "crossover time t0: alpha = 1.25 on the way down, after the maximum of alpha");
  tc.scalar("t0", units::kTime, "crossover time; NaN if not found", r.t0())
      .scalar("t0_stderr", units::kTime, r.jackknifed(), cs.t0_error)
      .scalar("level", units::kDimensionless, "alpha level", kCrossoverLevel)
      .scalar("alpha_max", units::kDimensionless, "maximum of alpha", cs.crossover.alpha_max)
      .scalar("t_alpha_max", units::kTime, "where alpha is largest", cs.crossover.t_max)
      .scalar("found", units::kDimensionless, "1 if t0 was found", cs.found ? 1.0 : 0.0);
  if (!cs.reason.empty()) tc.attribute("reason", cs.reason);
  tables.push_back(tc);
  for (const auto& e : r.growth) {
    Table tg("fits/growth/" + e.name(),
             "growth exponent: L(t) = A t^theta, least squares of ln L on ln t over the log-spaced "
             "analysis times in the window");
    tg.scalar("theta", units::kDimensionless, "growth exponent", e.g.fit.exponent)
        .scalar("theta_stderr", units::kDimensionless, r.fit_or_jackknife(), e.g.theta_error)
        .scalar("theta_fit_stderr", units::kDimensionless, "fit standard error",
                e.g.fit.exponent_stderr)
        .scalar("amplitude", units::kLength, "A", e.g.fit.amplitude)
        .scalar("t_min", units::kTime, "window start", r.result.growth_start)
        .scalar("t_max", units::kTime, "window end", r.result.growth_end)
        .scalar("points", units::kDimensionless, "times used", static_cast<double>(e.g.fit.points))
        .scalar("ok", units::kDimensionless, "1 if the fit succeeded", e.g.ok ? 1.0 : 0.0)
        .attribute("window_rule", r.result.growth_rule);
    if (!e.g.reason.empty()) tg.attribute("reason", e.g.reason);
    if (!e.g.warning.empty()) tg.attribute("warning", e.g.warning);
    tables.push_back(tg);
  }
  for (std::size_t f = 0; f < kFields<D>.size(); ++f) {
    const PorodSummary& s = f == kPsi ? r.result.porod_psi : r.result.porod_u;
    Table tp("fits/porod/" + std::string(kFields<D>[f].name),
             "Porod exponent at the last analysis time, on the (run-averaged) S(k)");
    tp.scalar("p", units::kDimensionless, "S ~ k^-p", s.fit.p)
        .scalar("p_stderr", units::kDimensionless, r.fit_or_jackknife(), s.p_error)
        .scalar("p_fit_stderr", units::kDimensionless, "fit standard error", s.fit.p_stderr)
        .scalar("time", units::kTime, "the time of the fit", s.time)
        .scalar("k_min", units::kWavenumber, "window start kl_min / L_0.25", s.fit.k_min)
        .scalar("k_max", units::kWavenumber, "window end kmax_fraction * k_max", s.fit.k_max)
        .scalar("points", units::kDimensionless, "k shells used", static_cast<double>(s.fit.points))
        .scalar("late_window_mean", units::kDimensionless,
                "mean of the per-time p over the growth window", s.late_mean)
        .scalar("late_window_stderr", units::kDimensionless,
                "standard deviation / sqrt(count) of those", s.late_error)
        .scalar("late_window_points", units::kDimensionless,
                "times with a Porod fit in the growth window", static_cast<double>(s.late_points))
        .scalar("ok", units::kDimensionless, "1 if the fit succeeded", s.ok ? 1.0 : 0.0);
    if (!s.reason.empty()) tp.attribute("reason", s.reason);
    tables.push_back(tp);
  }
}

// C(r) and S(k) of each field, and the velocity histogram where there is one, at one time.
template <int D>
void curve_tables(const Reduction<D>& r, const TimePoint<D>& p, Outputs& out) {
  const std::string step = fmt::format("{:012d}", p.step);
  const std::string prefix = "frames/" + step + "/";
  for (std::size_t f = 0; f < kFields<D>.size(); ++f) {
    const std::string name(kFields<D>[f].name);
    const CorrelationEnsembleResult& c = p.field[f].c;
    const double L = c.lengths.quarter.length, Llat = c.lengths.quarter.lattice;
    std::vector<double> rL, kL, SL;
    for (double x : c.r) rL.push_back(x / L);
    for (double k : c.k) kL.push_back(k * L);
    const double Ld = D == 2 ? Llat * Llat : Llat * Llat * Llat;  // (L / a)^d
    for (double s : c.s) SL.push_back(s / Ld);
    Table tc(prefix + name + "/correlation",
             "C(r)/C(0) of " + name +
                 ", C_raw averaged over the runs and divided by its r = 0 value; unit shells");
    tc.column("r_lattice", units::kLatticeLength, "shell centre n", c.r_lattice)
        .column("r", units::kLength, "shell centre n a", c.r)
        .column("C", units::kDimensionless, "C(r)/C(0)", c.c)
        .column("C_stderr", units::kDimensionless,
                "run-to-run standard error of the per-run C/C(0)" +
                    std::string(r.K > 1 ? "" : " (NaN: one run)"),
                c.c_stderr)
        .column("C_raw", units::kDimensionless, "un-normalised C(r), mean over runs", c.c_raw)
        .column("r_over_L", units::kDimensionless, "r / L_0.25 (scaling variable)", rL)
        .scalar("time", units::kTime, "analysis time", p.t)
        .scalar("L_0.25", units::kLength, "C/C(0) = 0.25", c.lengths.quarter.length)
        .scalar("L_0.25_stderr", units::kLength, r.jackknifed(), c.quarter_stderr);
    out.tables.push_back(tc);
    out.csv_files.emplace_back(tc, fmt::format("curves/{}_correlation_{}.csv", name, step));
    Table ts(prefix + name + "/structure_factor",
             "S(k) of " + name + " per lattice site, mean over runs; shells of width 2 pi / L");
    ts.column("k", units::kWavenumber, "shell centre 2 pi n / L", c.k)
        .column("S", units::kLatticeSites,
                fmt::format("S(k), mean over runs (multiply by a^{0} for R1^{0})", D), c.s)
        .column("S_stderr", units::kLatticeSites, r.run_to_run(), c.s_stderr)
        .column("kL", units::kDimensionless, "k L_0.25 (scaling variable)", kL)
        .column(
            fmt::format("S_over_L{}", D), units::kDimensionless,
            fmt::format("S / (L_0.25 / a)^{}: the scaling form S/L^d with L in lattice units", D),
            SL)
        .scalar("time", units::kTime, "analysis time", p.t)
        .scalar("L_0.25", units::kLength, "C/C(0) = 0.25", L)
        .scalar("porod_p", units::kDimensionless, "Porod exponent", p.field[f].porod.p)
        .scalar("porod_p_stderr", units::kDimensionless, r.fit_or_jackknife(),
                p.field[f].porod_error);
    out.tables.push_back(ts);
    out.csv_files.emplace_back(ts, fmt::format("curves/{}_structure_factor_{}.csv", name, step));
  }
  if (!p.histogram) return;
  constexpr std::size_t kT = index_of(kVelocityScalars<D>, "T"),
                        kKurtosis = index_of(kVelocityScalars<D>, "kurtosis"),
                        kTail = index_of(kVelocityScalars<D>, "tail_weight");
  static_assert(kT < kVelocityScalars<D>.size() && kKurtosis < kVelocityScalars<D>.size() &&
                kTail < kVelocityScalars<D>.size());
  const double sT = std::sqrt(p.velocity[kT].mean);
  std::vector<double> v, fv, fvse, fmbv;
  for (std::size_t b = 0; b < p.c.size(); ++b) {
    v.push_back(p.c[b] * sT);
    fv.push_back(p.f_c.mean[b] / sT);
    fvse.push_back(p.f_c.standard_error[b] / sT);
    fmbv.push_back(p.f_mb_c[b] / sT);
  }
  Table th(prefix + "velocity",
           fmt::format("distribution of the velocity components ({} pooled) as a density in c = "
                       "v_i / sqrt(T), each run scaled by its own T, mean over runs; the v columns "
                       "are the same density in velocity units with T the mean over runs",
                       DimensionWords<D>::components));
  th.column("c", units::kDimensionless, "bin centre in units of sqrt(T)", p.c)
      .column("f_c", units::kDimensionless, "density of c, mean over runs", p.f_c.mean)
      .column("f_c_stderr", units::kDimensionless, r.run_to_run(), p.f_c.standard_error)
      .column("f_MB_c", units::kDimensionless, "Maxwell-Boltzmann exp(-c^2/2)/sqrt(2 pi)", p.f_mb_c)
      .column("v", units::kVelocity, "c sqrt(T)", v)
      .column("f_v", units::kInverseVelocity, "f_c / sqrt(T)", fv)
      .column("f_v_stderr", units::kInverseVelocity, r.run_to_run(), fvse)
      .column("f_MB_v", units::kInverseVelocity, "Maxwell-Boltzmann density at T", fmbv)
      .scalar("time", units::kTime, "analysis time", p.t)
      .scalar("T", units::kTemperature, "mean over runs", p.velocity[kT].mean)
      .scalar("kurtosis", units::kDimensionless, "mean over runs", p.velocity[kKurtosis].mean)
      .scalar("kurtosis_stderr", units::kDimensionless, r.run_to_run(),
              p.velocity[kKurtosis].standard_error)
      .scalar("tail_weight", units::kDimensionless, "P(|v_i| > 3 sqrt(T)), mean over runs",
              p.velocity[kTail].mean)
      .scalar("tail_weight_stderr", units::kDimensionless, r.run_to_run(),
              p.velocity[kTail].standard_error)
      .scalar("distribution_time", units::kDimensionless, "1 if one of analysis.distribution_times",
              p.distribution ? 1.0 : 0.0);
  out.tables.push_back(th);
  out.csv_files.emplace_back(th, "curves/velocity_" + step + ".csv");
}

}  // namespace

template <int D>
Outputs reduction_tables(const Reduction<D>& r) {
  Outputs out;
  auto both = [&](Table t, const std::string& file) {
    out.tables.push_back(t);
    out.csv_files.emplace_back(std::move(t), file);
  };
  both(temperature_table(r), "temperature.csv");
  both(local_exponent_table(r), "local_exponent.csv");
  both(lengths_table(r), "lengths.csv");
  both(porod_table(r), "porod.csv");
  both(velocity_stats_table(r), "velocity_stats.csv");
  if (r.clusters) {
    both(clusters_table(r), "clusters.csv");
    both(cluster_sizes_table(r), "cluster_sizes.csv");
  }
  both(runs_table(r), "runs.csv");
  fit_tables(r, out.tables);
  for (const auto& p : r.points) curve_tables(r, p, out);
  return out;
}

template Outputs reduction_tables<2>(const Reduction<2>&);
template Outputs reduction_tables<3>(const Reduction<3>&);

}  // namespace granmd::analysis::reduction
