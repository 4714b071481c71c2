// The three-dimensional analysis kernels: the lattice, coarse graining, C(r) and S(k) by FFT
// against the O(M^6) direct sums, exact analytic fields, and the velocity distribution against
// sums written out here.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "granmd/analysis/coarse_grain.hpp"
#include "granmd/analysis/correlation.hpp"
#include "granmd/analysis/reference_correlation.hpp"
#include "granmd/analysis/velocity_distribution.hpp"
#include "granmd/config/config.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;
using testing::gaussian;

std::size_t cube(int M) { return static_cast<std::size_t>(M) * M * M; }

// |a - b| <= tol max(1, |b|) elementwise.
void expect_all_near(const std::vector<double>& a, const std::vector<double>& b, double tol,
                     const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR(a[i], b[i], tol * std::max(1.0, std::abs(b[i]))) << what << "[" << i << "]";
}

// A unit vector uniform on the sphere: cos(theta) uniform on [-1, 1], phi uniform on [0, 2 pi).
std::array<double, 3> random_direction(Rng& rng) {
  const double cz = 2.0 * rng.uniform() - 1.0, phi = 2.0 * std::numbers::pi * rng.uniform();
  const double sz = std::sqrt(1.0 - cz * cz);
  return {sz * std::cos(phi), sz * std::sin(phi), cz};
}

// ---- lattice -------------------------------------------------------------------------------

TEST(Lattice3, ValidatesLikeTheSquareLattice) {
  expect_input_error([] { Lattice<3>(100.0, 1); }, {"lattice size M = 1", "M >= 2"});
  expect_input_error([] { Lattice<3>(100.0, 200); }, {"M = 200", "does not fit", "L/M"});
  expect_input_error([] { Lattice<3>(0.0, 8); }, {"box_length"});
  // the configuration refuses such a lattice before a run, with the same bound
  EXPECT_EQ(kMaxAnalysisLattice3, kMaxLatticeSizeIn<3>);
  constexpr int too_big = kMaxLatticeSizeIn<3> + 1;
  expect_input_error([] { Lattice<3>(10.0 * too_big, too_big); },
                     {fmt::format("M = {}", too_big), "M <="});
  const Lattice<3> l(15.0, 5);
  EXPECT_EQ(l.sites(), 125u);
  EXPECT_EQ(l.max_shell(), 2);
  EXPECT_DOUBLE_EQ(l.cell_side(), 3.0);
}

TEST(Lattice3, SiteIndexIsRowMajorXFastest) {
  const Lattice<3> l(7.0, 7);
  for (std::size_t i = 0; i < l.sites(); ++i) {
    const auto c = l.coords(i);
    EXPECT_EQ(static_cast<std::size_t>((c[2] * 7 + c[1]) * 7 + c[0]), i);
    EXPECT_EQ(l.index(c), i);
  }
}

// ---- coarse graining -----------------------------------------------------------------------

struct Gas3 {
  std::array<std::vector<double>, 3> x, v;
};

Gas3 random_gas3(std::size_t n, double L, std::uint64_t seed) {
  Rng rng(seed);
  Gas3 g;
  for (int d = 0; d < 3; ++d) {
    g.x[d].resize(n);
    g.v[d].resize(n);
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      g.x[d][i] = rng.uniform() * L;
      g.v[d][i] = gaussian(rng);
    }
  return g;
}

