// Reading and checking the runs of a reduction (reduction_inputs.hpp).
#include "granmd/analysis/reduction_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "granmd/analysis/thermo_log.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/run_layout.hpp"
#include "granmd/io/trajectory_source.hpp"

namespace granmd::analysis::reduction {

namespace fs = std::filesystem;

namespace {

constexpr double nan = kNaN;

}  // namespace

void check_overrides(const ReductionOptions& options, bool posthoc) {
  const std::vector<std::string> reduction_keys = keys_with(kReductionOnly);
  const std::vector<std::string> frame_keys = keys_with(kFrameAnalysis);
  auto listed = [](const std::vector<std::string>& keys, const std::string& key) {
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  };
  for (const std::string& o : options.overrides) {
    const std::string key = o.substr(0, o.find('='));
    const bool ok = o.find('=') != std::string::npos &&
                    (listed(reduction_keys, key) || (posthoc && listed(frame_keys, key)));
    if (!ok)
      throw InputError(
          fmt::format("granmd analyze --set {}: only the reduction keys can be "
                      "changed after a run ({}), and with --from-trajectory also {}; "
                      "expected section.key=value",
                      o, listed_keys(kReductionOnly), listed_keys(kFrameAnalysis)));
  }
}

void require_run_dir(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec))
    throw InputError(
        fmt::format("{}: no such file or directory (granmd analyze takes run "
                    "directories or one trajectory file: H5MD, GSD, LAMMPS dump or data file)",
                    dir.string()));
  if (!fs::is_directory(dir, ec))
    throw InputError(
        fmt::format("{}: not a directory (expected a granmd run directory)", dir.string()));
}

namespace {

Config load_run_config(const fs::path& dir, const ReductionOptions& options) {
  const fs::path file = dir / run_layout::kConfig;
  if (!fs::exists(file))
    throw InputError(
        fmt::format("{}: not found (is {} a granmd run directory?)", file.string(), dir.string()));
  return load_config(file, options.overrides);
}

void load_thermo(RunBase& run) {
  const fs::path file = run.dir / run_layout::kThermo;
  if (!fs::exists(file)) {
    if (fs::exists(partial_path(file)))
      throw InputError(fmt::format(
          "{}: not found, but {} is: the run did not finish (continue it with granmd run "
          "--restart {})",
          file.string(), partial_path(file).filename().string(), run.dir.string()));
    throw InputError(
        fmt::format("{}: not found (the run's thermo log is needed for T(t))", file.string()));
  }
  const ThermoLog log = read_thermo_csv(file);
  const auto& time = log.column("time");
  const auto& temperature = log.column("temperature");
  const std::vector<double>* step = log.has("step") ? &log.column("step") : nullptr;
  const std::vector<double>* kurt = log.has("kurtosis_vx") ? &log.column("kurtosis_vx") : nullptr;
  for (std::size_t i = 0; i < log.rows(); ++i) {
    const bool keep = step ? (*step)[i] >= 0 : time[i] >= 0;
    if (!keep) continue;
    if (!run.t.empty() && !(time[i] > run.t.back()))
      throw InputError(fmt::format("{}: time {} follows {}; expected strictly increasing times",
                                   file.string(), time[i], run.t.back()));
    run.t.push_back(time[i]);
    run.T.push_back(temperature[i]);
    run.kurtosis_vx.push_back(kurt ? (*kurt)[i] : nan);
  }
  if (run.t.size() < 2)
    throw InputError(fmt::format("{}: {} rows with t >= 0; expected at least 2 (t = 0 and later)",
                                 file.string(), run.t.size()));
}

template <int D>
void load_frames(RunInput<D>& run, const fs::path& frames_dir, bool allow_posthoc) {
  std::vector<fs::path> files = list_frame_files(frames_dir);
  if (files.empty() && allow_posthoc) {
    const fs::path traj = run.dir / run_layout::kTrajectory;
    if (fs::exists(traj)) {
      files = analyse_trajectory(run.dir, frames_dir);
      run.frames_from_trajectory = true;
    } else if (fs::exists(partial_path(traj))) {
      throw InputError(fmt::format(
          "{}: no frame_*.h5 files, and {} is incomplete ({} exists): the run did not finish "
          "(continue it with granmd run --restart {})",
          frames_dir.string(), traj.string(), partial_path(traj).filename().string(),
          run.dir.string()));
    } else {
      throw InputError(fmt::format(
          "{}: no frame_*.h5 files and no {} to analyse post hoc (a run writes them with "
          "analysis.enabled = true, or frames with output.trajectory_times)",
          frames_dir.string(), traj.string()));
    }
  }
  if (files.empty())
    throw InputError(
        fmt::format("{}: no frame_*.h5 files (no frames to reduce)", frames_dir.string()));
  for (const fs::path& f : files) {
    FrameFile<D> ff = read_frame_file<D>(f);
    if (ff.step < 0) continue;
    run.frames.push_back(std::move(ff));
  }
  if (run.frames.empty())
    throw InputError(fmt::format("{}: no frame files with t >= 0", frames_dir.string()));
  const FrameResult<D>& first = run.frames.front().frame;
  for (const FrameFile<D>& f : run.frames) {
    if (f.frame.box_length != first.box_length || f.frame.lattice != first.lattice ||
        f.frame.particles != first.particles)
      throw InputError(fmt::format(
          "{}: L = {}, M = {}, N = {} but {} has L = {}, M = {}, N = {}; the frames of one run "
          "must share the box and the coarse-graining lattice",
          f.file.string(), f.frame.box_length, f.frame.lattice, f.frame.particles,
          run.frames.front().file.string(), first.box_length, first.lattice, first.particles));
  }
}

}  // namespace

