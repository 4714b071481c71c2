#pragma once
// Everything measured on one frame, in one call: the in-situ observer of the run driver and the
// post-hoc CLI (on H5MD frames) call the same function, so both give the same numbers for the
// same arrays. Bit-identical results need the particles in the same order (floating-point sums
// over particles depend on the order; counts, psi, clusters and vortex charges do not): pass them
// in id order, as the H5MD frames store them.
//
// Per frame: coarse grid (psi, u) -> C, S and the lengths L_0.25, L_0.5, first zero for psi and
// u; velocity distribution statistics; vortex counts of u; friends-of-friends clusters.
#include <cstddef>
#include <span>
#include <string>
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
  double cell_side = kPaperCellSide;   // used when M = 0: M = round(L / cell_side)
  VelocityHistogramParams velocity{};
  bool clusters = true;                // friends-of-friends (the most expensive part, O(N))
  double cluster_cut = kContactDistance;
  bool keep_grid = false;              // keep the CoarseGrid (fields) in the result
  bool keep_maps = false;              // keep the full C and S maps
  bool keep_vortex_charges = false;    // keep the per-plaquette charges
  double porod_kl_min = 3.0;           // Porod window, see fits.hpp
  double porod_kmax_fraction = 0.5;
};

struct FrameTimings {  // seconds of wall time per stage
  double coarse_grain = 0, correlation = 0, velocity = 0, vortices = 0, clusters = 0, total = 0;
};

struct FrameResult {
  double time = 0.0;
  double box_length = 0.0;
  int lattice = 0;  // M
  std::size_t particles = 0;
  double mean_count = 0.0;
  std::size_t empty_boxes = 0;
  CorrelationResult psi, u;
  PorodFit psi_porod, u_porod;  // window from each field's own L_0.25
  VelocityStats velocity;
  VortexCount vortices;
  ClusterResult clusters;       // empty (particles = 0) when params.clusters is false
  CoarseGrid grid;              // only with keep_grid
  FrameTimings timings;
};

class FrameAnalysis {
 public:
  explicit FrameAnalysis(FrameAnalysisParams params = {});

  // M <= 0 selects default_lattice(L, params.cell_side). Throws InputError (bad M, positions
  // outside [0, L), mismatched lengths, ...).
  FrameResult operator()(std::span<const double> x, std::span<const double> y,
                         std::span<const double> vx, std::span<const double> vy, double L, int M,
                         double time) const;

  const FrameAnalysisParams& params() const { return params_; }

 private:
  FrameAnalysisParams params_;
};

// The frame as tables for write_hdf5 / write_csv, under `prefix` (e.g. "t=50/", may be empty):
//   <prefix>frame                     scalars: time, L, M, N, cell side, mean count, empty boxes
//   <prefix>psi/correlation, u/...    columns r_lattice, r, C, C_raw, shell_count; scalars C0,
//                                      L_0.25, L_0.5, L_zero (+ *_lattice), means
//   <prefix>psi/structure_factor, u/. columns k, S, shell_count; Porod fit scalars
//   <prefix>velocity/histogram        columns c, f_c, f_MB_c, v, f_v, f_MB_v
//   <prefix>velocity/stats            scalars T, kurtosis..., tail weight, chi2
//   <prefix>vortices                  scalars
//   <prefix>clusters                  columns size, count (sizes present only); scalars
std::vector<Table> frame_tables(const FrameResult& frame, const std::string& prefix = "");

// The frame's scalars as a JSON object (for summary.json).
Json frame_summary(const FrameResult& frame);

}  // namespace granmd::analysis
