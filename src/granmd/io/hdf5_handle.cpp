#include "granmd/io/hdf5_handle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "granmd/core/error.hpp"

namespace granmd::h5 {
namespace {

// " (HDF5: <innermost message>)", or "" when HDF5 recorded nothing useful.
std::string detail() {
  const std::string message = last_error();
  return message.empty() ? std::string() : " (HDF5: " + message + ")";
}

std::string object_name(hid_t object) {
  const ssize_t n = H5Iget_name(object, nullptr, 0);
  if (n <= 0) return "?";
  std::string name(static_cast<std::size_t>(n) + 1, '\0');
  H5Iget_name(object, name.data(), name.size());
  name.resize(static_cast<std::size_t>(n));
  return name;
}

[[noreturn]] void write_failure(hid_t loc, const std::string& what, const std::string& object) {
  const std::string why = detail();  // read the stack before any other HDF5 call resets it
  throw std::runtime_error(fmt::format("{}: cannot {} '{}'{}", file_name(loc), what, object, why));
}

// Locks the file where the file system supports it and carries on where it does not (NFS,
// some cluster file systems), instead of refusing to open it. HDF5_USE_FILE_LOCKING still rules.
Handle file_access() {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
#if H5_VERSION_GE(1, 10, 7)
  if (fapl) H5Pset_file_locking(fapl.get(), true, true);
#endif
  return fapl;
}

// Link creation that makes missing parent groups, so callers write "state/x" directly.
Handle link_creation() {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8);
  return lcpl;
}

Handle make_space(std::span<const hsize_t> dims) {
  if (dims.empty()) return Handle(H5Screate(H5S_SCALAR), H5Sclose);
  return Handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
}

hsize_t product(std::span<const hsize_t> dims) {
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  return n;
}

Dims extent(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  Dims dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

// Fixed-length, NUL-padded UTF-8 string type of `width` bytes (HDF5 needs width >= 1).
Handle string_type(std::size_t width) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), std::max<std::size_t>(width, 1));
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

// Strings packed into fixed-width NUL-padded cells, as string_type(width) expects.
std::vector<char> pack_strings(const std::vector<std::string>& values, std::size_t width) {
  std::vector<char> packed(std::max<std::size_t>(width, 1) * std::max<std::size_t>(values.size(), 1),
                           '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    std::memcpy(packed.data() + i * width, values[i].data(), values[i].size());
  return packed;
}

std::size_t max_length(const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size());
  return width;
}

const char* class_name(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER: return "integer";
    case H5T_FLOAT: return "floating-point";
    case H5T_STRING: return "string";
    case H5T_COMPOUND: return "compound";
    default: return "non-numeric";
  }
}

// Reads every string of an attribute or a dataset, fixed- or variable-length (h5py writes
// variable-length strings by default, granmd fixed-length ones).
std::vector<std::string> read_strings(const Reader& reader, hid_t object, bool is_attribute,
                                      const std::string& what) {
  Handle type(is_attribute ? H5Aget_type(object) : H5Dget_type(object), H5Tclose);
  Handle space(is_attribute ? H5Aget_space(object) : H5Dget_space(object), H5Sclose);
  if (!type || !space) reader.fail("cannot read " + what + detail());
  if (H5Tget_class(type.get()) != H5T_STRING) reader.fail(what + " is not a string");
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count < 0) reader.fail("cannot read " + what + detail());
  const auto n = static_cast<std::size_t>(count);
  auto read_into = [&](hid_t memory_type, void* buffer) {
    const herr_t status = is_attribute
        ? H5Aread(object, memory_type, buffer)
        : H5Dread(object, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
    if (status < 0) reader.fail("cannot read " + what + detail());
  };

  std::vector<std::string> out;
  out.reserve(n);
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(memory.get(), H5T_VARIABLE);
    H5Tset_cset(memory.get(), H5Tget_cset(type.get()));  // HDF5 does not convert between csets
    std::vector<char*> pointers(n, nullptr);
    read_into(memory.get(), pointers.data());
    for (const char* p : pointers) out.emplace_back(p ? p : "");
#if H5_VERSION_GE(1, 12, 0)
    H5Treclaim(memory.get(), space.get(), H5P_DEFAULT, pointers.data());
#else
    H5Dvlen_reclaim(memory.get(), space.get(), H5P_DEFAULT, pointers.data());
#endif
  } else {
    const std::size_t width = H5Tget_size(type.get());
    const bool space_padded = H5Tget_strpad(type.get()) == H5T_STR_SPACEPAD;
    Handle memory(H5Tcopy(type.get()), H5Tclose);
    std::vector<char> buffer(std::max<std::size_t>(n * width, 1), '\0');
    read_into(memory.get(), buffer.data());
    for (std::size_t i = 0; i < n; ++i) {
      const char* cell = buffer.data() + i * width;
      std::string s(cell, strnlen(cell, width));
      if (space_padded) s.erase(s.find_last_not_of(' ') + 1);
      out.push_back(std::move(s));
    }
  }
  return out;
}

