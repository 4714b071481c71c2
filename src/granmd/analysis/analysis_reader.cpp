#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/io/hdf5_handle.hpp"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>
#include <hdf5.h>

#include "granmd/core/error.hpp"

namespace granmd::analysis {

namespace {

namespace fs = std::filesystem;

using Id = h5::Handle;  // io/hdf5_handle.hpp: one RAII wrapper for the whole program

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw InputError(fmt::format("{}: {}", file.string(), what));
}

// A string attribute (variable- or fixed-length); nullopt-like empty flag for other types.
bool read_string_attribute(hid_t attr, std::string& out) {
  Id type(H5Aget_type(attr), H5Tclose);
  if (!static_cast<bool>(type) || H5Tget_class(type.get()) != H5T_STRING) return false;
  Id space(H5Aget_space(attr), H5Sclose);
  if (!static_cast<bool>(space) || H5Sget_simple_extent_npoints(space.get()) != 1) return false;
  if (H5Tis_variable_str(type.get()) > 0) {
    Id mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    char* p = nullptr;
    if (H5Aread(attr, mem.get(), &p) < 0) return false;
    out = p ? p : "";
    if (p) H5free_memory(p);
    return true;
  }
  const std::size_t n = H5Tget_size(type.get());
  std::string buf(n, '\0');
  Id mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.get(), n);
  if (H5Aread(attr, mem.get(), buf.data()) < 0) return false;
  buf.resize(std::strlen(buf.c_str()));
  out = buf;
  return true;
}

struct AttrVisit {
  std::vector<std::pair<std::string, std::string>>* out;
};

herr_t attr_callback(hid_t obj, const char* name, const H5A_info_t*, void* data) {
  auto* v = static_cast<AttrVisit*>(data);
  Id attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!static_cast<bool>(attr)) return -1;
  std::string value;
  if (read_string_attribute(attr.get(), value)) v->out->emplace_back(name, std::move(value));
  return 0;
}

Attributes string_attributes(hid_t obj, const fs::path& file, const std::string& where) {
  Attributes out;
  AttrVisit visit{&out};
  hsize_t idx = 0;
  if (H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, attr_callback, &visit) < 0)
    fail(file, fmt::format("cannot read the attributes of '{}' (truncated or corrupt file?)", where));
  return out;
}

struct Walk {
  const fs::path* file;
  std::vector<Table>* tables;
  std::string path;  // of the group being iterated, without leading '/'
  Table* table;      // the table of that group
  std::vector<std::string> subgroups;
  std::string error;
  bool descriptions = true;
  bool error_is_message = false;  // error is a whole message (already names the file)
};

herr_t link_visit(hid_t group, const char* name, Walk* w) {
  Id obj(H5Oopen(group, name, H5P_DEFAULT), H5Oclose);
  const std::string full = w->path.empty() ? name : w->path + "/" + name;
  if (!static_cast<bool>(obj)) {
    w->error = fmt::format("cannot open '{}' (truncated or corrupt file?)", full);
    return -1;
  }
  const H5I_type_t kind = H5Iget_type(obj.get());
  if (kind == H5I_GROUP) {
    w->subgroups.emplace_back(name);
    return 0;
  }
  if (kind != H5I_DATASET) return 0;  // named datatypes: ignored
  Id type(H5Dget_type(obj.get()), H5Tclose);
  Id space(H5Dget_space(obj.get()), H5Sclose);
  if (!static_cast<bool>(type) || !static_cast<bool>(space)) {
    w->error = fmt::format("cannot read dataset '{}'", full);
    return -1;
  }
  if (H5Tget_class(type.get()) != H5T_FLOAT) {
    w->error = fmt::format("dataset '{}' is not floating point; an analysis file holds float64 "
                           "columns and scalars", full);
    return -1;
  }
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0 || rank > 1) {
    w->error = fmt::format("dataset '{}' has rank {}; an analysis file holds scalars and 1-D "
                           "columns", full, rank);
    return -1;
  }
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<double> values(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  if (!values.empty() &&
      H5Dread(obj.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    w->error = fmt::format("cannot read dataset '{}' (truncated or corrupt file?)", full);
    return -1;
  }
  std::string units, definition;
  if (w->descriptions)
    for (const auto& [k, v] : string_attributes(obj.get(), *w->file, full)) {
      if (k == "units") units = v;
      else if (k == "definition") definition = v;
    }
  if (rank == 0)
    w->table->scalars.push_back({name, std::move(units), std::move(definition),
                                 values.empty() ? 0.0 : values[0]});
  else
    w->table->columns.push_back({name, std::move(units), std::move(definition), std::move(values)});
  return 0;
}

// C callback: no exception may cross the HDF5 frames.
herr_t link_callback(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto* w = static_cast<Walk*>(data);
  try {
    return link_visit(group, name, w);
  } catch (const std::exception& e) {
    w->error = e.what();
    w->error_is_message = true;
    return -1;
  }
}

void walk_group(hid_t group, const std::string& path, const fs::path& file,
                std::vector<Table>& tables, bool root, Attributes* root_attributes,
                bool descriptions) {
  Table table(path);
  Attributes attrs = string_attributes(group, file, path.empty() ? "/" : path);
  if (root) {
    *root_attributes = std::move(attrs);
  } else {
    for (auto& [k, v] : attrs) {
      if (k == "definition") table.definition = v;
      else table.attributes.emplace_back(k, v);
    }
  }
  Walk w{&file, &tables, path, &table, {}, {}, descriptions};
  hsize_t idx = 0;
  if (H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &idx, link_callback, &w) < 0) {
    if (w.error_is_message) throw InputError(w.error);
    fail(file, w.error.empty()
                   ? fmt::format("cannot list group '{}' (truncated or corrupt file?)",
                                 path.empty() ? "/" : path)
                   : w.error);
  }
  if (!root && (!table.columns.empty() || !table.scalars.empty() || !table.attributes.empty() ||
                !table.definition.empty()))
    tables.push_back(std::move(table));
  for (const auto& sub : w.subgroups) {
    Id g(H5Gopen2(group, sub.c_str(), H5P_DEFAULT), H5Gclose);
    const std::string sub_path = path.empty() ? sub : path + "/" + sub;
    if (!static_cast<bool>(g)) fail(file, fmt::format("cannot open group '{}'", sub_path));
    walk_group(g.get(), sub_path, file, tables, false, nullptr, descriptions);
  }
}

}  // namespace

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

AnalysisFileContent read_hdf5(const fs::path& file, bool descriptions) {
  AnalysisFileContent out;
  out.file = file;
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(file, "file not found");
  if (!fs::is_regular_file(file, ec)) fail(file, "not a regular file");
  herr_t (*old_func)(hid_t, void*) = nullptr;
  void* old_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  struct Restore {
    herr_t (*f)(hid_t, void*);
    void* d;
    ~Restore() { H5Eset_auto2(H5E_DEFAULT, f, d); }
  } restore{old_func, old_data};
  if (H5Fis_hdf5(file.c_str()) <= 0) fail(file, "not an HDF5 file (or truncated)");
  Id fid(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!static_cast<bool>(fid)) fail(file, "cannot open the HDF5 file: truncated, corrupt, or locked by a writer");
  Id root(H5Gopen2(fid.get(), "/", H5P_DEFAULT), H5Gclose);
  if (!static_cast<bool>(root)) fail(file, "cannot open the root group");
  walk_group(root.get(), "", file, out.tables, true, &out.attributes, descriptions);
  return out;
}

}  // namespace granmd::analysis
