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
  VelocityDistribution<2> check(params.velocity);  // validates bins and range
}

template <int D>
FrameResult<D> FrameAnalysis::compute(const std::array<std::span<const double>, D>& pos,
                                      const std::array<std::span<const double>, D>& vel, double L,
                                      int M, double time) const {
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  if (M <= 0) M = default_lattice(L, params_.cell_side);
  const Lattice<D> lattice(L, M);

  FrameResult<D> r;
  r.time = time;
  r.box_length = L;
  r.lattice = M;
  r.particles = pos[0].size();

  auto t = clock::now();
  CoarseGrid<D> grid = coarse_grain<D>(pos, vel, lattice);
  r.mean_count = grid.mean_count;
  r.empty_boxes = grid.empty_boxes;
  r.timings.coarse_grain = seconds_since(t);

  t = clock::now();
  const FieldCorrelation<D> corr(lattice, CorrelationOptions{params_.keep_maps});
  r.psi = corr.scalar(grid.psi);
  std::array<std::span<const double>, D> u;  // the D components of the direction field
  for (int d = 0; d < D; ++d) u[d] = grid.u[d];
  r.u = corr.compute(u);
  auto porod = [&](const CorrelationResult<D>& c) {
    if (!c.lengths.quarter.crossed) return PorodFit{};
    return porod_fit(c.k, c.s, c.lengths.quarter.length, params_.porod_kl_min,
                     params_.porod_kmax_fraction);
  };
  r.psi_porod = porod(r.psi);
  r.u_porod = porod(r.u);
  r.timings.correlation = seconds_since(t);

  t = clock::now();
  VelocityDistribution<D> velocity(params_.velocity);
  velocity.accumulate(vel);
  r.velocity = velocity.reduce();
  r.timings.velocity = seconds_since(t);

  if constexpr (FrameResult<D>::has_vortices) {
    t = clock::now();
    r.vortices = count_vortices(grid.u[0], grid.u[1], lattice);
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

template FrameResult<2> FrameAnalysis::compute<2>(const std::array<std::span<const double>, 2>&,
                                                  const std::array<std::span<const double>, 2>&,
                                                  double, int, double) const;
template FrameResult<3> FrameAnalysis::compute<3>(const std::array<std::span<const double>, 3>&,
                                                  const std::array<std::span<const double>, 3>&,
                                                  double, int, double) const;

namespace {

// The numbers of kFieldNumbers<D> in `table` ("correlation", "structure_factor") of one field;
// a per-component number once per component (psi: "mean"; u: "mean_x", "mean_y"[, "mean_z"]).
template <int D>
void add_field_numbers(Table& t, std::string_view table, const CorrelationResult<D>& c,
                       const PorodFit& porod) {
  for (const FieldNumber<D>& n : kFieldNumbers<D>) {
    if (n.table != table) continue;
    const int components = n.per_component ? static_cast<int>(c.mean.size()) : 1;
    for (int d = 0; d < components; ++d)
      t.scalar(field_number_name(n, d, components), std::string(n.units), std::string(n.definition),
               n.get(c, porod, d));
  }
}

// "M x M" / "M x M x M": the words of a definition that name the dimension.
template <int D>
std::string lattice_words() {
  return D == 2 ? "M x M" : "M x M x M";
}

template <int D>
void add_field(std::vector<Table>& out, const std::string& prefix, const std::string& field,
               const CorrelationResult<D>& c, const PorodFit& porod) {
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
              std::span<const std::size_t>(c.r_count));
  add_field_numbers(tc, "correlation", c, porod);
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
              std::span<const std::size_t>(c.k_count));
  add_field_numbers(ts, "structure_factor", c, porod);
  out.push_back(std::move(ts));
}

}  // namespace

template <int D>
std::vector<Table> frame_tables(const FrameResult<D>& f, const std::string& prefix) {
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

  if constexpr (FrameResult<D>::has_vortices) {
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

template std::vector<Table> frame_tables<2>(const FrameResult<2>&, const std::string&);
template std::vector<Table> frame_tables<3>(const FrameResult<3>&, const std::string&);

}  // namespace granmd::analysis