// HDF5 closes every file still open when the process exits (an atexit handler). After a close
// that failed (a full disk) that handler crashes in H5F__close_cb, so a failed write would end
// in a segfault, losing the exit code and the message. granmd closes every file it writes
// explicitly and checks the result, so the handler is not needed: it is switched off before the
// library is first used (a static initializer of this, the io module's HDF5 layer).
const bool kNoHdf5AtExit = [] {
  H5dont_atexit();
  return true;
}();

}  // namespace

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::string last_error() {
  std::string message = innermost_error();
  // A failed write() is reported with a multi-line dump of its arguments; the system's own
  // words ("No space left on device") are the part a user needs.
  const std::string key = "error message = '";
  const std::size_t at = message.find(key);
  if (at != std::string::npos) {
    const std::size_t end = message.find('\'', at + key.size());
    message = message.substr(at + key.size(), end == std::string::npos ? std::string::npos
                                                                       : end - at - key.size());
  }
  return message;
}

std::string innermost_error() {
  std::string message;
  // Upward = from the function that detected the error towards the API: the first entry is the
  // most specific ("truncated file: eof = ...").
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned, const H5E_error2_t* error, void* data) -> herr_t {
        auto* out = static_cast<std::string*>(data);
        if (out->empty() && error->desc && *error->desc) *out = error->desc;
        return 0;
      },
      &message);
  return message;
}

std::string file_name(hid_t object) {
  const ssize_t n = H5Fget_name(object, nullptr, 0);
  if (n <= 0) return "<HDF5 file>";
  std::string name(static_cast<std::size_t>(n) + 1, '\0');
  H5Fget_name(object, name.data(), name.size());
  name.resize(static_cast<std::size_t>(n));
  return name;
}

std::string format_dims(std::span<const hsize_t> dims) {
  std::string s = "[";
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + "]";
}

// ---- Writing ----

Handle create_file(const std::filesystem::path& path) {
  silence_errors();
  Handle fapl = file_access();
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!file) {
    const std::string why = detail();
    throw std::runtime_error(fmt::format("{}: cannot create the HDF5 file{}", path.string(), why));
  }
  return file;
}

void flush_file(const Handle& file) {
  if (H5Fflush(file.get(), H5F_SCOPE_LOCAL) < 0) {
    const std::string why = detail();
    throw std::runtime_error(
        fmt::format("{}: cannot flush the HDF5 file{}", file_name(file.get()), why));
  }
}

void close_file(Handle& file) {
  if (!file) return;
  const std::string name = file_name(file.get());
  if (file.close() < 0) {
    const std::string why = detail();
    throw std::runtime_error(fmt::format("{}: cannot flush and close the HDF5 file{}", name, why));
  }
}

