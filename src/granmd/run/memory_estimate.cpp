#include "granmd/run/memory_estimate.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "granmd/core/error.hpp"
#include "granmd/init/initial_state.hpp"
#include "granmd/neighbor/contact_list.hpp"

namespace granmd {
namespace {

// ---- Bytes per item, from the arrays the code allocates -----------------------------------------

// ParticleState: x, y, vx, vy, fx, fy (double), id (int64) and the image counts (2 x int32); the
// Simulation's positions at the last crossing count (2 x double); a spatial sort
// (Simulation::sort_particles) holds one more array while it permutes.
constexpr double kStatePerParticle = 7 * 8 + 2 * 4 + 2 * 8 + 8;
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
// fy: 24 bytes with padding), its dense_set entry (4) and, with friction, the frictional record
// (40). About 5 % of the disks in the gas; twice that is budgeted for the clusters.
constexpr double kForcedFraction = 0.1;
constexpr double kWorkspacePerForced = 24 + 4 + 40;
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
constexpr double kClusterPerCell = 4 + 4;
// Per lattice site: the coarse grid (count 4, V 16, psi 8, unit vector 16), an FFT pass (real
// 8, half-plane complex ~8, spectrum ~4), the kept maps C and S of psi and u (4 x 8), the
// spectral plan's shell tables (~10), the vortex charges (4) and the frame tables that write
// the maps (~32): rounded up.
constexpr double kAnalysisPerSite = 160;
// Thermo log (run/run_driver.cpp): each row a vector of the 13 thermo columns (104 bytes, 24
// of vector and ~16 of malloc header), copied column by column when a checkpoint is written
// (104).
constexpr double kThermoPerRow = 104 + 24 + 16 + 104;

std::uint64_t to_bytes(double b) {
  if (!(b < 1.8e19)) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(std::ceil(b));
}

double gb(std::uint64_t bytes) { return static_cast<double>(bytes) / 1e9; }

// ---- Available memory ----------------------------------------------------------------------------

// The first whitespace-separated word of a file, "" if it cannot be read.
std::string first_word(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  if (in) in >> word;
  return word;
}

// A non-negative integer as the kernel writes it; false for "max", "" and anything else.
bool parse_count(const std::string& text, double& out) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::strtod(text.c_str(), nullptr);
  return true;
}

// MemAvailable of /proc/meminfo, bytes (infinity when absent).
double meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream words(line.substr(13));
    double kb = 0;
    if (words >> kb) return kb * 1024.0;
  }
  return std::numeric_limits<double>::infinity();
}

