// The per-frame analysis of a three-dimensional frame (FrameAnalysis on x, y, z, vx, vy, vz in a
// cube): C(r), S(k) and the lengths against the O(M^6) direct sums on the same coarse grid, the
// clusters against a union-find over all pairs written out here, the velocity statistics against
// direct sums, the vortices marked as not measured, and the 3D frame file read back.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/coarse_grain.hpp"
#include "granmd/analysis/correlation.hpp"
#include "granmd/analysis/frame_analysis.hpp"
#include "granmd/analysis/frame_files.hpp"
#include "granmd/analysis/frame_schema.hpp"
#include "granmd/analysis/observables.hpp"
#include "granmd/analysis/reference_correlation.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/core/rng.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;
using testing::gaussian;

struct Gas3 {
  std::vector<double> x, y, z, vx, vy, vz;
  std::size_t size() const { return x.size(); }
};

// N spheres in [0, L)^3 with density proportional to 1 + 0.9 cos(2 pi z / L) (so psi has a
// long-range structure and L_0.25 is crossed inside the lattice), velocities a smooth flow
// (cos(2 pi y/L), sin(2 pi x/L), 0.5) plus Gaussian noise of standard deviation `noise`, and a
// few fast particles (|v| ~ 8) so that the velocity tail is not empty.
Gas3 structured_gas(std::size_t n, double L, std::uint64_t seed, double noise = 0.4) {
  Rng rng(seed);
  Gas3 g;
  const double two_pi = 2.0 * std::numbers::pi;
  while (g.size() < n) {
    const double x = rng.uniform() * L, y = rng.uniform() * L, z = rng.uniform() * L;
    if (rng.uniform() * 1.9 > 1.0 + 0.9 * std::cos(two_pi * z / L)) continue;
    g.x.push_back(x);
    g.y.push_back(y);
    g.z.push_back(z);
    const double fast = g.size() % 97 == 0 ? 8.0 : 0.0;
    g.vx.push_back(std::cos(two_pi * y / L) + noise * gaussian(rng) + fast);
    g.vy.push_back(std::sin(two_pi * x / L) + noise * gaussian(rng));
    g.vz.push_back(0.5 + noise * gaussian(rng) - fast);
  }
  return g;
}

FrameResult<3> analyse(const Gas3& g, double L, int M, double t, FrameAnalysisParams p = {}) {
  return FrameAnalysis(p).compute<3>({g.x, g.y, g.z}, {g.vx, g.vy, g.vz}, L, M, t);
}

// Equal, with NaN equal to NaN (a length that is not crossed is NaN on both paths).
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }
void expect_near_curve(const std::vector<double>& a, const std::vector<double>& b, double tol,
                       const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR(a[i], b[i], tol * std::max(1.0, std::abs(b[i]))) << what << "[" << i << "]";
}
void expect_lengths_near(const CorrelationLengths& a, const CorrelationLengths& b,
                         const std::string& what) {
  for (const auto& [la, lb] :
       {std::pair{a.quarter, b.quarter}, {a.half, b.half}, {a.zero, b.zero}}) {
    EXPECT_EQ(la.crossed, lb.crossed) << what;
    if (lb.crossed)
      EXPECT_NEAR(la.length, lb.length, 1e-10 * lb.length) << what;
    else
      EXPECT_TRUE(std::isnan(la.length)) << what;
  }
}

