#pragma once
// Thin RAII over the HDF5 C API, and the one place where granmd writes and reads HDF5 datasets and
// attributes (h5md.cpp, checkpoint.cpp and the analysis files, analysis/analysis_file.cpp and
// analysis_reader.cpp, only describe layouts on top of these helpers).
//
// Error policy: writing failures (disk full, permissions) throw std::runtime_error naming the file
// and the object; reading failures throw granmd::InputError naming the file and the object, because
// every file we read is user input (an initial state, a checkpoint, an analysis file). HDF5's own
// error-stack printing is switched off (silence_errors, called by create_file and Reader) and never
// switched back on, so the user sees one message; the innermost HDF5 message is appended in
// parentheses where it helps (a truncated file says so). Closing can fail too (closing a dataset or
// a file writes what HDF5 still caches, so a full disk often shows up there first): every close
// inside these helpers is checked and reported like the call before it, and close_file,
// close_object and Reader::close do the same for the handles handed out. A Handle's destructor
// closes silently: it runs on error paths, where an error is already on its way.
//
// Strings: granmd writes fixed-length, NUL-padded UTF-8 (one encoding for every file); readers
// accept fixed- and variable-length strings (h5py's default, and analysis files of granmd before
// issue 12).
//
// Not part of the public API: only the io module and the analysis file layer include this header,
// so hdf5.h stays out of the rest of the code base.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace granmd::h5 {

