#include "granmd/io/trajectory_source.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>

#include <fmt/format.h>

#include "granmd/core/error.hpp"
#include "granmd/io/trajectory_formats.hpp"

namespace granmd {

namespace fs = std::filesystem;

namespace {

// The files of a run directory that granmd reads back ("trajectory.h5 or trajectory.gsd").
std::string run_files_read() {
  std::vector<std::string> files;
  for (const TrajectoryFormatFacts& f : kTrajectoryFormatFacts)
    if (granmd_reads(f) && run_writes(f)) files.emplace_back(f.run_file);
  std::string out;
  for (std::size_t k = 0; k < files.size(); ++k)
    out += (k == 0 ? "" : k + 1 == files.size() ? " or " : ", ") + files[k];
  return out;
}

}  // namespace

TrajectoryFormat parse_trajectory_format(std::string_view name, std::string_view key) {
  if (name == "auto") return TrajectoryFormat::automatic;
  if (const TrajectoryFormatEntry* e = find_trajectory_format(name); e && e->reader)
    return e->facts.reads;
  throw InputError(fmt::format("{} must be one of \"auto\", {}, got \"{}\"", key,
                               format_names(granmd_reads, "\"", ", "), name));
}

std::string_view format_name(TrajectoryFormat format) {
  return format == TrajectoryFormat::automatic ? "auto" : reader_format(format).facts.name;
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
  char head[8] = {};
  in.read(head, sizeof head);
  const std::string_view bytes(head, static_cast<std::size_t>(in.gcount()));
  const std::string readable = format_titles(granmd_reads);
  // Compressed files are refused by name (the readers seek in a file; decompress it first).
  const auto starts = [&](std::initializer_list<unsigned char> magic) {
    if (bytes.size() < magic.size()) return false;
    std::size_t k = 0;
    for (unsigned char m : magic)
      if (static_cast<unsigned char>(bytes[k++]) != m) return false;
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
                    "({}): decompress it first (e.g. {} -dk {}) and give the decompressed file",
                    path.string(), compression, readable, compression, path.string()));
  in.clear();
  in.seekg(0);
  std::string line, second;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) break;
  std::getline(in, second);
  const FileHead file_head{bytes, line, second};
  for (const TrajectoryFormatEntry& e : trajectory_formats()) {
    if (!e.detect || !e.detect(file_head)) continue;
    if (e.reader) return e.facts.reads;
    // A format granmd writes for other programs but does not read back.
    const std::string_view title = e.facts.title;
    throw InputError(fmt::format(
        "{}: {} {} file (granmd export --format {} writes them for {}); granmd reads {}: give "
        "the run's {} instead",
        path.string(),
        std::string_view("aeiouAEIOU").find(title.front()) != std::string_view::npos ? "an" : "a",
        title, e.facts.name, e.facts.used_by, readable, run_files_read()));
  }
  if (line.find('\0') != std::string::npos)
    throw InputError(fmt::format("{}: a binary file of none of the formats granmd reads ({})",
                                 path.string(), readable));
  for (const TrajectoryFormatEntry& e : trajectory_formats())
    if (e.facts.reads_any_text) return e.facts.reads;
  throw std::logic_error("detect_trajectory_format: no format reads text");
}

TrajectorySource::TrajectorySource(fs::path path, TrajectoryFormat format)
    : path_(std::move(path)), format_(format) {
  if (format_ == TrajectoryFormat::automatic)
    format_ = detect_trajectory_format(path_);  // checks the file
  else
    require_regular_file(path_);
  reader_ = reader_format(format_).reader(path_);
  if (reader_->frames() == 0) throw InputError(fmt::format("{}: holds no frames", path_.string()));
}

ParticleState TrajectorySource::frame(std::size_t k) const {
  if (k >= frames())
    throw std::out_of_range(fmt::format("TrajectorySource::frame({}) of {} frames", k, frames()));
  return reader_->frame(k);
}

std::size_t TrajectorySource::select(const FrameSelection& selection, std::string_view keys) const {
  const std::size_t count = frames();
  const std::vector<double>& frame_times = times();
  const auto n = static_cast<std::int64_t>(count);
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
  if (!has_times())
    throw InputError(
        fmt::format("{}: time {} requested ({}), but the file records no times "
                    "(a LAMMPS dump writes them with dump_modify ID time yes); "
                    "choose the frame by index instead",
                    path_.string(), t, keys));
  const double tolerance = kTimeTolerance * std::max(1.0, std::abs(t));
  std::size_t found = count;
  for (std::size_t k = 0; k < count; ++k) {
    if (std::abs(frame_times[k] - t) > tolerance) continue;
    if (found != count)
      throw InputError(
          fmt::format("{}: time {} requested ({}), and frames {} and {} both have "
                      "it; choose the frame by index instead",
                      path_.string(), t, keys, found, k));
    found = k;
  }
  if (found == count) {
    // The frames just before and after, to say what is there.
    double below = -std::numeric_limits<double>::infinity(), above = -below;
    for (double tk : frame_times) {
      if (tk < t) below = std::max(below, tk);
      if (tk > t) above = std::min(above, tk);
    }
    const std::string around =
        fmt::format("{}{}{}", std::isfinite(below) ? fmt::format("{}", below) : "",
                    std::isfinite(below) && std::isfinite(above) ? " and " : "",
                    std::isfinite(above) ? fmt::format("{}", above) : "");
    throw InputError(
        fmt::format("{}: no frame at time {} ({}); the nearest frames are at {} "
                    "({} frame(s) from {} to {}; a frame's time must equal it within "
                    "{:g} relative)",
                    path_.string(), t, keys, around, count, frame_times.front(), frame_times.back(),
                    kTimeTolerance));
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