RunBase open_run(const fs::path& dir, const ReductionOptions& options) {
  require_run_dir(dir);
  RunBase run;
  run.dir = dir;
  run.config = load_run_config(dir, options);
  return run;
}

template <int D>
RunInput<D> load_run(RunBase opened, const fs::path& frames_dir, bool allow_posthoc) {
  RunInput<D> run;
  static_cast<RunBase&>(run) = std::move(opened);
  run.frames_dir = frames_dir;
  load_thermo(run);
  load_frames(run, frames_dir, allow_posthoc);
  return run;
}

namespace {

// potential.r1=D of a bare trajectory's --set: the file's length of R1 (its disk diameter).
double positive_value_of(const std::string& assignment, const char* expected) {
  const std::string value = assignment.substr(assignment.find('=') + 1);
  char* end = nullptr;
  const double d = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(d) || !(d > 0))
    throw InputError(fmt::format("granmd analyze --set {}: expected {}", assignment, expected));
  return d;
}

double length_unit_of(const std::string& assignment) {
  const std::string value = assignment.substr(assignment.find('=') + 1);
  char* end = nullptr;
  const double d = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(d) || !(d > 0))
    throw InputError(
        fmt::format("granmd analyze --set {}: expected potential.r1=D, D > 0 the disk "
                    "diameter in the file's length unit (lengths are divided by it)",
                    assignment));
  return d;
}

}  // namespace

