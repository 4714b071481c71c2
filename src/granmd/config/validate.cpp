// validate(): every value in range, and the constraints between values. Messages read
// "<key> must be <expectation>, got <value>" so that the user sees what to change and to what.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "granmd/config/config_io.hpp"
#include "granmd/config/config_keys.hpp"
#include "granmd/config/dissipation_slots.hpp"
#include "granmd/core/error.hpp"
#include "granmd/io/trajectory_formats.hpp"

namespace granmd {
namespace {

using config_detail::dotted;
using config_detail::toml_value;

template <class T>
void require(bool ok, std::string_view key, const T& value, std::string_view expected) {
  if (!ok) throw InputError(fmt::format("{} must be {}, got {}", key, expected, toml_value(value)));
}

void require_one_of(std::string_view key, const std::string& value,
                    std::initializer_list<std::string_view> allowed) {
  for (const auto a : allowed) {
    if (value == a) return;
  }
  std::string list;
  for (const auto a : allowed) list += (list.empty() ? "" : ", ") + toml_value(std::string(a));
  require(false, key, value, "one of " + list);
}

// ---- NaN / inf, for every floating-point key (the key table knows which they are) ---------------
// Values read from TOML are already checked; this catches a Config built or edited in code.

void check_finite(std::string_view key, double v) {
  require(std::isfinite(v), key, v, "a finite number");
}
void check_finite(std::string_view key, const std::optional<double>& v) {
  if (v) check_finite(key, *v);
}
void check_finite(std::string_view key, const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) check_finite(fmt::format("{}[{}]", key, i), v[i]);
}
template <class T>
void check_finite(std::string_view, const T&) {}  // integers, booleans, strings

void check_all_finite(const Config& c) {
  config_detail::for_each_key(
      c, [](std::string_view section, std::string_view key, const auto& value, unsigned) {
        check_finite(dotted(section, key), value);
      });
}

// ---- Step counts --------------------------------------------------------------------------------
// The run converts every time to a step count, llround(t / dt), held in int64 (t = step * dt).
// A time beyond kMaxSteps steps would overflow that or run for ever (docs/config.md, "Limits").

std::string max_time(double dt) {
  return fmt::format("<= {:g} * integrator.dt = {:.6g} (at most {:g} steps)", kMaxSteps,
                     kMaxSteps * dt, kMaxSteps);
}

void check_steps(std::string_view key, double t, double dt) {
  require(t / dt <= kMaxSteps, key, t, max_time(dt));
}

// An interval between two actions (a thermo row, a checkpoint): at least one step, since a
// shorter one would silently mean every step, and at most kMaxSteps steps. `off` (if given) is
// the value that switches the action off, and its meaning.
void check_interval(std::string_view key, double every, double dt, std::string_view off = {}) {
  if (!off.empty() && every == 0) return;
  const std::string alternative = off.empty() ? std::string() : fmt::format("{} or ", off);
  require(every >= dt, key, every,
          fmt::format("{}>= integrator.dt = {} (at least one step)", alternative, toml_value(dt)));
  require(every / dt <= kMaxSteps, key, every, alternative + max_time(dt));
}

// ---- Per section --------------------------------------------------------------------------------

void check_system(const SystemConfig& s) {
  config_detail::check_box_spec(s);
  require(s.dimension == 2 || s.dimension == 3, "system.dimension", s.dimension,
          "2 (disks in a square box) or 3 (spheres in a cube)");
  require(s.n_particles >= 2, "system.n_particles", s.n_particles, ">= 2");
  // Particle indices are int32 in the neighbour, contact and cell lists.
  require(s.n_particles <= kMaxParticles, "system.n_particles", s.n_particles,
          fmt::format("<= {} (2^31 - 1: particle indices are 32-bit)", kMaxParticles));
  if (s.number_density) {
    require(*s.number_density > 0, "system.number_density", *s.number_density, "> 0");
  }
  if (s.box_length) require(*s.box_length > 0, "system.box_length", *s.box_length, "> 0");
}

// ---- The force laws: their names, keys and pairing rules are the laws' declarations ----------
// (model/law_registry.hpp); only the geometry every law shares (r1, r2) is checked by hand.

}  // namespace

