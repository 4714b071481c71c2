#pragma once
// Any file granmd reads frames from, whoever wrote it: an H5MD file (granmd's trajectory.h5,
// LAMMPS's dump h5md, h5py), a GSD file (HOOMD-blue, granmd's trajectory.gsd), a LAMMPS data file
// (one state) or a LAMMPS text dump. The format is told from the content unless given; a frame is
// picked by index or by time. Used for the initial state (initial.file, initial.format,
// initial.frame, initial.time) and by `granmd analyze FILE`. The readers and the detectors are
// the registry's (trajectory_formats.hpp); a frame is a 2D or a 3D state by the rule of
// foreign_frame.hpp; what each accepts is in docs/file-formats.md, "Files from other programs".
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "granmd/config/config.hpp"
#include "granmd/core/particle_state.hpp"
#include "granmd/io/trajectory_format.hpp"

namespace granmd {

// "auto" or the name of a format granmd reads (the values of initial.format); other ->
// InputError naming `key`.
TrajectoryFormat parse_trajectory_format(std::string_view name, std::string_view key);
std::string_view format_name(TrajectoryFormat format);

// The format of a file from its first bytes, by the registry's detectors in its order: the HDF5
// signature -> h5md; GSD's magic -> gsd (HOOMD-blue's files, granmd's trajectory.gsd); a first
// line starting with "ITEM:" -> lammps-dump; any other text -> lammps-data (whose reader then
// names the line that is not a data file's). A compressed file, a binary file of no known format,
// a format granmd writes but does not read (extended XYZ), a missing file or a directory ->
// InputError naming it and saying what to give instead.
TrajectoryFormat detect_trajectory_format(const std::filesystem::path& path);

// Which frame: by index (-1 the last, negative from the end as in Python), or the frame whose
// time equals `time` within kTimeTolerance * max(1, |time|).
struct FrameSelection {
  std::int64_t index = -1;
  std::optional<double> time;
};
inline constexpr double kTimeTolerance = 1e-9;

class TrajectorySource {
 public:
  // Opens the file (for a dump: reads its frame index). Problems -> InputError naming the file.
  explicit TrajectorySource(std::filesystem::path path,
                            TrajectoryFormat format = TrajectoryFormat::automatic);

  const std::filesystem::path& path() const { return path_; }
  TrajectoryFormat format() const { return format_; }
  std::size_t frames() const { return reader_->frames(); }
  // Whether the file records the frames' times (a data file: its one state is at t = 0; a dump
  // without ITEM: TIME does not, and its frames' times are then their steps).
  bool has_times() const { return reader_->has_times(); }
  // The frames' times (steps where the file records no times).
  const std::vector<double>& times() const { return reader_->times(); }

  // The frame k (0-based) as a state in id order, forces zero.
  ParticleState frame(std::size_t k) const;
  // The index the selection picks; InputError naming the file (and `keys`, the configuration
  // keys or options that made the selection) when there is no such frame.
  std::size_t select(const FrameSelection& selection, std::string_view keys) const;

 private:
  std::filesystem::path path_;
  TrajectoryFormat format_;
  std::shared_ptr<const TrajectoryReader> reader_;  // the format's, with the file's index
};

// The initial state that initial.file, initial.format, initial.frame and initial.time name.
ParticleState read_initial_file(const InitialConfig& initial);

}  // namespace granmd
