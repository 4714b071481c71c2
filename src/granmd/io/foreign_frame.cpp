#include "granmd/io/foreign_frame.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include <fmt/format.h>

#include "granmd/core/error.hpp"
#include "granmd/io/line_reader.hpp"

namespace granmd::foreign {

double square_side(double lx, double ly, const std::string& where) {
  if (!(std::isfinite(lx) && std::isfinite(ly) && lx > 0 && ly > 0))
    throw InputError(fmt::format("{}: the box is {} x {}; positive finite box sides are expected",
                                 where, lx, ly));
  if (std::abs(lx - ly) > kSquareTolerance * std::max(lx, ly))
    throw InputError(fmt::format("{}: the box is {} x {}, not square; granmd simulates a square "
                                 "periodic box L x L",
                                 where, lx, ly));
  return lx;
}

void check_planar(std::span<const double> z, std::span<const double> vx, std::span<const double> vy,
                  std::span<const double> vz, double L,
                  const std::function<std::string(std::size_t)>& where) {
  constexpr std::string_view kRule =
      "granmd is two-dimensional and reads a 3D file only when every particle has the same z and "
      "vz = 0";
  std::size_t far = 0;
  for (std::size_t i = 0; i < z.size(); ++i)
    if (std::abs(z[i] - z[0]) > std::abs(z[far] - z[0])) far = i;
  if (!z.empty() && !(std::abs(z[far] - z[0]) <= kPlanarTolerance * L))
    throw InputError(fmt::format(
        "{}: a three-dimensional system: z = {} here but z = {} for the first particle ({}), more "
        "than {:g} L = {:.6g} apart; {}",
        where(far), z[far], z[0], where(0), kPlanarTolerance, kPlanarTolerance * L, kRule));
  double v2 = 0;
  for (std::size_t i = 0; i < vx.size() && i < vy.size(); ++i)
    v2 = std::max(v2, vx[i] * vx[i] + vy[i] * vy[i]);
  std::size_t fast = 0;
  for (std::size_t i = 0; i < vz.size(); ++i)
    if (std::abs(vz[i]) > std::abs(vz[fast])) fast = i;
  if (!vz.empty() && !(std::abs(vz[fast]) <= kPlanarTolerance * std::sqrt(v2)))
    throw InputError(fmt::format(
        "{}: a three-dimensional system: vz = {}, more than {:g} times the largest in-plane speed "
        "{:.6g}; {}",
        where(fast), vz[fast], kPlanarTolerance, std::sqrt(v2), kRule));
}

bool into_box(double x, double lo, const Box& box, double& u, std::int64_t& image) {
  const double shifted = x - lo;
  if (!(std::abs(shifted) <= kFarFactor * box.length)) return false;
  std::int32_t taken = 0;
  u = box.wrap(shifted, taken);
  image += taken;
  return true;
}

bool set_image(std::int64_t image, std::int32_t& kept) {
  if (image < std::numeric_limits<std::int32_t>::min() ||
      image > std::numeric_limits<std::int32_t>::max())
    return false;
  kept = static_cast<std::int32_t>(image);
  return true;
}

std::size_t IdSlots::take(std::int64_t id, const LineReader& at) {
  const auto n = static_cast<std::int64_t>(line_.size());
  if (id < 1 || id > n)
    at.fail(fmt::format("atom id {} is outside 1..{}; the ids of the {} atoms must be 1..{} in any "
                        "order, without gaps (granmd numbers them 0..N-1)",
                        id, n, n, n));
  std::size_t& seen = line_[static_cast<std::size_t>(id - 1)];
  if (seen != 0) at.fail(fmt::format("atom id {} appears twice (first at line {})", id, seen));
  seen = at.number();
  return static_cast<std::size_t>(id - 1);
}

}  // namespace granmd::foreign
