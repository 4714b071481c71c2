// Frame files (analysis/frame_<step>.h5): naming, writing, reading back, and the post-hoc
// analysis of trajectory frames. Declared in frame_files.hpp and run_reduction.hpp (the post-hoc
// analysis).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "granmd/core/interrupt.hpp"

#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/axis_names.hpp"
#include "granmd/analysis/frame_files.hpp"
#include "granmd/analysis/frame_schema.hpp"
#include "granmd/analysis/observables.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/core/units.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/h5md.hpp"
#include "granmd/io/run_layout.hpp"
#include "granmd/io/trajectory_source.hpp"
#include "granmd/version.hpp"

namespace granmd::analysis {

namespace fs = std::filesystem;

FrameAnalysisParams frame_analysis_params(const Config& config) {
  FrameAnalysisParams params;
  params.cell_side = config.analysis.cell_side;
  params.cluster_cut = config.analysis.cluster_cut;
  return params;
}

fs::path frame_file_path(const fs::path& dir, std::int64_t step) {
  return dir / run_layout::frame_file_name(step);
}

template <int D>
void write_frame_file(const fs::path& file, const FrameResult<D>& frame, std::int64_t step) {
  write_hdf5(file, frame_tables(frame),
             {{"step", std::to_string(step)}, {"units", units::kStatement}});
}
template void write_frame_file<2>(const fs::path&, const FrameResult<2>&, std::int64_t);
template void write_frame_file<3>(const fs::path&, const FrameResult<3>&, std::int64_t);

namespace {

std::vector<std::size_t> counts_of(const std::vector<double>& v) {
  std::vector<std::size_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<std::size_t>(std::llround(v[i]));
  return out;
}

template <int D>
CorrelationResult<D> read_field(const AnalysisFileContent& f, const std::string& field,
                                const Lattice<D>& lattice, PorodFit& porod) {
  const std::string tc = field + "/correlation", ts = field + "/structure_factor";
  CorrelationResult<D> c;
  c.lattice = lattice;
  c.components = field == "psi" ? 1 : D;
  c.r_lattice = f.column(tc, "r_lattice");
  c.r = f.column(tc, "r");
  c.c = f.column(tc, "C");
  c.c_raw = f.column(tc, "C_raw");
  c.r_count = counts_of(f.column(tc, "shell_count"));
  c.k = f.column(ts, "k");
  c.s = f.column(ts, "S");
  c.k_count = counts_of(f.column(ts, "shell_count"));
  const std::size_t shells = static_cast<std::size_t>(lattice.max_shell()) + 1;
  for (const auto* col : {&c.r_lattice, &c.r, &c.c, &c.c_raw})
    if (col->size() != shells)
      throw InputError(fmt::format("{}: '{}' has {} shells but the lattice M = {} has {}",
                                   f.file.string(), tc, col->size(), lattice.size(), shells));
  if (c.k.size() != shells - 1 || c.s.size() != shells - 1)
    throw InputError(fmt::format("{}: '{}' has {} k shells but the lattice M = {} has {}",
                                 f.file.string(), ts, c.k.size(), lattice.size(), shells - 1));
  porod = PorodFit{};
  for (const FieldNumber<D>& n : kFieldNumbers<D>) {
    const std::string& table = n.table == "correlation" ? tc : ts;
    const int components = n.per_component ? c.components : 1;
    for (int d = 0; d < components; ++d)
      n.set(c, porod, d, f.scalar(table, field_number_name(n, d, components)));
  }
  // what the file states only through the values: a NaN length was not crossed, a NaN p not fitted
  for (const LengthDescription& l : kLengths) {
    LengthScale& s = c.lengths.*l.scale;
    s.threshold = l.threshold;
    s.crossed = std::isfinite(s.length);
  }
  porod.ok = std::isfinite(porod.p);
  return c;
}

// frame/dimension, 2 when absent (every 2D frame file).
int dimension_of(const AnalysisFileContent& f) {
  const Table* frame = f.find("frame");
  const analysis::Scalar* d = frame ? frame->find_scalar("dimension") : nullptr;
  if (!d) return 2;
  if (d->value != 3.0)
    throw InputError(
        fmt::format("{}: frame/dimension = {}; a frame file is 2D (no dimension) or 3D",
                    f.file.string(), d->value));
  return 3;
}

template <int D>
void read_frame(const AnalysisFileContent& f, const fs::path& file, std::int64_t& step_out,
                FrameResult<D>& r) {
  const std::string* step = f.attribute("step");
  if (!step)
    throw InputError(
        fmt::format("{}: missing file attribute 'step' (not a granmd frame file?)", file.string()));
  try {
    step_out = std::stoll(*step);
  } catch (const std::exception&) {
    throw InputError(
        fmt::format("{}: file attribute step = '{}' is not an integer", file.string(), *step));
  }
  if (const int d = dimension_of(f); d != D)
    throw InputError(
        fmt::format("{}: a {}D frame file where a {}D frame is expected (the frames "
                    "of a run, or of the runs of an ensemble, all have the run's "
                    "system.dimension)",
                    file.string(), d, D));
  const bool clusters = f.find("clusters") != nullptr;
  for (const FrameNumber<D>& s : kFrameNumbers<D>)
    if (s.stored() && s.set && (s.table != "clusters" || clusters))
      s.set(r, f.scalar(std::string(s.table), std::string(s.name)));
  Lattice<D> lattice;
  try {
    lattice = Lattice<D>(r.box_length, r.lattice);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: the frame's lattice (L = {}, M = {}) is invalid: {}",
                                 file.string(), r.box_length, r.lattice, e.what()));
  }
  r.psi = read_field(f, "psi", lattice, r.psi_porod);
  r.u = read_field(f, "u", lattice, r.u_porod);

