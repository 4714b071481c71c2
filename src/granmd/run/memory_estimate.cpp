#include "granmd/run/memory_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "granmd/core/error.hpp"
#include "granmd/init/initial_state.hpp"
#include "granmd/neighbor/cell_list.hpp"
#include "granmd/neighbor/contact_list.hpp"

namespace granmd {
namespace {

// ---- Bytes per item, from the arrays the code allocates -----------------------------------------

// ParticleState: x, y, vx, vy, fx, fy (double), id (int64) and the image counts (2 x int32); the
// Simulation's positions at the last crossing count (2 x double); a spatial sort
// (Simulation::sort_particles) holds one more array while it permutes.
constexpr double kStatePerParticle = 7 * 8 + 2 * 4 + 2 * 8 + 8;
// 3D: x, y, z, vx, vy, vz, fx, fy, fz, id (10 x 8), three image counts (3 x 4), the crossing
// positions (3 x 8) and the sort's array (8).
constexpr double kStatePerParticle3 = 10 * 8 + 3 * 4 + 3 * 8 + 8;
// CellList: order_ and cell_ (int32 per particle); start_ and the build's fill copy (int32 per
// cell).
constexpr double kCellsPerParticle = 4 + 4;
constexpr double kCellsPerCell = 4 + 4;
// Outer list: offset (int64 per particle) and neighbours (int32 per listed entry, each pair
// twice); the neighbours and the per-block build buffers, which hold the same entries again,
// are vectors grown by doubling as the list lengthens: measured 1.75 and 1.5 times what they
// hold (N = 20000, sigma = 0.3, after 4e4 steps).
constexpr double kOuterPerParticle = 8;
constexpr double kOuterPerPair = 4 * (1.75 + 1.5);
// Contact list: i and j (int32) per block, sized for every outer pair of the block before the
// pairs out of range are dropped (the capacity stays).
constexpr double kContactPerOuterPair = 4 + 4;
// Force workspace (force/pair_force.hpp), per disk that feels a force: the sparse force (i, fx,
// fy: 24 bytes with padding), its dense_set entry (4) and, with friction, the dissipative record
// (40). About 5 % of the disks in the gas; twice that is budgeted for the clusters.
constexpr double kForcedFraction = 0.1;
constexpr double kWorkspacePerForced = 24 + 4 + 40;
// 3D: the sparse force (i, fx, fy, fz: 32 bytes), dense_set (4), the dissipative record (56).
constexpr double kWorkspacePerForced3 = 32 + 4 + 56;
// Listed partners per disk: the shell keeps pairs beyond r2 almost always (V0 = 10 against a
// kinetic energy ~0.5), so a disk has sigma pi ((r2 + skin)^2 - r2^2) partners in a uniform
// gas; correlations and the onset of clustering raise that (measured: x1.35 after placement,
// x1.54 after 4e4 steps at sigma = 0.3, mu = 0.1), so the lists are budgeted at x1.6. A late,
// strongly clustered state lists more (up to ~5 partners per disk inside a cluster).
constexpr double kListMargin = 1.6;
// Initial placement (init/initial_state.cpp): next (int32 per disk), head (int32 per cell).
constexpr double kPlacementPerParticle = 4;
constexpr double kPlacementPerCell = 4;
// In-situ analysis of one frame (observe/in_situ_analysis.cpp, analysis/frame_analysis.cpp):
// x, y, vx, vy copied in id order (32), and the clusters (analysis/clusters.cpp): cell, sorted
// positions and index, union-find parent and size, labels, label of root (4 + 16 + 4 + 8 + 4
// + 4); the cluster grid of side cluster_cut (start and fill, int32).
constexpr double kAnalysisPerParticle = 32 + 40;
// 3D: six copies in id order (48), the clusters with three sorted coordinates (4 + 24 + 4 + 8 +
// 4 + 4).
constexpr double kAnalysisPerParticle3 = 48 + 48;
constexpr double kClusterPerCell = 4 + 4;
// Per lattice site: the coarse grid (count 4, V 16, psi 8, unit vector 16), an FFT pass (real
// 8, half-plane complex ~8, spectrum ~4), the kept maps C and S of psi and u (4 x 8), the
// spectral plan's shell tables (~10), the vortex charges (4) and the frame tables that write
// the maps (~32): rounded up.
constexpr double kAnalysisPerSite = 160;
// 3D, per site of the M^3 lattice: the coarse grid (count 4, V 24, psi 8, u 24), an FFT pass
// (real 8, half-space complex ~8, spectrum ~4), the kept C and S maps of psi and u and the shell
// tables, not all alive at once (no vortex charges in 3D). Measured from the peak RSS
// (docs/benchmarks.md, "Memory preflight"): 90 bytes a site at M = 200, 94 at M = 100; budgeted
// with 20 % to spare.
constexpr double kAnalysisPerSite3 = 110;
// Thermo log (run/run_driver.cpp): each row a vector of the 13 thermo columns (104 bytes, 24
// of vector and ~16 of malloc header), copied column by column when a checkpoint is written
// (104).
constexpr double kThermoPerRow = 104 + 24 + 16 + 104;

// The cells of the cluster finder's grid (analysis/clusters.cpp): side floor(L / cut), at most
// 8 N + 1024 cells in all (the same cap as there), none below 3 per side (brute force).
double cluster_cells(double L, double cut, double n, int d) {
  double side = std::floor(L / cut);
  const double most = 8.0 * n + 1024.0;
  side = std::min(side, std::floor(std::pow(most, 1.0 / d)) + 1);
  while (side >= 3 && std::pow(side, d) > most) side -= 1;
  return side < 3 ? 0.0 : std::pow(side, d);
}

std::uint64_t to_bytes(double b) {
  if (!(b < 1.8e19)) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(std::ceil(b));
}

double gb(std::uint64_t bytes) { return static_cast<double>(bytes) / 1e9; }

}  // namespace

MemoryEstimate estimate_run_memory(const Config& c, std::int64_t n_particles) {
  const double n = static_cast<double>(std::max<std::int64_t>(n_particles, 0));
  const int d = c.system.dimension == 3 ? 3 : 2;
  const bool three = d == 3;
  const double L = c.box_length();
  const double sigma = n / std::pow(L, d);  // number density, N / L^d
  const double r2 = c.potential.r2;
  const std::string n_key = "system.n_particles";

  // Listed entries (each pair both ways) of the outer list: the partners in the shell between
  // r2 and r2 + skin, of measure pi (R^2 - r2^2) in 2D and (4 pi / 3) (R^3 - r2^3) in 3D.
  const double range = r2 + c.neighbor.skin;
  const double shell = three ? 4.0 / 3.0 * std::numbers::pi * (std::pow(range, 3) - std::pow(r2, 3))
                             : std::numbers::pi * (range * range - r2 * r2);
  const double outer_pairs = n * kListMargin * sigma * shell;
  // The engine's own grid rule (capped in a dilute gas: neighbor/cell_list.hpp).
  const double cells_per_side =
      CellList::cells_per_side_for(L, range, static_cast<std::size_t>(n), d);
  const double blocks = std::ceil(n / static_cast<double>(ContactList::kBlock));

  MemoryEstimate e;
  const double state = n * (three ? kStatePerParticle3 : kStatePerParticle);
  const double cells = n * kCellsPerParticle + std::pow(cells_per_side, d) * kCellsPerCell;
  const double outer = n * kOuterPerParticle + outer_pairs * kOuterPerPair;
  // Per block also the small vectors of the lists, schedules and workspace (~10 x 24 bytes).
  const double contacts = outer_pairs * kContactPerOuterPair + blocks * 256;
  const double workspace =
      n * kForcedFraction * (three ? kWorkspacePerForced3 : kWorkspacePerForced);

  const PlacementGrid grid = placement_grid(L, r2, static_cast<std::size_t>(n), d);
  const double grid_cells = std::pow(static_cast<double>(grid.side), d);
  const double placement =
      c.initial.file.empty() ? n * kPlacementPerParticle + grid_cells * kPlacementPerCell : 0.0;

  // The analysis of a frame (or, without it, the id-ordered copies of a trajectory frame).
  double lattice = 0.0, per_frame = 0.0;
  std::string lattice_key = "analysis.cell_side";
  if (c.analysis.enabled) {
    double m = static_cast<double>(c.analysis.lattice);
    if (m <= 0)
      m = std::round(L / c.analysis.cell_side);
    else
      lattice_key = "analysis.lattice";
    lattice = std::pow(m, d) * (three ? kAnalysisPerSite3 : kAnalysisPerSite);
    per_frame = n * (three ? kAnalysisPerParticle3 : kAnalysisPerParticle) +
                cluster_cells(L, c.analysis.cluster_cut, n, d) * kClusterPerCell;
  } else if (!c.output.trajectory_times.empty()) {
    per_frame = n * 8.0 * 2 * d;  // positions and velocities in id order
  }
  const double rows =
      std::floor((c.initial.relax_time + c.run.duration) / c.output.thermo_every) + 2;
  const double thermo = rows * kThermoPerRow;

  e.terms = {{"particle state", to_bytes(state), n_key},
             {"neighbour cells", to_bytes(cells), n_key},
             {"outer neighbour list", to_bytes(outer), n_key},
             {"contact list", to_bytes(contacts), n_key},
             {"force workspace", to_bytes(workspace), n_key},
             {"initial placement grid", to_bytes(placement), n_key},
             {"analysis lattice", to_bytes(lattice), lattice_key},
             {"analysis of a frame", to_bytes(per_frame), n_key},
             {"thermo log", to_bytes(thermo), "output.thermo_every"}};
  std::stable_sort(e.terms.begin(), e.terms.end(),
                   [](const MemoryTerm& a, const MemoryTerm& b) { return a.bytes > b.bytes; });
  // The placement grid is freed before the lists are built, so the peak is the state with the
  // larger of the two phases; the thermo log lives through both. The program itself (code,
  // libraries, HDF5 and FFTW state, the thread stacks) is resident at any size.
  const double engine = cells + outer + contacts + workspace + lattice + per_frame;
  e.total = to_bytes(kProgramBytes + state + std::max(placement, engine) + thermo);
  return e;
}

std::uint64_t estimate_run_bytes(const Config& c, std::int64_t n_particles) {
  return estimate_run_memory(c, n_particles).total;
}

void check_memory(const Config& c, std::int64_t n_particles) {
  const MemoryEstimate e = estimate_run_memory(c, n_particles);
  const std::uint64_t available = available_memory_bytes();
  if (static_cast<double>(e.total) <= kMaxMemoryFraction * static_cast<double>(available)) return;
  std::string terms;
  for (std::size_t k = 0; k < e.terms.size() && k < 4; ++k) {
    if (e.terms[k].bytes == 0) break;
    terms += fmt::format("{}{} {:.3g} GB", k ? ", " : "", e.terms[k].name, gb(e.terms[k].bytes));
  }
  const MemoryTerm& main = e.terms.front();
  const bool from_env = std::getenv("GRANMD_MEMORY_LIMIT_BYTES") != nullptr;
  std::string hint;
  if (main.key == "system.n_particles")
    hint = fmt::format("reduce system.n_particles (now {})", n_particles);
  else if (main.key == "analysis.cell_side")
    hint = fmt::format(
        "increase analysis.cell_side (now {}: the lattice of M^{} boxes dominates) or set "
        "analysis.enabled = false",
        c.analysis.cell_side, c.system.dimension);
  else if (main.key == "analysis.lattice")
    hint = fmt::format("reduce analysis.lattice (now {})", c.analysis.lattice);
  else
    hint = fmt::format("increase {}", main.key);
  throw InputError(
      fmt::format("the run needs about {:.3g} GB of memory but {:.3g} GB is available{} (at most "
                  "{:.0f} % of it "
                  "may be planned); main terms: {}; {}",
                  gb(e.total), gb(available),
                  from_env ? " (GRANMD_MEMORY_LIMIT_BYTES)" : " (MemAvailable / cgroup limit)",
                  100 * kMaxMemoryFraction, terms, hint));
}

}  // namespace granmd