void create_group(hid_t loc, const std::string& path) {
  Handle lcpl = link_creation();
  Handle group(H5Gcreate2(loc, path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group) write_failure(loc, "create group", path);
}

void write_raw(hid_t loc, const std::string& path, hid_t file_type, hid_t memory_type,
               const void* data, std::span<const hsize_t> dims) {
  Handle lcpl = link_creation();
  Handle space = make_space(dims);
  Handle dataset(H5Dcreate2(loc, path.c_str(), file_type, space.get(), lcpl.get(), H5P_DEFAULT,
                            H5P_DEFAULT),
                 H5Dclose);
  if (!dataset) write_failure(loc, "create dataset", path);
  // A zero-length dataset (an empty array) is valid and has nothing to write.
  if (product(dims) > 0 &&
      H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    write_failure(loc, "write dataset", path);
}

void write_attribute_raw(hid_t loc, const std::string& object, const std::string& name,
                         hid_t file_type, hid_t memory_type, const void* data,
                         std::span<const hsize_t> dims) {
  Handle space = make_space(dims);
  Handle attribute(H5Acreate_by_name(loc, object.c_str(), name.c_str(), file_type, space.get(),
                                     H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  if (!attribute) write_failure(loc, "create attribute", object + "@" + name);
  if (H5Awrite(attribute.get(), memory_type, data) < 0)
    write_failure(loc, "write attribute", object + "@" + name);
}

void write_string_attribute(hid_t loc, const std::string& object, const std::string& name,
                            std::string_view value) {
  const std::vector<std::string> one{std::string(value)};
  Handle type = string_type(max_length(one));
  const std::vector<char> packed = pack_strings(one, max_length(one));
  write_attribute_raw(loc, object, name, type.get(), type.get(), packed.data(), Dims{});
}

void write_string_attribute(hid_t loc, const std::string& object, const std::string& name,
                            const std::vector<std::string>& values) {
  const std::size_t width = max_length(values);
  Handle type = string_type(width);
  const std::vector<char> packed = pack_strings(values, width);
  write_attribute_raw(loc, object, name, type.get(), type.get(), packed.data(),
                      Dims{values.size()});
}

void write_string_dataset(hid_t loc, const std::string& path, std::string_view value) {
  const std::vector<std::string> one{std::string(value)};
  Handle type = string_type(max_length(one));
  const std::vector<char> packed = pack_strings(one, max_length(one));
  write_raw(loc, path, type.get(), type.get(), packed.data(), Dims{});
}

Handle create_series(hid_t loc, const std::string& path, hid_t file_type,
                     std::span<const hsize_t> frame_dims) {
  Dims dims{0}, max_dims{H5S_UNLIMITED}, chunk;
  // One chunk per frame for per-particle arrays (a frame is written and read whole); scalar
  // series (step, time, observables) are tiny, so many frames share a chunk.
  chunk.push_back(frame_dims.empty() ? 256 : 1);
  for (hsize_t d : frame_dims) {
    if (d == 0) throw std::invalid_argument("h5::create_series: zero-sized frame of " + path);
    dims.push_back(d);
    max_dims.push_back(d);
    chunk.push_back(d);
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()),
               H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!space || !dcpl || H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) < 0)
    write_failure(loc, "set up dataset", path);
  Handle lcpl = link_creation();
  Handle dataset(H5Dcreate2(loc, path.c_str(), file_type, space.get(), lcpl.get(), dcpl.get(),
                            H5P_DEFAULT),
                 H5Dclose);
  if (!dataset) write_failure(loc, "create dataset", path);
  return dataset;
}

void append_raw(hid_t dataset, hid_t memory_type, const void* data) {
  Dims dims;
  {
    Handle space(H5Dget_space(dataset), H5Sclose);
    if (!space) write_failure(dataset, "extend dataset", object_name(dataset));
    dims = extent(space.get());
  }
  if (dims.empty()) throw std::logic_error("h5::append_raw: not a series: " + object_name(dataset));
  Dims start(dims.size(), 0), count = dims;
  start[0] = dims[0];
  count[0] = 1;
  dims[0] += 1;
  if (H5Dset_extent(dataset, dims.data()) < 0)
    write_failure(dataset, "extend dataset", object_name(dataset));
  Handle file_space(H5Dget_space(dataset), H5Sclose);
  Handle memory_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr),
                      H5Sclose);
  if (!file_space || !memory_space ||
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                          nullptr) < 0 ||
      H5Dwrite(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data) < 0)
    write_failure(dataset, "append to dataset", object_name(dataset));
}

void hard_link(hid_t loc, const std::string& target, const std::string& link) {
  Handle lcpl = link_creation();
  if (H5Lcreate_hard(loc, target.c_str(), loc, link.c_str(), lcpl.get(), H5P_DEFAULT) < 0)
    write_failure(loc, "link " + target + " as", link);
}

// ---- Reading ----

hsize_t Dataset::elements() const { return product(dims); }

