// The frame stages of a reduction (reduction_state.hpp): every analysis time reduced over the
// runs (C and S averaged before the lengths are read off, the frame scalars of observables.hpp
// as means with run-to-run errors, the velocity histograms), the Porod fit at each time, the
// growth exponents of each field and length over the growth window, and the Porod summary.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granmd/analysis/analysis_times.hpp"
#include "granmd/analysis/reduction_state.hpp"
#include "granmd/core/error.hpp"

namespace granmd::analysis::reduction {

namespace {

template <int D>
const CorrelationResult<D>& field_of(const FrameResult<D>& f, std::size_t field) {
  return f.*(kFields<D>[field].correlation);
}

std::vector<double> normalised(std::span<const double> raw) {
  std::vector<double> g(raw.size(), nan);
  if (!raw.empty() && raw[0] > 0.0)
    for (std::size_t i = 0; i < raw.size(); ++i) g[i] = raw[i] / raw[0];
  return g;
}

// The Porod fit on a run-averaged S, its window from the averaged C's L_0.25.
PorodFit porod_on(const CorrelationEnsembleResult& e, const Settings& set) {
  if (!e.lengths.quarter.crossed || e.k.empty()) return PorodFit{};
  return porod_fit(e.k, e.s, e.lengths.quarter.length, set.porod_kl_min, set.porod_kmax_fraction);
}

// The jackknife error of the Porod exponent at frame i (K > 1), else the fit's standard error:
// each leave-one-out mean of (C_raw, S) gives its own L_0.25, window and fit.
template <int D>
double porod_error(const Reduction<D>& r, std::size_t i, std::size_t field, const PorodFit& fit) {
  if (!fit.ok) return nan;
  if (r.K < 2) return fit.p_stderr;
  std::vector<std::vector<double>> blocks;
  for (const auto& run : r.runs) {
    const CorrelationResult<D>& c = field_of(run.frames[i].frame, field);
    std::vector<double> b = c.c_raw;
    b.insert(b.end(), c.s.begin(), c.s.end());
    blocks.push_back(std::move(b));
  }
  const CorrelationResult<D>& first = field_of(r.runs[0].frames[i].frame, field);
  const std::size_t nc = first.c_raw.size();
  return jackknife_stderr(blocks, [&](std::span<const double> m) {
    const LengthScale L = crossing_length(normalised(m.subspan(0, nc)), 0.25, r.cell);
    if (!L.crossed) return nan;
    const PorodFit p = porod_fit(first.k, m.subspan(nc), L.length, r.settings.porod_kl_min,
                                 r.settings.porod_kmax_fraction);
    return p.ok ? p.p : nan;
  });
}

// Mean and run-to-run error of each scalar of `list` over the runs' frames i.
template <int D, std::size_t N>
FrameScalarStats<N> scalar_stats(const Reduction<D>& r, std::size_t i,
                                 const std::array<FrameNumber<D>, N>& list) {
  FrameScalarStats<N> out;
  for (std::size_t s = 0; s < N; ++s) {
    std::vector<double> values;
    for (const auto& run : r.runs) values.push_back(list[s].get(run.frames[i].frame));
    out[s] = ensemble_scalar(values);
  }
  return out;
}

template <int D>
TimePoint<D> reduce_time(const Reduction<D>& r, std::size_t i,
                         const std::set<std::int64_t>& log_steps,
                         const std::set<std::int64_t>& dist_steps) {
  const std::size_t n = r.runs[0].frames.size();
  const FrameFile<D>& first = r.runs[0].frames[i];
  TimePoint<D> p;
  p.step = first.step;
  p.t = first.frame.time;
  p.log_grid = log_steps.count(p.step) > 0;
  p.distribution = dist_steps.count(p.step) > 0;
  p.histogram = p.distribution || i == 0 || i + 1 == n;
  for (std::size_t f = 0; f < kFields<D>.size(); ++f) {
    CorrelationEnsemble<D> e;
    for (const auto& run : r.runs) e.accumulate(field_of(run.frames[i].frame, f));
    p.field[f].c = e.reduce();
  }
  p.velocity = scalar_stats(r, i, kVelocityScalars<D>);
  p.vortices = scalar_stats(r, i, kVortexScalars<D>);
  p.clusters = std::all_of(r.runs.begin(), r.runs.end(), [&](const RunInput<D>& run) {
    return run.frames[i].frame.clusters.particles > 0;
  });
  if (p.clusters) p.cluster = scalar_stats(r, i, kClusterScalars<D>);
  if (p.histogram) {
    std::vector<std::vector<double>> hist;
    for (const auto& run : r.runs) {
      const FrameResult<D>& f = run.frames[i].frame;
      if (!hist.empty() && f.velocity.f.size() != hist[0].size())
        throw InputError(fmt::format("{}: the velocity histogram has {} bins but {} has {}",
                                     run.frames[i].file.string(), f.velocity.f.size(),
                                     first.file.string(), hist[0].size()));
      hist.push_back(f.velocity.f);
    }
    p.f_c = ensemble_curves(hist);
    p.c = first.frame.velocity.c;
    p.f_mb_c = first.frame.velocity.f_mb;
  }
  for (std::size_t f = 0; f < kFields<D>.size(); ++f) {
    FieldPoint& fp = p.field[f];
    fp.porod = porod_on(fp.c, r.settings);
    fp.porod_error = porod_error(r, i, f, fp.porod);
  }
  return p;
}

// The growth window: [analysis.growth_start, analysis.growth_end] where set, else from
// max(t0, t_last/10) (after the crossover, and a decade) to the last analysis time.
template <int D>
void growth_window(Reduction<D>& r) {
  const double t_last = r.points.back().t;
  const CrossoverSummary& cs = r.result.crossover;
  const Settings& set = r.settings;
  std::string start_rule, end_rule;
  if (set.growth_start > 0) {
    r.result.growth_start = set.growth_start;
    start_rule = fmt::format("analysis.growth_start = {} (set)", set.growth_start);
  } else if (cs.found) {
    r.result.growth_start = std::max(cs.crossover.t0, t_last / 10);
    start_rule =
        fmt::format("auto: max(t0, t_last/10) = max({:.4g}, {:.4g})", cs.crossover.t0, t_last / 10);
  } else {
    r.result.growth_start = t_last / 10;
    start_rule = fmt::format("auto: t_last/10 = {:.4g} (no t0)", t_last / 10);
  }
  if (set.growth_end > 0) {
    r.result.growth_end = set.growth_end;
    end_rule = fmt::format("analysis.growth_end = {} (set)", set.growth_end);
  } else {
    r.result.growth_end = t_last;
    end_rule = fmt::format("auto: the last analysis time t_last = {:.4g}", t_last);
  }
  r.result.growth_rule =
      "start " + start_rule + "; end " + end_rule +
      (r.runs[0].bare ? "; every frame of the trajectory inside the window"
                      : "; only the log-spaced analysis times (analysis.first_time, "
                        "analysis.times_per_decade) inside the window");
}

// theta of one field and length on the analysis times `used` (K > 1: jackknife over the runs,
// each leave-one-out mean C giving its own lengths).
template <int D>
GrowthSummary fit_one(const Reduction<D>& r, std::size_t field, std::size_t length,
                      const std::vector<std::size_t>& used, const std::vector<double>& times) {
  const double a = r.result.growth_start, b = r.result.growth_end;
  const LengthDescription& ld = kLengths[length];
  GrowthSummary g;
  std::vector<double> L;
  L.reserve(used.size());
  for (std::size_t i : used) L.push_back((r.points[i].field[field].c.lengths.*ld.scale).length);
  if (!(a < b)) {
    g.reason = fmt::format("empty window [{:.4g}, {:.4g}]", a, b);
    return g;
  }
  g.fit = power_law_fit(times, L, a, b);
  g.ok = g.fit.ok;
  if (!g.ok) {
    g.reason =
        fmt::format("{} ({} log-spaced analysis times in the window)", g.fit.reason, used.size());
    return g;
  }
  const std::size_t below = static_cast<std::size_t>(
      std::count_if(L.begin(), L.end(), [&](double l) { return std::isfinite(l) && l < r.cell; }));
  if (below > 0)
    g.warning = fmt::format(
        "{} of the {} fitted lengths are below one box side a = {:.4g} R1: there they come from "
        "the interpolation inside the first shell and do not resolve the domains",
        below, L.size(), r.cell);
  if (r.K < 2) {
    g.theta_error = g.fit.exponent_stderr;
    return g;
  }
  std::vector<std::vector<double>> blocks;
  for (const auto& run : r.runs) {
    std::vector<double> block;
    for (std::size_t i : used) {
      const auto& raw = field_of(run.frames[i].frame, field).c_raw;
      block.insert(block.end(), raw.begin(), raw.end());
    }
    blocks.push_back(std::move(block));
  }
  const std::size_t nc = field_of(r.runs[0].frames[0].frame, field).c_raw.size();
  g.theta_error = jackknife_stderr(blocks, [&](std::span<const double> m) {
    std::vector<double> Lk;
    for (std::size_t j = 0; j < used.size(); ++j)
      Lk.push_back(crossing_length(normalised(m.subspan(j * nc, nc)), ld.threshold, r.cell).length);
    const PowerLawFit f = power_law_fit(times, Lk, a, b);
    return f.ok ? f.exponent : nan;
  });
  return g;
}

// Why there is no Porod fit at the last time.
std::string porod_reason(const CorrelationEnsembleResult& c, const Settings& set) {
  const double k_min = set.porod_kl_min / c.lengths.quarter.length;
  const double k_max = set.porod_kmax_fraction * (c.k.empty() ? nan : c.k.back());
  if (!c.lengths.quarter.crossed)
    return "C/C(0) never falls to 0.25 at the last time (no L for the window)";
  if (!(k_min < k_max))
    return fmt::format(
        "empty window: kl_min / L_0.25 = {:.4g} exceeds kmax_fraction * k_max = {:.4g} 1/R1 (the "
        "domains, L_0.25 = {:.3g} R1, are too small for a Porod tail on this lattice)",
        k_min, k_max, c.lengths.quarter.length);
  return fmt::format("fewer than 3 k shells in the window [{:.4g}, {:.4g}] 1/R1", k_min, k_max);
}

}  // namespace

template <int D>
void reduce_frames(Reduction<D>& r) {
  const Config& c = r.runs[0].config;
  std::set<std::int64_t> log_steps, dist_steps;
  if (r.runs[0].bare) {
    // A bare trajectory's frames are whatever the file holds: each is a growth-fit time, and the
    // velocity histograms are those of its first and last frames.
    for (const FrameFile<D>& f : r.runs[0].frames) log_steps.insert(f.step);
  } else {
    log_steps = log_grid_steps(c);
    dist_steps = distribution_steps(c);
  }
  const FrameResult<D>& f0 = r.runs[0].frames[0].frame;
  r.box = f0.box_length;
  r.M = f0.lattice;
  r.N = f0.particles;
  r.cell = r.box / r.M;
  for (std::size_t i = 0; i < r.runs[0].frames.size(); ++i)
    r.points.push_back(reduce_time(r, i, log_steps, dist_steps));
  r.clusters = std::all_of(r.points.begin(), r.points.end(),
                           [](const TimePoint<D>& p) { return p.clusters; });
  for (const auto& p : r.points) {
    r.result.times.push_back(p.t);
    r.result.L_psi.push_back(p.field[kPsi].c.lengths.quarter.length);
    r.result.L_u.push_back(p.field[kU].c.lengths.quarter.length);
  }
}

template <int D>
void fit_growth(Reduction<D>& r) {
  growth_window(r);
  const double a = r.result.growth_start, b = r.result.growth_end;
  std::vector<std::size_t> used;
  std::vector<double> times;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    TimePoint<D>& p = r.points[i];
    if (p.log_grid && p.t > 0 && p.t >= a && p.t <= b) {
      used.push_back(i);
      times.push_back(p.t);
      p.growth_fit = true;
    }
  }
  for (std::size_t f = 0; f < kFields<D>.size(); ++f)
    for (std::size_t l = 0; l < kLengths.size(); ++l)
      r.growth.push_back({f, l, fit_one(r, f, l, used, times)});
  r.result.theta_psi = r.growth[kPsi * kLengths.size() + kQuarter].g;
  r.result.theta_u = r.growth[kU * kLengths.size() + kQuarter].g;
}

template <int D>
void summarise_porod(Reduction<D>& r) {
  const TimePoint<D>& last = r.points.back();
  for (std::size_t f = 0; f < kFields<D>.size(); ++f) {
    PorodSummary s;
    s.time = last.t;
    s.fit = last.field[f].porod;
    s.ok = s.fit.ok;
    s.p_error = last.field[f].porod_error;
    if (!s.ok) s.reason = porod_reason(last.field[f].c, r.settings);
    std::vector<double> late;
    for (const auto& q : r.points)
      if (q.growth_fit && q.field[f].porod.ok) late.push_back(q.field[f].porod.p);
    s.late_points = late.size();
    if (!late.empty()) {
      const ScalarStats st = ensemble_scalar(late);
      s.late_mean = st.mean;
      s.late_error = st.standard_error;
    }
    (f == kPsi ? r.result.porod_psi : r.result.porod_u) = s;
  }
}

template void reduce_frames<2>(Reduction<2>&);
template void reduce_frames<3>(Reduction<3>&);
template void fit_growth<2>(Reduction<2>&);
template void fit_growth<3>(Reduction<3>&);
template void summarise_porod<2>(Reduction<2>&);
template void summarise_porod<3>(Reduction<3>&);

}  // namespace granmd::analysis::reduction
