#include "granmd/analysis/analysis_reader.hpp"

#include <fmt/format.h>

#include "granmd/core/error.hpp"
#include "granmd/io/hdf5_handle.hpp"

namespace granmd::analysis {

const Table* AnalysisFileContent::find(std::string_view name) const {
  for (const auto& t : tables)
    if (t.name == name) return &t;
  return nullptr;
}

const std::string* AnalysisFileContent::attribute(std::string_view key) const {
  for (const auto& [k, v] : attributes)
    if (k == key) return &v;
  return nullptr;
}

const Table& AnalysisFileContent::table(std::string_view name) const {
  const Table* t = find(name);
  if (!t) throw InputError(fmt::format("{}: missing table '{}'", file.string(), name));
  return *t;
}

const std::vector<double>& AnalysisFileContent::column(std::string_view t,
                                                       std::string_view name) const {
  const Column* c = table(t).find_column(name);
  if (!c) throw InputError(fmt::format("{}: missing column '{}/{}'", file.string(), t, name));
  return c->values;
}

double AnalysisFileContent::scalar(std::string_view t, std::string_view name) const {
  const Scalar* s = table(t).find_scalar(name);
  if (!s) throw InputError(fmt::format("{}: missing scalar '{}/{}'", file.string(), t, name));
  return s->value;
}

AnalysisFileContent read_hdf5(const std::filesystem::path& file, bool descriptions) {
  AnalysisFileContent out;
  out.file = file;
  h5::Reader reader(file);
  // walk() gives a group's datasets right after the group and before any other group, so the
  // table being filled is always the last one started.
  Table table;
  bool in_table = false;  // false at the root, whose attributes are the file's
  auto finish_table = [&] {
    if (in_table && (!table.columns.empty() || !table.scalars.empty() ||
                     !table.attributes.empty() || !table.definition.empty()))
      out.tables.push_back(std::move(table));
  };
  reader.walk(
      [&](const h5::Group& group) {
        finish_table();
        table = Table(group.path);
        in_table = !group.path.empty();
        for (auto& [key, value] : reader.string_attributes(group)) {
          if (!in_table)
            out.attributes.emplace_back(std::move(key), std::move(value));
          else if (key == "definition")
            table.definition = std::move(value);
          else
            table.attributes.emplace_back(std::move(key), std::move(value));
        }
      },
      [&](const h5::Group&, const h5::Dataset& ds) {
        if (!ds.floating())
          reader.fail(
              fmt::format("dataset '{}' is not floating point; an analysis file holds "
                          "float64 columns and scalars",
                          ds.path));
        if (ds.rank() > 1)
          reader.fail(
              fmt::format("dataset '{}' has rank {}; an analysis file holds scalars and "
                          "1-D columns",
                          ds.path, ds.rank()));
        std::vector<double> values = reader.read<double>(ds);
        std::string units, definition;
        if (descriptions)
          for (auto& [key, value] : reader.string_attributes(ds)) {
            if (key == "units")
              units = std::move(value);
            else if (key == "definition")
              definition = std::move(value);
          }
        std::string name = ds.path.substr(ds.path.rfind('/') + 1);  // npos + 1 = 0 at the root
        if (ds.rank() == 0)
          table.scalars.push_back(
              {std::move(name), std::move(units), std::move(definition), values.front()});
        else
          table.columns.push_back(
              {std::move(name), std::move(units), std::move(definition), std::move(values)});
      });
  finish_table();
  reader.close();
  return out;
}

}  // namespace granmd::analysis
