#pragma once
// The run configuration: what is simulated and how. Read from TOML (config_io.hpp), every value
// overridable from the command line with --set section.key=value, validated before anything runs.
// Units (docs/analysis.md, "Units"): lengths in R1 (the hard-core diameter), m = 1, k_B = 1,
// energies and temperatures in eps (V0 = 10 eps by default), times in tau = R1 sqrt(m/eps); the
// paper's dt = 5e-4 is in these units.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "granmd/model/law_registry.hpp"

namespace granmd {

// Number density used when neither system.number_density nor system.box_length is given.
inline constexpr double kDefaultNumberDensity = 0.30;
// Largest area fraction N pi r2^2 / (4 L^2) accepted: the initial placement is random sequential
// addition with no pair closer than r2, which stalls near the 2D jamming fraction 0.547; 0.45
// leaves enough room for it to finish quickly.
inline constexpr double kMaxPlacementFraction = 0.45;

// Bounds on the size of a run (validate.cpp, docs/config.md). Every time key divided by
// integrator.dt is a step count held in int64 (t = step * dt); 1e15 steps keep it, and sums of
// such counts, far from overflow (2^63 = 9.2e18), and is ~10^6 times the longest run anyone
// can afford (the paper's run is 1.1e6 steps).
inline constexpr double kMaxSteps = 1e15;
// Particle indices are int32 in the neighbour and contact lists and the cell lists.
inline constexpr std::int64_t kMaxParticles = 2147483647;  // 2^31 - 1
// The neighbour cell list numbers its cells with int32: at most this many cells per side
// (46340^2 < 2^31 - 1).
inline constexpr std::int64_t kMaxNeighborCellsPerSide = 46340;
// OpenMP threads; more than this is a typo, not a machine.
inline constexpr int kMaxThreads = 4096;
// Log-spaced analysis times per decade; each is an analysis frame written to disk.
inline constexpr int kMaxTimesPerDecade = 10000;

// Random sequential addition of spheres jams near volume fraction 0.384; 3D placement is refused
// above this volume fraction at diameter r2 (0.31 for the paper's packing fraction in 3D).
inline constexpr double kMaxPlacementFraction3 = 0.34;
// 3D cells are numbered with int32 too: at most this many per side (1290^3 < 2^31).
inline constexpr std::int64_t kMaxNeighborCellsPerSide3 = 1290;
// The 3D coarse-graining lattice has at most this many boxes per side (analysis/lattice.hpp,
// kMaxLatticeSizeIn<3>: 1024^3 sites, one double field 8 GB); checked before a run.
inline constexpr int kMaxAnalysisLattice3 = 1024;

struct SystemConfig {
  // 2 (disks in a square, the paper's) or 3 (spheres in a cube: the engine's 3D kernels).
  int dimension = 2;
  std::int64_t n_particles = 10000;
  // Exactly one of number_density (sigma = N / L^d) and box_length may be set; if neither is,
  // number_density = kDefaultNumberDensity. parse_config and default_config fill that default in,
  // so a Config they return has exactly one of the two set.
  std::optional<double> number_density;
  std::optional<double> box_length;

  bool operator==(const SystemConfig&) const = default;
};

// The keys of the force laws that are not any one law's: the normal law and the geometry every
// law shares. Each law's own keys (potential.v0, potential.k_n, [friction],
// dissipation.restitution, dissipation.damping, ...) are declared by the law
// (model/law_registry.hpp) and held in Config::law_parameters.
struct PotentialConfig {
  // The normal force law (docs/laws.md): "shell" (the paper's, default), "spring" (linear,
  // F = k_n delta for overlap delta = r1 - r > 0), "hertz" (F = k_n delta^(3/2)).
  std::string law = "shell";
  double r1 = 1.0;  // hard-core diameter (contact distance); the disk diameter of every law
  double r2 = 1.1;  // outer edge of the shell; 0 < r2 - r1 < r1 (the other laws: placement only)

  bool operator==(const PotentialConfig&) const = default;
};

// The two dissipation slots (docs/laws.md, as LAMMPS GRANULAR's damping and tangential):
// normal damping ("none", "dashpot" with potential.law = "spring", "kuwabara-kono" with
// "hertz") and the friction force ("friction": the paper's solid friction, default; "none").
// Both may be set at once; dissipation starts at t = 0, after the elastic stage.
struct DissipationConfig {
  std::string normal = "none";
  std::string tangential = "friction";
  // The single slot of configurations written before the two (dissipation.law = "friction" |
  // "dashpot" | "kuwabara-kono"): still read, mapped onto the two slots when a file or --set is
  // read (config_io.hpp: "friction" -> tangential = "friction", normal = "none"; "dashpot" and
  // "kuwabara-kono" -> normal = that, tangential = "none"), and then unset.
  std::optional<std::string> law;

  bool operator==(const DissipationConfig&) const = default;
};

struct IntegratorConfig {
  double dt = 5e-4;  // time step, > 0

  bool operator==(const IntegratorConfig&) const = default;
};

struct NeighborConfig {
  double skin = 0.3;               // Verlet skin; rebuild when a particle moved more than skin/2
  double contact_skin = 0.05;      // skin of the inner contact list (rebuilt from the outer one)
  std::int64_t sort_every = 2000;  // steps between spatial re-sorts of particle memory (0 = never)

