#pragma once
// The rules by which a frame written by another program (LAMMPS data files and dumps, H5MD and
// GSD files of other writers) becomes a granmd state: a square periodic box (a cube in 3D) with its
// origin at 0, particles numbered 0..N-1, in two or three dimensions. Each rule is stated once,
// here, and shared by the readers (docs/file-formats.md, "Files from other programs").
//
// Two or three dimensions (frame_dimension): a frame stored in three dimensions (z in the file)
// is read as a 2D state when it holds a flat system, every particle's z within kPlanarTolerance L
// of the first one's and every |vz| at most kPlanarTolerance times the largest in-plane speed
// (what LAMMPS's `dimension 2` writes: z = 0, vz = 0, a thin z box); z, vz and the z image are
// then dropped and the z side of the box is not used. Any other such frame is read as a 3D state
// (dimension = 3; z, vz, image_z filled, z folded into [0, L) as x and y are), which needs a box
// periodic in x, y and z with three equal sides, a cube [L, L, L] (kSquareTolerance); otherwise
// InputError naming the particle that is not flat and what the box is.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "granmd/core/box.hpp"

namespace granmd {

class LineReader;

namespace foreign {

// Box sides equal to this relative tolerance are one square (or cube) side: LAMMPS stores a side
// as hi - lo, which may round differently for x, y and z.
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

// A particle's place in the file, for messages: "<file>:<line>", or "<file>: dataset '...',
// frame f, particle k"; i is the particle in the arrays' order.
using Where = std::function<std::string(std::size_t)>;

// What a frame stored in three dimensions says about the third one.
struct ThirdDimension {
  std::span<const double> z;   // every particle's z as the file has it (lengths as x, y); empty:
                               // the file has no z (a dump without a z column)
  std::span<const double> vz;  // every particle's vz; empty: the file has none
  Where z_at, vz_at;           // where a particle's z / vz is in the file
  std::optional<double> lz;    // the box's z side (zhi - zlo, the third edge); none: no z bounds
  bool periodic = true;        // whether z is periodic (files that record no boundary: true)
  std::string box_at;          // where the box is in the file: "lines 6-8", "dataset '...'"
  std::string boundary;        // z's boundary as the file writes it, for messages ("ff", "none")
};

// The dimension of the state a frame becomes, by the rule at the top: 2 for a flat system (and
// for a file without z), 3 for any other when the box is a periodic cube of side L (L: the square
// side of x and y, already checked). A system that is not flat in a box that is not a periodic
// cube, or 3D without vz: InputError "<z_at(i)>: a three-dimensional system: ..., and the box
// (<box_at>) is lx x ly x lz, not a cube; ...". vx, vy give the in-plane speed scale.
int frame_dimension(const ThirdDimension& third, std::span<const double> vx,
                    std::span<const double> vy, double L);

// u = x - lo (the box origin moved to 0) wrapped into [0, L), or false for a coordinate
// kFarFactor box lengths away (the caller names it). The box lengths taken off are added to
// `image` (the file's image count of that coordinate, 0 where it has none), so that an unwrapped
// input keeps its unwrapped position u + image L. The same for x, y and (in 3D) z.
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

// A text file's atom count bounded by its size before anything is allocated for it: an atom's
// line holds at least an id, a type and two coordinates ("1 1 0 0\n", kMinAtomLineBytes), so a
// count above file size / kMinAtomLineBytes is a damaged header. Fails at the reader's current
// line, naming `what` (the header field) and the file's size.
inline constexpr std::int64_t kMinAtomLineBytes = 8;
void require_atoms_fit(const LineReader& at, std::int64_t atoms, std::string_view what);

}  // namespace foreign
}  // namespace granmd
