#pragma once
// The GSD 2.x file layer (General Simulation Data, the format of HOOMD-blue; the specification is
// gsd's doc/file-layer.rst): named N x M chunks of plain numbers grouped in frames, written from
// this specification (no GSD library). gsd_trajectory.hpp puts HOOMD-schema frames on top of it.
//
// On disk (all integers little-endian, as every GSD file in practice):
//   header   256 bytes: magic 0x65DF65DF65DF65DF, index location and capacity (entries),
//            namelist location and capacity (64-byte units), schema version, gsd version (2.0),
//            application and schema names (64 bytes each, NUL-padded), 80 reserved bytes.
//   index    32 bytes per chunk: frame, N, location, M, name id, type, flags; sorted by frame,
//            then name id; the first entry with location 0 ends the list.
//   namelist the chunk names, each NUL-terminated, in id order; an empty name ends the list.
//   data     each chunk's N x M values (M the fast index), wherever `location` says.
//
// Crash safety of GsdFileWriter: a chunk's data is written (appended) first; end_frame() then
// writes the frame's new names into the namelist and its index entries, in one write each, into
// space that was zero; when a block is full, a larger copy is written at the end of the file and
// only then is the header (one 256-byte write) pointed at it. So a kill at any moment leaves a
// file that reads as the frames ended so far (the data of an unfinished frame is unreferenced).
// Everything is written with pwrite, i.e. handed to the operating system at once; close() fsyncs.
//
// GsdFileReader checks the whole layout on opening; any problem is an InputError naming the file
// (and the chunk and frame where there is one).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace granmd::gsd {

// Chunk element types and their codes in the index (the specification's gsd_type).
enum class Type : std::uint8_t {
  uint8 = 1,
  uint16 = 2,
  uint32 = 3,
  uint64 = 4,
  int8 = 5,
  int16 = 6,
  int32 = 7,
  int64 = 8,
  float32 = 9,
  float64 = 10,
  character = 11,  // UTF-8 text (GSD 2.1)
};

// Bytes per element; 0 for a code that is not a type.
std::size_t size_of(std::uint8_t type_code);
// "float32", "uint64", ... ("type 42" for an unknown code), for messages.
std::string type_name(std::uint8_t type_code);

template <class T>
constexpr Type type_of() {
  if constexpr (std::is_same_v<T, std::uint8_t>)
    return Type::uint8;
  else if constexpr (std::is_same_v<T, std::uint16_t>)
    return Type::uint16;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return Type::uint32;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return Type::uint64;
  else if constexpr (std::is_same_v<T, std::int8_t>)
    return Type::int8;
  else if constexpr (std::is_same_v<T, std::int16_t>)
    return Type::int16;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return Type::int32;
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return Type::int64;
  else if constexpr (std::is_same_v<T, float>)
    return Type::float32;
  else if constexpr (std::is_same_v<T, double>)
    return Type::float64;
  else
    static_assert(sizeof(T) == 0, "not a GSD element type");
}

// One index entry as the writer and the reader hold it (the 32 bytes on disk less the flags).
struct IndexEntry {
  std::uint64_t frame, n;
  std::int64_t location;
  std::uint32_t m;
  std::uint16_t id;
  std::uint8_t type;
};

// Schema name and version of a file, e.g. "hoomd" 1.4.
struct Schema {
  std::string name;
  std::uint16_t major = 0, minor = 0;
};

// Writes a new GSD file, frame by frame. Misuse (a chunk written twice in one frame, an empty
// name, N x M = 0 elements, a call after close) throws std::logic_error / std::invalid_argument;
// failed system calls throw std::system_error naming the file.
class GsdFileWriter {
 public:
  GsdFileWriter() = default;
  // Creates (or truncates) `path` with an empty index and namelist.
  GsdFileWriter(const std::filesystem::path& path, std::string_view application,
                const Schema& schema);
  // Closes the descriptor without fsync (a writer destroyed on an error path).
  ~GsdFileWriter();
  GsdFileWriter(GsdFileWriter&&) noexcept;
  GsdFileWriter& operator=(GsdFileWriter&&) noexcept;
  GsdFileWriter(const GsdFileWriter&) = delete;
  GsdFileWriter& operator=(const GsdFileWriter&) = delete;

