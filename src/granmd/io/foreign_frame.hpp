#pragma once
// The rules by which a frame written by another program (LAMMPS data files and dumps, H5MD files
// of other writers) becomes a granmd state: a square periodic box with its origin at 0, a
// two-dimensional system, particles numbered 0..N-1. Each rule is stated once, here, and shared by
// the readers (docs/file-formats.md, "Files from other programs").
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "granmd/core/box.hpp"

namespace granmd {

class LineReader;

namespace foreign {

// Box sides equal to this relative tolerance are one square side: LAMMPS stores a side as
// hi - lo, which may round differently for x and y.
inline constexpr double kSquareTolerance = 1e-12;

// A file in three dimensions holds a two-dimensional system when every particle's z lies within
// kPlanarTolerance * L of the first particle's and every |vz| is at most kPlanarTolerance times
// the largest in-plane speed (a LAMMPS run with `dimension 2` has z = 0 and vz = 0 exactly; the
// tolerance admits float32 copies and rounding, never a real third dimension).
inline constexpr double kPlanarTolerance = 1e-6;

// A coordinate this many box lengths from the box is not a position in it (wrapping it would keep
// none of its digits); unwrapped coordinates a few box lengths away are fine.
inline constexpr double kFarFactor = 1e6;

// The side L of a box lx x ly: InputError "<where>: the box is lx x ly, not square; ..." unless
// the sides are equal (kSquareTolerance), and for sides that are not positive and finite.
double square_side(double lx, double ly, const std::string& where);

// InputError "<where(i)>: a three-dimensional system ..." unless z and vz describe a 2D system
// (kPlanarTolerance), i the offending particle in the arrays' order and where(i) its place in the
// file ("<file>:<line>", or the dataset and particle). vx, vy give the in-plane speed scale, L the
// length scale. Empty z or vz: nothing to check.
void check_planar(std::span<const double> z, std::span<const double> vx, std::span<const double> vy,
                  std::span<const double> vz, double L,
                  const std::function<std::string(std::size_t)>& where);

// u = x - lo (the box origin moved to 0) wrapped into [0, L), or false for a coordinate
// kFarFactor box lengths away (the caller names it). The box lengths taken off are added to
// `image` (the file's image count of that coordinate, 0 where it has none), so that an unwrapped
// input keeps its unwrapped position u + image L.
bool into_box(double x, double lo, const Box& box, double& u, std::int64_t& image);

// `image` as granmd keeps it (32 bits, as GSD), or false when it does not fit.
bool set_image(std::int64_t image, std::int32_t& kept);

// The slots 0..N-1 of the LAMMPS atom ids 1..N of one section or frame, in any order: an id
// outside 1..N (a gap, or ids that do not start at 1) or seen twice -> InputError at the reader's
// line, naming the id.
class IdSlots {
 public:
  explicit IdSlots(std::size_t n) : line_(n, 0) {}
  std::size_t take(std::int64_t id, const LineReader& at);

 private:
  std::vector<std::size_t> line_;  // line where each slot's id was seen, 0 = not yet
};

}  // namespace foreign
}  // namespace granmd