  VelocityStats& v = r.velocity;
  v.frames = 1;
  v.c = f.column("velocity/histogram", "c");
  v.f = f.column("velocity/histogram", "f_c");
  v.f_mb = f.column("velocity/histogram", "f_MB_c");
  v.v = f.column("velocity/histogram", "v");
  v.f_raw = f.column("velocity/histogram", "f_v");
  v.f_mb_raw = f.column("velocity/histogram", "f_MB_v");
  if (v.c.size() >= 2) v.bin_width = v.c[1] - v.c[0];
  if (v.v.size() >= 2) v.raw_bin_width = v.v[1] - v.v[0];

  if (clusters) {
    ClusterResult& c = r.clusters;
    c.particles = r.particles;
    const auto& sizes = f.column("clusters", "size");
    const auto& counts = f.column("clusters", "count");
    if (sizes.size() != counts.size())
      throw InputError(
          fmt::format("{}: clusters/size and clusters/count differ in length", file.string()));
    c.size_count.assign(c.largest + 1, 0);
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      const auto s = static_cast<std::size_t>(std::llround(sizes[i]));
      if (s >= c.size_count.size()) c.size_count.resize(s + 1, 0);
      c.size_count[s] = static_cast<std::size_t>(std::llround(counts[i]));
    }
  }
}

}  // namespace

void write_analysed_frame(const fs::path& file, const FrameAnalysis& analyse, int dimension,
                          std::span<const double> x, std::span<const double> y,
                          std::span<const double> z, std::span<const double> vx,
                          std::span<const double> vy, std::span<const double> vz, double L, int M,
                          double time, std::int64_t step) {
  if (dimension == 3)
    write_frame_file(file, analyse.compute<3>({x, y, z}, {vx, vy, vz}, L, M, time), step);
  else
    write_frame_file(file, analyse.compute<2>({x, y}, {vx, vy}, L, M, time), step);
}

template <int D>
FrameFile<D> read_frame_file(const fs::path& file) {
  const AnalysisFileContent f = read_hdf5(file, /*descriptions=*/false);
  FrameFile<D> out;
  out.file = file;
  read_frame(f, file, out.step, out.frame);
  return out;
}
template FrameFile<2> read_frame_file<2>(const fs::path&);
template FrameFile<3> read_frame_file<3>(const fs::path&);

int frame_file_dimension(const fs::path& file) {
  return dimension_of(read_hdf5(file, /*descriptions=*/false));
}

std::vector<fs::path> list_frame_files(const fs::path& dir) {
  std::vector<std::pair<long long, fs::path>> found;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return {};
  for (const auto& entry : fs::directory_iterator(dir)) {
    const auto step = run_layout::frame_file_step(entry.path().filename().string());
    if (step && entry.is_regular_file()) found.emplace_back(*step, entry.path());
  }
  std::sort(found.begin(), found.end());
  std::vector<fs::path> out;
  out.reserve(found.size());
  for (auto& [s, p] : found) out.push_back(std::move(p));
  return out;
}

namespace {

// An empty frames directory (stale frame files of an earlier analysis removed).
void prepare_frames_dir(const fs::path& frames_dir) {
  fs::create_directories(frames_dir);
  for (const fs::path& stale : list_frame_files(frames_dir)) fs::remove(stale);
}

// Frame k of `file` (particles in id order, as the in-situ observer passes them) analysed and
// written as frame_<step>.h5; a refused frame names the file, the frame and the lattice keys
// (`lattice_from` says where they were read).
// Between frames: a polite stop (SIGTERM, Ctrl-C) ends the post-hoc analysis here; no reduction
// is written, and the frames of --from-trajectory and of a trajectory file, written into a
// staging directory (run_reduction.cpp), are dropped: the previous frames and reduction stay.
void stop_if_interrupted(const fs::path& frames_dir) {
  if (const int sig = interrupt_signal())
    throw Interrupted(
        fmt::format("{} received: the post-hoc analysis into {} stopped between frames; "
                    "no reduction was written (the previous one is unchanged); run the "
                    "same command again to redo it",
                    signal_name(sig), frames_dir.string()),
        sig);
}

fs::path analyse_and_write(const FrameAnalysis& analyse, const ParticleState& s,
                           const Config& config, const std::string& file, std::size_t k,
                           const std::string& lattice_from, const fs::path& frames_dir) {
  fs::path out = frame_file_path(frames_dir, s.step);
  try {
    write_analysed_frame(out, analyse, s.dimension, s.x, s.y, s.z, s.vx, s.vy, s.vz, s.box.length,
                         config.analysis.lattice, s.time, s.step);
  } catch (const InputError& e) {
    throw InputError(
        fmt::format("{}: frame {} (t = {}): {} (coarse-graining lattice{}: analysis.lattice = {}, "
                    "analysis.cell_side = {}, box L = {} R1)",
                    file, k, s.time, e.what(), lattice_from, config.analysis.lattice,
                    config.analysis.cell_side, s.box.length));
  }
  return out;
}

}  // namespace