// Owns one HDF5 identifier and closes it with the matching H5?close function.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);

  Handle() = default;
  Handle(hid_t id, Closer closer) noexcept : id_(id), closer_(closer) {}
  Handle(Handle&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const noexcept { return id_; }
  explicit operator bool() const noexcept { return id_ >= 0; }

  // Closes now and returns HDF5's status: closing a file flushes it, and that can fail, so the
  // writers check it instead of leaving it to the destructor.
  herr_t close() noexcept {
    herr_t status = 0;
    if (id_ >= 0) status = closer_(std::exchange(id_, H5I_INVALID_HID));
    return status;
  }
  void reset() noexcept { (void)close(); }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// Memory and file types of the C++ scalars we store. Files are always little-endian IEEE/two's
// complement whatever the host, so a file is the same bytes on every machine.
template <class T>
struct TypeOf;
template <>
struct TypeOf<double> {
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
};
template <>
struct TypeOf<std::int64_t> {
  static hid_t memory() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
};
template <>
struct TypeOf<std::uint64_t> {
  static hid_t memory() { return H5T_NATIVE_UINT64; }
  static hid_t file() { return H5T_STD_U64LE; }
};
template <>
struct TypeOf<int> {
  static hid_t memory() { return H5T_NATIVE_INT; }
  static hid_t file() { return H5T_STD_I32LE; }
};

using Dims = std::vector<hsize_t>;

// Switches off HDF5's automatic printing of its error stack (per thread in thread-safe builds, so
// every entry point calls it; it is cheap).
void silence_errors();

// The innermost message on HDF5's current error stack, "" if none; for a failed system call
// only the system's message (e.g. "No space left on device").
std::string last_error();
// The innermost message as HDF5 wrote it.
std::string innermost_error();

// The file an HDF5 object belongs to, as it was named when opened.
std::string file_name(hid_t object);

// "[3, 100, 2]"
std::string format_dims(std::span<const hsize_t> dims);

// ---- Writing (failures throw std::runtime_error "file: cannot ... 'object' (HDF5: ...)") ----

// Creates (truncates) a file for writing.
Handle create_file(const std::filesystem::path& path);
// Hands everything written so far to the operating system (H5Fflush; no fsync).
void flush_file(const Handle& file);
// Closes a file opened for writing and throws if the final flush fails. Every other handle on the
// file must already be closed.
void close_file(Handle& file);

// Creates the group `path` and any missing parents.
void create_group(hid_t loc, const std::string& path);
// Opens the group `path`, creating it and any missing parents first (several tables share a
// parent, and a table's group may already exist as the parent of another); a dataset in the way
// is a failure.
Handle open_or_create_group(hid_t loc, const std::string& path);
// Closes an object opened for writing (a group from open_or_create_group) and throws if HDF5
// reports a failure.
void close_object(Handle& object);

// One dataset of a fixed shape (dims empty = scalar); missing parent groups are created.
void write_raw(hid_t loc, const std::string& path, hid_t file_type, hid_t memory_type,
               const void* data, std::span<const hsize_t> dims);

template <class T>
void write_dataset(hid_t loc, const std::string& path, std::span<const T> data, const Dims& dims) {
  write_raw(loc, path, TypeOf<T>::file(), TypeOf<T>::memory(), data.data(), dims);
}
template <class T>
void write_dataset(hid_t loc, const std::string& path, const std::vector<T>& data) {
  write_dataset<T>(loc, path, std::span<const T>(data), Dims{data.size()});
}
template <class T>
void write_scalar(hid_t loc, const std::string& path, T value) {
  write_dataset<T>(loc, path, std::span<const T>(&value, 1), Dims{});
}

// An attribute `name` on the object `object` (relative to loc; "." is loc itself).
void write_attribute_raw(hid_t loc, const std::string& object, const std::string& name,
                         hid_t file_type, hid_t memory_type, const void* data,
                         std::span<const hsize_t> dims);

template <class T>
void write_attribute(hid_t loc, const std::string& object, const std::string& name,
                     std::span<const T> values) {
  write_attribute_raw(loc, object, name, TypeOf<T>::file(), TypeOf<T>::memory(), values.data(),
                      Dims{values.size()});
}
template <class T>
void write_attribute(hid_t loc, const std::string& object, const std::string& name, T value) {
  write_attribute_raw(loc, object, name, TypeOf<T>::file(), TypeOf<T>::memory(), &value, Dims{});
}

// Strings are stored as fixed-length, NUL-padded UTF-8 (h5py reads them as bytes: .decode()).
// A std::string_view value is one (scalar) string; a vector is a 1D array of strings.
void write_string_attribute(hid_t loc, const std::string& object, const std::string& name,
                            std::string_view value);
void write_string_attribute(hid_t loc, const std::string& object, const std::string& name,
                            const std::vector<std::string>& values);
void write_string_dataset(hid_t loc, const std::string& path, std::string_view value);

// An extensible time series [0, frame_dims...] (unlimited first dimension), chunked by frame,
// left open for append().
Handle create_series(hid_t loc, const std::string& path, hid_t file_type,
                     std::span<const hsize_t> frame_dims);
// Grows a series by one frame and writes it; `data` holds exactly one frame.
void append_raw(hid_t dataset, hid_t memory_type, const void* data);

template <class T>
void append(const Handle& dataset, std::span<const T> frame) {
  append_raw(dataset.get(), TypeOf<T>::memory(), frame.data());
}

// A second name `link` for the existing object `target` (H5MD shares step/time this way).
void hard_link(hid_t loc, const std::string& target, const std::string& link);

// ---- Reading (failures throw InputError "file: ...") ----

struct Dataset {
  Handle handle;
  std::string path;  // as asked for, for messages
  Dims dims;         // empty for a scalar
  H5T_class_t type_class = H5T_NO_CLASS;

  std::size_t rank() const { return dims.size(); }
  hsize_t elements() const;
  bool floating() const { return type_class == H5T_FLOAT; }
};

// A group met by Reader::walk, open while its visitors run.
struct Group {
  Handle handle;
  std::string path;  // from the root, without the leading '/'; "" is the root
};

using StringAttributes = std::vector<std::pair<std::string, std::string>>;

// A file opened read-only, with every read failure reported as InputError naming the file.
class Reader {
 public:
  // Missing file, a directory, a non-HDF5 or truncated file -> InputError naming the file.
  explicit Reader(const std::filesystem::path& path);

  const std::string& file() const { return file_; }
  hid_t id() const { return handle_.get(); }

  // Throws InputError("<file>: <message>").
  [[noreturn]] void fail(const std::string& message) const;

  bool has_dataset(const std::string& path) const;
  bool has_group(const std::string& path) const;
  bool has_attribute(const std::string& object, const std::string& name) const;

  // Opens a dataset; missing -> "<file>: missing dataset '<path>'<hint>".
  Dataset dataset(const std::string& path, std::string_view hint = {}) const;

  // Names of the links in a group, sorted.
  std::vector<std::string> children(const std::string& group) const;

  // Walks every group of the file depth first, the links of a group in name order (byte order,
  // as h5dump lists them): `group` is called for a group, then `dataset` for each dataset
  // directly in it, then the groups in it are walked. A dataset is described (dims, type class),
  // not read, and open only while `dataset` runs. Links to other objects (named datatypes) are
  // skipped.
  void walk(const std::function<void(const Group&)>& group,
            const std::function<void(const Group&, const Dataset&)>& dataset) const;

  // Every scalar string attribute of the object (fixed- or variable-length) in name order;
  // attributes of other types or shapes are skipped.
  StringAttributes string_attributes(const Group& group) const;
  StringAttributes string_attributes(const Dataset& dataset) const;

  // Reads a whole dataset, or the hyperslab start/count, converting to T (HDF5 converts e.g.
  // float32 -> double exactly). T floating requires a float dataset, T integral an integer one.
  template <class T>
  std::vector<T> read(const Dataset& ds, std::span<const hsize_t> start = {},
                      std::span<const hsize_t> count = {}) const {
    check_class(ds, std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER);
    std::vector<T> out(selection_size(ds, count));
    read_raw(ds, TypeOf<T>::memory(), out.data(), start, count);
    return out;
  }

  // A dataset holding exactly one value (a scalar or shape [1]).
  template <class T>
  T read_scalar(const std::string& path, std::string_view hint = {}) const {
    Dataset ds = dataset(path, hint);
    if (ds.elements() != 1)
      fail("dataset '" + path + "' has shape " + format_dims(ds.dims) + "; one value expected");
    return read<T>(ds).front();
  }

  // Numeric attribute values (scalar or 1D), converted to T; the class check is as for read().
  template <class T>
  std::vector<T> read_attribute(const std::string& object, const std::string& name) const {
    std::size_t count = 0;
    Handle attribute =
        open_attribute(object, name, std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER, count);
    std::vector<T> out(count);
    read_attribute_raw(attribute, object, name, TypeOf<T>::memory(), out.data(), count);
    return out;
  }
  // A string attribute (fixed- or variable-length, scalar or 1D), one entry per string.
  std::vector<std::string> read_string_attribute(const std::string& object,
                                                 const std::string& name) const;
  // A scalar string dataset (fixed- or variable-length).
  std::string read_string_dataset(const std::string& path) const;

  // Closes the file now and reports a failure (the destructor closes too, silently). Every
  // handle taken from this reader must already be closed.
  void close();

 private:
  Dataset describe(Handle handle, const std::string& path) const;
  void walk_group(Group& group, const std::function<void(const Group&)>& on_group,
                  const std::function<void(const Group&, const Dataset&)>& on_dataset) const;
  // H5Literate's callback of walk_group (a C callback: exceptions are carried out, not thrown).
  static herr_t visit_link(hid_t group, const char* name, const H5L_info_t* info, void* data);
  StringAttributes string_attributes(const Handle& object, const std::string& path) const;
  void check_class(const Dataset& ds, H5T_class_t wanted) const;
  std::size_t selection_size(const Dataset& ds, std::span<const hsize_t> count) const;
  void read_raw(const Dataset& ds, hid_t memory_type, void* out, std::span<const hsize_t> start,
                std::span<const hsize_t> count) const;
  bool has_object(const std::string& path, H5I_type_t type) const;
  Handle open_attribute(const std::string& object, const std::string& name, H5T_class_t wanted,
                        std::size_t& count) const;
  // Reads the attribute and closes it.
  void read_attribute_raw(Handle& attribute, const std::string& object, const std::string& name,
                          hid_t memory_type, void* out, std::size_t count) const;

  std::string file_;
  Handle handle_;
};

}  // namespace granmd::h5
