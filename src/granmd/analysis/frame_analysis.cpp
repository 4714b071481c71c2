#include "granmd/analysis/frame_analysis.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "granmd/analysis/axis_names.hpp"
#include "granmd/analysis/checks.hpp"
#include "granmd/analysis/frame_schema.hpp"
#include "granmd/core/units.hpp"

namespace granmd::analysis {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

FrameAnalysis::FrameAnalysis(FrameAnalysisParams params) : params_(params) {
  detail::require_positive("FrameAnalysis", "cell_side", params.cell_side);
  detail::require_positive("FrameAnalysis", "cluster_cut", params.cluster_cut);
  detail::require_positive("FrameAnalysis", "porod_kl_min", params.porod_kl_min);
  detail::require_positive("FrameAnalysis", "porod_kmax_fraction", params.porod_kmax_fraction);
  VelocityDistribution check(params.velocity);  // validates bins and range
}

namespace {

// The coarse grid in the form a result keeps: the named 2D grid (what the vortices and the
// bindings read), or the 3D one; and the components of its direction field u.
CoarseGrid grid_of(const std::array<std::span<const double>, 2>& pos,
                   const std::array<std::span<const double>, 2>& vel, const Lattice& lattice) {
  return coarse_grain(pos[0], pos[1], vel[0], vel[1], lattice);
}
CoarseGrid3 grid_of(const std::array<std::span<const double>, 3>& pos,
                    const std::array<std::span<const double>, 3>& vel, const Lattice3& lattice) {
  return coarse_grain<3>(pos, vel, lattice);
}
std::array<std::span<const double>, 2> direction_of(const CoarseGrid& g) { return {g.ux, g.uy}; }
std::array<std::span<const double>, 3> direction_of(const CoarseGrid3& g) {
  return {g.u[0], g.u[1], g.u[2]};
}

}  // namespace

template <int D>
FrameResultD<D> FrameAnalysis::compute(const std::array<std::span<const double>, D>& pos,
                                       const std::array<std::span<const double>, D>& vel, double L,
                                       int M, double time) const {
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  if (M <= 0) M = default_lattice(L, params_.cell_side);
  const LatticeD<D> lattice(L, M);

  FrameResultD<D> r;
  r.time = time;
  r.box_length = L;
  r.lattice = M;
  r.particles = pos[0].size();

  auto t = clock::now();
  auto grid = grid_of(pos, vel, lattice);
  r.mean_count = grid.mean_count;
  r.empty_boxes = grid.empty_boxes;
  r.timings.coarse_grain = seconds_since(t);

  t = clock::now();
  const FieldCorrelationD<D> corr(lattice, CorrelationOptions{params_.keep_maps});
  r.psi = corr.scalar(grid.psi);
  const auto u = direction_of(grid);
  r.u = corr.compute(u);
  auto porod = [&](const CorrelationResultD<D>& c) {
    if (!c.lengths.quarter.crossed) return PorodFit{};
    return porod_fit(c.k, c.s, c.lengths.quarter.length, params_.porod_kl_min,
                     params_.porod_kmax_fraction);
  };
  r.psi_porod = porod(r.psi);
  r.u_porod = porod(r.u);
  r.timings.correlation = seconds_since(t);

  t = clock::now();
  VelocityDistributionD<D> velocity(params_.velocity);
  velocity.accumulate(vel);
  r.velocity = velocity.reduce();
  r.timings.velocity = seconds_since(t);

  if constexpr (FrameResultD<D>::has_vortices) {
    t = clock::now();
    r.vortices = count_vortices(grid.ux, grid.uy, lattice);
    if (!params_.keep_vortex_charges) r.vortices.charge = {};
    r.timings.vortices = seconds_since(t);
  }

  if (params_.clusters) {
    t = clock::now();
    r.clusters = find_clusters<D>(pos, L, ClusterParams{params_.cluster_cut, false});
    r.timings.clusters = seconds_since(t);
  }
  if (params_.keep_grid) r.grid = std::move(grid);
  r.timings.total = seconds_since(t_start);
  return r;
}

template FrameResultD<2> FrameAnalysis::compute<2>(const std::array<std::span<const double>, 2>&,
                                                   const std::array<std::span<const double>, 2>&,
                                                   double, int, double) const;
template FrameResultD<3> FrameAnalysis::compute<3>(const std::array<std::span<const double>, 3>&,
                                                   const std::array<std::span<const double>, 3>&,
                                                   double, int, double) const;

FrameResult FrameAnalysis::operator()(std::span<const double> x, std::span<const double> y,
                                      std::span<const double> vx, std::span<const double> vy,
                                      double L, int M, double time) const {
  return compute<2>({x, y}, {vx, vy}, L, M, time);
}

FrameResult3 FrameAnalysis::operator()(std::span<const double> x, std::span<const double> y,
                                       std::span<const double> z, std::span<const double> vx,
                                       std::span<const double> vy, std::span<const double> vz,
                                       double L, int M, double time) const {
  return compute<3>({x, y, z}, {vx, vy, vz}, L, M, time);
}

namespace {

void add_lengths(Table& t, const CorrelationLengths& l) {
  const std::pair<const LengthScale*, std::string> ls[3] = {
      {&l.quarter, "0.25"}, {&l.half, "0.5"}, {&l.zero, "zero"}};
  for (const auto& [p, tag] : ls) {
    const std::string what =
        tag == "zero" ? "the first zero of C/C(0)" : "where C/C(0) first falls to " + tag;
    t.scalar("L_" + tag, units::kLength,
             "correlation length: " + what +
                 ", linear interpolation between unit shells; NaN if not crossed",
             p->length);
    t.scalar("L_" + tag + "_lattice", units::kLatticeLength,
             "the same length in units of the box side a = L/M", p->lattice);
  }
}

// "M x M" / "M x M x M", "^2" / "^3": the words of a definition that name the dimension (the 2D
// definitions are those written before 3D, character for character).
template <int D>
std::string lattice_words() {
  return D == 2 ? "M x M" : "M x M x M";
}

template <int D>
void add_field(std::vector<Table>& out, const std::string& prefix, const std::string& field,
               const CorrelationResultD<D>& c, const PorodFit& porod) {
  const std::string sym = field == "psi" ? "psi" : "u";
  Table tc(prefix + field + "/correlation",
           "spherically averaged equal-time correlation C(r) = <a(R).a(R+r)> - <a>.<a> of the "
           "hardened field " +
               sym + ", by FFT on the periodic " + lattice_words<D>() +
               " lattice; shell n collects "
               "n - 1/2 <= |r|/a < n + 1/2");
  tc.column("r_lattice", units::kLatticeLength, "shell centre n", c.r_lattice)
      .column("r", units::kLength, "shell centre n a, a = L/M", c.r)
      .column("C", units::kDimensionless, "C(r)/C(0)", c.c)
      .column("C_raw", units::kDimensionless, "C(r), un-normalised", c.c_raw)
      .column("shell_count", units::kDimensionless, "lattice vectors in the shell",
              std::span<const std::size_t>(c.r_count))
      .scalar("C0", units::kDimensionless,
              "un-normalised C(0) = variance of the field (summed over components)", c.c0);
  for (std::size_t i = 0; i < c.mean.size(); ++i)
    tc.scalar(c.mean.size() == 1 ? "mean" : "mean_" + std::string(detail::kPositionNames[i]),
              units::kDimensionless, "lattice average <a> of the component", c.mean[i]);
  add_lengths(tc, c.lengths);
  out.push_back(std::move(tc));

  Table ts(
      prefix + field + "/structure_factor",
      fmt::format(
          "structure factor S(k) = sum_c |FFT(a_c - <a_c>)|^2 / M^{} (per lattice site), averaged "
          "over shells of width 2 pi / L centred on k = 2 pi n / L, k = 0 excluded",
          D));
  ts.column("k", units::kWavenumber, "shell centre 2 pi n / L", c.k)
      .column("S", units::kLatticeSites,
              fmt::format("shell-averaged S(k); multiply by a^{0} for R1^{0}", D), c.s)
      .column("shell_count", units::kDimensionless, "wavevectors in the shell",
              std::span<const std::size_t>(c.k_count))
      .scalar("porod_p", units::kDimensionless,
              "Porod exponent p of S ~ k^-p, least squares in log-log over [k_min, k_max]", porod.p)
      .scalar("porod_p_stderr", units::kDimensionless, "standard error of porod_p", porod.p_stderr)
      .scalar("porod_k_min", units::kWavenumber, "Porod window start: kl_min / L_0.25", porod.k_min)
      .scalar("porod_k_max", units::kWavenumber, "Porod window end: kmax_fraction * largest k",
              porod.k_max)
      .scalar("porod_points", units::kDimensionless, "shells in the Porod window",
              static_cast<double>(porod.points));
  out.push_back(std::move(ts));
}

template <int D>
std::vector<Table> tables_of(const FrameResultD<D>& f, const std::string& prefix) {
  std::vector<Table> out;
  Table fr(prefix + "frame", "frame analysed and its coarse-graining lattice");
  frame_schema::add_scalars(fr, f, "frame");
  out.push_back(std::move(fr));
  add_field(out, prefix, "psi", f.psi, f.psi_porod);
  add_field(out, prefix, "u", f.u, f.u_porod);

  const VelocityStats& v = f.velocity;
  Table vh(prefix + "velocity/histogram",
           std::string("distribution of the velocity components ") +
               (D == 2 ? "vx and vy" : "vx, vy and vz") +
               " pooled, as densities: scaled bins "
               "in c = v_i / sqrt(T) (columns c, f_c, f_MB_c) and raw bins in v (columns v, f_v, "
               "f_MB_v); sum f dc = 1 - outside_fraction");
  vh.column("c", units::kDimensionless, "bin centre in units of sqrt(T)", v.c)
      .column("f_c", units::kDimensionless, "density of c", v.f)
      .column("f_MB_c", units::kDimensionless, "Maxwell-Boltzmann density exp(-c^2/2)/sqrt(2 pi)",
              v.f_mb)
      .column("v", units::kVelocity, "raw bin centre", v.v)
      .column("f_v", units::kInverseVelocity, "density of v_i", v.f_raw)
      .column("f_MB_v", units::kInverseVelocity, "Maxwell-Boltzmann density at T", v.f_mb_raw);
  out.push_back(std::move(vh));
  Table vs(prefix + "velocity/stats", "moments of the pooled velocity components");
  frame_schema::add_scalars(vs, f, "velocity/stats");
  out.push_back(std::move(vs));

  if constexpr (FrameResultD<D>::has_vortices) {
    Table vt(prefix + "vortices",
             "winding numbers of u around the lattice plaquettes; plaquettes touching a u = 0 box "
             "are skipped");
    frame_schema::add_scalars(vt, f, "vortices");
    out.push_back(std::move(vt));
  } else {
    Table vt(prefix + "vortices", std::string(VorticesNotMeasured::reason));
    vt.attribute(std::string(frame_schema::kMeasured), "no");
    out.push_back(std::move(vt));
  }

  if (f.clusters.particles > 0) {
    const ClusterResult& c = f.clusters;
    std::vector<double> sizes, counts;
    for (std::size_t s = 1; s < c.size_count.size(); ++s)
      if (c.size_count[s] > 0) {
        sizes.push_back(static_cast<double>(s));
        counts.push_back(static_cast<double>(c.size_count[s]));
      }
    Table ct(prefix + "clusters",
             "friends-of-friends clusters: particles closer than cut are friends (periodic)");
    ct.column("size", units::kParticles, "cluster size s (sizes present only)", std::move(sizes))
        .column("count", units::kDimensionless, "number of clusters of size s", std::move(counts));
    frame_schema::add_scalars(ct, f, "clusters");
    out.push_back(std::move(ct));
  }
  return out;
}

template <int D>
Json summary_of(const FrameResultD<D>& f) {
  Json j = Json::object();
  if constexpr (D != 2) j["dimension"] = D;  // absent: 2, as in every summary written before 3D
  j["time"] = f.time;
  j["L"] = f.box_length;
  j["M"] = f.lattice;
  j["N"] = f.particles;
  j["T"] = f.velocity.temperature;
  j["kurtosis"] = f.velocity.kurtosis;
  j["tail_weight"] = f.velocity.tail_weight;
  auto field = [](const CorrelationResultD<D>& c, const PorodFit& p) {
    Json o = Json::object();
    o["C0"] = c.c0;
    o["L_0.25"] = c.lengths.quarter.length;
    o["L_0.5"] = c.lengths.half.length;
    o["L_zero"] = c.lengths.zero.length;
    o["porod_p"] = p.p;
    o["porod_p_stderr"] = p.p_stderr;
    return o;
  };
  j["psi"] = field(f.psi, f.psi_porod);
  j["u"] = field(f.u, f.u_porod);
  Json v = Json::object();
  if constexpr (FrameResultD<D>::has_vortices) {
    v["plus"] = f.vortices.plus;
    v["minus"] = f.vortices.minus;
    v["skipped"] = f.vortices.skipped;
  } else {
    v["measured"] = false;
    v["reason"] = VorticesNotMeasured::reason;
  }
  j["vortices"] = v;
  if (f.clusters.particles > 0) {
    Json c = Json::object();
    c["clusters"] = f.clusters.clusters;
    c["largest"] = f.clusters.largest;
    c["mean_size"] = f.clusters.mean_size;
    c["weight_mean_size"] = f.clusters.weight_mean_size;
    j["clusters"] = c;
  }
  return j;
}

}  // namespace

std::vector<Table> frame_tables(const FrameResult& f, const std::string& prefix) {
  return tables_of(f, prefix);
}
std::vector<Table> frame_tables(const FrameResult3& f, const std::string& prefix) {
  return tables_of(f, prefix);
}
Json frame_summary(const FrameResult& f) { return summary_of(f); }
Json frame_summary(const FrameResult3& f) { return summary_of(f); }

}  // namespace granmd::analysis
