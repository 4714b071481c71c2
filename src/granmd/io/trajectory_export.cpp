#include "granmd/io/trajectory_export.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/directory_lock.hpp"
#include "granmd/io/run_layout.hpp"
#include "granmd/io/trajectory_formats.hpp"
#include "granmd/version.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;

// The z edge of `--h5md-box 3d`: one R1, the thickness of a disk, as the extended XYZ cell's third
// vector (a slab for viewers; nothing depends on its value, the system being flat).
constexpr double kFlatZEdge = 1.0;

// `granmd export`'s --frames: "all", or frame indices "0,3,-1" (negative from the end, as in
// Python), each at most once; returned as indices into the file's `count` frames.
std::vector<int> export_frames(const std::string& spec, int count, const std::string& file) {
  std::vector<int> frames;
  if (spec == "all") {
    for (int f = 0; f < count; ++f) frames.push_back(f);
    return frames;
  }
  std::size_t at = 0;
  while (at <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', at), spec.size());
    const std::string item = spec.substr(at, comma - at);
    std::size_t used = 0;
    int f = 0;
    try {
      f = std::stoi(item, &used);
    } catch (const std::exception&) { used = 0; }
    if (item.empty() || used != item.size())
      throw InputError(
          fmt::format("granmd export --frames {}: '{}' is not a frame index; give all, or "
                      "indices like 0,5,-1",
                      spec, item));
    const int index = f < 0 ? count + f : f;
    if (index < 0 || index >= count)
      throw InputError(
          fmt::format("granmd export --frames {}: frame {} requested, but {} has {} "
                      "frame(s) (0..{}, or -1 for the last)",
                      spec, f, file, count, count - 1));
    if (std::find(frames.begin(), frames.end(), index) != frames.end())
      throw InputError(
          fmt::format("granmd export --frames {}: frame {} is listed twice", spec, index));
    frames.push_back(index);
    at = comma + 1;
  }
  return frames;
}

std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The default output of a format: in a run directory the run's file of that format, else the
// input renamed with the format's extension. An H5MD output, the input's own format, is named
// after its flavour instead (trajectory_2d.h5, <stem>_3d.h5).
std::string default_out(const ExportRequest& r, const TrajectoryFormatFacts& format,
                        bool run_directory) {
  const fs::path input = r.input;
  if (!format.writes.many_frames) return {};  // one state: named after its step, once it is read
  if (format.name == H5mdFormat::facts.name) {
    const std::string name = fmt::format("trajectory_{}{}", r.h5md_box, format.extension);
    return run_directory ? (input / name).string()
                         : (input.parent_path() / fmt::format("{}_{}{}", input.stem().string(),
                                                              r.h5md_box, format.extension))
                               .string();
  }
  // A format no run writes is named as a run's file would be.
  const std::string run_name = format.run_file.empty()
                                   ? fmt::format("trajectory{}", format.extension)
                                   : std::string(format.run_file);
  return run_directory ? (input / run_name).string()
                       : fs::path(input).replace_extension(format.extension).string();
}

// "h5md (H5MD: ...), gsd (GSD: HOOMD-blue, freud, OVITO, MDAnalysis), ... and lammps-data (...)"
std::string export_formats() {
  std::vector<std::string> items;
  for (const TrajectoryFormatEntry& e : trajectory_formats())
    if (export_writes(e.facts))
      items.push_back(fmt::format("{} ({}: {})", e.facts.name, e.facts.title, e.facts.used_by));
  std::string list;
  for (std::size_t k = 0; k < items.size(); ++k)
    list += (k == 0 ? "" : k + 1 == items.size() ? " and " : ", ") + items[k];
  return list;
}

}  // namespace

