#pragma once
// Generic, self-describing output of analysis results: named columns and scalars, each with
// `units` and `definition` strings, grouped in tables; written as HDF5, CSV or JSON.
//
// HDF5 layout (write_hdf5): one group per table at the table's path (e.g. "psi/correlation";
// intermediate groups are created, a group may hold sub-tables). In it:
//   - one 1-D float64 dataset per column, attributes `units`, `definition` (UTF-8 strings)
//   - one scalar float64 dataset per scalar, same attributes
//   - the table's string attributes as group attributes, plus `definition` if set
// File attributes go on the root group, with `granmd_analysis_format` = "1".
// CSV (write_csv): '#' comment lines (table name, definition, attributes, scalars with units,
// one line per column "name [units]: definition"), then a header row of column names and one
// row per index; all columns must have the same length. Numbers use the shortest decimal form
// that reads back to the same double; NaN is written "nan".
// JSON (write_json): a Json value, pretty-printed; NaN and infinities become null.
// Every writer writes through io/atomic_file.hpp (a temporary in the same directory, renamed
// over the target), so a reader never sees a partial file. A table that cannot be laid out
// throws InputError naming it; a failed write (HDF5 through io/hdf5_handle, or the operating
// system) std::runtime_error / std::system_error naming the file and object.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace granmd::analysis {

struct Column {
  std::string name, units, definition;
  std::vector<double> values;
};

struct Scalar {
  std::string name, units, definition;
  double value = 0.0;
};

struct Table {
  std::string name;        // group path, components separated by '/'
  std::string definition;  // optional description
  std::vector<Column> columns;
  std::vector<Scalar> scalars;
  std::vector<std::pair<std::string, std::string>> attributes;

  Table() = default;
  explicit Table(std::string table_name, std::string table_definition = {})
      : name(std::move(table_name)), definition(std::move(table_definition)) {}
  Table& column(std::string n, std::string u, std::string d, std::vector<double> v);
  Table& column(std::string n, std::string u, std::string d, std::span<const std::size_t> v);
  Table& scalar(std::string n, std::string u, std::string d, double v);
  Table& attribute(std::string key, std::string value);
  const Column* find_column(std::string_view n) const;
  const Scalar* find_scalar(std::string_view n) const;
};

using Attributes = std::vector<std::pair<std::string, std::string>>;

// Throws InputError naming the table / column: empty or duplicate names, '/' in a column or
// scalar name, a table path that is empty or has empty components.
void write_hdf5(const std::filesystem::path& file, std::span<const Table> tables,
                const Attributes& file_attributes = {});
// A header row and the rows (numbers in shortest round-trip form, NaN as nan), and beside it
// <file>-metadata.json: {"table", "csv", "definition", "attributes", "scalars": [{name, value,
// units, definition}], "columns": [{name, units, definition}]} (docs/file-formats.md).
void write_csv(const std::filesystem::path& file, const Table& table);
std::filesystem::path csv_metadata_path(const std::filesystem::path& csv);  // "<csv>-metadata.json"

// JSON values are nlohmann::ordered_json (Debian's nlohmann-json3-dev): objects keep their keys
// in insertion order, so summary.json reads in the order it is written.
using Json = nlohmann::ordered_json;

// Pretty-printed (indent 2) through a temporary; NaN and infinities become null.
void write_json(const std::filesystem::path& file, const Json& value);

}  // namespace granmd::analysis