// C, S, counts and lengths of the frame against the direct sums (reference_correlation) on the
// grid coarse-grained here.
void expect_matches_reference(const CorrelationResult<3>& got, const CorrelationResult<3>& ref,
                              const std::string& what) {
  EXPECT_EQ(got.components, ref.components) << what;
  EXPECT_EQ(got.r_count, ref.r_count) << what;
  EXPECT_EQ(got.k_count, ref.k_count) << what;
  EXPECT_NEAR(got.c0, ref.c0, 1e-12) << what;
  expect_near_curve(got.mean, ref.mean, 1e-12, what + " mean");
  expect_near_curve(got.c_raw, ref.c_raw, 1e-12, what + " C_raw");
  expect_near_curve(got.c, ref.c, 1e-12, what + " C");
  expect_near_curve(got.s, ref.s, 1e-10, what + " S");
  expect_near_curve(got.r, ref.r, 1e-14, what + " r");
  expect_near_curve(got.k, ref.k, 1e-14, what + " k");
  expect_lengths_near(got.lengths, ref.lengths, what);
}

TEST(FrameAnalysis3, CorrelationsAndLengthsEqualTheDirectSumsOnTheSameGrid) {
  const double L = 30.0;
  const Gas3 g = structured_gas(6000, L, 11);
  FrameAnalysisParams p;
  p.cell_side = 3.0;  // M = round(30 / 3) = 10, as in 2D
  p.keep_grid = true;
  const FrameResult<3> r = analyse(g, L, 0, 2.5, p);
  static_assert(FrameResult<3>::dimension == 3);
  EXPECT_EQ(r.lattice, 10);
  EXPECT_EQ(r.particles, 6000u);
  EXPECT_EQ(r.time, 2.5);
  EXPECT_DOUBLE_EQ(r.mean_count, 6000.0 / 1000.0);

  const Lattice<3> lat(L, 10);
  const CoarseGrid<3> grid = coarse_grain<3>({g.x, g.y, g.z}, {g.vx, g.vy, g.vz}, lat);
  EXPECT_EQ(r.grid.psi, grid.psi);
  EXPECT_EQ(r.grid.u[2], grid.u[2]);
  EXPECT_EQ(r.empty_boxes, grid.empty_boxes);

  expect_matches_reference(r.psi, reference_correlation(lat, grid.psi), "psi");
  expect_matches_reference(r.u, reference_correlation(lat, grid.u[0], grid.u[1], grid.u[2]), "u");
  // The structure is long-ranged enough for the lengths to be crossed inside n_max = 4.
  EXPECT_TRUE(r.psi.lengths.quarter.crossed);
  EXPECT_TRUE(r.u.lengths.half.crossed);
  EXPECT_EQ(r.u.mean.size(), 3u);

  // The Porod fit is the 2D one, on the 3D curve and its own L_0.25.
  const PorodFit pf = porod_fit(r.psi.k, r.psi.s, r.psi.lengths.quarter.length, p.porod_kl_min,
                                p.porod_kmax_fraction);
  EXPECT_TRUE(same(r.psi_porod.p, pf.p));
  EXPECT_EQ(r.psi_porod.points, pf.points);

  // An explicit M wins over cell_side, as in 2D.
  const FrameResult<3> r6 = analyse(g, L, 6, 2.5, p);
  EXPECT_EQ(r6.lattice, 6);
  EXPECT_EQ(r6.psi.r_count.size(), 3u);  // n_max = floor(5/2) = 2
  EXPECT_EQ(r6.grid.psi.size(), 216u);
}

// The friendship graph's components by a union-find over all N(N-1)/2 pairs, the distance by
// minimum image in each of the three components; labels numbered in the order of each
// cluster's lowest-index member.
std::vector<std::int32_t> brute_force_labels(const Gas3& g, double L, double cut) {
  const std::size_t n = g.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i];
    return i;
  };
  auto image = [L](double d) { return d - L * std::round(d / L); };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const double dx = image(g.x[i] - g.x[j]), dy = image(g.y[i] - g.y[j]),
                   dz = image(g.z[i] - g.z[j]);
      if (dx * dx + dy * dy + dz * dz < cut * cut) parent[root(i)] = root(j);
    }
  std::vector<std::int32_t> label(n, -1), of_root(n, -1);
  std::int32_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = root(i);
    if (of_root[r] < 0) of_root[r] = next++;
    label[i] = of_root[r];
  }
  return label;
}

