// Reading HDF5 files (hdf5_handle.hpp, "Reading"): the Reader and its walk over groups,
// datasets and string attributes.
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>

#include "granmd/core/available_memory.hpp"
#include "granmd/core/error.hpp"
#include "granmd/io/hdf5_handle.hpp"
#include "granmd/io/hdf5_internal.hpp"

namespace granmd::h5 {

using namespace internal;

namespace {

// Reads every string of an attribute or a dataset of string type `type` and dataspace `space`,
// fixed- or variable-length (h5py writes variable-length strings by default, granmd fixed-length
// ones, and analysis files before issue 12 variable-length ones).
std::vector<std::string> read_strings(const Reader& reader, hid_t object, bool is_attribute,
                                      hid_t type, hid_t space, const std::string& what) {
  const hssize_t count = H5Sget_simple_extent_npoints(space);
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
  Handle memory;
  if (H5Tis_variable_str(type) > 0) {
    memory = Handle(H5Tcopy(H5T_C_S1), H5Tclose);
    if (!memory) reader.fail("cannot read " + what + detail());
    H5Tset_size(memory.get(), H5T_VARIABLE);
    H5Tset_cset(memory.get(), H5Tget_cset(type));  // HDF5 does not convert between csets
    std::vector<char*> pointers(n, nullptr);
    read_into(memory.get(), pointers.data());
    for (const char* p : pointers) out.emplace_back(p ? p : "");
#if H5_VERSION_GE(1, 12, 0)
    H5Treclaim(memory.get(), space, H5P_DEFAULT, pointers.data());
#else
    H5Dvlen_reclaim(memory.get(), space, H5P_DEFAULT, pointers.data());
#endif
  } else {
    const std::size_t width = H5Tget_size(type);
    const bool space_padded = H5Tget_strpad(type) == H5T_STR_SPACEPAD;
    // The file's own width, padding and cset: HDF5 then copies the bytes as they are.
    memory = Handle(H5Tcopy(type), H5Tclose);
    if (!memory) reader.fail("cannot read " + what + detail());
    std::vector<char> buffer(std::max<std::size_t>(n * width, 1), '\0');
    read_into(memory.get(), buffer.data());
    for (std::size_t i = 0; i < n; ++i) {
      const char* cell = buffer.data() + i * width;
      std::string s(cell, strnlen(cell, width));
      if (space_padded) s.erase(s.find_last_not_of(' ') + 1);
      out.push_back(std::move(s));
    }
  }
  if (std::string why; !close_all(why, memory)) reader.fail("cannot close " + what + why);
  return out;
}

// read_strings of an object whose type and dataspace are still to be opened (and checked).
std::vector<std::string> read_strings(const Reader& reader, hid_t object, bool is_attribute,
                                      const std::string& what) {
  Handle type(is_attribute ? H5Aget_type(object) : H5Dget_type(object), H5Tclose);
  Handle space(is_attribute ? H5Aget_space(object) : H5Dget_space(object), H5Sclose);
  if (!type || !space) reader.fail("cannot read " + what + detail());
  if (H5Tget_class(type.get()) != H5T_STRING) reader.fail(what + " is not a string");
  std::vector<std::string> out =
      read_strings(reader, object, is_attribute, type.get(), space.get(), what);
  if (std::string why; !close_all(why, type, space)) reader.fail("cannot close " + what + why);
  return out;
}

struct AttributeNames {
  std::vector<std::string> names;
  std::exception_ptr error;
};

herr_t list_attribute(hid_t, const char* name, const H5A_info_t*, void* data) {
  auto* listing = static_cast<AttributeNames*>(data);
  try {
    listing->names.emplace_back(name);
    return 0;
  } catch (...) {
    listing->error = std::current_exception();
    return -1;
  }
}

// The most a filter can shrink data: deflate's limit is 1032:1 (a 258-byte match in ~2 bits),
// and the other filters HDF5 ships (shuffle, fletcher32, szip, nbit, scale-offset) shrink less.
// A filtered dataset may therefore hold at most this many times the file's bytes.
constexpr double kMaxFilterRatio = 1032.0;

// Largest fraction of the available memory one read may take (as run/memory_estimate.hpp's
// kMaxMemoryFraction: the rest is for the program and what the reader builds from the values).
constexpr double kMaxReadFraction = 0.9;

// The product of the dims as a double (a corrupt or hostile file may give dims whose product
// overflows 64 bits).
double element_count(std::span<const hsize_t> dims) {
  double n = 1;
  for (const hsize_t d : dims) n *= static_cast<double>(d);
  return n;
}

std::string bytes_text(double bytes) {
  return bytes >= 1e9   ? fmt::format("{:.3g} GB", bytes / 1e9)
         : bytes >= 1e6 ? fmt::format("{:.3g} MB", bytes / 1e6)
         : bytes >= 1e3 ? fmt::format("{:.3g} kB", bytes / 1e3)
                        : fmt::format("{:.0f} bytes", bytes);
}

// A dataset's shape is only a promise of its header: a chunked dataset may be declared with
// 2^32 rows of which no chunk was ever written (HDF5 then reads the fill value), so its shape
// alone would have the readers allocate far more than the file holds. The values of a dataset
// take at most the file's size, kMaxFilterRatio times that when it is compressed, plus one chunk
// that a writer killed between extending the dataset and writing it left unwritten (granmd's
// own series, chunked by frame: h5md.cpp). Anything larger is refused before it is read.
void check_fits_in_file(const Reader& reader, const Dataset& ds, double element_bytes) {
  const double values = element_count(ds.dims) * element_bytes;
  hsize_t file_bytes = 0;
  if (H5Fget_filesize(reader.id(), &file_bytes) < 0)
    reader.fail("cannot read the size of the file" + detail());
  Handle plist(H5Dget_create_plist(ds.handle.get()), H5Pclose);
  if (!plist) reader.fail("cannot read the layout of dataset '" + ds.path + "'" + detail());
  const bool filtered = H5Pget_nfilters(plist.get()) > 0;
  double chunk_bytes = 0;
  if (H5Pget_layout(plist.get()) == H5D_CHUNKED) {
    Dims chunk(std::max<std::size_t>(ds.rank(), 1), 0);
    const int rank = H5Pget_chunk(plist.get(), static_cast<int>(chunk.size()), chunk.data());
    if (rank < 0) reader.fail("cannot read the chunks of dataset '" + ds.path + "'" + detail());
    chunk.resize(static_cast<std::size_t>(rank));
    chunk_bytes = element_count(chunk) * element_bytes;
  }
  const double capacity =
      (filtered ? kMaxFilterRatio : 1.0) * static_cast<double>(file_bytes) + chunk_bytes;
  if (values <= capacity) return;
  reader.fail(fmt::format(
      "dataset '{}' has shape {}: {} of values, more than the {}-byte file can hold {}; a "
      "truncated or corrupt file, or a sparse dataset whose rows were never written, is refused "
      "before it is read",
      ds.path, format_dims(ds.dims), bytes_text(values), file_bytes,
      filtered ? fmt::format("compressed (at most {:.0f}:1)", kMaxFilterRatio)
               : std::string("uncompressed")));
}

}  // namespace

// ---- Reading ----

hsize_t Dataset::elements() const { return product(dims); }

Reader::Reader(const std::filesystem::path& path) : file_(path.string()) {
  silence_errors();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) fail("file not found");
  if (std::filesystem::is_directory(status)) fail("is a directory, not an HDF5 file");
  // A FIFO or a device would block or mislead H5Fis_hdf5.
  if (!std::filesystem::is_regular_file(status)) fail("not a regular file");
  const htri_t is_hdf5 = H5Fis_hdf5(file_.c_str());
  if (is_hdf5 < 0) fail("cannot read the file" + detail());
  if (is_hdf5 == 0) fail("not an HDF5 file");
  handle_ = Handle(H5Fopen(file_.c_str(), H5F_ACC_RDONLY, file_access()), H5Fclose);
  if (!handle_)
    fail("cannot open the HDF5 file: truncated, corrupt, or locked by a writer" + detail());
}

