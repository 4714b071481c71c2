#pragma once
// The registry of the trajectory formats: one line per format (kTrajectoryFormatList), each a
// struct in its own file pair (trajectory_format.hpp says what it holds). Walked by
// output.formats' and initial.format's validation (config/validate.cpp: the facts only, which
// are compile-time data, so config needs no link to io), the run's trajectory files
// (run/run_driver_trajectories.cpp), `granmd export` (trajectory_export.cpp), the readers and
// format detection (trajectory_source.cpp), Python's TrajectoryWriter and the messages that list
// the known formats. The order is that of detection and of every list shown to the user.
#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "granmd/io/gsd_trajectory.hpp"
#include "granmd/io/h5md.hpp"
#include "granmd/io/lammps_data.hpp"
#include "granmd/io/lammps_dump.hpp"
#include "granmd/io/trajectory_format.hpp"
#include "granmd/io/trajectory_writer.hpp"
#include "granmd/io/xyz_trajectory.hpp"

namespace granmd {

template <class... Format>
struct FormatList {};

// The registry.
using TrajectoryFormatList =
    FormatList<H5mdFormat, GsdFormat, XyzFormat, LammpsDataFormat, LammpsDumpFormat>;

template <class... Format>
constexpr std::array<TrajectoryFormatFacts, sizeof...(Format)> facts_of(FormatList<Format...>) {
  return {Format::facts...};
}
inline constexpr auto kTrajectoryFormatFacts = facts_of(TrajectoryFormatList{});

// The kinds of format the lists below select.
// A run writes it beside its trajectory.h5 (output.formats).
constexpr bool run_writes(const TrajectoryFormatFacts& f) { return !f.run_file.empty(); }
// granmd reads it (initial.format, granmd analyze FILE).
constexpr bool granmd_reads(const TrajectoryFormatFacts& f) {
  return f.reads != TrajectoryFormat::automatic;
}
// `granmd export` writes it.
constexpr bool export_writes(const TrajectoryFormatFacts& f) { return f.writes.two_d; }

// A format's behaviours, where it has them (nullptr where not).
struct TrajectoryFormatEntry {
  TrajectoryFormatFacts facts;
  std::unique_ptr<TrajectoryWriter> (*writer)() = nullptr;
  void (*write_state)(const std::filesystem::path& path, const ParticleState& state,
                      const TrajectoryMetadata& metadata, std::string_view source) = nullptr;
  std::unique_ptr<TrajectoryReader> (*reader)(const std::filesystem::path& path) = nullptr;
  bool (*detect)(const FileHead& head) = nullptr;
};

std::span<const TrajectoryFormatEntry> trajectory_formats();
// By name ("gsd"); nullptr if there is none.
const TrajectoryFormatEntry* find_trajectory_format(std::string_view name);
// The format that reads `format` (not TrajectoryFormat::automatic).
const TrajectoryFormatEntry& reader_format(TrajectoryFormat format);

// A field of the formats `select` picks, for messages: `quote` around each, ", " between and
// `last` before the last. Inline, as the facts: config/ uses it.
inline std::string format_list(bool (*select)(const TrajectoryFormatFacts&),
                               std::string_view TrajectoryFormatFacts::*field,
                               std::string_view quote, std::string_view last) {
  std::string out;
  std::size_t shown = 0, count = 0;
  for (const TrajectoryFormatFacts& f : kTrajectoryFormatFacts) count += select(f) ? 1 : 0;
  for (const TrajectoryFormatFacts& f : kTrajectoryFormatFacts) {
    if (!select(f)) continue;
    if (shown > 0) out += shown + 1 == count ? last : std::string_view(", ");
    ++shown;
    out.append(quote).append(f.*field).append(quote);
  }
  return out;
}
// Their names: "h5md, gsd or xyz", "\"h5md\", \"gsd\", \"xyz\"".
inline std::string format_names(bool (*select)(const TrajectoryFormatFacts&),
                                std::string_view quote = "", std::string_view last = " or ") {
  return format_list(select, &TrajectoryFormatFacts::name, quote, last);
}
// Their titles: "H5MD, GSD, LAMMPS data and LAMMPS dump".
inline std::string format_titles(bool (*select)(const TrajectoryFormatFacts&),
                                 std::string_view last = " and ") {
  return format_list(select, &TrajectoryFormatFacts::title, "", last);
}

}  // namespace granmd
