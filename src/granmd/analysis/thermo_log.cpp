#include "granmd/analysis/thermo_log.hpp"

#include <charconv>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "granmd/core/error.hpp"

namespace granmd::analysis {

namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

}  // namespace

bool ThermoLog::has(std::string_view name) const {
  for (const auto& n : names)
    if (n == name) return true;
  return false;
}

const std::vector<double>& ThermoLog::column(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return columns[i];
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError(fmt::format("{}: no column '{}' (columns: {})", file.string(), name, list));
}

ThermoLog read_thermo_csv(const std::filesystem::path& file) {
  ThermoLog log;
  log.file = file;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the thermo log", file.string()));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::size_t pos = 0, line_no = 0;
  bool header = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    const bool last_unterminated = end == std::string::npos;
    if (last_unterminated) end = text.size();
    const std::string_view line = trim(std::string_view(text).substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    const auto cells = split(line);
    if (!header) {
      for (auto c : cells) {
        const std::string name(trim(c));
        if (name.empty())
          throw InputError(
              fmt::format("{}:{}: empty column name in the header", file.string(), line_no));
        if (log.has(name))
          throw InputError(
              fmt::format("{}:{}: duplicate column '{}'", file.string(), line_no, name));
        log.names.push_back(name);
      }
      log.columns.resize(log.names.size());
      header = true;
      continue;
    }
    if (cells.size() != log.names.size())
      throw InputError(fmt::format(
          "{}:{}: {} cells but the header has {} columns{}", file.string(), line_no, cells.size(),
          log.names.size(),
          last_unterminated ? " (the last line is incomplete: a truncated file?)" : ""));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string_view cell = trim(cells[c]);
      double v = 0.0;
      const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (ec != std::errc() || ptr != cell.data() + cell.size() || cell.empty())
        throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", file.string(),
                                     line_no, log.names[c], cell));
      log.columns[c].push_back(v);
    }
  }
  if (!header) throw InputError(fmt::format("{}: empty file, no header line", file.string()));
  return log;
}

}  // namespace granmd::analysis
