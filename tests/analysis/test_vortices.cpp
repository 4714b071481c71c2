#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "granmd/analysis/vortices.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;

constexpr int M = 16;

// Direction field with angle theta(ix, iy) (box centres at integer coordinates).
template <class Angle>
void field(Angle angle, std::vector<double>& ux, std::vector<double>& uy) {
  ux.assign(M * M, 0.0);
  uy.assign(M * M, 0.0);
  for (int iy = 0; iy < M; ++iy)
    for (int ix = 0; ix < M; ++ix) {
      const double th = angle(ix, iy);
      ux[iy * M + ix] = std::cos(th);
      uy[iy * M + ix] = std::sin(th);
    }
}

long total_charge(const VortexCount& v) {
  long q = 0;
  for (auto c : v.charge) q += c;
  return q;
}

TEST(Vortices, UniformFieldHasNone) {
  std::vector<double> ux, uy;
  field([](int, int) { return 0.7; }, ux, uy);
  const VortexCount v = count_vortices(ux, uy, Lattice<2>(M * 7.0, M));
  EXPECT_EQ(v.plus, 0u);
  EXPECT_EQ(v.minus, 0u);
  EXPECT_EQ(v.skipped, 0u);
  EXPECT_EQ(v.plaquettes, static_cast<std::size_t>(M * M));
}

TEST(Vortices, PlantedVortexAndAntivortex) {
  const Lattice<2> lat(M * 7.0, M);
  for (int sign : {+1, -1}) {
    std::vector<double> ux, uy;
    // centred on plaquette (7, 7), whose corners are the boxes (7..8, 7..8)
    field([sign](int ix, int iy) { return std::atan2(sign * (iy - 7.5), ix - 7.5); }, ux, uy);
    const VortexCount v = count_vortices(ux, uy, lat);
    EXPECT_EQ(v.charge[7 * M + 7], sign);
    // away from the seams of the (non-periodic) planted field only the planted defect exists
    int interior_plus = 0, interior_minus = 0;
    for (int iy = 2; iy < M - 3; ++iy)
      for (int ix = 2; ix < M - 3; ++ix) {
        interior_plus += v.charge[iy * M + ix] == 1;
        interior_minus += v.charge[iy * M + ix] == -1;
      }
    EXPECT_EQ(interior_plus, sign > 0 ? 1 : 0);
    EXPECT_EQ(interior_minus, sign > 0 ? 0 : 1);
    EXPECT_EQ(total_charge(v), 0);  // the torus carries no net charge
  }
}

TEST(Vortices, PairIsCountedExactly) {
  const Lattice<2> lat(M * 7.0, M);
  std::vector<double> ux, uy;
  field([](int ix,
           int iy) { return std::atan2(iy - 7.5, ix - 5.5) - std::atan2(iy - 7.5, ix - 9.5); },
        ux, uy);
  const VortexCount v = count_vortices(ux, uy, lat);
  EXPECT_EQ(v.plus, 1u);
  EXPECT_EQ(v.minus, 1u);
  EXPECT_EQ(v.other, 0u);
  EXPECT_EQ(v.charge[7 * M + 5], 1);
  EXPECT_EQ(v.charge[7 * M + 9], -1);
  EXPECT_DOUBLE_EQ(v.density_plus, 1.0 / (lat.box_length() * lat.box_length()));
  EXPECT_DOUBLE_EQ(v.density_minus, v.density_plus);
}

TEST(Vortices, PlaquettesTouchingEmptyBoxesAreSkipped) {
  std::vector<double> ux, uy;
  field([](int, int) { return 0.0; }, ux, uy);
  ux[0] = uy[0] = 0.0;  // box (0, 0) empty: plaquettes (0,0), (M-1,0), (0,M-1), (M-1,M-1)
  const Lattice<2> lat(M * 7.0, M);
  const VortexCount v = count_vortices(ux, uy, lat);
  EXPECT_EQ(v.skipped, 4u);
  EXPECT_DOUBLE_EQ(v.valid_area, (M * M - 4) * 49.0);
  EXPECT_EQ(v.plus + v.minus, 0u);
}

TEST(Vortices, RejectsBadFields) {
  const std::vector<double> small(10, 1.0), ok(M * M, 1.0);
  expect_input_error([&] { count_vortices(small, ok, Lattice<2>(M * 7.0, M)); }, {"ux", "M^2"});
}

}  // namespace
}  // namespace granmd::analysis
