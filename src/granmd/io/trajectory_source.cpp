#include "granmd/io/trajectory_source.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>

#include <fmt/format.h>

#include "granmd/core/error.hpp"
#include "granmd/io/gsd_trajectory.hpp"
#include "granmd/io/h5md_reader.hpp"
#include "granmd/io/lammps_data.hpp"

namespace granmd {

namespace fs = std::filesystem;

TrajectoryFormat parse_trajectory_format(std::string_view name, std::string_view key) {
  if (name == "auto") return TrajectoryFormat::automatic;
  if (name == "h5md") return TrajectoryFormat::h5md;
  if (name == "lammps-data") return TrajectoryFormat::lammps_data;
  if (name == "lammps-dump") return TrajectoryFormat::lammps_dump;
  if (name == "gsd") return TrajectoryFormat::gsd;
  throw InputError(
      fmt::format("{} must be one of \"auto\", \"h5md\", \"gsd\", \"lammps-data\", "
                  "\"lammps-dump\", got \"{}\"",
                  key, name));
}

std::string_view format_name(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::automatic: return "auto";
    case TrajectoryFormat::h5md: return "h5md";
    case TrajectoryFormat::lammps_data: return "lammps-data";
    case TrajectoryFormat::lammps_dump: return "lammps-dump";
    case TrajectoryFormat::gsd: return "gsd";
  }
  return "auto";
}

// Only regular files are read: a FIFO blocks in open until a writer comes, and a device such as
// /dev/zero never ends; both would hang the program before it can answer a signal.
static void require_regular_file(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows symbolic links
  if (ec || !fs::exists(st)) throw InputError(path.string() + ": file not found");
  if (fs::is_directory(st)) throw InputError(path.string() + ": is a directory, not a file");
  if (!fs::is_regular_file(st))
    throw InputError(path.string() + ": not a regular file (" +
                     (fs::is_fifo(st)                                      ? "a FIFO"
                      : fs::is_character_file(st) || fs::is_block_file(st) ? "a device"
                      : fs::is_socket(st)                                  ? "a socket"
                                                                           : "a special file") +
                     "); only regular files are read");
}

TrajectoryFormat detect_trajectory_format(const fs::path& path) {
  require_regular_file(path);
  // An empty file has no format to tell (it was "expected a LAMMPS data file" whatever its name).
  if (std::error_code ec; fs::file_size(path, ec) == 0 && !ec)
    throw InputError(path.string() + ": the file is empty (0 bytes); nothing to read");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot be opened for reading");
  // HDF5's signature is at offset 0 for every file granmd and LAMMPS write (HDF5 also allows
  // 512, 1024, ... after a user block; h5py and these writers do not make one).
  constexpr char kHdf5[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  char head[8] = {};
  in.read(head, sizeof head);
  if (in.gcount() == 8 && std::equal(head, head + 8, kHdf5)) return TrajectoryFormat::h5md;
  // GSD's magic number 0x65DF65DF65DF65DF, little-endian, at offset 0 (gsd_file.hpp)
  constexpr char kGsd[8] = {'\xdf', '\x65', '\xdf', '\x65', '\xdf', '\x65', '\xdf', '\x65'};
  if (in.gcount() == 8 && std::equal(head, head + 8, kGsd)) return TrajectoryFormat::gsd;
  // Compressed files are refused by name (the readers seek in a file; decompress it first).
  const auto starts = [&](std::initializer_list<unsigned char> magic) {
    if (in.gcount() < static_cast<std::streamsize>(magic.size())) return false;
    std::size_t k = 0;
    for (unsigned char m : magic)
      if (static_cast<unsigned char>(head[k++]) != m) return false;
    return true;
  };
  const char* compression = starts({0x1f, 0x8b})                       ? "gzip"
                            : starts({'B', 'Z', 'h'})                  ? "bzip2"
                            : starts({0xfd, '7', 'z', 'X', 'Z', 0x00}) ? "xz"
                            : starts({0x28, 0xb5, 0x2f, 0xfd})         ? "zstd"
                                                                       : nullptr;
  if (compression)
    throw InputError(
        fmt::format("{}: a {}-compressed file; granmd reads trajectories uncompressed "
                    "(H5MD, GSD, LAMMPS dumps and data files): decompress it first "
                    "(e.g. {} -dk {}) and give the decompressed file",
                    path.string(), compression,
                    std::string_view(compression) == "gzip" ? "gzip" : compression, path.string()));
  in.clear();
  in.seekg(0);
  std::string line, second;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) break;
  std::getline(in, second);
  if (line.rfind("ITEM:", 0) == 0) return TrajectoryFormat::lammps_dump;
  // Extended XYZ (granmd export --format xyz, ASE, OVITO): a count line, then Lattice=/Properties=
  const bool count_line =
      !line.empty() && line.find_first_not_of(" \t\r0123456789") == std::string::npos;
  if (count_line && (second.find("Lattice=") != std::string::npos ||
                     second.find("Properties=") != std::string::npos))
    throw InputError(
        fmt::format("{}: an extended XYZ file (granmd export --format xyz writes them for "
                    "OVITO and ASE); granmd reads H5MD, GSD, LAMMPS dumps and data files: "
                    "give the run's trajectory.h5 or trajectory.gsd instead",
                    path.string()));
  if (line.find('\0') != std::string::npos)
    throw InputError(
        fmt::format("{}: a binary file that is neither HDF5 (H5MD) nor GSD; granmd reads "
                    "H5MD, GSD, LAMMPS dumps and data files",
                    path.string()));
  return TrajectoryFormat::lammps_data;
}