TEST(CoarseGrain3, MatchesBoxByBoxMembership) {
  // a = L/M = 2 exactly, so the interval test below is exact in floating point.
  const int M = 6;
  const double L = 2.0 * M;
  const Lattice<3> lat(L, M);
  const std::size_t N = 700;  // ~3 per box: some boxes empty, some above the mean
  const Gas3 gas = random_gas3(N, L, 42);
  const CoarseGrid<3> g =
      coarse_grain<3>({gas.x[0], gas.x[1], gas.x[2]}, {gas.v[0], gas.v[1], gas.v[2]}, lat);
  ASSERT_EQ(g.count.size(), cube(M));
  EXPECT_EQ(g.particles, N);
  EXPECT_DOUBLE_EQ(g.mean_count, static_cast<double>(N) / cube(M));
  std::size_t empty = 0;
  for (int iz = 0; iz < M; ++iz)
    for (int iy = 0; iy < M; ++iy)
      for (int ix = 0; ix < M; ++ix) {
        const std::array<int, 3> box = {ix, iy, iz};
        int n = 0;
        std::array<double, 3> sum{};
        for (std::size_t i = 0; i < N; ++i) {
          bool inside = true;
          for (int d = 0; d < 3; ++d)
            inside = inside && gas.x[d][i] >= 2.0 * box[d] && gas.x[d][i] < 2.0 * (box[d] + 1);
          if (!inside) continue;
          ++n;
          for (int d = 0; d < 3; ++d) sum[d] += gas.v[d][i];
        }
        const std::size_t b = (static_cast<std::size_t>(iz) * M + iy) * M + ix;
        EXPECT_EQ(g.count[b], n) << "box " << b;
        EXPECT_EQ(g.psi[b], n * static_cast<double>(cube(M)) > static_cast<double>(N) ? 1.0 : -1.0);
        if (n == 0) {
          ++empty;
          for (int d = 0; d < 3; ++d) EXPECT_EQ(g.u[d][b], 0.0);
          continue;
        }
        const double speed = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]) / n;
        for (int d = 0; d < 3; ++d) {
          EXPECT_NEAR(g.v[d][b], sum[d] / n, 1e-14);
          EXPECT_NEAR(g.u[d][b], sum[d] / n / speed, 1e-12);
        }
      }
  EXPECT_EQ(g.empty_boxes, empty);
  EXPECT_GT(empty, 0u);  // the test exercised the empty-box rule
}