void Reader::fail(const std::string& message) const {
  throw InputError(fmt::format("{}: {}", file_, message));
}

void Reader::close() {
  if (std::string why; !close_all(why, handle_)) fail("cannot close the HDF5 file" + why);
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
  const bool found = object && H5Iget_type(object.get()) == type;
  if (std::string why; !close_all(why, object)) fail("cannot close '" + prefix + "'" + why);
  return found;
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
  Handle handle(H5Dopen2(id(), path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!handle) fail("cannot open dataset '" + path + "'" + detail());
  return describe(std::move(handle), path);
}

Dataset Reader::describe(Handle handle, const std::string& path) const {
  Dataset ds;
  ds.path = path;
  ds.handle = std::move(handle);
  Handle space(H5Dget_space(ds.handle.get()), H5Sclose);
  Handle type(H5Dget_type(ds.handle.get()), H5Tclose);
  if (!space || !type) fail("cannot read dataset '" + path + "'" + detail());
  if (H5Sget_simple_extent_type(space.get()) == H5S_NULL)
    fail("dataset '" + path + "' is empty (null dataspace)");
  ds.dims = extent(space.get());
  ds.type_class = H5Tget_class(type.get());
  const double element_bytes = static_cast<double>(H5Tget_size(type.get()));
  if (std::string why; !close_all(why, space, type))
    fail("cannot close the dataspace or type of dataset '" + path + "'" + why);
  check_fits_in_file(*this, ds, element_bytes);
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
  if (std::string why; !close_all(why, g)) fail("cannot close group '" + group + "'" + why);
  std::sort(names.begin(), names.end());
  return names;
}

namespace {
// The state of one walk_group, shared with its H5Literate callback.
struct LinkVisit {
  const Reader* reader;
  const Group* group;
  const std::function<void(const Group&, const Dataset&)>* on_dataset;
  std::vector<Group> subgroups;
  std::exception_ptr error;
};
}  // namespace

void Reader::walk(const std::function<void(const Group&)>& group,
                  const std::function<void(const Group&, const Dataset&)>& dataset) const {
  Group root{Handle(H5Gopen2(id(), "/", H5P_DEFAULT), H5Gclose), ""};
  if (!root.handle) fail("cannot open the root group" + detail());
  walk_group(root, group, dataset);
}

void Reader::walk_group(Group& group, const std::function<void(const Group&)>& on_group,
                        const std::function<void(const Group&, const Dataset&)>& on_dataset) const {
  on_group(group);
  // The datasets are visited inside the iteration, each closed before the next is opened: the
  // cheapest order for HDF5, which matters for the many small frame files.
  LinkVisit visit{this, &group, &on_dataset, {}, nullptr};
  hsize_t index = 0;
  const herr_t status =
      H5Literate(group.handle.get(), H5_INDEX_NAME, H5_ITER_INC, &index, visit_link, &visit);
  if (visit.error) std::rethrow_exception(visit.error);
  const std::string where = group.path.empty() ? "/" : group.path;
  if (status < 0)
    fail("cannot list group '" + where + "', the file is truncated or corrupt" + detail());
  for (Group& sub : visit.subgroups) walk_group(sub, on_group, on_dataset);
  if (std::string why; !close_all(why, group.handle))
    fail("cannot close group '" + where + "'" + why);
}

herr_t Reader::visit_link(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto* visit = static_cast<LinkVisit*>(data);
  try {
    const Reader& reader = *visit->reader;
    const std::string& parent = visit->group->path;
    std::string path = parent.empty() ? std::string(name) : parent + "/" + name;
    Handle object(H5Oopen(group, name, H5P_DEFAULT), H5Oclose);
    if (!object)
      reader.fail("cannot open '" + path + "', the file is truncated or corrupt" + detail());
    const H5I_type_t type = H5Iget_type(object.get());
    if (type == H5I_GROUP) {
      visit->subgroups.push_back(Group{std::move(object), std::move(path)});
    } else if (type == H5I_DATASET) {
      Dataset ds = reader.describe(std::move(object), path);
      (*visit->on_dataset)(*visit->group, ds);
      if (std::string why; !close_all(why, ds.handle))
        reader.fail("cannot close dataset '" + path + "'" + why);
    } else if (std::string why; !close_all(why, object)) {
      reader.fail("cannot close '" + path + "'" + why);
    }
    return 0;
  } catch (...) {
    visit->error = std::current_exception();
    return -1;
  }
}

StringAttributes Reader::string_attributes(const Group& group) const {
  return string_attributes(group.handle, group.path.empty() ? "/" : group.path);
}

StringAttributes Reader::string_attributes(const Dataset& dataset) const {
  return string_attributes(dataset.handle, dataset.path);
}

StringAttributes Reader::string_attributes(const Handle& object, const std::string& path) const {
  AttributeNames listing;
  hsize_t index = 0;
  const herr_t status =
      H5Aiterate2(object.get(), H5_INDEX_NAME, H5_ITER_INC, &index, list_attribute, &listing);
  if (listing.error) std::rethrow_exception(listing.error);
  if (status < 0)
    fail("cannot read the attributes of '" + path + "', the file is truncated or corrupt" +
         detail());
  StringAttributes out;
  for (const std::string& name : listing.names) {
    Handle attribute(H5Aopen(object.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
    Handle type(attribute ? H5Aget_type(attribute.get()) : H5I_INVALID_HID, H5Tclose);
    Handle space(attribute ? H5Aget_space(attribute.get()) : H5I_INVALID_HID, H5Sclose);
    const std::string what = fmt::format("attribute '{}' of '{}'", name, path);
    if (!attribute || !type || !space) fail("cannot read " + what + detail());
    if (H5Tget_class(type.get()) == H5T_STRING && H5Sget_simple_extent_npoints(space.get()) == 1) {
      std::vector<std::string> value =
          read_strings(*this, attribute.get(), true, type.get(), space.get(), what);
      out.emplace_back(name, std::move(value.front()));
    }
    if (std::string why; !close_all(why, type, space, attribute))
      fail(fmt::format("cannot close {}{}", what, why));
  }
  return out;
}

void Reader::check_class(const Dataset& ds, H5T_class_t wanted) const {
  if (ds.type_class != wanted)
    fail(fmt::format("dataset '{}' holds {} values; {} values are expected", ds.path,
                     class_name(ds.type_class), class_name(wanted)));
}

// Every read() allocates its selection first: bounded here by the memory this process may use
// (available_memory.hpp), at 8 bytes a value (double and int64, the widest types read), so that
// a dataset that fits in its file but not in memory is an InputError naming it, not a
// std::bad_alloc (or the kernel's OOM killer) later.
std::size_t Reader::selection_size(const Dataset& ds, std::span<const hsize_t> count) const {
  const double n = count.empty() ? element_count(ds.dims) : element_count(count);
  const double available = static_cast<double>(available_memory_bytes());
  if (8.0 * n > kMaxReadFraction * available)
    fail(
        fmt::format("reading {} of dataset '{}' (shape {}) needs {} of memory, but {} is "
                    "available{}",
                    count.empty() ? std::string("all") : "the selection " + format_dims(count),
                    ds.path, format_dims(ds.dims), bytes_text(8.0 * n), bytes_text(available),
                    std::getenv("GRANMD_MEMORY_LIMIT_BYTES") ? " (GRANMD_MEMORY_LIMIT_BYTES)"
                                                             : " (MemAvailable / cgroup limit)"));
  return static_cast<std::size_t>(n);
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
    if (status >= 0)
      if (std::string why; !close_all(why, file_space, memory_space))
        fail("cannot close the dataspaces of dataset '" + ds.path + "'" + why);
  }
  if (status < 0)
    fail("cannot read dataset '" + ds.path + "', the file is truncated or corrupt" + detail());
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
  if (std::string why; !close_all(why, type, space)) fail("cannot close " + what + why);
  return attribute;
}

void Reader::read_attribute_raw(Handle& attribute, const std::string& object,
                                const std::string& name, hid_t memory_type, void* out,
                                std::size_t count) const {
  const std::string what = "attribute '" + name + "' of '" + object + "'";
  if (count > 0 && H5Aread(attribute.get(), memory_type, out) < 0)
    fail("cannot read " + what + detail());
  if (std::string why; !close_all(why, attribute)) fail("cannot close " + what + why);
}

std::vector<std::string> Reader::read_string_attribute(const std::string& object,
                                                       const std::string& name) const {
  const std::string what = "attribute '" + name + "' of '" + object + "'";
  Handle attribute(H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  if (!attribute) fail("missing " + what);
  std::vector<std::string> values = read_strings(*this, attribute.get(), true, what);
  if (std::string why; !close_all(why, attribute)) fail("cannot close " + what + why);
  return values;
}

std::string Reader::read_string_dataset(const std::string& path) const {
  Dataset ds = dataset(path);
  std::vector<std::string> values =
      read_strings(*this, ds.handle.get(), false, "dataset '" + path + "'");
  if (values.size() != 1)
    fail("dataset '" + path + "' holds " + std::to_string(values.size()) +
         " strings; one is expected");
  if (std::string why; !close_all(why, ds.handle))
    fail("cannot close dataset '" + path + "'" + why);
  return std::move(values.front());
}

}  // namespace granmd::h5