BareTrajectory analyse_bare_trajectory(const fs::path& file, const fs::path& frames_dir,
                                       const ReductionOptions& options) {
  // The frame analysis and reduction keys may be set, and potential.r1 (the length unit); the
  // other keys describe a simulation, which a bare trajectory is not.
  double unit = 1.0;
  std::optional<double> dt;  // integrator.dt: the time of a step, for a file that records no times
  std::vector<std::string> overrides;
  for (const std::string& o : options.overrides) {
    const std::string key = o.substr(0, o.find('='));
    if (key == "potential.r1" && o.find('=') != std::string::npos) {
      unit = length_unit_of(o);
      continue;
    }
    if (key == "integrator.dt" && o.find('=') != std::string::npos) {
      dt =
          positive_value_of(o,
                            "integrator.dt=DT, DT > 0 the time of one step in the file's time unit "
                            "(t = step x DT for a file that records no times)");
      continue;
    }
    const auto frame_keys = keys_with(kFrameAnalysis), reduction_keys = keys_with(kReductionOnly);
    const bool ok =
        o.find('=') != std::string::npos &&
        (std::find(frame_keys.begin(), frame_keys.end(), key) != frame_keys.end() ||
         std::find(reduction_keys.begin(), reduction_keys.end(), key) != reduction_keys.end());
    if (!ok)
      throw InputError(
          fmt::format("granmd analyze {} --set {}: a trajectory file takes only the "
                      "frame analysis keys ({}), the reduction keys ({}), "
                      "potential.r1 (the file's length of R1) and integrator.dt (the time of a "
                      "step, for a file without times); expected "
                      "section.key=value",
                      file.string(), o, listed_keys(kFrameAnalysis), listed_keys(kReductionOnly)));
    overrides.push_back(o);
  }
  BareTrajectory out;
  RunBase& run = out.run;
  run.dir = file;
  run.config = parse_config("", "granmd analyze --set", overrides);
  run.frames_dir = frames_dir;
  run.frames_from_trajectory = true;
  run.bare = true;
  const TrajectorySource source(file);
  if (dt && source.has_times())
    throw InputError(
        fmt::format("granmd analyze {} --set integrator.dt: the file records its frames' "
                    "times, which are used as they are; integrator.dt is for a file that "
                    "records only steps (HOOMD-blue's GSD, a LAMMPS dump without ITEM: TIME)",
                    file.string()));
  const std::vector<fs::path> written =
      analyse_trajectory_file(source, frames_dir, run.config, unit, dt);
  out.dimension = frame_file_dimension(written.front());
  const std::string format(format_name(source.format()));
  run.source = Json::object();
  run.source["file"] = file.string();
  run.source["format"] = format;
  run.source["frames"] = source.frames();
  run.source["length_unit"] =
      unit == 1.0 ? std::string(
                        "R1 = 1 length unit of the file (assumed; granmd analyze --set "
                        "potential.r1=D for disks of diameter D in the file's units)")
                  : fmt::format(
                        "R1 = {} length units of the file (--set potential.r1 = {}): "
                        "positions, box and velocities were divided by it",
                        unit, unit);
  run.source["time_unit"] =
      source.has_times() ? std::string("tau = the file's time unit, times as the file gives them")
      : dt               ? fmt::format(
                               "the file records no times: t = step x {} (--set integrator.dt = {}), in "
                                             "the time unit of that dt",
                               *dt, *dt)
           : std::string(
                 "the file records no times (HOOMD-blue's GSD; a LAMMPS dump without "
                 "ITEM: TIME, dump_modify ID time yes writes them): t is the step "
                 "(--set integrator.dt=DT gives t = step x DT)");
  run.source["mass"] =
      out.dimension == 3
          ? "m = 1 (granmd's spheres have unit mass): T = <v^2>/3 from the velocities"
          : "m = 1 (granmd's disks have unit mass): T = <v^2>/2 from the velocities";
  return out;
}

template <int D>
RunInput<D> load_bare_trajectory(BareTrajectory analysed) {
  RunInput<D> run;
  static_cast<RunBase&>(run) = std::move(analysed.run);
  load_frames(run, run.frames_dir, /*allow_posthoc=*/false);
  // The system as the file has it (the configuration's defaults describe no run).
  const FrameResult<D>& first = run.frames.front().frame;
  run.config.system.dimension = D;
  run.config.system.n_particles = static_cast<std::int64_t>(first.particles);
  run.config.system.box_length = first.box_length;
  run.config.system.number_density.reset();
  for (const FrameFile<D>& f : run.frames) {
    run.t.push_back(f.frame.time);
    run.T.push_back(f.frame.velocity.temperature);
    run.kurtosis_vx.push_back(f.frame.velocity.kurtosis_x);
  }
  return run;
}