TrajectorySource::TrajectorySource(fs::path path, TrajectoryFormat format)
    : path_(std::move(path)), format_(format) {
  if (format_ == TrajectoryFormat::automatic)
    format_ = detect_trajectory_format(path_);  // checks the file
  else
    require_regular_file(path_);
  switch (format_) {
    case TrajectoryFormat::h5md:
      frames_ = static_cast<std::size_t>(h5md_frame_count(path_));
      times_ = h5md_frame_times(path_);
      has_times_ = h5md_records_times(path_);
      break;
    case TrajectoryFormat::lammps_data:
      frames_ = 1;
      times_ = {0.0};
      break;
    case TrajectoryFormat::gsd: {
      GsdFrameTimes t = gsd_frame_times(path_);
      frames_ = t.times.size();
      times_ = std::move(t.times);
      has_times_ = t.recorded;
      break;
    }
    case TrajectoryFormat::lammps_dump:
      dump_ = index_lammps_dump(path_);
      frames_ = dump_.size();
      for (const LammpsDumpFrame& f : dump_) {
        has_times_ = has_times_ && f.time.has_value();
        times_.push_back(f.time ? *f.time : static_cast<double>(f.step));
      }
      break;
    case TrajectoryFormat::automatic: break;
  }
  if (frames_ == 0) throw InputError(fmt::format("{}: holds no frames", path_.string()));
}

ParticleState TrajectorySource::frame(std::size_t k) const {
  if (k >= frames_)
    throw std::out_of_range(fmt::format("TrajectorySource::frame({}) of {} frames", k, frames_));
  switch (format_) {
    case TrajectoryFormat::h5md: return read_h5md_frame(path_, static_cast<int>(k));
    case TrajectoryFormat::lammps_data: return read_lammps_data(path_);
    case TrajectoryFormat::lammps_dump: return read_lammps_dump_frame(path_, dump_[k]);
    case TrajectoryFormat::gsd: {
      // A HOOMD-written GSD has no log/granmd/time: the frame's time is its step, as the index
      // says (times_), not 0 (which made every later frame "after" the first at t = 0).
      ParticleState s = read_gsd_frame(path_, static_cast<int>(k));
      if (!has_times_) s.time = times_[k];
      return s;
    }
    case TrajectoryFormat::automatic: break;
  }
  throw std::logic_error("TrajectorySource: format not resolved");
}

std::size_t TrajectorySource::select(const FrameSelection& selection, std::string_view keys) const {
  const auto n = static_cast<std::int64_t>(frames_);
  if (!selection.time) {
    const std::int64_t index = selection.index < 0 ? n + selection.index : selection.index;
    if (index < 0 || index >= n)
      throw InputError(
          fmt::format("{}: frame {} requested ({}), but the file has {} frame(s) "
                      "(0..{}, or -1 for the last)",
                      path_.string(), selection.index, keys, n, n - 1));
    return static_cast<std::size_t>(index);
  }
  const double t = *selection.time;
  if (!has_times_)
    throw InputError(
        fmt::format("{}: time {} requested ({}), but the file records no times "
                    "(a LAMMPS dump writes them with dump_modify ID time yes); "
                    "choose the frame by index instead",
                    path_.string(), t, keys));
  const double tolerance = kTimeTolerance * std::max(1.0, std::abs(t));
  std::size_t found = frames_;
  for (std::size_t k = 0; k < frames_; ++k) {
    if (std::abs(times_[k] - t) > tolerance) continue;
    if (found != frames_)
      throw InputError(
          fmt::format("{}: time {} requested ({}), and frames {} and {} both have "
                      "it; choose the frame by index instead",
                      path_.string(), t, keys, found, k));
    found = k;
  }
  if (found == frames_) {
    // The frames just before and after, to say what is there.
    double below = -std::numeric_limits<double>::infinity(), above = -below;
    for (double tk : times_) {
      if (tk < t) below = std::max(below, tk);
      if (tk > t) above = std::min(above, tk);
    }
    const std::string around =
        fmt::format("{}{}{}", std::isfinite(below) ? fmt::format("{}", below) : "",
                    std::isfinite(below) && std::isfinite(above) ? " and " : "",
                    std::isfinite(above) ? fmt::format("{}", above) : "");
    throw InputError(fmt::format(
        "{}: no frame at time {} ({}); the nearest frames are at {} "
        "({} frame(s) from {} to {}; a frame's time must equal it within "
        "{:g} relative)",
        path_.string(), t, keys, around, frames_, times_.front(), times_.back(), kTimeTolerance));
  }
  return found;
}

ParticleState read_initial_file(const InitialConfig& initial) {
  const TrajectorySource source(initial.file,
                                parse_trajectory_format(initial.format, "initial.format"));
  const std::string keys = initial.time ? fmt::format("initial.time = {}", *initial.time)
                                        : fmt::format("initial.frame = {}", initial.frame);
  return source.frame(source.select({initial.frame, initial.time}, keys));
}

}  // namespace granmd