// The cgroup's limit less its current use, bytes (infinity when there is no limit). cgroup v2:
// the process's own group (from /proc/self/cgroup, "0::/path") or the root of the mount;
// cgroup v1: the memory controller's mount.
double cgroup_available() {
  std::string own;
  {
    std::ifstream in("/proc/self/cgroup");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("0::", 0) == 0) own = line.substr(3);
  }
  std::vector<std::string> dirs;
  if (!own.empty() && own != "/") dirs.push_back("/sys/fs/cgroup" + own);
  dirs.push_back("/sys/fs/cgroup");
  for (const std::string& dir : dirs) {
    double limit = 0;
    if (!parse_count(first_word(dir + "/memory.max"), limit)) continue;
    double used = 0;
    if (!parse_count(first_word(dir + "/memory.current"), used)) used = 0;
    return std::max(0.0, limit - used);
  }
  double limit = 0;
  // v1 writes a huge number (~2^63) for "no limit".
  if (parse_count(first_word("/sys/fs/cgroup/memory/memory.limit_in_bytes"), limit) &&
      limit < 1e18) {
    double used = 0;
    if (!parse_count(first_word("/sys/fs/cgroup/memory/memory.usage_in_bytes"), used)) used = 0;
    return std::max(0.0, limit - used);
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

MemoryEstimate estimate_run_memory(const Config& c, std::int64_t n_particles) {
  const double n = static_cast<double>(std::max<std::int64_t>(n_particles, 0));
  const double L = c.box_length();
  const double sigma = n / (L * L);
  const double r2 = c.potential.r2;
  const std::string n_key = "system.n_particles";

  // Listed entries (each pair both ways) of the outer list.
  const double range = r2 + c.neighbor.skin;
  const double outer_pairs =
      n * kListMargin * sigma * std::numbers::pi * (range * range - r2 * r2);
  const double cells_per_side = std::floor(L / (r2 + c.neighbor.skin));
  const double blocks = std::ceil(n / static_cast<double>(ContactList::kBlock));

  MemoryEstimate e;
  const double state = n * kStatePerParticle;
  const double cells = n * kCellsPerParticle + cells_per_side * cells_per_side * kCellsPerCell;
  const double outer = n * kOuterPerParticle + outer_pairs * kOuterPerPair;
  // Per block also the small vectors of the lists, schedules and workspace (~10 x 24 bytes).
  const double contacts = outer_pairs * kContactPerOuterPair + blocks * 256;
  const double workspace = n * kForcedFraction * kWorkspacePerForced;

  const PlacementGrid grid = placement_grid(L, r2, static_cast<std::size_t>(n));
  const double grid_cells = static_cast<double>(grid.side) * static_cast<double>(grid.side);
  const double placement =
      c.initial.file.empty() ? n * kPlacementPerParticle + grid_cells * kPlacementPerCell : 0.0;

  // The analysis of a frame (or, without it, the id-ordered copies of a trajectory frame).
  double lattice = 0.0, per_frame = 0.0;
  std::string lattice_key = "analysis.cell_side";
  if (c.analysis.enabled) {
    double m = static_cast<double>(c.analysis.lattice);
    if (m <= 0) m = std::round(L / c.analysis.cell_side);
    else lattice_key = "analysis.lattice";
    lattice = m * m * kAnalysisPerSite;
    const double cluster_side = std::floor(L / c.analysis.cluster_cut);
    per_frame = n * kAnalysisPerParticle + cluster_side * cluster_side * kClusterPerCell;
  } else if (!c.output.trajectory_times.empty()) {
    per_frame = n * 32;
  }
  const double rows = std::floor((c.initial.relax_time + c.run.duration) / c.output.thermo_every) + 2;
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
  // larger of the two phases; the thermo log lives through both.
  const double engine = cells + outer + contacts + workspace + lattice + per_frame;
  e.total = to_bytes(state + std::max(placement, engine) + thermo);
  return e;
}

std::uint64_t estimate_run_bytes(const Config& c, std::int64_t n_particles) {
  return estimate_run_memory(c, n_particles).total;
}

std::uint64_t available_memory_bytes() {
  if (const char* env = std::getenv("GRANMD_MEMORY_LIMIT_BYTES"); env != nullptr && *env) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(env, &end);
    if (errno != 0 || end == env || *end != '\0' || !std::isfinite(v) || v <= 0)
      throw InputError(fmt::format(
          "environment variable GRANMD_MEMORY_LIMIT_BYTES = '{}' must be a positive number of "
          "bytes (such as 8e9)",
          env));
    return to_bytes(v);
  }
  const double available = std::min(meminfo_available(), cgroup_available());
  return std::isfinite(available) ? to_bytes(available)
                                  : std::numeric_limits<std::uint64_t>::max();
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
    hint = fmt::format("increase analysis.cell_side (now {}: the M x M lattice dominates) or set "
                       "analysis.enabled = false",
                       c.analysis.cell_side);
  else if (main.key == "analysis.lattice")
    hint = fmt::format("reduce analysis.lattice (now {})", c.analysis.lattice);
  else
    hint = fmt::format("increase {}", main.key);
  throw InputError(fmt::format(
      "the run needs about {:.3g} GB of memory but {:.3g} GB is available{} (at most {:.0f} % of it "
      "may be planned); main terms: {}; {}",
      gb(e.total), gb(available),
      from_env ? " (GRANMD_MEMORY_LIMIT_BYTES)" : " (MemAvailable / cgroup limit)",
      100 * kMaxMemoryFraction, terms, hint));
}

}  // namespace granmd