void check_same_configuration(const std::vector<RunBase>& runs) {
  for (std::size_t k = 1; k < runs.size(); ++k) {
    const auto differences = differing_keys(runs[0].config, runs[k].config, kMayDifferInEnsemble);
    if (!differences.empty()) {
      const KeyDifference& d = differences.front();
      throw InputError(fmt::format(
          "mixed configurations: {} = {} in {} but {} in {}; an ensemble needs runs of one "
          "configuration (only {} may differ)",
          d.key, d.value_a, (runs[0].dir / run_layout::kConfig).string(), d.value_b,
          (runs[k].dir / run_layout::kConfig).string(), listed_keys(kMayDifferInEnsemble)));
    }
    for (std::size_t j = 0; j < k; ++j)
      if (runs[k].config.initial.seed == runs[j].config.initial.seed)
        throw InputError(fmt::format(
            "{} and {} have the same initial.seed = {}: the runs are not independent (the same "
            "run twice?)",
            runs[j].dir.string(), runs[k].dir.string(), runs[k].config.initial.seed));
  }
}

template <int D>
void check_same_times(const std::vector<RunInput<D>>& runs) {
  const RunInput<D>& a = runs[0];
  for (std::size_t k = 1; k < runs.size(); ++k) {
    const RunInput<D>& b = runs[k];
    const std::size_t n = std::min(a.frames.size(), b.frames.size());
    for (std::size_t i = 0; i <= n; ++i) {
      if (i == n) {
        if (a.frames.size() != b.frames.size())
          throw InputError(fmt::format(
              "{} has {} analysis times but {} has {} (first unmatched: t = {}); an ensemble "
              "needs the same analysis times in every run",
              (a.dir / run_layout::kFrames).string(), a.frames.size(),
              (b.dir / run_layout::kFrames).string(), b.frames.size(),
              a.frames.size() > n ? a.frames[n].frame.time : b.frames[n].frame.time));
        break;
      }
      if (a.frames[i].step != b.frames[i].step)
        throw InputError(fmt::format(
            "analysis time {} is t = {} (step {}) in {} but t = {} (step {}) in {}; an ensemble "
            "needs the same analysis times in every run",
            i, a.frames[i].frame.time, a.frames[i].step, (a.dir / run_layout::kFrames).string(),
            b.frames[i].frame.time, b.frames[i].step, (b.dir / run_layout::kFrames).string()));
    }
    if (a.t.size() != b.t.size())
      throw InputError(
          fmt::format("{} has {} rows with t >= 0 but {} has {}; an ensemble needs "
                      "the same thermo times",
                      (a.dir / run_layout::kThermo).string(), a.t.size(),
                      (b.dir / run_layout::kThermo).string(), b.t.size()));
    for (std::size_t i = 0; i < a.t.size(); ++i)
      if (std::abs(a.t[i] - b.t[i]) > 1e-9 * std::max(1.0, std::abs(a.t[i])))
        throw InputError(fmt::format("thermo row {} (t >= 0) is t = {} in {} but t = {} in {}", i,
                                     a.t[i], (a.dir / run_layout::kThermo).string(), b.t[i],
                                     (b.dir / run_layout::kThermo).string()));
  }
}

#define GRANMD_REDUCTION_INPUTS(D)                                      \
  template RunInput<(D)> load_run<(D)>(RunBase, const fs::path&, bool); \
  template RunInput<(D)> load_bare_trajectory<(D)>(BareTrajectory);     \
  template void check_same_times<(D)>(const std::vector<RunInput<(D)>>&);
GRANMD_REDUCTION_INPUTS(2)
GRANMD_REDUCTION_INPUTS(3)
#undef GRANMD_REDUCTION_INPUTS

}  // namespace granmd::analysis::reduction