Reader::Reader(const std::filesystem::path& path) : file_(path.string()) {
  silence_errors();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) fail("file not found");
  if (std::filesystem::is_directory(status)) fail("is a directory, not an HDF5 file");
  const htri_t is_hdf5 = H5Fis_hdf5(file_.c_str());
  if (is_hdf5 < 0) fail("cannot read the file" + detail());
  if (is_hdf5 == 0) fail("not an HDF5 file");
  Handle fapl = file_access();
  handle_ = Handle(H5Fopen(file_.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
  if (!handle_) fail("cannot open the HDF5 file: truncated, corrupt, or locked by a writer" + detail());
}

void Reader::fail(const std::string& message) const {
  throw InputError(fmt::format("{}: {}", file_, message));
}

bool Reader::has_object(const std::string& path, H5I_type_t type) const {
  // H5Lexists fails rather than answering false when a parent is missing, so walk the path.
  std::string prefix;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    std::size_t end = path.find('/', begin);
    if (end == std::string::npos) end = path.size();
    if (end > begin && path.compare(begin, end - begin, ".") != 0) {
      if (!prefix.empty()) prefix += '/';
      prefix.append(path, begin, end - begin);
      if (H5Lexists(id(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    begin = end + 1;
  }
  if (prefix.empty()) return type == H5I_GROUP;  // the root
  Handle object(H5Oopen(id(), prefix.c_str(), H5P_DEFAULT), H5Oclose);
  return object && H5Iget_type(object.get()) == type;
}

bool Reader::has_dataset(const std::string& path) const { return has_object(path, H5I_DATASET); }
bool Reader::has_group(const std::string& path) const { return has_object(path, H5I_GROUP); }

bool Reader::has_attribute(const std::string& object, const std::string& name) const {
  if (!has_dataset(object) && !has_group(object)) return false;
  return H5Aexists_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

Dataset Reader::dataset(const std::string& path, std::string_view hint) const {
  if (!has_dataset(path)) {
    if (has_group(path)) fail(fmt::format("'{}' is a group, a dataset is expected{}", path, hint));
    fail(fmt::format("missing dataset '{}'{}", path, hint));
  }
  Dataset ds;
  ds.path = path;
  ds.handle = Handle(H5Dopen2(id(), path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.handle) fail("cannot open dataset '" + path + "'" + detail());
  Handle space(H5Dget_space(ds.handle.get()), H5Sclose);
  Handle type(H5Dget_type(ds.handle.get()), H5Tclose);
  if (!space || !type) fail("cannot read dataset '" + path + "'" + detail());
  if (H5Sget_simple_extent_type(space.get()) == H5S_NULL)
    fail("dataset '" + path + "' is empty (null dataspace)");
  ds.dims = extent(space.get());
  ds.type_class = H5Tget_class(type.get());
  return ds;
}

std::vector<std::string> Reader::children(const std::string& group) const {
  Handle g(H5Gopen2(id(), group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g) fail("missing group '" + group + "'");
  H5G_info_t info;
  if (H5Gget_info(g.get(), &info) < 0) fail("cannot list group '" + group + "'" + detail());
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t n =
        H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (n < 0) fail("cannot list group '" + group + "'" + detail());
    std::string name(static_cast<std::size_t>(n) + 1, '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(n));
    names.push_back(std::move(name));
  }
  std::sort(names.begin(), names.end());
  return names;
}

void Reader::check_class(const Dataset& ds, H5T_class_t wanted) const {
  if (ds.type_class != wanted)
    fail(fmt::format("dataset '{}' holds {} values; {} values are expected", ds.path,
                     class_name(ds.type_class), class_name(wanted)));
}

std::size_t Reader::selection_size(const Dataset& ds, std::span<const hsize_t> count) const {
  return static_cast<std::size_t>(count.empty() ? ds.elements() : product(count));
}

void Reader::read_raw(const Dataset& ds, hid_t memory_type, void* out,
                      std::span<const hsize_t> start, std::span<const hsize_t> count) const {
  herr_t status = 0;
  if (count.empty()) {
    if (ds.elements() == 0) return;
    status = H5Dread(ds.handle.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out);
  } else {
    if (start.size() != ds.rank() || count.size() != ds.rank())
      throw std::logic_error("h5::Reader::read: hyperslab rank differs from " + ds.path);
    Handle file_space(H5Dget_space(ds.handle.get()), H5Sclose);
    Handle memory_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr),
                        H5Sclose);
    status = (!file_space || !memory_space ||
              H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr,
                                  count.data(), nullptr) < 0)
                 ? -1
                 : H5Dread(ds.handle.get(), memory_type, memory_space.get(), file_space.get(),
                           H5P_DEFAULT, out);
  }
  if (status < 0) fail("cannot read dataset '" + ds.path + "', the file is truncated or corrupt" +
                       detail());
}

Handle Reader::open_attribute(const std::string& object, const std::string& name,
                              H5T_class_t wanted, std::size_t& count) const {
  const std::string what = "attribute '" + name + "' of '" + object + "'";
  Handle attribute(H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  if (!attribute) fail("missing " + what);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  if (!type || !space) fail("cannot read " + what + detail());
  if (H5Tget_class(type.get()) != wanted)
    fail(fmt::format("{} holds {} values; {} values are expected", what,
                     class_name(H5Tget_class(type.get())), class_name(wanted)));
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) fail("cannot read " + what + detail());
  count = static_cast<std::size_t>(n);
  return attribute;
}

void Reader::read_attribute_raw(const Handle& attribute, const std::string& object,
                                const std::string& name, hid_t memory_type, void* out,
                                std::size_t count) const {
  if (count > 0 && H5Aread(attribute.get(), memory_type, out) < 0)
    fail("cannot read attribute '" + name + "' of '" + object + "'" + detail());
}

std::vector<std::string> Reader::read_string_attribute(const std::string& object,
                                                       const std::string& name) const {
  const std::string what = "attribute '" + name + "' of '" + object + "'";
  Handle attribute(H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  if (!attribute) fail("missing " + what);
  return read_strings(*this, attribute.get(), true, what);
}

std::string Reader::read_string_dataset(const std::string& path) const {
  Dataset ds = dataset(path);
  std::vector<std::string> values =
      read_strings(*this, ds.handle.get(), false, "dataset '" + path + "'");
  if (values.size() != 1) fail("dataset '" + path + "' holds " + std::to_string(values.size()) +
                               " strings; one is expected");
  return std::move(values.front());
}

}  // namespace granmd::h5
