#pragma once
// Everything measured on one frame, in one call: the in-situ observer of the run driver and the
// post-hoc CLI (on H5MD frames) call the same function, so both give the same numbers for the
// same arrays. Bit-identical results need the particles in the same order (floating-point sums
// over particles depend on the order; counts, psi, clusters and vortex charges do not): pass them
// in id order, as the H5MD frames store them.
//
// Per frame: coarse grid (psi, u) -> C, S and the lengths L_0.25, L_0.5, first zero for psi and
// u; velocity distribution statistics; vortex counts of u; friends-of-friends clusters.
//
// In D = 2 (disks in a square, the paper's) or D = 3 (spheres in a cube of side L): the same
// stages on the M^D lattice (M = analysis.lattice or round(L / cell_side) in both), C and S over
// circular or spherical shells, the D velocity components pooled, clusters by minimum image in D
// components. Vortices are measured in 2D only (see VorticesNotMeasured).
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "granmd/analysis/analysis_file.hpp"
#include "granmd/analysis/clusters.hpp"
#include "granmd/analysis/coarse_grain.hpp"
#include "granmd/analysis/correlation.hpp"
#include "granmd/analysis/fits.hpp"
#include "granmd/analysis/velocity_distribution.hpp"
#include "granmd/analysis/vortices.hpp"

namespace granmd::analysis {

struct FrameAnalysisParams {
  double cell_side = kPaperCellSide;  // used when M = 0: M = round(L / cell_side)
  VelocityHistogramParams velocity{};
  bool clusters = true;  // friends-of-friends (the most expensive part, O(N))
  double cluster_cut = kContactDistance;
  bool keep_grid = false;            // keep the coarse grid (fields) in the result
  bool keep_maps = false;            // keep the full C and S maps
  bool keep_vortex_charges = false;  // keep the per-plaquette charges
  double porod_kl_min = 3.0;         // Porod window, see fits.hpp
  double porod_kmax_fraction = 0.5;
};

struct FrameTimings {  // seconds of wall time per stage
  double coarse_grain = 0, correlation = 0, velocity = 0, vortices = 0, clusters = 0, total = 0;
};

// What a 3D frame holds where a 2D frame holds its VortexCount. The vortices of vortices.hpp are
// point defects of a planar direction field: the winding of the angle of u = (ux, uy) around a
// plaquette. A three-component u has no such angle (its defects are hedgehogs and lines, of other
// codimension), so nothing is counted in 3D; this type, rather than a count of zeros, says so.
struct VorticesNotMeasured {
  static constexpr std::string_view reason =
      "not measured: vortices are winding-number defects of a planar (2D) direction field; a "
      "three-dimensional frame has none";
};

template <int D>
struct FrameResult {
  static_assert(D == 2 || D == 3, "frames are two- or three-dimensional");
  static constexpr int dimension = D;
  static constexpr bool has_vortices = D == 2;
  double time = 0.0;
  double box_length = 0.0;
  int lattice = 0;  // M (M^D boxes)
  std::size_t particles = 0;
  double mean_count = 0.0;  // N / M^D
  std::size_t empty_boxes = 0;
  CorrelationResult<D> psi, u;
  PorodFit psi_porod, u_porod;  // window from each field's own L_0.25
  VelocityStats velocity;       // D components pooled; kurtosis_z NaN in 2D
  std::conditional_t<D == 2, VortexCount, VorticesNotMeasured> vortices;
  ClusterResult clusters;  // empty (particles = 0) when params.clusters is false
  CoarseGrid<D> grid;      // only with keep_grid
  FrameTimings timings;
};

class FrameAnalysis {
 public:
  explicit FrameAnalysis(FrameAnalysisParams params = {});

  // A frame in the box [0, L)^D, the components of positions and velocities as arrays
  // (x, y[, z]), on the M^D lattice (M <= 0 selects default_lattice(L, params.cell_side)); in 3D
  // without vortices. Throws InputError (bad M, positions outside [0, L), mismatched lengths, ...).
  template <int D>
  FrameResult<D> compute(const std::array<std::span<const double>, D>& positions,
                         const std::array<std::span<const double>, D>& velocities, double L, int M,
                         double time) const;

  const FrameAnalysisParams& params() const { return params_; }

 private:
  FrameAnalysisParams params_;
};

// The frame as tables for write_hdf5 / write_csv, under `prefix` (e.g. "t=50/", may be empty):
//   <prefix>frame                     scalars: time, L, M, N, cell side, mean count, empty boxes
//                                     (3D also: dimension = 3; a frame without it is 2D)
//   <prefix>psi/correlation, u/...    columns r_lattice, r, C, C_raw, shell_count; scalars C0,
//                                      L_0.25, L_0.5, L_zero (+ *_lattice), means
//   <prefix>psi/structure_factor, u/. columns k, S, shell_count; Porod fit scalars
//   <prefix>velocity/histogram        columns c, f_c, f_MB_c, v, f_v, f_MB_v
//   <prefix>velocity/stats            scalars T, kurtosis..., tail weight, chi2
//   <prefix>vortices                  scalars (3D: no scalars, attribute measured = "no" and the
//                                     reason as its definition)
//   <prefix>clusters                  columns size, count (sizes present only); scalars
template <int D>
std::vector<Table> frame_tables(const FrameResult<D>& frame, const std::string& prefix = "");

extern template FrameResult<2> FrameAnalysis::compute<2>(
    const std::array<std::span<const double>, 2>&, const std::array<std::span<const double>, 2>&,
    double, int, double) const;
extern template FrameResult<3> FrameAnalysis::compute<3>(
    const std::array<std::span<const double>, 3>&, const std::array<std::span<const double>, 3>&,
    double, int, double) const;
extern template std::vector<Table> frame_tables<2>(const FrameResult<2>&, const std::string&);
extern template std::vector<Table> frame_tables<3>(const FrameResult<3>&, const std::string&);

}  // namespace granmd::analysis
