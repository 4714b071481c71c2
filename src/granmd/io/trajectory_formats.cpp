#include "granmd/io/trajectory_formats.hpp"

#include <stdexcept>
#include <vector>

namespace granmd {
namespace {

// A format's row: the behaviours its struct declares, nullptr for the others.
template <class Format>
TrajectoryFormatEntry entry_of() {
  TrajectoryFormatEntry e{.facts = Format::facts};
  if constexpr (requires { &Format::writer; }) e.writer = &Format::writer;
  if constexpr (requires { &Format::write_state; }) e.write_state = &Format::write_state;
  if constexpr (requires { &Format::reader; }) e.reader = &Format::reader;
  if constexpr (requires { &Format::detect; }) e.detect = &Format::detect;
  return e;
}

template <class... Format>
std::vector<TrajectoryFormatEntry> entries_of(FormatList<Format...>) {
  // A format that says it writes must have a writer; one that says it reads, a reader.
  static_assert(((Format::facts.writes.two_d ==
                  (
                      requires { &Format::writer; } || requires { &Format::write_state; })) &&
                 ...));
  static_assert(((granmd_reads(Format::facts) == requires { &Format::reader; }) && ...));
  return {entry_of<Format>()...};
}

}  // namespace

std::span<const TrajectoryFormatEntry> trajectory_formats() {
  static const std::vector<TrajectoryFormatEntry> entries = entries_of(TrajectoryFormatList{});
  return entries;
}

const TrajectoryFormatEntry* find_trajectory_format(std::string_view name) {
  for (const TrajectoryFormatEntry& e : trajectory_formats())
    if (e.facts.name == name) return &e;
  return nullptr;
}

const TrajectoryFormatEntry& reader_format(TrajectoryFormat format) {
  for (const TrajectoryFormatEntry& e : trajectory_formats())
    if (format != TrajectoryFormat::automatic && e.facts.reads == format) return e;
  throw std::logic_error("reader_format: no format reads this TrajectoryFormat");
}

}  // namespace granmd
