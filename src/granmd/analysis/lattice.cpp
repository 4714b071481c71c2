#include "granmd/analysis/lattice.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "granmd/core/error.hpp"

namespace granmd::analysis {

int default_lattice(double box_length, double cell_side) {
  if (!std::isfinite(box_length) || box_length <= 0.0)
    throw InputError(
        fmt::format("default_lattice: box_length L = {} must be finite and > 0", box_length));
  if (!std::isfinite(cell_side) || cell_side <= 0.0)
    throw InputError(
        fmt::format("default_lattice: cell_side = {} must be finite and > 0", cell_side));
  const double m = std::round(box_length / cell_side);
  if (m < 2.0)
    throw InputError(fmt::format(
        "default_lattice: box_length L = {} and cell_side = {} give M = round(L/cell_side) = {} "
        "boxes per side; expected M >= 2",
        box_length, cell_side, m));
  if (m > kMaxLatticeSize)
    throw InputError(fmt::format(
        "default_lattice: box_length L = {} and cell_side = {} give M = {} > {} boxes per side",
        box_length, cell_side, m, kMaxLatticeSize));
  return static_cast<int>(m);
}

template <int D>
Lattice<D>::Lattice(double box_length, int boxes_per_side) : m_(boxes_per_side), l_(box_length) {
  if (boxes_per_side < 2)
    throw InputError(
        fmt::format("lattice size M = {}: expected M >= 2 boxes per side", boxes_per_side));
  if (boxes_per_side > kMaxLatticeSizeIn<D>)
    throw InputError(fmt::format("lattice size M = {}: expected M <= {} boxes per side",
                                 boxes_per_side, kMaxLatticeSizeIn<D>));
  if (!std::isfinite(box_length) || box_length <= 0.0)
    throw InputError(fmt::format("box_length L = {}: expected a finite box side > 0", box_length));
  if (box_length / boxes_per_side < kMinCellSide)
    throw InputError(fmt::format(
        "lattice size M = {} does not fit box side L = {}: cell side L/M = {} is below the "
        "minimum {} (one particle diameter R1); use M <= {}",
        boxes_per_side, box_length, box_length / boxes_per_side, kMinCellSide,
        static_cast<long long>(std::floor(box_length / kMinCellSide))));
}

template <int D>
double Lattice<D>::dk() const {
  return 2.0 * std::numbers::pi / l_;
}

template class Lattice<2>;
template class Lattice<3>;

}  // namespace granmd::analysis