std::vector<std::size_t> sizes_of(const std::vector<std::int32_t>& labels) {
  std::vector<std::size_t> members;
  for (std::int32_t l : labels) {
    if (static_cast<std::size_t>(l) >= members.size()) members.resize(l + 1, 0);
    ++members[l];
  }
  std::vector<std::size_t> count(*std::max_element(members.begin(), members.end()) + 1, 0);
  for (std::size_t s : members) ++count[s];
  return count;
}

Gas3 uniform_gas(std::size_t n, double L, std::uint64_t seed) {
  Rng rng(seed);
  Gas3 g;
  for (std::size_t i = 0; i < n; ++i) {
    g.x.push_back(rng.uniform() * L);
    g.y.push_back(rng.uniform() * L);
    g.z.push_back(rng.uniform() * L);
    g.vx.push_back(gaussian(rng));
    g.vy.push_back(gaussian(rng));
    g.vz.push_back(gaussian(rng));
  }
  return g;
}

TEST(Clusters3, EqualAUnionFindOverAllPairs) {
  // L = 12: 10^3 cells of the 27-cell search; L = 200: the cell count capped at 8N + 1024
  // (17^3 cells of side 11.8); L = 3: nc = 2 < 3, the all-pairs fallback. At L = 12 a sphere
  // has 500/1728 * (4/3) pi 1.1^3 = 1.6 friends on average: many clusters of many sizes.
  struct Case {
    std::size_t n;
    double L;
    double cut;
    std::uint64_t seed;
  };
  for (const Case c : {Case{500, 12.0, 1.1, 1}, Case{500, 12.0, 1.6, 2}, Case{500, 200.0, 1.1, 3},
                       Case{60, 3.0, 1.1, 4}}) {
    Gas3 g = uniform_gas(c.n, c.L, c.seed);
    if (c.L > 100.0)  // a dilute gas has no pairs: plant friends of every 5th particle
      for (std::size_t i = 0; i < c.n; i += 5) {
        g.x[i + 1] = std::fmod(g.x[i] + 0.6, c.L);
        g.z[i + 2] = std::fmod(g.z[i + 1] + 0.0, c.L);
        g.x[i + 2] = std::fmod(g.x[i + 1] + 0.7, c.L);
        g.y[i + 1] = g.y[i + 2] = g.y[i];
        g.z[i + 1] = g.z[i + 2] = g.z[i];
      }
    const std::vector<std::int32_t> want = brute_force_labels(g, c.L, c.cut);
    const ClusterResult got = find_clusters<3>({g.x, g.y, g.z}, c.L, {c.cut, true});
    EXPECT_EQ(got.labels, want) << "L = " << c.L << ", cut = " << c.cut;
    EXPECT_EQ(got.size_count, sizes_of(want)) << "L = " << c.L;
    EXPECT_EQ(got.particles, c.n);
    EXPECT_GT(got.largest, 2u) << "L = " << c.L << ": the case should have non-trivial clusters";
    EXPECT_LT(got.clusters, c.n) << "L = " << c.L;
    EXPECT_EQ(find_clusters_brute_force<3>({g.x, g.y, g.z}, c.L, {c.cut, true}).labels, want);
  }
}

