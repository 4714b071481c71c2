#pragma once
// Reading back what write_hdf5 (analysis_file.hpp) writes: the per-frame files
// analysis/frame_<step>.h5 and the reduced analysis.h5.
//
// Every group that holds a dataset or an attribute becomes a Table whose name is the group path
// without the leading '/' ("psi/correlation"); its 1-D float64 datasets are columns, its scalar
// datasets scalars, each with the `units` and `definition` attributes it carries; the group's
// `definition` attribute is the table's definition, its other string attributes the table's
// attributes. Tables come in HDF5 name order (depth first), columns and scalars in name order:
// look them up by name (find / find_column / find_scalar), do not rely on the order.
// Anything that cannot be read (missing file, not HDF5, truncated, a dataset that is not float64
// 0-D or 1-D) throws InputError naming the file and the object.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "granmd/analysis/analysis_file.hpp"

namespace granmd::analysis {

struct AnalysisFileContent {
  std::filesystem::path file;
  Attributes attributes;  // string attributes of the root group (granmd_analysis_format, ...)
  std::vector<Table> tables;

  const Table* find(std::string_view name) const;
  const std::string* attribute(std::string_view key) const;
  // The table, or InputError "<file>: missing table '<name>'".
  const Table& table(std::string_view name) const;
  // A column / scalar of a table, or InputError naming the file, the table and the name.
  const std::vector<double>& column(std::string_view table, std::string_view name) const;
  double scalar(std::string_view table, std::string_view name) const;
};

// descriptions = false skips the `units` and `definition` attributes of the datasets (left
// empty), about twice as fast for the many small frame files.
AnalysisFileContent read_hdf5(const std::filesystem::path& file, bool descriptions = true);

}  // namespace granmd::analysis