  bool operator==(const NeighborConfig&) const = default;
};

struct InitialConfig {
  std::uint64_t seed = 1;
  double speed = 1.0;        // every disk starts with this speed (T ~ speed^2 / 2)
  double relax_time = 50.0;  // elastic (mu = 0) stage before friction; t = 0 at its end; >= 0
  std::string file;          // optional state to start from (skips placement and relaxation)
  // How `file` is read: "auto" (by its content), "h5md", "gsd", "lammps-data", "lammps-dump"
  // (docs/file-formats.md, "Files from other programs").
  std::string format = "auto";
  std::int64_t frame = -1;     // the file's frame: index, -1 = last, negative from the end
  std::optional<double> time;  // or the frame at this time (tau, within 1e-9 relative); not both

  bool operator==(const InitialConfig&) const = default;
};

struct RunConfig {
  double duration = 500.0;  // time after t = 0 to simulate, > 0
  int threads = 0;          // OpenMP threads; 0 = OMP_NUM_THREADS or all cores
  // Run on one thread while that is faster (other processes on the cores); same bits either way
  // (run/thread_governor.hpp). false: always `threads`, e.g. for benchmarks.
  bool adapt_threads = true;

  bool operator==(const RunConfig&) const = default;
};

struct OutputConfig {
  double thermo_every = 0.5;             // time between thermo log rows, > 0
  std::vector<double> trajectory_times;  // H5MD frames at these times (within [0, duration])
  double checkpoint_every = 50.0;        // time between checkpoints (0 = only at the end)
  std::string progress = "auto";         // "auto" (only on a terminal), "always", "never"
  // Trajectory files written at trajectory_times: "h5md" (trajectory.h5, always: restarts and
  // analyze --from-trajectory read it), "gsd" (trajectory.gsd, HOOMD schema), "xyz"
  // (trajectory.xyz, extended XYZ); the same frames in each.
  std::vector<std::string> formats = {"h5md"};
  std::string author;  // h5md/author@name of trajectory.h5 ("" -> "unknown")

  bool operator==(const OutputConfig&) const = default;
};

struct AnalysisConfig {
  bool enabled = true;       // in-situ analysis during the run
  double cell_side = 7.125;  // coarse-graining box side; M = round(L / cell_side)
  int lattice = 0;           // M x M lattice; 0 = derived from cell_side
  std::vector<double> distribution_times = {50.0, 150.0, 300.0, 500.0};
  int times_per_decade = 20;  // log-spaced analysis times for L(t)
  double first_time = 1.0;    // first log-spaced analysis time
  double cluster_cut = 1.1;   // friends-of-friends distance for clusters
  // Fit windows of the run / ensemble reduction (docs/analysis.md, "Run and ensemble reduction").
  // Times in tau; 0 means the automatic rule.
  double haff_start = 0.0;  // Haff fit T0/(1+t/tau)^2 on [haff_start, haff_end]
  double haff_end = 0.0;    // 0 = auto: half the time of the maximum of alpha(t)
  double growth_start =
      0.0;  // L ~ t^theta on [growth_start, growth_end]; 0 = auto: max(t0, t_last/10)
  double growth_end = 0.0;  // 0 = auto: the last analysis time
  double porod_kl_min =
      3.0;  // Porod fit of the run's S(k) on k in [kl_min / L, kmax_fraction k_max]
  double porod_kmax_fraction = 0.5;

  bool operator==(const AnalysisConfig&) const = default;
};

struct Config {
  SystemConfig system;
  PotentialConfig potential;
  DissipationConfig dissipation;
  LawParameters law_parameters = default_law_parameters();  // every law's keys
  IntegratorConfig integrator;
  NeighborConfig neighbor;
  InitialConfig initial;
  RunConfig run;
  OutputConfig output;
  AnalysisConfig analysis;

  // Derived quantities (valid after validation).
  // From box_length or sqrt(N / number_density); kDefaultNumberDensity if neither is set.
  double box_length() const;
  // The value of a law's number key ("friction.mu"); std::invalid_argument if no law declares it.
  double law_number(std::string_view dotted_key) const;
  const std::string& law_word(std::string_view dotted_key) const;  // a word key's value

  bool operator==(const Config&) const = default;  // every field
};

// What may be done with a key besides setting it (the key table, config_keys.hpp, says it next
// to each key; these are the only lists of such keys).
enum KeyFact : unsigned {
  kNoFacts = 0,
  kMayChangeOnRestart = 1u << 0,   // granmd run --restart may change it (how long, how chatty)
  kMayDifferInEnsemble = 1u << 1,  // the runs of one ensemble may differ in it (seed, threads)
  kReductionOnly = 1u << 2,        // read only by the reduction: granmd analyze --set changes it
  kFrameAnalysis = 1u << 3,        // the frame analysis: changed only by analyze --from-trajectory
};

// Every key of the table, in table order: its dotted name ("run.duration"), its default value as
// TOML writes it ("(unset)" for an unset optional) and its facts.
struct KeyInfo {
  std::string name, default_value;
  unsigned facts = kNoFacts;
};
std::vector<KeyInfo> configuration_keys();

// The words granmd keys and the docs use for each fact ("may_change_on_restart", ...).
std::vector<std::string> fact_names(unsigned facts);

// The dotted names of the keys with every bit of `facts`, in table order; listed_keys joins
// them with ", " for messages.
std::vector<std::string> keys_with(unsigned facts);
std::string listed_keys(unsigned facts);

// A key whose value differs between two configurations.
struct KeyDifference {
  std::string key, value_a, value_b;  // values as TOML writes them
};
// The keys that differ between a and b, skipping those with any bit of `ignored` (e.g.
// kMayChangeOnRestart), in table order. An unset optional key reads "(unset)".
std::vector<KeyDifference> differing_keys(const Config& a, const Config& b, unsigned ignored);

}  // namespace granmd