TEST(Clusters3, PeriodicInZAndStrictAtTheCut) {
  const double L = 10.0;
  // Friends across the z = 0 face only: 0.5 apart through the boundary, 9.5 directly.
  const std::vector<double> x = {5.0, 5.0, 2.0}, y = {5.0, 5.0, 2.0}, z = {0.2, 9.7, 5.0};
  const ClusterResult r = find_clusters<3>({x, y, z}, L, {1.1, true});
  EXPECT_EQ(r.clusters, 2u);
  EXPECT_EQ(r.labels, (std::vector<std::int32_t>{0, 0, 1}));
  // Exactly cut apart along z is not a friendship (distance < cut).
  const std::vector<double> zc = {0.25, 1.25, 5.0};
  EXPECT_EQ(find_clusters<3>({x, y, zc}, L, {1.0}).clusters, 3u);
  EXPECT_EQ(find_clusters<3>({x, y, zc}, L, {1.0000001}).clusters, 2u);
  expect_input_error([&] { find_clusters<3>({x, y, std::vector<double>{1.0}}, L); }, {"z has 1"});
  expect_input_error(
      [&] {
        find_clusters<3>({x, y, std::vector<double>{1.0, 10.0, 2.0}}, L);
      },
      {"z[1] = 10"});
}

TEST(FrameAnalysis3, ClustersAreTheAllPairsComponents) {
  const double L = 12.0;
  const Gas3 g = uniform_gas(500, L, 7);
  FrameAnalysisParams p;
  p.cell_side = 2.0;
  const FrameResult<3> r = analyse(g, L, 0, 0.0, p);
  const std::vector<std::int32_t> want = brute_force_labels(g, L, p.cluster_cut);
  const std::vector<std::size_t> sizes = sizes_of(want);
  EXPECT_EQ(r.clusters.size_count, sizes);
  EXPECT_EQ(r.clusters.clusters,
            static_cast<std::size_t>(*std::max_element(want.begin(), want.end()) + 1));
  EXPECT_EQ(r.clusters.largest, sizes.size() - 1);
  double s2 = 0;
  for (std::size_t s = 0; s < sizes.size(); ++s) s2 += static_cast<double>(s * s * sizes[s]);
  EXPECT_DOUBLE_EQ(r.clusters.weight_mean_size, s2 / 500.0);
  p.clusters = false;
  EXPECT_EQ(analyse(g, L, 0, 0.0, p).clusters.particles, 0u);
}

TEST(FrameAnalysis3, VelocityStatisticsEqualDirectSums) {
  const double L = 30.0;
  const Gas3 g = structured_gas(6000, L, 5);
  const FrameResult<3> r = analyse(g, L, 10, 0.0);
  const std::size_t n = g.size();
  double v2 = 0;
  for (std::size_t i = 0; i < n; ++i)
    v2 += g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i];
  const double T = v2 / (3.0 * n);  // eps/k_B: <|v|^2>/d, m = 1
  EXPECT_NEAR(r.velocity.temperature, T, 1e-12 * T);
  double c2 = 0, c4 = 0;
  std::size_t tail = 0;
  std::array<double, 3> a2{}, a4{};
  const std::array<const std::vector<double>*, 3> comps = {&g.vx, &g.vy, &g.vz};
  for (int d = 0; d < 3; ++d)
    for (double v : *comps[d]) {
      const double c = v / std::sqrt(T);
      c2 += c * c;
      c4 += c * c * c * c;
      a2[d] += c * c;
      a4[d] += c * c * c * c;
      tail += std::abs(c) > 3.0;
    }
  const double m = 3.0 * n;
  EXPECT_EQ(r.velocity.samples, 3 * n);
  EXPECT_NEAR(r.velocity.kurtosis, (c4 / m) / ((c2 / m) * (c2 / m)), 1e-10);
  const double kz = (a4[2] / n) / ((a2[2] / n) * (a2[2] / n));
  EXPECT_NEAR(r.velocity.kurtosis_x, (a4[0] / n) / ((a2[0] / n) * (a2[0] / n)), 1e-10);
  EXPECT_NEAR(r.velocity.kurtosis_y, (a4[1] / n) / ((a2[1] / n) * (a2[1] / n)), 1e-10);
  EXPECT_NEAR(r.velocity.kurtosis_z, kz, 1e-10);
  EXPECT_GT(tail, 0u);
  EXPECT_NEAR(r.velocity.tail_weight, static_cast<double>(tail) / m, 1e-15);
  // The 2D frame has no third component.
  const FrameResult<2> r2 = FrameAnalysis().compute<2>({g.x, g.y}, {g.vx, g.vy}, L, 10, 0.0);
  EXPECT_TRUE(std::isnan(r2.velocity.kurtosis_z));
}

