// summary.json of a reduction (reduction_state.hpp): the fitted numbers, each with its error,
// window and rule; the frame scalars at the distribution times and at the end, as the
// observables' descriptions (observables.hpp) say.
#include <cmath>

#include <fmt/format.h>

#include "granmd/analysis/reduction_state.hpp"
#include "granmd/io/run_layout.hpp"
#include "granmd/version.hpp"

namespace granmd::analysis::reduction {

namespace {

Json window(double a, double b) { return Json(std::vector<double>{a, b}); }

// The scalars of `list` that summary.json shows, from their statistics at one time.
template <int D, std::size_t N>
void put_scalars(Json& o, const std::array<FrameNumber<D>, N>& list,
                 const FrameScalarStats<N>& stats) {
  for (std::size_t s = 0; s < N; ++s) {
    const FrameNumber<D>& d = list[s];
    if (d.summary == InSummary::no) continue;
    const std::string name(d.reduced_name());
    o[name] = stats[s].mean;
    if (d.summary == InSummary::value_and_stderr) o[name + "_stderr"] = stats[s].standard_error;
    if (!d.summary_definition.empty()) o[name + "_definition"] = std::string(d.summary_definition);
  }
}

template <int D>
Json runs_and_system(const Reduction<D>& r, Json j) {
  const Config& c = r.runs[0].config;
  Json runs = Json::array();
  for (const auto& run : r.runs) {
    Json o = Json::object();
    o["dir"] = run.dir.string();
    o["seed"] = static_cast<unsigned long long>(run.config.initial.seed);
    o["frames_dir"] = run.frames_dir.string();
    o["frames_from_trajectory"] = run.frames_from_trajectory;
    runs.push_back(o);
  }
  j["run_count"] = r.K;
  j["runs"] = runs;
  j["errors"] = r.K > 1 ? fmt::format(
                              "standard errors over the K = {} runs: run-to-run for averaged "
                              "quantities, jackknife for derived ones (L, tau, t0, theta, p)",
                              r.K)
                        : "one run: run-to-run errors are null; fitted numbers carry the fit's "
                          "standard error";
  Json sys = Json::object();
  sys["dimension"] = D;
  sys["N"] = r.N;
  sys["box_length"] = r.box;
  const double volume = D == 2 ? r.box * r.box : r.box * r.box * r.box;  // L^d
  sys["number_density"] = static_cast<double>(r.N) / volume;
  // A bare trajectory's file says nothing of friction, time step or run length.
  const bool bare = r.runs[0].bare;
  sys["mu"] = bare ? Json(nullptr) : Json(c.law_number("friction.mu"));
  sys["dt"] = bare ? Json(nullptr) : Json(c.integrator.dt);
  sys["duration"] = bare ? Json(nullptr) : Json(c.run.duration);
  // the elastic stage before t = 0: the report's second reading of the time origin needs it
  sys["relax_time"] = bare ? Json(nullptr) : Json(c.initial.relax_time);
  sys["lattice_M"] = r.M;
  sys["cell_side"] = r.cell;
  j["system"] = sys;
  j["analysis_times"] = r.points.size();
  j["thermo_rows"] = r.temperature.t.size();
  return j;
}

// Haff's law tested by its exponent: the free-p fit, its errors, the shifted windows.
Json haff_exponent_json(const HaffSummary& h) {
  const HaffExponentFit& f = h.exponent;
  Json e = Json::object();
  e["law"] = "T(t) = T0 / (1 + t/tau)^p, p free, least squares on ln T; Haff: p = 2";
  e["ok"] = f.ok;
  if (!f.ok) {
    e["reason"] = f.reason;
    return e;
  }
  e["p"] = f.p;
  e["p_stderr"] = h.p_error;
  e["p_fit_stderr"] = f.p_stderr;
  e["p_systematic"] = h.p_systematic;
  e["p_total_stderr"] = std::hypot(h.p_error, h.p_systematic);
  e["tau"] = f.tau;
  e["tau_fit_stderr"] = f.tau_stderr;
  e["T0"] = f.T0;
  e["residual_rms_lnT"] = f.residual_rms;
  e["tau_p2_systematic"] = h.tau_systematic;
  e["systematic_rule"] =
      "largest |change| of p (and of the p = 2 fit's tau) over the windows whose start moves by "
      "10 % and 20 % of the window's length and whose end moves back by 20 %";
  Json shifted = Json::array();
  for (const auto& w : h.shifted)
    shifted.push_back({{"window", {w.start, w.end}}, {"p", w.p}, {"tau_p2", w.tau}});
  e["shifted_windows"] = shifted;
  return e;
}

template <int D>
Json haff_json(const Reduction<D>& r) {
  const HaffSummary& h = r.result.haff;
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
  haff["stderr_method"] = r.stderr_method();
  if (h.ok) haff["exponent"] = haff_exponent_json(h);
  return haff;
}

template <int D>
Json crossover_json(const Reduction<D>& r) {
  const CrossoverSummary& cs = r.result.crossover;
  Json co = Json::object();
  co["found"] = cs.found;
  if (!cs.reason.empty()) co["reason"] = cs.reason;
  co["t0"] = r.t0();
  co["t0_stderr"] = cs.t0_error;
  co["level"] = kCrossoverLevel;
  co["rule"] =
      "t0: first time after the global maximum of alpha(t) = -dlnT/dlnt where alpha falls "
      "through 1.25 (the crossing on the way down), alpha from the run-averaged T(t), "
      "least-squares slope over +-0.1 in ln t on a 0.02 grid, t0 interpolated in ln t";
  co["alpha_max"] = cs.crossover.alpha_max;
  co["alpha_max_stderr"] = cs.alpha_max_error;
  co["t_alpha_max"] = cs.crossover.t_max;
  co["alpha_end"] = cs.alpha_end;
  co["alpha_end_stderr"] = cs.alpha_end_error;
  co["t_alpha_end"] = cs.t_alpha_end;
  co["alpha_end_definition"] = "alpha at the last point of its ln t grid (the late-time exponent)";
  co["stderr_method"] = r.K > 1 ? r.stderr_method() : "none (one run)";
  return co;
}

template <int D>
Json growth_json(const Reduction<D>& r) {
  Json gr = Json::object();
  gr["law"] = "L(t) = A t^theta, least squares of ln L on ln t";
  gr["window"] = window(r.result.growth_start, r.result.growth_end);
  gr["window_rule"] = r.result.growth_rule;
  gr["stderr_method"] = r.stderr_method();
  gr["note"] =
      "fit errors treat the times as independent; the L(t) of one run are correlated, so "
      "the fit error understates the uncertainty; the jackknife over runs does not";
  for (const auto& e : r.growth) {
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
    o["length"] = std::string(kLengths[e.length].summary);
    gr[e.name()] = o;
  }
  return gr;
}

template <int D>
Json porod_json(const Reduction<D>& r) {
  Json po = Json::object();
  po["law"] = fmt::format(
      "S(k) ~ k^-p, least squares of ln S on ln k (expected p = {} for psi, {} for u{})",
      kFields<D>[kPsi].expected_porod, kFields<D>[kU].expected_porod,
      D == 3 ? ": d + n in d = 3" : "");
  po["rule"] = fmt::format(
      "p is fitted at the last analysis time on the (run-averaged) S(k), k in [kl_min / L_0.25, "
      "kmax_fraction * k_max] with analysis.porod_kl_min = {}, analysis.porod_kmax_fraction = "
      "{}, L_0.25 from the (run-averaged) C; late_window_mean is the mean of the per-time p "
      "(porod.csv) over the log-spaced times of the growth window, its stderr the standard "
      "deviation of those over sqrt(count) (neighbouring times are correlated)",
      r.settings.porod_kl_min, r.settings.porod_kmax_fraction);
  po["stderr_method"] = r.stderr_method();
  for (std::size_t f = 0; f < kFields<D>.size(); ++f) {
    const PorodSummary& s = f == kPsi ? r.result.porod_psi : r.result.porod_u;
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
    po[std::string(kFields<2>[f].name)] = o;
  }
  return po;
}

template <int D>
Json velocity_json(const Reduction<D>& r) {
  Json at = Json::array();
  std::vector<double> times;
  for (const auto& p : r.points) {
    if (!p.distribution) continue;
    times.push_back(p.t);
    Json o = Json::object();
    o["time"] = p.t;
    o["step"] = static_cast<long long>(p.step);
    put_scalars(o, kVelocityScalars<D>, p.velocity);
    at.push_back(o);
  }
  Json vd = Json::object();
  vd["definition"] = fmt::format(
      "velocity components {} pooled; kurtosis <c^4>/<c^2>^2 (3 for MB), "
      "tail_weight P(|v_i| > 3 sqrt(T)) (0.0027 for MB); mean over runs",
      DimensionWords<D>::components);
  vd["distribution_times"] = times;
  vd["at"] = at;
  return vd;
}

template <int D>
Json end_json(const Reduction<D>& r) {
  const TimePoint<D>& e = r.points.back();
  Json end = Json::object();
  end["time"] = e.t;
  end["L_psi"] = e.field[kPsi].c.lengths.quarter.length;
  end["L_psi_stderr"] = e.field[kPsi].c.quarter_stderr;
  end["L_u"] = e.field[kU].c.lengths.quarter.length;
  end["L_u_stderr"] = e.field[kU].c.quarter_stderr;
  if constexpr (FrameResult<D>::has_vortices) {
    put_scalars(end, kVortexScalars<D>, e.vortices);
  } else {
    Json v = Json::object();
    v["measured"] = false;
    v["reason"] = std::string(VorticesNotMeasured::reason);
    end["vortices"] = v;
  }
  if (r.clusters) {
    Json cl = Json::object();
    cl["cut"] = r.runs[0].frames.back().frame.clusters.cut;
    put_scalars(cl, kClusterScalars<D>, e.cluster);
    end["clusters"] = cl;
  }
  return end;
}

template <int D>
Json files_json(const Reduction<D>& r) {
  Json files = Json::object();
  files["hdf5"] = run_layout::kAnalysisFile;
  Json csv = Json::array();
  for (const char* f : run_layout::kTableFiles) csv.push_back(f);
  if (r.clusters)
    for (const char* f : run_layout::kClusterTableFiles) csv.push_back(f);
  files["csv"] = csv;
  files["curves"] =
      "curves/{psi,u}_{correlation,structure_factor}_<step>.csv at every analysis "
      "time, curves/velocity_<step>.csv at t = 0, the distribution times and the end";
  return files;
}

}  // namespace

template <int D>
Json reduction_summary(const Reduction<D>& r) {
  Json j = Json::object();
  j["kind"] = r.kind;
  j["granmd_version"] = std::string(kVersion);
  j["git_revision"] = std::string(kGitRevision);
  j["format"] = "granmd-reduction 1";
  j = runs_and_system(r, std::move(j));
  Json temp = Json::object();
  temp["T0"] = r.result.T0;
  temp["T0_stderr"] = r.temperature.T0_stderr;
  temp["T0_definition"] =
      r.runs[0].bare ? fmt::format("T = {} from the velocities of the first frame (t = {})",
                                   DimensionWords<D>::temperature, r.temperature.t.front())
                     : fmt::format(
                           "T = {} from thermo.csv at t = 0 (first row with t >= 0), averaged "
                           "over runs",
                           DimensionWords<D>::temperature);
  j["temperature"] = temp;
  if (r.runs[0].bare) {
    // What a bare trajectory (granmd analyze FILE) cannot give, and the file it came from.
    j["source"] = r.runs[0].source;
    Json skipped = Json::object();
    skipped["local_exponent"] =
        "no thermo.csv: bare trajectory (alpha(t) = -dlnT/dlnt needs the thermo series)";
    skipped["crossover"] = "no thermo.csv: bare trajectory (t0 is read off alpha(t))";
    skipped["haff"] = "no thermo.csv: bare trajectory (Haff's fit is made on the thermo series)";
    j["skipped"] = skipped;
  }
  j["haff"] = haff_json(r);
  j["crossover"] = crossover_json(r);
  j["growth"] = growth_json(r);
  j["porod"] = porod_json(r);
  j["velocity"] = velocity_json(r);
  j["end"] = end_json(r);
  j["files"] = files_json(r);
  return j;
}

template Json reduction_summary<2>(const Reduction<2>&);
template Json reduction_summary<3>(const Reduction<3>&);

}  // namespace granmd::analysis::reduction
