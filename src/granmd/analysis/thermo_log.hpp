#pragma once
// Reading a run's thermo log (thermo.csv, written by the run driver through io/csv_writer.hpp):
// a header line of column names, then one line of comma-separated numbers per row ("nan", "inf"
// accepted). Lines starting with '#' and blank lines are skipped.
// Errors (InputError naming the file, and the line where there is one): a missing or empty file,
// a row whose number of cells differs from the header (a truncated last line says so), a cell
// that is not a number, a duplicate column name.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace granmd::analysis {

struct ThermoLog {
  std::filesystem::path file;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[c][row]

  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
  bool has(std::string_view name) const;
  // The column, or InputError "<file>: no column '<name>' (columns: ...)".
  const std::vector<double>& column(std::string_view name) const;
};

ThermoLog read_thermo_csv(const std::filesystem::path& file);

}  // namespace granmd::analysis