// "> 0", ">= 0", "in (0, 1]", with the key's note: the expectation of a number key's bounds
// (validation's messages and the docs table of law_table.cpp).
std::string config_detail::expected_range(const ParamSpec& p) {
  const bool low = p.lower > -kUnbounded, high = p.upper < kUnbounded;
  std::string range;
  if (low && high) {
    range = fmt::format("in {}{}, {}{}", p.lower_inclusive ? "[" : "(", p.lower, p.upper,
                        p.upper_inclusive ? "]" : ")");
  } else if (low) {
    range = fmt::format("{} {}", p.lower_inclusive ? ">=" : ">", p.lower);
  } else if (high) {
    range = fmt::format("{} {}", p.upper_inclusive ? "<=" : "<", p.upper);
  }
  if (!p.note.empty()) range += fmt::format(" ({})", p.note);
  return range;
}

namespace {

void check_law_key(const LawParameters::Value& v) {
  const ParamSpec& p = *v.spec;
  const std::string key = p.dotted();
  if (p.is_word()) {
    if (p.choice_index(v.word) < p.choices.size()) return;
    std::string list;
    for (const auto c : p.choices) list += (list.empty() ? "" : ", ") + toml_value(std::string(c));
    require(false, key, v.word, "one of " + list);
  }
  const bool above = p.lower_inclusive ? v.number >= p.lower : v.number > p.lower;
  const bool below = p.upper_inclusive ? v.number <= p.upper : v.number < p.upper;
  require(above && below, key, v.number, config_detail::expected_range(p));
}

// The law a slot names (one of the slot's laws).
const LawSpec& slot_law(const LawSlot& slot, const std::string& name) {
  if (const LawSpec* law = find_law(slot, name)) return *law;
  std::string list;
  for (const LawSpec* l : slot.laws)
    list += (list.empty() ? "" : ", ") + toml_value(std::string(l->name));
  require(false, slot.key, name, "one of " + list);
  throw std::logic_error("unreachable");
}

// The pairs of laws that are defined (docs/laws.md, "Combinations"), as each dissipation law
// declares them (LawSpec::needs_normal and its reason).
void check_pairing(std::string_view key, const LawSpec& law, const Config& c) {
  const std::string& normal = c.potential.law;
  if (law.pairs_with(normal)) return;
  // Named as the user wrote it when the older single slot set it.
  const std::string from = c.dissipation.law ? fmt::format(" (from dissipation.law = {})",
                                                           toml_value(*c.dissipation.law))
                                             : "";
  std::string needed;
  for (const auto n : law.needs_normal)
    needed += (needed.empty() ? "" : " or ") + toml_value(std::string(n));
  throw InputError(fmt::format("{} = {}{} needs potential.law = {} ({}), got potential.law = {}",
                               key, toml_value(std::string(law.name)), from, needed, law.needs_why,
                               toml_value(normal)));
}

const LawSpec& normal_law(const Config& c) { return slot_law(kLawSlots[0], c.potential.law); }

void check_laws(const Config& c) {
  config_detail::check_legacy_dissipation_law(c.dissipation);
  const PotentialConfig& p = c.potential;
  normal_law(c);
  const LawSpec& damping = slot_law(kLawSlots[1], c.dissipation.normal);
  const LawSpec& tangential = slot_law(kLawSlots[2], c.dissipation.tangential);
  require(p.r1 > 0, "potential.r1", p.r1, "> 0");
  if (!(p.r2 > p.r1)) {
    throw InputError(fmt::format("potential.r2 must exceed potential.r1 = {}, got {}",
                                 toml_value(p.r1), toml_value(p.r2)));
  }
  // A shell thicker than the core would let a third disk sit inside a pair's shell overlap, which
  // the model (and the paper) excludes.
  require(p.r2 - p.r1 < p.r1, "potential.r2", p.r2,
          fmt::format("< 2 * potential.r1 = {} (shell width r2 - r1 below the core diameter r1)",
                      toml_value(2 * p.r1)));
  // Every law's keys are checked, whether or not its law is chosen: a bound is the key's.
  for (const LawParameters::Value& v : c.law_parameters.values()) check_law_key(v);
  check_pairing("dissipation.normal", damping, c);
  check_pairing("dissipation.tangential", tangential, c);
}

// The distance below which pairs interact (the normal law's cutoff key: the shell's outer edge,
// the contact distance r1 of the soft laws). The neighbour cells are this plus the skin.
std::string_view pair_cutoff_key(const Config& c) { return normal_law(c).cutoff_key; }
double pair_cutoff(const Config& c) {
  return pair_cutoff_key(c) == "potential.r2" ? c.potential.r2 : c.potential.r1;
}

void check_stepping(const IntegratorConfig& i, const NeighborConfig& n) {
  require(i.dt > 0, "integrator.dt", i.dt, "> 0");
  require(n.skin > 0, "neighbor.skin", n.skin, "> 0");
  require(n.contact_skin > 0 && n.contact_skin <= 0.5 * n.skin, "neighbor.contact_skin",
          n.contact_skin, "> 0 and <= skin / 2");
  require(n.sort_every >= 0 && static_cast<double>(n.sort_every) <= kMaxSteps,
          "neighbor.sort_every", n.sort_every,
          fmt::format(">= 0 (0 = never) and <= {:g}", kMaxSteps));
}

void check_initial(const InitialConfig& i, double dt) {
  // TOML integers are signed 64-bit: a larger seed could not be written back by to_toml.
  constexpr auto kMaxSeed = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  require(i.seed <= kMaxSeed, "initial.seed", i.seed,
          fmt::format("a non-negative integer <= {}", kMaxSeed));
  require(i.speed > 0, "initial.speed", i.speed, "> 0");
  require(i.relax_time >= 0, "initial.relax_time", i.relax_time, ">= 0");
  check_steps("initial.relax_time", i.relax_time, dt);
  if (i.format != "auto" && std::ranges::none_of(kTrajectoryFormatFacts, [&](const auto& f) {
        return granmd_reads(f) && f.name == i.format;
      }))
    require(false, "initial.format", i.format,
            "one of \"auto\", " + format_names(granmd_reads, "\"", ", "));
  // The frame is chosen by index or by time, not both; without a file the keys would be ignored.
  if (i.time && i.frame != -1)
    throw InputError(
        fmt::format("initial.frame = {} and initial.time = {} are both set; choose the "
                    "frame by one of them (initial.frame = -1, the default, with "
                    "initial.time)",
                    i.frame, toml_value(*i.time)));
  if (i.file.empty()) {
    const char* orphan = i.time               ? "initial.time"
                         : i.frame != -1      ? "initial.frame"
                         : i.format != "auto" ? "initial.format"
                                              : nullptr;
    if (orphan)
      throw InputError(
          fmt::format("{} is set but initial.file is empty; it says how to read "
                      "initial.file (set the file, or drop {})",
                      orphan, orphan));
  }
}

void check_run(const RunConfig& r, double relax_time, double dt) {
  // At least one step: a shorter run would be reported as finished without having run.
  require(r.duration >= dt, "run.duration", r.duration,
          fmt::format(">= integrator.dt = {} (at least one step)", toml_value(dt)));
  check_steps("run.duration", r.duration, dt);
  // The step counter runs from -relax_time / dt to duration / dt.
  if ((relax_time + r.duration) / dt > kMaxSteps) {
    throw InputError(fmt::format(
        "initial.relax_time + run.duration must be {}, got {} + {} = {:.6g}", max_time(dt),
        toml_value(relax_time), toml_value(r.duration), relax_time + r.duration));
  }
  require(r.threads >= 0 && r.threads <= kMaxThreads, "run.threads", r.threads,
          fmt::format(">= 0 (0 = OMP_NUM_THREADS or all cores) and <= {}", kMaxThreads));
}

// Times at which something is written: each >= 0, strictly increasing, so that the writers can
// walk the list once. Times after run.duration are allowed: a run is often extended by a
// restart with a longer duration, and those frames are written then; each must still be a step
// count that fits (check_steps).
void check_times(std::string_view key, const std::vector<double>& times, double dt) {
  for (std::size_t i = 0; i < times.size(); ++i) {
    const std::string item = fmt::format("{}[{}]", key, i);
    require(times[i] >= 0, item, times[i], ">= 0");
    check_steps(item, times[i], dt);
    if (i > 0 && times[i] <= times[i - 1]) {
      require(false, key, times,
              fmt::format("sorted ascending without duplicates ({} = {} does not exceed {})", item,
                          toml_value(times[i]), toml_value(times[i - 1])));
    }
  }
}

void check_output(const OutputConfig& o, double dt) {
  check_interval("output.thermo_every", o.thermo_every, dt);
  check_times("output.trajectory_times", o.trajectory_times, dt);
  check_interval("output.checkpoint_every", o.checkpoint_every, dt, "0 (only at the end)");
  require_one_of("output.progress", o.progress, {"auto", "always", "never"});
  // The author goes into an HDF5 attribute of every H5MD file, whose header holds at most 64 KB
  // (a longer one fails when the first trajectory frame is written, after the run started).
  constexpr std::size_t kMaxAuthor = 4096;
  if (o.author.size() > kMaxAuthor)
    throw InputError(
        fmt::format("output.author must be at most {} bytes (it is written into every "
                    "H5MD file's h5md/author attribute), got {} bytes",
                    kMaxAuthor, o.author.size()));
  // The names are the trajectory format registry's (io/trajectory_formats.hpp: compile-time data).
  for (std::size_t i = 0; i < o.formats.size(); ++i) {
    const std::string item = fmt::format("output.formats[{}]", i);
    require(
        std::ranges::any_of(kTrajectoryFormatFacts,
                            [&](const auto& f) { return run_writes(f) && f.name == o.formats[i]; }),
        item, o.formats[i], "one of " + format_names(run_writes, "\"", ", "));
    for (std::size_t j = 0; j < i; ++j)
      require(
          o.formats[j] != o.formats[i], "output.formats", o.formats,
          fmt::format("a list without repeats ({} repeats {})", item, toml_value(o.formats[i])));
  }
  // trajectory.h5 is what a restart rebuilds the other trajectory files from, and what
  // analyze --from-trajectory reads.
  require(std::find(o.formats.begin(), o.formats.end(), "h5md") != o.formats.end(),
          "output.formats", o.formats,
          "a list that includes \"h5md\" (restarts and analyze --from-trajectory read "
          "trajectory.h5; the other formats are written beside it)");
}

void check_analysis(const AnalysisConfig& a, double dt) {
  require(a.cell_side > 0, "analysis.cell_side", a.cell_side, "> 0");
  require(a.lattice >= 0, "analysis.lattice", a.lattice, ">= 0 (0 = derived from cell_side)");
  check_times("analysis.distribution_times", a.distribution_times, dt);
  // Each log-spaced time is an analysis frame (a file): a bound keeps a typo from writing
  // millions of them.
  require(a.times_per_decade >= 1 && a.times_per_decade <= kMaxTimesPerDecade,
          "analysis.times_per_decade", a.times_per_decade,
          fmt::format(">= 1 and <= {}", kMaxTimesPerDecade));
  require(a.first_time > 0, "analysis.first_time", a.first_time, "> 0");
  check_steps("analysis.first_time", a.first_time, dt);
  require(a.cluster_cut > 0, "analysis.cluster_cut", a.cluster_cut, "> 0");
  require(a.haff_start >= 0, "analysis.haff_start", a.haff_start, ">= 0");
  require(a.haff_end >= 0, "analysis.haff_end", a.haff_end, ">= 0 (0 = automatic)");
  if (a.haff_end > 0) {
    require(a.haff_end > a.haff_start, "analysis.haff_end", a.haff_end,
            fmt::format("0 (automatic) or > analysis.haff_start = {}", toml_value(a.haff_start)));
  }
  require(a.growth_start >= 0, "analysis.growth_start", a.growth_start, ">= 0 (0 = automatic)");
  require(a.growth_end >= 0, "analysis.growth_end", a.growth_end, ">= 0 (0 = automatic)");
  if (a.growth_end > 0 && a.growth_start > 0) {
    require(
        a.growth_end > a.growth_start, "analysis.growth_end", a.growth_end,
        fmt::format("0 (automatic) or > analysis.growth_start = {}", toml_value(a.growth_start)));
  }
  require(a.porod_kl_min > 0, "analysis.porod_kl_min", a.porod_kl_min, "> 0");
  require(a.porod_kmax_fraction > 0 && a.porod_kmax_fraction <= 1, "analysis.porod_kmax_fraction",
          a.porod_kmax_fraction, "in (0, 1]");
}

// ---- The box against the particles and the grids ------------------------------------------------

// Rounds x to 4 significant digits towards `down` or up, so that a limit quoted in a message is
// itself accepted when the user copies it.
double round_limit(double x, bool down) {
  const double scale = std::pow(10.0, 3 - std::floor(std::log10(x)));
  return (down ? std::floor(x * scale) : std::ceil(x * scale)) / scale;
}

std::string box_spec(const SystemConfig& s) {
  if (s.box_length) return fmt::format("system.box_length = {}", toml_value(*s.box_length));
  return fmt::format("system.number_density = {}",
                     toml_value(s.number_density.value_or(kDefaultNumberDensity)));
}

// Random sequential addition with no pair closer than r2 jams near area fraction 0.547.
void check_placement(const Config& c, double L) {
  const double n = static_cast<double>(c.system.n_particles);
  const double r2 = c.potential.r2;
  if (c.system.dimension == 3) {
    const double sphere = std::numbers::pi * r2 * r2 * r2 / 6;
    const double fraction = n / (L * L * L) * sphere;
    if (fraction <= kMaxPlacementFraction3) return;
    throw InputError(fmt::format(
        "{} is too high to place the spheres (system.dimension = 3): the volume fraction at "
        "diameter potential.r2 = {}, N pi r2^3 / (6 L^3) = {:.4g}, exceeds {} (random placement "
        "of spheres jams near 0.38); the maximum number density is {}",
        box_spec(c.system), toml_value(r2), fraction, kMaxPlacementFraction3,
        round_limit(kMaxPlacementFraction3 / sphere, true)));
  }
  const double disk_area = std::numbers::pi * r2 * r2 / 4;
  const double fraction = n / (L * L) * disk_area;
  if (fraction <= kMaxPlacementFraction) return;
  const double max_density = kMaxPlacementFraction / disk_area;
  const std::string why = fmt::format(
      "the area fraction at diameter potential.r2 = {}, "
      "N pi r2^2 / (4 L^2) = {:.4g}, exceeds {} (random placement jams near 0.547); for "
      "r2 = {} the maximum number density is {}",
      toml_value(r2), fraction, kMaxPlacementFraction, toml_value(r2),
      round_limit(max_density, true));
  if (c.system.box_length) {
    throw InputError(
        fmt::format("{} is too small to place system.n_particles = {} disks: {} (box_length >= {})",
                    box_spec(c.system), c.system.n_particles, why,
                    round_limit(std::sqrt(n / max_density), false)));
  }
  throw InputError(fmt::format("{} is too high to place the disks: {}", box_spec(c.system), why));
}

// The cell list needs 3 cells per side for its 3 x 3 stencil to see distinct neighbours, and
// numbers its cells with int32 (at most kMaxNeighborCellsPerSide per side).
void check_neighbor_grid(const Config& c, double L) {
  const double cell = pair_cutoff(c) + c.neighbor.skin;
  const std::string_view cutoff = pair_cutoff_key(c);
  const std::int64_t most =
      c.system.dimension == 3 ? kMaxNeighborCellsPerSide3 : kMaxNeighborCellsPerSide;
  if (std::floor(L / cell) > static_cast<double>(most)) {
    throw InputError(fmt::format(
        "the box is too large for the neighbour cells: L = {:.6g} (system.n_particles = {}, {}) "
        "holds more than {} cells of side {} + neighbor.skin = {:.6g} per side; L must "
        "be < {:.6g} (a denser or smaller system)",
        L, c.system.n_particles, box_spec(c.system), most, cutoff, cell,
        static_cast<double>(most + 1) * cell));
  }
  if (L >= 3 * cell) return;
  throw InputError(fmt::format(
      "the box is too small for the neighbour cells: L = {:.6g} (system.n_particles = {}, {}) "
      "but 3 cells of side {} + neighbor.skin = {:.6g} need L >= {:.6g}; increase "
      "system.n_particles (or the box size)",
      L, c.system.n_particles, box_spec(c.system), cutoff, cell, 3 * cell));
}

// Coarse-graining cells narrower than a disk would make the local density field meaningless, and
// a 1 x 1 lattice has no spatial structure; the analysis refuses both (analysis/lattice.hpp), so
// they are caught here, before the run, naming the key. The derived lattice M = round(L /
// cell_side) is only checked when the analysis runs: a tiny test box with analysis off is valid.
void check_lattice(const Config& c, double L) {
  const AnalysisConfig& a = c.analysis;
  const double r1 = c.potential.r1;
  if (a.lattice > 0) {
    require(L / a.lattice >= r1, "analysis.lattice", a.lattice,
            fmt::format("<= L / potential.r1 = {:.6g} (cells of side L / lattice at least r1)",
                        std::floor(L / r1)));
  }
  if (!a.enabled) return;
  // The cluster analysis (friends of friends closer than cluster_cut) needs the minimum image,
  // cut < L/2; and a cut below a tenth of the core diameter finds no contact at all while its
  // cell grid of side cut grows as (L / cut)^d. Checked here, before any file is written.
  require(a.cluster_cut < 0.5 * L, "analysis.cluster_cut", a.cluster_cut,
          fmt::format("< L/2 = {:.6g} (the minimum image; L is the box side)", 0.5 * L));
  require(a.cluster_cut >= 0.1 * r1, "analysis.cluster_cut", a.cluster_cut,
          fmt::format(">= potential.r1 / 10 = {:.6g} (pairs closer than the cut are in contact; "
                      "the default is potential.r2)",
                      0.1 * r1));
  const bool three = c.system.dimension == 3;
  if (a.lattice > 0) {
    require(a.lattice >= 2, "analysis.lattice", a.lattice, "0 (derived) or >= 2");
    if (three)
      require(a.lattice <= kMaxAnalysisLattice3, "analysis.lattice", a.lattice,
              fmt::format("<= {} in 3D (M^3 boxes)", kMaxAnalysisLattice3));
    return;
  }
  const double m = std::round(L / a.cell_side);
  if (three)
    require(m <= kMaxAnalysisLattice3, "analysis.cell_side", a.cell_side,
            fmt::format(">= L / {:.1f} = {:.6g} in 3D, so that the lattice round(L / cell_side) "
                        "has at most {}^3 boxes (it would have {:.0f}^3)",
                        kMaxAnalysisLattice3 + 0.5, L / (kMaxAnalysisLattice3 + 0.5),
                        kMaxAnalysisLattice3, m));
  require(m >= 2, "analysis.cell_side", a.cell_side,
          fmt::format("<= L / 1.5 = {:.6g} so that the lattice round(L / cell_side) has at least "
                      "2 x 2 cells (or set analysis.enabled = false)",
                      L / 1.5));
  require(L / m >= r1, "analysis.cell_side", a.cell_side,
          fmt::format("large enough for cells of side L / round(L / cell_side) >= potential.r1 "
                      "= {} (that side is {:.6g} here)",
                      toml_value(r1), L / m));
}

}  // namespace

void validate(const Config& c) {
  check_all_finite(c);
  check_system(c.system);
  check_laws(c);
  check_stepping(c.integrator, c.neighbor);
  // Every time key is checked as a step count, so dt is checked first (check_stepping).
  const double dt = c.integrator.dt;
  check_initial(c.initial, dt);
  check_run(c.run, c.initial.relax_time, dt);
  check_output(c.output, dt);
  check_analysis(c.analysis, dt);
  // Cross checks last: they rely on the single values being sane.
  const double L = c.box_length();
  // Random placement is the start of a run without initial.file only: a file's state is taken
  // as it is (its overlaps, if any, are named when the forces are first computed).
  if (c.initial.file.empty()) check_placement(c, L);
  check_neighbor_grid(c, L);
  check_lattice(c, L);
}

}  // namespace granmd
