#include "granmd/analysis/analysis_file.hpp"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "granmd/core/error.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/hdf5_handle.hpp"

namespace granmd::analysis {

// ---------------------------------------------------------------------------------- Table --

Table& Table::column(std::string n, std::string u, std::string d, std::vector<double> v) {
  columns.push_back({std::move(n), std::move(u), std::move(d), std::move(v)});
  return *this;
}

Table& Table::column(std::string n, std::string u, std::string d, std::span<const std::size_t> v) {
  std::vector<double> values(v.begin(), v.end());
  return column(std::move(n), std::move(u), std::move(d), std::move(values));
}

Table& Table::scalar(std::string n, std::string u, std::string d, double v) {
  scalars.push_back({std::move(n), std::move(u), std::move(d), v});
  return *this;
}

Table& Table::attribute(std::string key, std::string value) {
  attributes.emplace_back(std::move(key), std::move(value));
  return *this;
}

const Column* Table::find_column(std::string_view n) const {
  for (const auto& c : columns)
    if (c.name == n) return &c;
  return nullptr;
}

const Scalar* Table::find_scalar(std::string_view n) const {
  for (const auto& s : scalars)
    if (s.name == n) return &s;
  return nullptr;
}

namespace {

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

void validate_table(const Table& t) {
  if (t.name.empty()) throw InputError("analysis table: name is empty; expected a group path");
  if (t.name.front() == '/' || t.name.back() == '/' || t.name.find("//") != std::string::npos)
    throw InputError(fmt::format(
        "analysis table '{}': name has an empty path component; expected e.g. \"psi/correlation\"",
        t.name));
  std::set<std::string> seen;
  auto check = [&](const std::string& n, std::string_view what) {
    if (n.empty())
      throw InputError(fmt::format("analysis table '{}': a {} has an empty name", t.name, what));
    if (n.find('/') != std::string::npos)
      throw InputError(
          fmt::format("analysis table '{}': {} name '{}' contains '/'", t.name, what, n));
    if (!seen.insert(n).second)
      throw InputError(fmt::format("analysis table '{}': duplicate name '{}'", t.name, n));
  };
  for (const auto& c : t.columns) check(c.name, "column");
  for (const auto& s : t.scalars) check(s.name, "scalar");
}

// ------------------------------------------------------------------------------------ HDF5 --

// Every name one write_hdf5 call puts in its file, so that a name written twice (or a group that
// is a dataset of another table) is refused as bad input naming the table before any table is
// written, instead of surfacing as an HDF5 failure halfway through.
void check_layout(const std::filesystem::path& file, std::span<const Table> tables,
                  const Attributes& file_attributes) {
  std::set<std::string> groups, datasets, root_attributes{"granmd_analysis_format"};
  std::set<std::pair<std::string, std::string>> attributes;  // (table, key)
  for (const auto& [key, value] : file_attributes) {
    if (key.empty())
      throw InputError(
          fmt::format("write_hdf5 {}: a file attribute has an empty name", file.string()));
    if (!root_attributes.insert(key).second)
      throw InputError(
          fmt::format("write_hdf5 {}: file attribute '{}' is written twice", file.string(), key));
  }
  for (const Table& t : tables) {
    for (std::size_t end = 0;;) {  // every group on the table's path, the table's own last
      end = t.name.find('/', end + 1);
      const std::string group = t.name.substr(0, end);
      if (datasets.count(group))
        throw InputError(fmt::format(
            "write_hdf5 {}: table '{}' needs the group '{}', but that is a column or scalar of "
            "another table",
            file.string(), t.name, group));
      groups.insert(group);
      if (end == std::string::npos) break;
    }
    auto claim = [&](const std::string& name) {
      const std::string path = t.name + "/" + name;
      if (groups.count(path) || !datasets.insert(path).second)
        throw InputError(fmt::format("write_hdf5 {}: '{}' is written twice", file.string(), path));
    };
    for (const auto& c : t.columns) claim(c.name);
    for (const auto& s : t.scalars) claim(s.name);
    auto claim_attribute = [&](const std::string& key) {
      if (key.empty())
        throw InputError(
            fmt::format("write_hdf5 {}: table '{}' has an attribute with an empty "
                        "name",
                        file.string(), t.name));
      if (!attributes.emplace(t.name, key).second)
        throw InputError(fmt::format("write_hdf5 {}: attribute '{}' of table '{}' is written twice",
                                     file.string(), key, t.name));
    };
    if (!t.definition.empty()) claim_attribute("definition");
    for (const auto& [key, value] : t.attributes) claim_attribute(key);
  }
}

void write_table_h5(hid_t file, const Table& t) {
  h5::Handle group = h5::open_or_create_group(file, t.name);
  const hid_t g = group.get();
  for (const auto& c : t.columns) {
    h5::write_dataset<double>(g, c.name, c.values);
    h5::write_string_attribute(g, c.name, "units", c.units);
    h5::write_string_attribute(g, c.name, "definition", c.definition);
  }
  for (const auto& s : t.scalars) {
    h5::write_scalar<double>(g, s.name, s.value);
    h5::write_string_attribute(g, s.name, "units", s.units);
    h5::write_string_attribute(g, s.name, "definition", s.definition);
  }
  if (!t.definition.empty()) h5::write_string_attribute(g, ".", "definition", t.definition);
  for (const auto& [k, v] : t.attributes) h5::write_string_attribute(g, ".", k, v);
  h5::close_object(group);
}

}  // namespace

void write_hdf5(const std::filesystem::path& file, std::span<const Table> tables,
                const Attributes& file_attributes) {
  for (const auto& t : tables) validate_table(t);
  write_file_atomically(file, [&](const std::filesystem::path& tmp) {
    h5::Handle f = h5::create_file(tmp);
    // Checked once the file exists, so that a directory that cannot be written is reported as
    // such (an I/O failure) whatever the tables hold.
    check_layout(file, tables, file_attributes);
    h5::write_string_attribute(f.get(), ".", "granmd_analysis_format", "1");
    for (const auto& [k, v] : file_attributes) h5::write_string_attribute(f.get(), ".", k, v);
    for (const auto& t : tables) write_table_h5(f.get(), t);
    // Closing flushes: on a full disk this is where the write fails, and the file must then not
    // be committed over the old one.
    h5::close_file(f);
  });
}

void write_csv(const std::filesystem::path& file, const Table& t) {
  validate_table(t);
  for (const auto& c : t.columns)
    if (c.values.size() != t.columns.front().values.size())
      throw InputError(fmt::format(
          "write_csv {}: column '{}' of table '{}' has {} rows but '{}' has {}; expected equal "
          "lengths",
          file.string(), c.name, t.name, c.values.size(), t.columns.front().name,
          t.columns.front().values.size()));
  // The CSV is a header row and the rows, nothing else, so numpy.genfromtxt(names=True),
  // pandas.read_csv and spreadsheets read it with their plain calls; what describes it (table,
  // definition, units, scalars) goes beside it, to <file>-metadata.json (the sidecar name W3C's
  // CSV-on-the-Web uses), written in the same commit group so the two never disagree.
  std::string s;
  for (std::size_t j = 0; j < t.columns.size(); ++j) {
    if (j) s += ',';
    s += t.columns[j].name;
  }
  s += "\n";
  const std::size_t rows = t.columns.empty() ? 0 : t.columns.front().values.size();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < t.columns.size(); ++j) {
      if (j) s += ',';
      s += number_text(t.columns[j].values[i]);
    }
    s += "\n";
  }
  Json meta = Json::object();
  meta["table"] = t.name;
  meta["csv"] = file.filename().string();
  meta["definition"] = t.definition;
  meta["attributes"] = Json::object();
  for (const auto& [k, v] : t.attributes) meta["attributes"][k] = v;
  meta["scalars"] = Json::array();
  for (const auto& sc : t.scalars)
    meta["scalars"].push_back({{"name", sc.name},
                               {"value", sc.value},
                               {"units", sc.units},
                               {"definition", sc.definition}});
  meta["columns"] = Json::array();
  for (const auto& c : t.columns)
    meta["columns"].push_back({{"name", c.name}, {"units", c.units}, {"definition", c.definition}});
  CommitGroup pair;  // nests into the caller's group, if any
  write_text_atomically(file, s);
  write_json(csv_metadata_path(file), meta);
  pair.commit();
}

std::filesystem::path csv_metadata_path(const std::filesystem::path& csv) {
  std::filesystem::path p = csv;
  p += "-metadata.json";
  return p;
}

void write_json(const std::filesystem::path& file, const Json& value) {
  // Bytes that are not UTF-8 (a directory name, an author given in another encoding) are
  // written as U+FFFD rather than failing after the run's other files exist.
  write_text_atomically(file, value.dump(2, ' ', false, Json::error_handler_t::replace) + "\n");
}

}  // namespace granmd::analysis
