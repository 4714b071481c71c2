#include "granmd/io/foreign_frame.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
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
    throw InputError(
        fmt::format("{}: the box is {} x {}, not square; granmd simulates a square "
                    "periodic box L x L (in 3D a cube [L, L, L])",
                    where, lx, ly));
  return lx;
}

namespace {

constexpr std::string_view kRule =
    "granmd reads a 3D file as a 2D system when every particle has the same z and vz = 0, else as "
    "a 3D system, in a box periodic in x, y and z with three equal sides: a cube [L, L, L]";

// Why the frame is not a flat (2D) system: "<where>: a three-dimensional system: ...", naming
// the particle farthest from the first one's z, or the fastest in z; nothing when it is flat.
std::optional<std::string> not_flat(const ThirdDimension& t, std::span<const double> vx,
                                    std::span<const double> vy, double L) {
  const std::span<const double> z = t.z, vz = t.vz;
  std::size_t far = 0;
  for (std::size_t i = 0; i < z.size(); ++i)
    if (std::abs(z[i] - z[0]) > std::abs(z[far] - z[0])) far = i;
  if (!z.empty() && !(std::abs(z[far] - z[0]) <= kPlanarTolerance * L))
    return fmt::format(
        "{}: a three-dimensional system: z = {} here but z = {} for the first particle ({}), more "
        "than {:g} L = {:.6g} apart",
        t.z_at(far), z[far], z[0], t.z_at(0), kPlanarTolerance, kPlanarTolerance * L);
  double v2 = 0;  // the largest in-plane speed, squared
  for (std::size_t i = 0; i < vx.size() && i < vy.size(); ++i)
    v2 = std::max(v2, vx[i] * vx[i] + vy[i] * vy[i]);
  std::size_t fast = 0;
  for (std::size_t i = 0; i < vz.size(); ++i)
    if (std::abs(vz[i]) > std::abs(vz[fast])) fast = i;
  if (!vz.empty() && !(std::abs(vz[fast]) <= kPlanarTolerance * std::sqrt(v2)))
    return fmt::format(
        "{}: a three-dimensional system: vz = {}, more than {:g} times the largest in-plane speed "
        "{:.6g}",
        t.vz_at(fast), vz[fast], kPlanarTolerance, std::sqrt(v2));
  return std::nullopt;
}

}  // namespace

int frame_dimension(const ThirdDimension& third, std::span<const double> vx,
                    std::span<const double> vy, double L) {
  const std::optional<std::string> breach = not_flat(third, vx, vy, L);
  if (!breach) return 2;
  // A 3D state: the box must be the cube of side L, periodic in z too (x and y are checked by
  // the reader, with the square side L).
  std::string box;
  if (!third.lz)
    box = fmt::format("the box ({}) has no z side", third.box_at);
  else if (!(std::isfinite(*third.lz) &&
             std::abs(*third.lz - L) <= kSquareTolerance * std::max(L, std::abs(*third.lz))))
    box = fmt::format("the box ({}) is {} x {} x {}, not a cube", third.box_at, L, L, *third.lz);
  else if (!third.periodic)
    box = fmt::format("the box ({}) is not periodic in z (boundary {})", third.box_at,
                      third.boundary);
  if (!box.empty()) throw InputError(fmt::format("{}, and {}; {}", *breach, box, kRule));
  if (third.z.empty())
    throw InputError(
        fmt::format("{}, but the file has no z; a 3D system needs every particle's "
                    "x, y and z",
                    *breach));
  if (third.vz.empty())
    throw InputError(
        fmt::format("{}, but the file has no vz; a 3D system needs the velocities "
                    "vx, vy and vz",
                    *breach));
  return 3;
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
    at.fail(
        fmt::format("atom id {} is outside 1..{}; the ids of the {} atoms must be 1..{} in any "
                    "order, without gaps (granmd numbers them 0..N-1)",
                    id, n, n, n));
  std::size_t& seen = line_[static_cast<std::size_t>(id - 1)];
  if (seen != 0) at.fail(fmt::format("atom id {} appears twice (first at line {})", id, seen));
  seen = at.number();
  return static_cast<std::size_t>(id - 1);
}

void require_atoms_fit(const LineReader& at, std::int64_t atoms, std::string_view what) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(at.file(), ec);
  if (ec) return;  // not a sized file: the reader's own checks apply
  const auto most = static_cast<std::int64_t>(size / kMinAtomLineBytes);
  if (atoms > most)
    at.fail(
        fmt::format("'{}' says {} atoms, but the file has {} bytes: at most {} atom lines of "
                    "{} bytes or more fit in it (a damaged or truncated file)",
                    what, atoms, size, most, kMinAtomLineBytes));
}

}  // namespace granmd::foreign
