#pragma once
// What one trajectory format is, for the registry (trajectory_formats.hpp): its facts as
// compile-time data (name, extension, what it can write, whether granmd reads it) and the
// interface of its reader. A format is a struct in its own header, e.g. GsdFormat in
// gsd_trajectory.hpp:
//
//   struct GsdFormat {
//     static constexpr TrajectoryFormatFacts facts{...};
//     // any of these, as the format can:
//     static std::unique_ptr<TrajectoryWriter> writer();       // frames -> a growing file
//     static void write_state(const std::filesystem::path&, const ParticleState&,
//                             const TrajectoryMetadata&, std::string_view source);
//                                                              // one state -> a whole file
//     static std::unique_ptr<TrajectoryReader> reader(const std::filesystem::path&);
//     static bool detect(const FileHead&);                     // tells the format from the bytes
//   };
//
// The facts are plain data so that config/validate.cpp can list the names without linking io.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "granmd/core/particle_state.hpp"

namespace granmd {

// The formats granmd reads (initial.format, `granmd analyze FILE`, the fuzz targets). Writers of
// other formats need no value here: they are found by name.
enum class TrajectoryFormat { automatic, h5md, gsd, lammps_data, lammps_dump };

// What a format's writer can hold.
struct FormatCapabilities {
  bool two_d = false;           // a 2D state (a square box)
  bool three_d = false;         // a 3D state (a cube)
  bool velocities = false;      // the velocities
  bool images = false;          // the periodic image counts (unwrapped positions)
  bool many_frames = false;     // a trajectory (false: one state per file)
  bool negative_steps = false;  // frames of the elastic stage (t < 0)
};

struct TrajectoryFormatFacts {
  std::string_view name = {};       // output.formats, --format, initial.format
  std::string_view extension = {};  // of `granmd export`'s default output; Python's writer by path
  std::string_view other_extension =
      {};  // also taken as this format by Python's writer ("" if none)
  std::string_view run_file =
      {};                       // in a run directory (output.formats), "" if a run never writes it
  std::string_view title = {};  // "GSD", in messages
  std::string_view used_by = {};   // the programs that open it, in messages
  FormatCapabilities writes = {};  // all false: granmd does not write it
  // For formats granmd reads: its value (TrajectoryFormat::automatic: not read).
  TrajectoryFormat reads = TrajectoryFormat::automatic;
  // Detection's last resort: text that no format's detect() claims is read as this format.
  bool reads_any_text = false;
};

// The start of a file, for the formats' detect(): its first 8 bytes and its first non-blank line
// and the line after it.
struct FileHead {
  std::string_view bytes;
  std::string_view first_line, second_line;
};

// The frames of one file, indexed when it is opened (problems -> InputError naming the file).
class TrajectoryReader {
 public:
  virtual ~TrajectoryReader() = default;
  virtual std::size_t frames() const = 0;
  // The frames' times; steps where the file records none (has_times() false).
  virtual const std::vector<double>& times() const = 0;
  virtual bool has_times() const = 0;
  // Frame k (0-based, k < frames()) as a state in id order, forces zero.
  virtual ParticleState frame(std::size_t k) const = 0;
};

// A reader whose index is its frames' times, which most formats need and nothing more.
class IndexedTrajectoryReader : public TrajectoryReader {
 public:
  std::size_t frames() const override { return times_.size(); }
  const std::vector<double>& times() const override { return times_; }
  bool has_times() const override { return has_times_; }

 protected:
  IndexedTrajectoryReader(std::filesystem::path path, std::vector<double> times, bool has_times)
      : path_(std::move(path)), times_(std::move(times)), has_times_(has_times) {}
  std::filesystem::path path_;
  std::vector<double> times_;
  bool has_times_;
};

}  // namespace granmd