TEST(FrameAnalysis3, VorticesAreMarkedNotMeasured) {
  static_assert(!FrameResult<3>::has_vortices && FrameResult<2>::has_vortices);
  const double L = 30.0;
  const Gas3 g = structured_gas(3000, L, 9);
  const FrameResult<3> r = analyse(g, L, 10, 1.0);
  EXPECT_EQ(r.timings.vortices, 0.0);
  const std::vector<Table> tables = frame_tables(r);
  const auto vt = std::find_if(tables.begin(), tables.end(),
                               [](const Table& t) { return t.name == "vortices"; });
  ASSERT_NE(vt, tables.end());
  EXPECT_TRUE(vt->scalars.empty());
  EXPECT_TRUE(vt->columns.empty());
  ASSERT_EQ(vt->attributes.size(), 1u);
  EXPECT_EQ(vt->attributes[0], (std::pair<std::string, std::string>{"measured", "no"}));
  EXPECT_NE(vt->definition.find("not measured"), std::string::npos);
}

TEST(FrameAnalysis3, TablesNameTheThirdDimensionAnd2DTablesDoNot) {
  const double L = 30.0;
  const Gas3 g = structured_gas(3000, L, 13);
  const std::vector<Table> t3 = frame_tables(analyse(g, L, 10, 1.0));
  const std::vector<Table> t2 =
      frame_tables(FrameAnalysis().compute<2>({g.x, g.y}, {g.vx, g.vy}, L, 10, 1.0));
  auto table = [](const std::vector<Table>& ts, const std::string& name) -> const Table& {
    return *std::find_if(ts.begin(), ts.end(), [&](const Table& t) { return t.name == name; });
  };
  ASSERT_NE(table(t3, "frame").find_scalar("dimension"), nullptr);
  EXPECT_EQ(table(t3, "frame").find_scalar("dimension")->value, 3.0);
  EXPECT_NE(table(t3, "frame").find_scalar("mean_count")->definition.find("N/M^3"),
            std::string::npos);
  EXPECT_NE(table(t3, "u/correlation").find_scalar("mean_z"), nullptr);
  EXPECT_NE(table(t3, "velocity/stats").find_scalar("kurtosis_z"), nullptr);
  EXPECT_NE(table(t3, "psi/structure_factor").definition.find("M^3"), std::string::npos);
  EXPECT_EQ(table(t2, "frame").find_scalar("dimension"), nullptr);
  EXPECT_EQ(table(t2, "u/correlation").find_scalar("mean_z"), nullptr);
  EXPECT_EQ(table(t2, "velocity/stats").find_scalar("kurtosis_z"), nullptr);
  EXPECT_NE(table(t2, "psi/structure_factor").definition.find("M^2"), std::string::npos);
  EXPECT_EQ(table(t2, "vortices").scalars.size(), 8u);
}