std::vector<fs::path> analyse_trajectory(const fs::path& run_dir, const fs::path& frames_dir,
                                         const std::vector<std::string>& overrides) {
  const fs::path config_file = run_dir / run_layout::kConfig;
  if (!fs::exists(config_file))
    throw InputError(
        fmt::format("{}: not found; the post-hoc analysis needs the run's "
                    "configuration (is {} a granmd run directory?)",
                    config_file.string(), run_dir.string()));
  const Config config = load_config(config_file, overrides);
  const fs::path traj = run_dir / run_layout::kTrajectory;
  if (!fs::exists(traj)) {
    if (fs::exists(partial_path(traj)))
      throw InputError(fmt::format(
          "{}: not found, but {} is: the run did not finish (continue it with granmd run "
          "--restart {})",
          traj.string(), partial_path(traj).filename().string(), run_dir.string()));
    throw InputError(
        fmt::format("{}: not found; nothing to analyse post hoc (set "
                    "output.trajectory_times, or keep analysis.enabled = true)",
                    traj.string()));
  }
  const int frames = h5md_frame_count(traj);
  const FrameAnalysis analyse(frame_analysis_params(config));
  prepare_frames_dir(frames_dir);
  std::vector<fs::path> written;
  for (int k = 0; k < frames; ++k) {
    stop_if_interrupted(frames_dir);
    const ParticleState s = read_h5md_frame(traj, k);
    if (s.step < 0) continue;
    if (static_cast<std::int64_t>(s.size()) != config.system.n_particles)
      throw InputError(
          fmt::format("{}: frame {} has {} particles but {} says system.n_particles "
                      "= {}",
                      traj.string(), k, s.size(), config_file.string(), config.system.n_particles));
    if (s.dimension != config.system.dimension)
      throw InputError(fmt::format("{}: frame {} is {}D but {} says system.dimension = {}",
                                   traj.string(), k, s.dimension, config_file.string(),
                                   config.system.dimension));
    written.push_back(analyse_and_write(analyse, s, config, traj.string(),
                                        static_cast<std::size_t>(k),
                                        " from " + config_file.string(), frames_dir));
  }
  return written;
}

std::vector<fs::path> analyse_trajectory_file(const TrajectorySource& source,
                                              const fs::path& frames_dir, const Config& config,
                                              double length_unit,
                                              std::optional<double> time_per_step) {
  const std::string file = source.path().string();
  const FrameAnalysis analyse(frame_analysis_params(config));
  prepare_frames_dir(frames_dir);
  std::vector<fs::path> written;
  std::int64_t last_step = -1;
  double last_time = 0.0;
  std::size_t first_n = 0;
  int first_dimension = 2;
  for (std::size_t k = 0; k < source.frames(); ++k) {
    stop_if_interrupted(frames_dir);
    ParticleState s = source.frame(k);
    if (s.step < 0) continue;  // a granmd trajectory's elastic stage, as for a run directory
    if (time_per_step && !source.has_times()) s.time = static_cast<double>(s.step) * *time_per_step;
    // Lengths in R1 = length_unit file units; 1 leaves every value as it is (bit for bit).
    if (length_unit != 1.0) {
      for (auto* v : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz})  // z, vz empty in 2D
        for (double& value : *v) value /= length_unit;
      s.box = Box(s.box.length / length_unit);
    }
    if (!written.empty() && !(s.step > last_step && s.time > last_time))
      throw InputError(fmt::format(
          "{}: frame {} is step {} at t = {}, after step {} at t = {}; a trajectory's frames must "
          "follow each other in step and time",
          file, k, s.step, s.time, last_step, last_time));
    if (written.empty()) {
      first_n = s.size();
      first_dimension = s.dimension;
    }
    if (s.size() != first_n || s.dimension != first_dimension)
      throw InputError(
          fmt::format("{}: frame {} has {} particles in {}D but the first frame has {} "
                      "in {}D; one system is expected",
                      file, k, s.size(), s.dimension, first_n, first_dimension));
    written.push_back(analyse_and_write(analyse, s, config, file, k, "", frames_dir));
    last_step = s.step;
    last_time = s.time;
  }
  if (written.empty())
    throw InputError(
        fmt::format("{}: no frame with step >= 0 among its {} frame(s); nothing to "
                    "analyse",
                    file, source.frames()));
  return written;
}

}  // namespace granmd::analysis
