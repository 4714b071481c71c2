#include "granmd/io/hdf5_handle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <stdexcept>

#include "granmd/core/error.hpp"
#include "granmd/io/hdf5_internal.hpp"

namespace granmd::h5 {
namespace {

using namespace internal;

std::string object_name(hid_t object) {
  const ssize_t n = H5Iget_name(object, nullptr, 0);
  if (n <= 0) return "?";
  std::string name(static_cast<std::size_t>(n) + 1, '\0');
  H5Iget_name(object, name.data(), name.size());
  name.resize(static_cast<std::size_t>(n));
  return name;
}

// `object` (relative to `loc`) as a path from the root, so that a message about a dataset written
// through its group names the whole path ("psi/correlation/r", not "r").
std::string qualified(hid_t loc, const std::string& object) {
  if (H5Iget_type(loc) != H5I_GROUP) return object;
  std::string base = object_name(loc);
  if (base == "?" || base == "/") return object;
  if (base.front() == '/') base.erase(0, 1);
  return object == "." ? base : base + "/" + object;
}

// `why` is detail() taken right after the failing call: any later HDF5 call (even a successful
// close) clears the error stack.
[[noreturn]] void write_failure(hid_t loc, const std::string& what, const std::string& object,
                                const std::string& why) {
  throw std::runtime_error(
      fmt::format("{}: cannot {} '{}'{}", file_name(loc), what, qualified(loc, object), why));
}

[[noreturn]] void write_failure(hid_t loc, const std::string& what, const std::string& object) {
  const std::string why = detail();  // read the stack before any other HDF5 call resets it
  write_failure(loc, what, object, why);
}

// Closes the handles of a write; a failure is a write failure of `object`.
template <class... Handles>
void close_written(hid_t loc, const std::string& object, Handles&... handles) {
  if (std::string why; !close_all(why, handles...)) write_failure(loc, "close", object, why);
}

// Link creation that makes missing parent groups, so callers write "state/x" directly. Only a
// name that is not ASCII is flagged UTF-8: HDF5 keeps such links only in its newer group format
// and converts a group when the first one arrives, which makes the many small groups of the
// analysis files slower to write and to walk (a frame file takes about 4% longer to read).
Handle link_creation(std::string_view name) {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  if (std::any_of(name.begin(), name.end(), [](char c) { return (c & 0x80) != 0; }))
    H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8);
  return lcpl;
}

Handle make_space(std::span<const hsize_t> dims) {
  if (dims.empty()) return Handle(H5Screate(H5S_SCALAR), H5Sclose);
  return Handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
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
  std::vector<char> packed(
      std::max<std::size_t>(width, 1) * std::max<std::size_t>(values.size(), 1), '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    std::memcpy(packed.data() + i * width, values[i].data(), values[i].size());
  return packed;
}

std::size_t max_length(const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size());
  return width;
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

namespace internal {

// Locks the file where the file system supports it and carries on where it does not (NFS,
// some cluster file systems), instead of refusing to open it. HDF5_USE_FILE_LOCKING still rules.
// One list for the whole process, never closed: making one per file is measurable when a
// reduction reads hundreds of small frame files.
hid_t file_access() {
  static const hid_t fapl = [] {
    const hid_t p = H5Pcreate(H5P_FILE_ACCESS);
    if (p < 0) return hid_t{H5P_DEFAULT};
#if H5_VERSION_GE(1, 10, 7)
    H5Pset_file_locking(p, true, true);
#endif
    return p;
  }();
  return fapl;
}

}  // namespace internal

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::string last_error() {
  std::string message = innermost_error();
  // A failed write() is reported with a multi-line dump of its arguments; the system's own
  // words ("No space left on device") are the part a user needs.
  const std::string key = "error message = '";
  const std::size_t at = message.find(key);
  if (at != std::string::npos) {
    const std::size_t end = message.find('\'', at + key.size());
    message = message.substr(at + key.size(),
                             end == std::string::npos ? std::string::npos : end - at - key.size());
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
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, file_access()), H5Fclose);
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

namespace {
// A new group `path` (missing parents made), open.
Handle new_group(hid_t loc, const std::string& path) {
  Handle lcpl = link_creation(path);
  Handle group(H5Gcreate2(loc, path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group) write_failure(loc, "create group", path);
  close_written(loc, path, lcpl);
  return group;
}
}  // namespace

void create_group(hid_t loc, const std::string& path) {
  Handle group = new_group(loc, path);
  close_written(loc, path, group);
}

Handle open_or_create_group(hid_t loc, const std::string& path) {
  // H5Lexists fails, rather than answering false, below a missing link: test each prefix.
  bool exists = true;
  std::size_t end = 0;
  do {
    end = path.find('/', end + 1);
    exists = H5Lexists(loc, path.substr(0, end).c_str(), H5P_DEFAULT) > 0;
  } while (exists && end != std::string::npos);
  if (exists) {
    Handle group(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), H5Gclose);
    if (!group) write_failure(loc, "open group", path);
    return group;
  }
  return new_group(loc, path);
}

void close_object(Handle& object) {
  if (!object) return;
  const std::string file = file_name(object.get());
  std::string name = object_name(object.get());
  if (!name.empty() && name.front() == '/' && name.size() > 1) name.erase(0, 1);
  if (object.close() < 0) {
    const std::string why = detail();
    throw std::runtime_error(fmt::format("{}: cannot close '{}'{}", file, name, why));
  }
}

void write_raw(hid_t loc, const std::string& path, hid_t file_type, hid_t memory_type,
               const void* data, std::span<const hsize_t> dims) {
  Handle lcpl = link_creation(path);
  Handle space = make_space(dims);
  Handle dataset(
      H5Dcreate2(loc, path.c_str(), file_type, space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose);
  if (!dataset) write_failure(loc, "create dataset", path);
  // A zero-length dataset (an empty array) is valid and has nothing to write.
  if (product(dims) > 0 &&
      H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    write_failure(loc, "write dataset", path);
  // Closing the dataset writes HDF5's sieve buffer: the first place a full disk may show.
  close_written(loc, path, dataset, space, lcpl);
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
  if (std::string why; !close_all(why, attribute, space))
    write_failure(loc, "close attribute", object + "@" + name, why);
}

void write_string_attribute(hid_t loc, const std::string& object, const std::string& name,
                            std::string_view value) {
  const std::size_t width = std::max<std::size_t>(value.size(), 1);
  Handle type = string_type(width);
  std::vector<char> packed(width, '\0');
  std::memcpy(packed.data(), value.data(), value.size());
  write_attribute_raw(loc, object, name, type.get(), type.get(), packed.data(), Dims{});
  if (std::string why; !close_all(why, type))
    write_failure(loc, "close the string type of attribute", object + "@" + name, why);
}

void write_string_attribute(hid_t loc, const std::string& object, const std::string& name,
                            const std::vector<std::string>& values) {
  const std::size_t width = max_length(values);
  Handle type = string_type(width);
  const std::vector<char> packed = pack_strings(values, width);
  write_attribute_raw(loc, object, name, type.get(), type.get(), packed.data(),
                      Dims{values.size()});
  if (std::string why; !close_all(why, type))
    write_failure(loc, "close the string type of attribute", object + "@" + name, why);
}

void write_string_dataset(hid_t loc, const std::string& path, std::string_view value) {
  const std::vector<std::string> one{std::string(value)};
  Handle type = string_type(max_length(one));
  const std::vector<char> packed = pack_strings(one, max_length(one));
  write_raw(loc, path, type.get(), type.get(), packed.data(), Dims{});
  close_written(loc, path, type);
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
  Handle lcpl = link_creation(path);
  Handle dataset(
      H5Dcreate2(loc, path.c_str(), file_type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
      H5Dclose);
  if (!dataset) write_failure(loc, "create dataset", path);
  close_written(loc, path, space, dcpl, lcpl);
  return dataset;
}

void append_raw(hid_t dataset, hid_t memory_type, const void* data) {
  Dims dims;
  {
    Handle space(H5Dget_space(dataset), H5Sclose);
    if (!space) write_failure(dataset, "extend dataset", object_name(dataset));
    dims = extent(space.get());
    if (std::string why; !close_all(why, space))
      write_failure(dataset, "extend dataset", object_name(dataset), why);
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
  if (std::string why; !close_all(why, file_space, memory_space))
    write_failure(dataset, "append to dataset", object_name(dataset), why);
}

void hard_link(hid_t loc, const std::string& target, const std::string& link) {
  Handle lcpl = link_creation(link);
  if (H5Lcreate_hard(loc, target.c_str(), loc, link.c_str(), lcpl.get(), H5P_DEFAULT) < 0)
    write_failure(loc, "link " + target + " as", link);
  close_written(loc, link, lcpl);
}

}  // namespace granmd::h5