TEST(FrameFile3, RoundTripsAndIsToldApartFrom2D) {
  testing::TempDir tmp("framefile3");
  const double L = 30.0;
  const Gas3 g = structured_gas(4000, L, 17);
  const FrameResult<3> r = analyse(g, L, 10, 7.25);
  const auto file = frame_file_path(tmp.path(), 72500);
  write_frame_file(file, r, 72500);
  EXPECT_EQ(frame_file_dimension(file), 3);
  const FrameFile<3> back = read_frame_file<3>(file);
  EXPECT_EQ(back.step, 72500);
  const FrameResult<3>& b = back.frame;
  for (const auto& s : kFrameNumbers<3>)
    EXPECT_TRUE(same(s.get(b), s.get(r))) << s.table << "/" << s.name;
  for (const auto& [got, want] : {std::pair{&b.psi, &r.psi}, {&b.u, &r.u}}) {
    EXPECT_EQ(got->components, want->components);
    EXPECT_EQ(got->mean, want->mean);
    EXPECT_EQ(got->c0, want->c0);
    EXPECT_EQ(got->r, want->r);
    EXPECT_EQ(got->c, want->c);
    EXPECT_EQ(got->c_raw, want->c_raw);
    EXPECT_EQ(got->r_count, want->r_count);
    EXPECT_EQ(got->k, want->k);
    EXPECT_EQ(got->s, want->s);
    EXPECT_EQ(got->k_count, want->k_count);
    EXPECT_TRUE(same(got->lengths.quarter.lattice, want->lengths.quarter.lattice));
    EXPECT_TRUE(same(got->lengths.zero.length, want->lengths.zero.length));
  }
  EXPECT_EQ(b.u.mean.size(), 3u);
  EXPECT_TRUE(same(b.u_porod.p, r.u_porod.p));
  EXPECT_EQ(b.u_porod.points, r.u_porod.points);
  EXPECT_EQ(b.velocity.f, r.velocity.f);
  EXPECT_EQ(b.velocity.f_mb_raw, r.velocity.f_mb_raw);
  EXPECT_EQ(b.velocity.kurtosis_z, r.velocity.kurtosis_z);
  EXPECT_EQ(b.clusters.size_count, r.clusters.size_count);
  EXPECT_GT(b.clusters.particles, 0u);
  // The file marks the vortices as not measured.
  const AnalysisFileContent content = read_hdf5(file);
  const Table* vt = content.find("vortices");
  ASSERT_NE(vt, nullptr);
  EXPECT_TRUE(vt->scalars.empty());
  ASSERT_NE(std::find(vt->attributes.begin(), vt->attributes.end(),
                      std::pair<std::string, std::string>{"measured", "no"}),
            vt->attributes.end());

  // Each reader refuses the other dimension, naming the file.
  expect_input_error([&] { (void)read_frame_file<2>(file); },
                     {file.filename().string(), "3D frame file", "2D"});
  const auto file2 = frame_file_path(tmp.path(), 100);
  write_frame_file(file2, FrameAnalysis().compute<2>({g.x, g.y}, {g.vx, g.vy}, L, 10, 1.0), 100);
  EXPECT_EQ(frame_file_dimension(file2), 2);
  expect_input_error([&] { (void)read_frame_file<3>(file2); },
                     {file2.filename().string(), "2D frame file"});
}

TEST(FrameAnalysis3, RejectsBadInputNamingTheArray) {
  const double L = 30.0;
  Gas3 g = structured_gas(200, L, 3);
  const FrameAnalysis fa;
  Gas3 bad = g;
  bad.z[7] = L;
  expect_input_error([&] { (void)analyse(bad, L, 10, 0.0); }, {"z[7]"});
  bad = g;
  bad.vz.pop_back();
  expect_input_error([&] { (void)analyse(bad, L, 10, 0.0); }, {"vz"});
  expect_input_error([&] { (void)analyse(g, 2000.0, 2000, 0.0); }, {"M = 2000"});
}

TEST(Observables, PorodExpectationFollowsTheDimension) {
  // psi: k^-(d+1); u with n = d components: k^-(d+n) = k^-2d.
  static_assert(kFields<2>[kPsi].expected_porod == 3.0 && kFields<2>[kU].expected_porod == 4.0);
  static_assert(kFields<3>[kPsi].expected_porod == 4.0 && kFields<3>[kU].expected_porod == 6.0);
  EXPECT_EQ(&kFields<2>, &kFields<2>);
  EXPECT_EQ(kFields<3>[kU].components, 3);
  EXPECT_EQ(kFields<3>[kPsi].name, "psi");
}

}  // namespace
}  // namespace granmd::analysis
