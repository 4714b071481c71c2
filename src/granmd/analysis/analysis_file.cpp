#include "granmd/analysis/analysis_file.hpp"
#include "granmd/io/hdf5_handle.hpp"

#include "granmd/io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <hdf5.h>

#include "granmd/core/error.hpp"

namespace granmd::analysis {

// ---------------------------------------------------------------------------------- Table --

Table& Table::column(std::string n, std::string u, std::string d, std::vector<double> v) {
  columns.push_back({std::move(n), std::move(u), std::move(d), std::move(v)});
  return *this;
}

Table& Table::column(std::string n, std::string u, std::string d,
                     std::span<const std::size_t> v) {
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
      throw InputError(fmt::format("analysis table '{}': {} name '{}' contains '/'", t.name, what, n));
    if (!seen.insert(n).second)
      throw InputError(fmt::format("analysis table '{}': duplicate name '{}'", t.name, n));
  };
  for (const auto& c : t.columns) check(c.name, "column");
  for (const auto& s : t.scalars) check(s.name, "scalar");
}


// ----------------------------------------------------------------------------- HDF5 helpers --

using Handle = h5::Handle;  // io/hdf5_handle.hpp: one RAII wrapper for the whole program

void h5_check(bool ok, const std::filesystem::path& file, std::string_view what) {
  if (ok) return;
  const std::string hdf5 = h5::last_error();  // e.g. the file system's "No space left on device"
  throw std::runtime_error(fmt::format("write_hdf5 {}: HDF5 failed to {}{}", file.string(), what,
                                       hdf5.empty() ? std::string() : " (HDF5: " + hdf5 + ")"));
}

void write_string_attribute(hid_t obj, const std::string& key, const std::string& value,
                            const std::filesystem::path& file) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  h5_check(static_cast<bool>(type), file, "create a string type");
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj, key.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  h5_check(static_cast<bool>(attr), file, fmt::format("create attribute '{}'", key));
  const char* p = value.c_str();
  h5_check(H5Awrite(attr.get(), type.get(), &p) >= 0, file, fmt::format("write attribute '{}'", key));
}

void write_dataset(hid_t group, const std::string& name, const double* data, hsize_t n,
                   bool scalar, const std::string& units, const std::string& definition,
                   const std::filesystem::path& file) {
  Handle space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  h5_check(static_cast<bool>(space), file, fmt::format("create the dataspace of '{}'", name));
  Handle ds(H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                       H5P_DEFAULT),
            H5Dclose);
  h5_check(static_cast<bool>(ds), file, fmt::format("create dataset '{}'", name));
  if (scalar || n > 0)
    h5_check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0, file,
             fmt::format("write dataset '{}'", name));
  write_string_attribute(ds.get(), "units", units, file);
  write_string_attribute(ds.get(), "definition", definition, file);
}

// Opens the group at `path`, creating the missing components.
hid_t open_or_create_group(hid_t root, const std::string& path, const std::filesystem::path& file) {
  hid_t current = H5Gopen2(root, "/", H5P_DEFAULT);
  h5_check(current >= 0, file, "open the root group");
  std::size_t pos = 0;
  while (pos <= path.size()) {
    const std::size_t next = path.find('/', pos);
    const std::string part = path.substr(pos, next == std::string::npos ? std::string::npos : next - pos);
    hid_t child;
    if (H5Lexists(current, part.c_str(), H5P_DEFAULT) > 0)
      child = H5Gopen2(current, part.c_str(), H5P_DEFAULT);
    else
      child = H5Gcreate2(current, part.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(current);
    h5_check(child >= 0, file, fmt::format("open or create group '{}' of '{}' (is it a dataset?)", part, path));
    current = child;
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return current;
}

void write_table_h5(hid_t fid, const Table& t, const std::filesystem::path& file) {
  Handle group(open_or_create_group(fid, t.name, file), H5Gclose);
  for (const auto& c : t.columns) {
    if (H5Lexists(group.get(), c.name.c_str(), H5P_DEFAULT) > 0)
      throw InputError(fmt::format("write_hdf5 {}: '{}/{}' is written twice", file.string(),
                                   t.name, c.name));
    write_dataset(group.get(), c.name, c.values.data(), c.values.size(), false, c.units,
                  c.definition, file);
  }
  for (const auto& s : t.scalars) {
    if (H5Lexists(group.get(), s.name.c_str(), H5P_DEFAULT) > 0)
      throw InputError(fmt::format("write_hdf5 {}: '{}/{}' is written twice", file.string(),
                                   t.name, s.name));
    write_dataset(group.get(), s.name, &s.value, 1, true, s.units, s.definition, file);
  }
  if (!t.definition.empty()) write_string_attribute(group.get(), "definition", t.definition, file);
  for (const auto& [k, v] : t.attributes) write_string_attribute(group.get(), k, v, file);
}

}  // namespace

void write_hdf5(const std::filesystem::path& file, std::span<const Table> tables,
                const Attributes& file_attributes) {
  for (const auto& t : tables) validate_table(t);
  write_file_atomically(file, [&](const std::filesystem::path& tmp) {
    hid_t fid_raw;
    H5E_BEGIN_TRY { fid_raw = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT); }
    H5E_END_TRY;
    if (fid_raw < 0)
      throw std::runtime_error(fmt::format(
          "write_hdf5: cannot create {} (does the directory exist, is it writable?)",
          tmp.string()));
    Handle fid(fid_raw, H5Fclose);
    {
      Handle root(H5Gopen2(fid.get(), "/", H5P_DEFAULT), H5Gclose);
      write_string_attribute(root.get(), "granmd_analysis_format", "1", file);
      for (const auto& [k, v] : file_attributes) write_string_attribute(root.get(), k, v, file);
      for (const auto& t : tables) write_table_h5(fid.get(), t, file);
    }
    // Closing flushes: on a full disk this is where the write fails, and the file must then not
    // be committed over the old one.
    h5::close_file(fid);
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
  std::string s;
  auto one_line = [](std::string text) {
    for (char& ch : text)
      if (ch == '\n' || ch == '\r') ch = ' ';
    return text;
  };
  s += fmt::format("# granmd analysis table: {}\n", one_line(t.name));
  if (!t.definition.empty()) s += fmt::format("# definition: {}\n", one_line(t.definition));
  for (const auto& [k, v] : t.attributes) s += fmt::format("# {}: {}\n", one_line(k), one_line(v));
  for (const auto& sc : t.scalars)
    s += fmt::format("# scalar {} = {} [{}]: {}\n", sc.name, number_text(sc.value),
                     one_line(sc.units), one_line(sc.definition));
  for (const auto& c : t.columns)
    s += fmt::format("# column {} [{}]: {}\n", c.name, one_line(c.units), one_line(c.definition));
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
  write_text_atomically(file, s);
}

void write_json(const std::filesystem::path& file, const Json& value) {
  write_text_atomically(file, value.dump(2) + "\n");
}

}  // namespace granmd::analysis