// Frames are read from the H5MD file one at a time (a trajectory may not fit in memory) and
// written by the format's writer: a trajectory as "<out>.partial" renamed when complete, one state
// (a LAMMPS data file) through write_text_atomically, so an existing output is replaced whole or
// not at all. A run directory is locked meanwhile (a restart extending it must not race the
// export).
void export_trajectory(const ExportRequest& request) {
  const TrajectoryFormatEntry* entry = find_trajectory_format(request.format);
  if (!entry || !export_writes(entry->facts))
    throw InputError(fmt::format("granmd export --format {}: unknown format; the formats are {}",
                                 request.format, export_formats()));
  const TrajectoryFormatFacts& format = entry->facts;
  const bool h5md = format.name == H5mdFormat::facts.name;
  if (request.h5md_box != "2d" && request.h5md_box != "3d")
    throw InputError(
        fmt::format("granmd export --h5md-box {}: expected 2d (granmd's layout) or 3d (a "
                    "flat system in a box [L, L, 1], for MDAnalysis)",
                    request.h5md_box));
  if (request.h5md_box != "2d" && !h5md)
    throw InputError(fmt::format("granmd export --h5md-box {}: only for --format h5md, not {}",
                                 request.h5md_box, request.format));
  const std::string& input = request.input;
  std::error_code ec;
  if (!fs::exists(input, ec))
    throw InputError(fmt::format("granmd export {}: no such run directory or file", input));
  fs::path file = input;
  double diameter = 1.0;  // particles/diameter in R1: potential.r1, which is 1 unless a config says
  std::string config_toml;
  std::uint64_t seed = 0;
  DirectoryLock lock;
  const bool run_directory = fs::is_directory(input, ec);
  if (run_directory) {
    file = fs::path(input) / run_layout::kTrajectory;
    if (!fs::exists(file, ec)) {
      const fs::path partial = partial_path(file);
      throw InputError(
          fs::exists(partial, ec)
              ? fmt::format("granmd export {}: the run has not finished (there is only {}); "
                            "export that file by naming it, or finish the run with "
                            "granmd run --restart {}",
                            input, partial.string(), input)
              : fmt::format("granmd export {}: no {} there (not a run directory, or a run "
                            "without output.trajectory_times)",
                            input, run_layout::kTrajectory));
    }
    if (fs::exists(fs::path(input) / run_layout::kConfig, ec)) {
      const Config config = load_config(fs::path(input) / run_layout::kConfig);
      diameter = config.potential.r1;
      seed = config.initial.seed;
      config_toml = file_text(fs::path(input) / run_layout::kConfig);
    }
    // A read-only run cannot be extended by a restart, so it needs no lock to be read, and it
    // could not hold one; its export goes elsewhere (--out).
    const bool read_only = ::access(input.c_str(), W_OK) != 0;
    if (read_only && request.out.empty())
      throw InputError(
          fmt::format("granmd export {}: the run directory is not writable ({}); give "
                      "--out FILE in a writable directory",
                      input, std::strerror(errno)));
    if (!read_only) lock = DirectoryLock(input, "granmd export");
  }
  std::string out = request.out.empty() ? default_out(request, format, run_directory) : request.out;
  const auto same_as_input = [&](const std::string& o) {
    if (fs::exists(o, ec) && fs::equivalent(o, file, ec))
      throw InputError(fmt::format("granmd export --out {}: that is the input file", o));
  };
  if (!out.empty()) same_as_input(out);
  // What a killed export left: under the run's lock its partial outputs there, elsewhere the
  // temporaries of dead processes beside --out.
  if (lock.held()) remove_stale_temporaries(input);
  if (!out.empty()) remove_orphaned_temporaries(out);
  const int count = h5md_frame_count(file);
  const bool one_state = !format.writes.many_frames;
  // A one-state format (a LAMMPS data file): the last frame unless --frames names one.
  const std::string spec = !request.frames.empty() ? request.frames : one_state ? "-1" : "all";
  const std::vector<int> frames = export_frames(spec, count, file.string());
  if (frames.empty())
    throw InputError(fmt::format("granmd export {}: {} holds no frames", input, file.string()));
  if (one_state && frames.size() != 1)
    throw InputError(
        fmt::format("granmd export --frames {}: a {} file holds one state; name "
                    "one frame (--frame K, default -1: the last)",
                    spec, format.title));
  TrajectoryMetadata metadata{config_toml, kVersion, kGitRevision, "", seed, diameter};
  // What the format cannot hold is refused naming the frame, before it is written.
  const auto check = [&](const ParticleState& state, int k) {
    if (!(state.dimension == 3 ? format.writes.three_d : format.writes.two_d))
      throw InputError(fmt::format("{}: frame {} is a {}D state, which {} cannot hold",
                                   file.string(), k, state.dimension, format.title));
    if (state.step < 0 && !format.writes.negative_steps)
      throw InputError(
          fmt::format("{}: frame {} has step {}, but {}'s step is unsigned (a frame of the elastic "
                      "stage?); leave it out with --frames, or export as {}",
                      file.string(), k, state.step, format.title,
                      format_names([](const TrajectoryFormatFacts& f) {
                        return export_writes(f) && f.writes.negative_steps;
                      })));
  };

  if (one_state) {
    const ParticleState state = read_h5md_frame(file, frames[0]);
    check(state, frames[0]);
    if (out.empty()) {
      const std::string name = fmt::format("state_{}{}", state.step, format.extension);
      out = run_directory ? (fs::path(input) / name).string()
                          : (fs::path(input).parent_path() /
                             fmt::format("{}_{}", fs::path(input).stem().string(), name))
                                .string();
      same_as_input(out);
      remove_orphaned_temporaries(out);
    }
    metadata.dimension = state.dimension;
    entry->write_state(out, state, metadata, fmt::format("{} frame {}", file.string(), frames[0]));
    fmt::print("granmd: exported frame {} (step {}) of {} to {}\n", frames[0], state.step,
               file.string(), out);
    return;
  }

  // A failure on the way removes "<out>.partial" and leaves `out` as it was.
  const std::unique_ptr<TrajectoryWriter> writer = entry->writer();
  try {
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const ParticleState state = read_h5md_frame(file, frames[k]);
      check(state, frames[k]);
      if (k == 0) {
        if (request.h5md_box == "3d" && state.dimension != 2)
          throw InputError(
              fmt::format("granmd export --h5md-box 3d: {} holds a 3D system, whose H5MD "
                          "file has a 3D box already; export it with --h5md-box 2d (the default)",
                          file.string()));
        metadata.dimension = state.dimension;
        if (request.h5md_box == "3d") metadata.flat_z_edge = kFlatZEdge;
        writer->open(out, state.size(), state.box.length, metadata);
      }
      writer->append(state);
    }
    writer->close();
  } catch (...) {
    fs::remove(partial_path(out), ec);
    throw;
  }
  fmt::print("granmd: exported {} frame(s) of {} to {}\n", frames.size(), file.string(), out);
}

}  // namespace granmd
