#pragma once
// Topological defects of the direction field u (paper: "emergence and diffusive coarsening of
// vortices"; generalised Porod tail k^-(d+n) of S_uu).
//
// Plaquette (ix, iy) has the corners at the box centres (ix, iy), (ix+1, iy), (ix+1, iy+1),
// (ix, iy+1) (periodic), visited counter-clockwise (x right, y up); its centre lies at
// ((ix+1) a, (iy+1) a). With theta = angle of u, the winding number is
//   q = (1 / 2 pi) sum_edges wrap(theta_next - theta_this),  wrap() into (-pi, pi],
// computed as atan2(u x u', u . u') per edge, so q is an integer: +1 vortex, -1 antivortex
// (|q| = 2 is possible only for degenerate fields and is counted as such in `other`).
// Plaquettes with a corner where u = 0 (empty box or zero mean velocity) are skipped and
// counted in `skipped`. On the torus the total charge sum q vanishes when nothing is skipped.
// Densities are per unit area of the whole box: count / L^2 (R1^-2).
// Two-dimensional only (the Lattice argument is the square one): the winding of an angle exists
// for a planar field. A 3D frame reports no vortices (FrameResult<3>::vortices is
// VorticesNotMeasured, frame_analysis.hpp), not a count of zero.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "granmd/analysis/lattice.hpp"

namespace granmd::analysis {

struct VortexCount {
  std::size_t plus = 0;             // q = +1
  std::size_t minus = 0;            // q = -1
  std::size_t other = 0;            // |q| >= 2
  std::size_t skipped = 0;          // plaquettes touching a u = 0 box
  std::size_t plaquettes = 0;       // M^2
  double density_plus = 0.0;        // plus / L^2
  double density_minus = 0.0;       // minus / L^2
  double valid_area = 0.0;          // (plaquettes - skipped) a^2
  std::vector<std::int8_t> charge;  // q per plaquette [iy*M + ix], 0 where skipped
};

// Throws InputError if ux or uy is not an M^2 finite field.
VortexCount count_vortices(std::span<const double> ux, std::span<const double> uy,
                           const Lattice<2>& lattice);

}  // namespace granmd::analysis