  // One chunk of the current frame: n rows of m elements (m the fast index), n * m values.
  template <class T>
  void write_chunk(std::string_view name, std::span<const T> values, std::uint64_t n,
                   std::uint32_t m) {
    if (values.size() != n * m)
      throw std::invalid_argument("GsdFileWriter::write_chunk: " + std::string(name) +
                                  ": the values are not N x M");
    write_raw(name, type_of<T>(), values.data(), n, m);
  }
  void write_raw(std::string_view name, Type type, const void* data, std::uint64_t n,
                 std::uint32_t m);
  // Ends the current frame: its chunks become visible to readers (see above).
  void end_frame();
  // fsyncs and closes. Does nothing when not open. A frame not ended is dropped.
  void close();

  bool is_open() const { return fd_ >= 0; }
  std::uint64_t frames() const { return frame_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  using Entry = IndexEntry;
  std::uint16_t name_id(std::string_view name);
  void pwrite_all(const void* data, std::size_t size, std::uint64_t offset);
  void write_header();
  void grow_index(std::size_t needed);
  void grow_namelist(std::size_t needed_bytes);

  std::filesystem::path path_;
  int fd_ = -1;
  std::string application_;
  Schema schema_;
  std::uint64_t end_ = 0;                                        // bytes in the file
  std::uint64_t index_location_ = 0, index_capacity_ = 0;        // capacity in entries
  std::uint64_t namelist_location_ = 0, namelist_capacity_ = 0;  // capacity in 64-byte units
  std::vector<std::string> names_;                               // id -> name
  std::size_t names_on_disk_ = 0;     // names already in the namelist block
  std::uint64_t namelist_bytes_ = 0;  // bytes used by those names
  std::vector<Entry> index_;          // every entry of the ended frames, in index order
  std::vector<Entry> pending_;        // the current frame's chunks
  std::uint64_t frame_ = 0;           // frames ended
};

// One chunk as the index describes it.
struct ChunkInfo {
  std::string name;
  std::uint64_t frame = 0, n = 0;
  std::uint32_t m = 0;
  std::uint8_t type = 0;
  std::int64_t location = 0;
};

// Reads a GSD 2.x file. The constructor checks the header, the namelist and every index entry
// (type known, data inside the file, names present, frames in order); the whole index is kept in
// memory, chunks are read on request.
class GsdFileReader {
 public:
  explicit GsdFileReader(const std::filesystem::path& path);
  ~GsdFileReader();
  GsdFileReader(const GsdFileReader&) = delete;
  GsdFileReader& operator=(const GsdFileReader&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::uint64_t frames() const { return frames_; }
  const std::string& application() const { return application_; }
  const Schema& schema() const { return schema_; }
  std::uint16_t version_major() const { return version_major_; }
  std::uint16_t version_minor() const { return version_minor_; }
  const std::vector<std::string>& names() const { return names_; }

  // The chunk `name` of `frame`, if the frame has one.
  std::optional<ChunkInfo> find(std::uint64_t frame, std::string_view name) const;
  // Its values, which must be of type T (else InputError naming the chunk, its type and T's).
  template <class T>
  std::vector<T> read(const ChunkInfo& chunk) const {
    check_type(chunk, static_cast<std::uint8_t>(type_of<T>()));
    std::vector<T> values(static_cast<std::size_t>(chunk.n * chunk.m));
    read_raw(chunk, values.data(), values.size() * sizeof(T));
    return values;
  }
  // Values of a float32 or float64 chunk as doubles (float32 converts exactly).
  std::vector<double> read_real(const ChunkInfo& chunk) const;
  // Text of an int8/uint8/character chunk row by row (NUL-terminated or full rows), as
  // particles/types stores names.
  std::vector<std::string> read_strings(const ChunkInfo& chunk) const;

  // InputError "<file>: <message>".
  [[noreturn]] void fail(const std::string& message) const;
  // InputError "<file>: chunk '<name>' of frame <f>: <message>".
  [[noreturn]] void fail(const ChunkInfo& chunk, const std::string& message) const;

 private:
  void read_layout();  // the constructor's checks
  void check_type(const ChunkInfo& chunk, std::uint8_t type) const;
  void read_raw(const ChunkInfo& chunk, void* out, std::size_t bytes) const;
  void read_at(void* out, std::size_t bytes, std::uint64_t offset, const std::string& what) const;

  using Entry = IndexEntry;
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::string application_;
  Schema schema_;
  std::uint16_t version_major_ = 0, version_minor_ = 0;
  std::vector<std::string> names_;
  std::vector<Entry> index_;
  std::uint64_t frames_ = 0;
};

}  // namespace granmd::gsd