TEST(CoarseGrain3, StrictMeanCountClampAndZeroVelocity) {
  const Lattice<3> lat(4.0, 2);  // 8 boxes of side 2; N = 8 particles, mean count 1
  const double top = std::nextafter(4.0, 0.0);
  // Box 0 holds two, boxes 1..5 one each, box 6 none, box 7 (the far corner, where x just below
  // L may round to x/a = M and is clamped) one at rest.
  const std::vector<double> x = {0.5, 1.5, 3.0, 0.1, 3.0, 0.1, 3.0, top};
  const std::vector<double> y = {0.5, 1.5, 0.1, 3.0, 3.0, 0.1, 0.1, top};
  const std::vector<double> z = {0.5, 1.5, 0.1, 0.1, 0.1, 3.0, 3.0, top};
  const std::vector<double> vx = {1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0};
  const std::vector<double> vy = {0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0};
  const std::vector<double> vz = {2.0, 0.0, -3.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const CoarseGrid<3> g = coarse_grain<3>({x, y, z}, {vx, vy, vz}, lat);
  EXPECT_EQ(g.count, (std::vector<std::int32_t>{2, 1, 1, 1, 1, 1, 0, 1}));
  EXPECT_EQ(g.psi, (std::vector<double>{1, -1, -1, -1, -1, -1, -1, -1}));  // 1 > 1 is false
  EXPECT_DOUBLE_EQ(g.v[0][0], 1.0);
  EXPECT_DOUBLE_EQ(g.v[1][0], 1.0);
  EXPECT_DOUBLE_EQ(g.v[2][0], 1.0);
  for (int d = 0; d < 3; ++d) EXPECT_DOUBLE_EQ(g.u[d][0], 1.0 / std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(g.u[2][1], -1.0);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(g.u[d][7], 0.0);  // |V| = 0
  EXPECT_EQ(g.empty_boxes, 1u);
  EXPECT_EQ(g.zero_velocity_boxes, 1u);
}

TEST(CoarseGrain3, RejectsBadInputNamingTheArray) {
  const Lattice<3> lat(10.0, 2);
  const std::vector<double> ok = {1.0, 2.0}, one = {1.0};
  const std::vector<double> out = {1.0, 10.0};
  const std::vector<double> nan = {1.0, std::numeric_limits<double>::quiet_NaN()};
  expect_input_error(
      [&] {
        coarse_grain<3>({ok, ok, one}, {ok, ok, ok}, lat);
      },
      {"coarse_grain", "z has 1"});
  expect_input_error([&] { coarse_grain<3>({ok, ok, ok}, {ok, ok, one}, lat); }, {"vz has 1"});
  expect_input_error(
      [&] {
        coarse_grain<3>({ok, ok, out}, {ok, ok, ok}, lat);
      },
      {"z[1] = 10", "[0, L)"});
  expect_input_error(
      [&] {
        coarse_grain<3>({ok, ok, ok}, {ok, ok, nan}, lat);
      },
      {"vz[1]", "not finite"});
}

// ---- correlation and structure factor --------------------------------------------------------

void expect_same(const CorrelationResult<3>& fast, const CorrelationResult<3>& ref) {
  constexpr double tol = 1e-12;
  EXPECT_EQ(fast.components, ref.components);
  EXPECT_NEAR(fast.c0, ref.c0, tol * std::abs(ref.c0));
  EXPECT_EQ(fast.r_count, ref.r_count);
  EXPECT_EQ(fast.k_count, ref.k_count);
  using Curve = std::vector<double> CorrelationResult<3>::*;
  const std::pair<Curve, const char*> curves[] = {
      {&CorrelationResult<3>::mean, "mean"},   {&CorrelationResult<3>::c_map, "c_map"},
      {&CorrelationResult<3>::s_map, "s_map"}, {&CorrelationResult<3>::c_raw, "c_raw"},
      {&CorrelationResult<3>::c, "c"},         {&CorrelationResult<3>::s, "s"},
      {&CorrelationResult<3>::r, "r"},         {&CorrelationResult<3>::k, "k"}};
  for (const auto& [curve, name] : curves) expect_all_near(fast.*curve, ref.*curve, tol, name);
  for (auto l :
       {&CorrelationLengths::quarter, &CorrelationLengths::half, &CorrelationLengths::zero}) {
    EXPECT_EQ((fast.lengths.*l).crossed, (ref.lengths.*l).crossed);
    if ((ref.lengths.*l).crossed) {
      EXPECT_NEAR((fast.lengths.*l).lattice, (ref.lengths.*l).lattice, 1e-10);
    }
  }
}

class Fft3MatchesDirectSum : public ::testing::TestWithParam<int> {};

TEST_P(Fft3MatchesDirectSum, ScalarGaussianField) {
  const int M = GetParam();
  const Lattice<3> lat(M * kPaperCellSide, M);
  const auto a = testing::gaussian_field(cube(M), 500 + M);
  expect_same(FieldCorrelation<3>(lat, {.keep_maps = true}).scalar(a),
              reference_correlation(lat, a));
}

TEST_P(Fft3MatchesDirectSum, ScalarSignField) {
  const int M = GetParam();
  const Lattice<3> lat(M * kPaperCellSide, M);
  const auto a = testing::sign_field(cube(M), 600 + M, 0.3);
  const CorrelationResult<3> fast = FieldCorrelation<3>(lat, {.keep_maps = true}).scalar(a);
  expect_same(fast, reference_correlation(lat, a));
  // Parseval: sum_q S(q) = M^3 C(0), and C(0) = 1 - <psi>^2 for a +-1 field.
  double total = 0.0;
  for (double s : fast.s_map) total += s;
  EXPECT_NEAR(total, static_cast<double>(cube(M)) * fast.c0, 1e-10 * total);
  EXPECT_NEAR(fast.c0, 1.0 - fast.mean[0] * fast.mean[0], 1e-12);
}

TEST_P(Fft3MatchesDirectSum, UnitVectorFieldWithEmptyBoxes) {
  const int M = GetParam();
  const Lattice<3> lat(M * kPaperCellSide, M);
  Rng rng(700 + M);
  std::array<std::vector<double>, 3> u;
  for (auto& c : u) c.assign(cube(M), 0.0);
  for (std::size_t i = 0; i < cube(M); ++i) {
    if (rng.uniform() < 0.15) continue;  // u = 0 in an "empty box"
    const auto n = random_direction(rng);
    for (int d = 0; d < 3; ++d) u[d][i] = n[d];
  }
  const CorrelationResult<3> fast =
      FieldCorrelation<3>(lat, {.keep_maps = true}).vector(u[0], u[1], u[2]);
  EXPECT_EQ(fast.components, 3);
  expect_same(fast, reference_correlation(lat, u[0], u[1], u[2]));
  // The lengths are those of the dimension-free rule on the normalised curve.
  const CorrelationLengths expect = correlation_lengths(fast.c, lat.cell_side());
  EXPECT_EQ(fast.lengths.zero.crossed, expect.zero.crossed);
  if (expect.zero.crossed) { EXPECT_EQ(fast.lengths.zero.length, expect.zero.length); }
}

INSTANTIATE_TEST_SUITE_P(Lattices, Fft3MatchesDirectSum, ::testing::Values(6, 7, 8, 9, 10));

TEST(Correlation3, PlaneWaveHasItsStructureFactorAtItsWavevector) {
  // a(R) = cos(2 pi q0.R / M): B(q) = M^3/2 at q = +-q0, 0 elsewhere, so S(+-q0) = M^3/4, and
  // C(r) = cos(2 pi q0.r / M) / 2. q0 = (3, 9, 1) has minimum image (3, -1, 1), |q0| = sqrt(11):
  // shell 3; its mirror -q0 = (7, 1, 9) lies in the half of the zone FFTW does not store.
  const int M = 10;
  const Lattice<3> lat(M * 1.5, M);
  const std::array<int, 3> q0 = {3, 9, 1};
  std::vector<double> a(cube(M)), expect_c(cube(M));
  for (std::size_t i = 0; i < cube(M); ++i) {
    const auto R = lat.coords(i);
    const double phase = 2.0 * std::numbers::pi * (q0[0] * R[0] + q0[1] * R[1] + q0[2] * R[2]) / M;
    a[i] = std::cos(phase);
    expect_c[i] = 0.5 * std::cos(phase);
  }
  const CorrelationResult<3> res = FieldCorrelation<3>(lat, {.keep_maps = true}).scalar(a);
  const double peak = static_cast<double>(cube(M)) / 4.0;
  const std::size_t plus = lat.index(q0), minus = lat.index({M - q0[0], M - q0[1], M - q0[2]});
  for (std::size_t i = 0; i < cube(M); ++i)
    EXPECT_NEAR(res.s_map[i], i == plus || i == minus ? peak : 0.0, 1e-11 * peak)
        << "q index " << i;
  expect_all_near(res.c_map, expect_c, 1e-12, "c_map");
  EXPECT_NEAR(res.c0, 0.5, 1e-12);
  // Shell 3 holds the two peaks among its k_count[3] wavevectors; the other shells nothing.
  const int shell = static_cast<int>(std::lround(std::sqrt(11.0)));  // 3.32 -> shell 3
  for (int n = 1; n <= lat.max_shell(); ++n)
    EXPECT_NEAR(res.s[n - 1], n == shell ? 2.0 * peak / res.k_count[n - 1] : 0.0, 1e-11 * peak)
        << "shell " << n;
  EXPECT_NEAR(res.k[shell - 1], shell * 2.0 * std::numbers::pi / lat.box_length(), 1e-15);
}

TEST(Correlation3, FieldConstantInZReproducesItsCrossSection) {
  // a3(x, y, z) = a2(x, y): C3(dx, dy, dz) = C2(dx, dy) for every dz, and B3(q) = M B2(qx, qy)
  // at qz = 0, 0 otherwise, so S3(qx, qy, 0) = M S2(qx, qy) (S per site: |B|^2 / M^D).
  const int M = 9;
  const Lattice<2> lat2(M * 2.0, M);
  const Lattice<3> lat3(M * 2.0, M);
  const std::size_t sq = static_cast<std::size_t>(M) * M;
  const auto ux2 = testing::gaussian_field(sq, 31), uy2 = testing::gaussian_field(sq, 32, -0.2);
  std::vector<double> ux3(cube(M)), uy3(cube(M)), uz3(cube(M), 0.0);
  for (std::size_t i = 0; i < cube(M); ++i) {
    ux3[i] = ux2[i % sq];
    uy3[i] = uy2[i % sq];
  }
  const CorrelationResult<2> c2 = FieldCorrelation<2>(lat2, {.keep_maps = true}).vector(ux2, uy2);
  const CorrelationResult<3> c3 =
      FieldCorrelation<3>(lat3, {.keep_maps = true}).vector(ux3, uy3, uz3);
  EXPECT_NEAR(c3.c0, c2.c0, 1e-12 * c2.c0);
  EXPECT_NEAR(c3.c_raw[0], c2.c_raw[0], 1e-12 * c2.c0);  // shell 0 is the origin in both
  for (std::size_t i = 0; i < cube(M); ++i) {
    const std::size_t plane = i % sq;
    EXPECT_NEAR(c3.c_map[i], c2.c_map[plane], 1e-12 * c2.c0) << "r index " << i;
    const double s = i < sq ? M * c2.s_map[plane] : 0.0;
    EXPECT_NEAR(c3.s_map[i], s, 1e-11 * M * c2.c0) << "q index " << i;
  }
}

TEST(Correlation3, RejectsFieldsOfTheWrongSize) {
  const Lattice<3> lat(8.0, 4);
  const std::vector<double> flat(16, 1.0);
  expect_input_error([&] { FieldCorrelation<3>(lat).scalar(flat); }, {"component 0", "M^3 = 64"});
  expect_input_error([&] { reference_correlation(lat, flat); }, {"reference_correlation", "M^3"});
}

// ---- velocity distribution -----------------------------------------------------------------

TEST(VelocityDistribution3, MatchesDirectSums) {
  const std::size_t N = 20000;
  Rng rng(9);
  std::array<std::vector<double>, 3> v;
  for (auto& c : v) {
    c.resize(N);
    for (auto& x : c) x = 0.7 * gaussian(rng);
  }
  const VelocityHistogramParams params{.bins = 40, .range = 4.0};
  const VelocityStats s = velocity_distribution(v[0], v[1], v[2], params);

  double sum2 = 0.0;
  for (const auto& c : v)
    for (double x : c) sum2 += x * x;
  const double T = sum2 / (3.0 * N);
  std::array<double, 3> m2{}, m4{};
  std::vector<double> counts(params.bins, 0.0);
  std::size_t tail = 0;
  const double dc = 2.0 * params.range / params.bins;
  for (int d = 0; d < 3; ++d)
    for (double x : v[d]) {
      const double c = x / std::sqrt(T);
      m2[d] += c * c;
      m4[d] += c * c * c * c;
      tail += std::abs(c) > 3.0;
      for (int b = 0; b < params.bins; ++b)
        if (c >= -params.range + b * dc && c < -params.range + (b + 1) * dc) counts[b] += 1.0;
    }
  EXPECT_EQ(s.samples, 3 * N);
  EXPECT_NEAR(s.temperature, T, 1e-13 * T);
  const double* per_axis[3] = {&s.kurtosis_x, &s.kurtosis_y, &s.kurtosis_z};
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(*per_axis[d], (m4[d] / N) / ((m2[d] / N) * (m2[d] / N)), 1e-12) << "axis " << d;
    EXPECT_NEAR(*per_axis[d], 3.0, 0.15) << "axis " << d;  // Gaussian; sd sqrt(24/N) = 0.035
  }
  const double p2 = m2[0] + m2[1] + m2[2], p4 = m4[0] + m4[1] + m4[2], n3 = 3.0 * N;
  EXPECT_NEAR(s.kurtosis, (p4 / n3) / ((p2 / n3) * (p2 / n3)), 1e-12);
  EXPECT_NEAR(s.tail_weight, tail / n3, 1e-15);
  double inside = 0.0;
  for (int b = 0; b < params.bins; ++b) {
    EXPECT_NEAR(s.f[b], counts[b] / (n3 * dc), 1e-12) << "bin " << b;
    inside += counts[b];
  }
  EXPECT_NEAR(s.outside_fraction, 1.0 - inside / n3, 1e-15);
}

TEST(VelocityDistribution3, EqualSpeedsInRandomDirectionsHaveKurtosisNineFifths) {
  // c = s cos(theta) with cos(theta) uniform on [-1, 1]: <c^4>/<c^2>^2 = (1/5)/(1/9) = 9/5.
  const std::size_t N = 40000;
  Rng rng(10);
  std::array<std::vector<double>, 3> v;
  for (auto& c : v) c.resize(N);
  for (std::size_t i = 0; i < N; ++i) {
    const auto n = random_direction(rng);
    for (int d = 0; d < 3; ++d) v[d][i] = 2.0 * n[d];
  }
  const VelocityStats s = velocity_distribution(v[0], v[1], v[2]);
  EXPECT_NEAR(s.temperature, 4.0 / 3.0, 1e-12);  // |v|^2 = 4 for every particle
  EXPECT_NEAR(s.kurtosis, 9.0 / 5.0, 0.03);
  EXPECT_NEAR(s.kurtosis_z, 9.0 / 5.0, 0.05);
  EXPECT_EQ(s.tail_weight, 0.0);  // |c| <= 2/sqrt(4/3) = sqrt(3) < 3
}

TEST(VelocityDistribution3, RejectsBadInputNamingTheComponent) {
  const std::vector<double> ok = {1.0, 2.0}, one = {1.0};
  const std::vector<double> nan = {1.0, std::numeric_limits<double>::quiet_NaN()};
  VelocityDistribution<3> d;
  expect_input_error([&] { d.accumulate(ok, ok, one); }, {"vz has 1"});
  expect_input_error([&] { d.accumulate(ok, ok, nan); }, {"vz[1]", "not finite"});
  EXPECT_EQ(d.frames(), 0u);
  d.accumulate(ok, ok, ok);
  EXPECT_EQ(d.reduce().samples, 6u);
  EXPECT_TRUE(std::isnan(velocity_distribution(ok, ok).kurtosis_z));  // 2D has no z
}

}  // namespace
}  // namespace granmd::analysis
