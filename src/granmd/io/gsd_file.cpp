#include "granmd/io/gsd_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "granmd/core/error.hpp"

namespace granmd::gsd {
namespace {

// GSD files are little-endian byte images of the header, index and data; this code copies
// integers and arrays to and from those images with memcpy.
static_assert(std::endian::native == std::endian::little,
              "the GSD writer and reader assume a little-endian host");

constexpr std::uint64_t kMagic = 0x65DF65DF65DF65DFULL;
constexpr std::size_t kHeaderSize = 256;
constexpr std::size_t kEntrySize = 32;
constexpr std::size_t kNameUnit = 64;                // the namelist is allocated in 64-byte units
constexpr std::size_t kNameFieldSize = 64;           // application and schema names, NUL-padded
constexpr std::uint32_t kVersion = (2u << 16) | 0u;  // file layer 2.0
// First allocation; both blocks grow by doubling (a copy at the end of the file).
constexpr std::uint64_t kInitialIndexEntries = 128;
constexpr std::uint64_t kInitialNameUnits = 16;

// Byte offsets in the header and in an index entry (the specification's structs).
namespace header_at {
constexpr std::size_t magic = 0, index_location = 8, index_entries = 16, namelist_location = 24,
                      namelist_units = 32, schema_version = 40, gsd_version = 44, application = 48,
                      schema = 112;
}
namespace entry_at {
constexpr std::size_t frame = 0, n = 8, location = 16, m = 24, id = 28, type = 30, flags = 31;
}

template <class T>
void put(unsigned char* buffer, std::size_t at, T value) {
  std::memcpy(buffer + at, &value, sizeof(T));
}
template <class T>
T get(const unsigned char* buffer, std::size_t at) {
  T value;
  std::memcpy(&value, buffer + at, sizeof(T));
  return value;
}

std::string fixed_string(const unsigned char* field, std::size_t size) {
  const auto* begin = reinterpret_cast<const char*>(field);
  return std::string(begin, std::find(begin, begin + size, '\0'));
}

[[noreturn]] void throw_errno(const std::filesystem::path& path, const char* what) {
  throw std::system_error(errno, std::generic_category(), path.string() + ": " + what);
}

}  // namespace

std::size_t size_of(std::uint8_t type_code) {
  switch (type_code) {
    case 1:
    case 5:
    case 11: return 1;
    case 2:
    case 6: return 2;
    case 3:
    case 7:
    case 9: return 4;
    case 4:
    case 8:
    case 10: return 8;
    default: return 0;
  }
}

std::string type_name(std::uint8_t type_code) {
  static constexpr const char* kNames[] = {"",       "uint8",   "uint16",  "uint32",
                                           "uint64", "int8",    "int16",   "int32",
                                           "int64",  "float32", "float64", "character"};
  if (type_code >= 1 && type_code <= 11) return kNames[type_code];
  return fmt::format("type {}", type_code);
}

// ---- Writer -------------------------------------------------------------------------------------

GsdFileWriter::GsdFileWriter(const std::filesystem::path& path, std::string_view application,
                             const Schema& schema)
    : path_(path), application_(application), schema_(schema) {
  if (application_.size() >= kNameFieldSize || schema_.name.size() >= kNameFieldSize)
    throw std::invalid_argument(
        "GsdFileWriter: application and schema names are limited to 63 bytes");
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw_errno(path, "cannot create");
  index_location_ = kHeaderSize;
  index_capacity_ = kInitialIndexEntries;
  namelist_location_ = index_location_ + index_capacity_ * kEntrySize;
  namelist_capacity_ = kInitialNameUnits;
  end_ = namelist_location_ + namelist_capacity_ * kNameUnit;
  // Header, empty index and empty namelist in one write: zeros mark both lists as empty.
  std::vector<unsigned char> start(end_, 0);
  pwrite_all(start.data(), start.size(), 0);
  write_header();
}

GsdFileWriter::~GsdFileWriter() {
  if (fd_ >= 0) ::close(fd_);
}

GsdFileWriter::GsdFileWriter(GsdFileWriter&& o) noexcept { *this = std::move(o); }

GsdFileWriter& GsdFileWriter::operator=(GsdFileWriter&& o) noexcept {
  if (this == &o) return *this;
  if (fd_ >= 0) ::close(fd_);
  path_ = std::move(o.path_);
  fd_ = std::exchange(o.fd_, -1);
  application_ = std::move(o.application_);
  schema_ = std::move(o.schema_);
  end_ = o.end_;
  index_location_ = o.index_location_;
  index_capacity_ = o.index_capacity_;
  namelist_location_ = o.namelist_location_;
  namelist_capacity_ = o.namelist_capacity_;
  names_ = std::move(o.names_);
  names_on_disk_ = o.names_on_disk_;
  namelist_bytes_ = o.namelist_bytes_;
  index_ = std::move(o.index_);
  pending_ = std::move(o.pending_);
  frame_ = o.frame_;
  return *this;
}

void GsdFileWriter::pwrite_all(const void* data, std::size_t size, std::uint64_t offset) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  while (size > 0) {
    const ssize_t written = ::pwrite(fd_, bytes, size, static_cast<off_t>(offset));
    if (written < 0) {
      if (errno == EINTR) continue;
      throw_errno(path_, "cannot write");
    }
    bytes += written;
    size -= static_cast<std::size_t>(written);
    offset += static_cast<std::uint64_t>(written);
  }
}

void GsdFileWriter::write_header() {
  unsigned char h[kHeaderSize] = {};
  put<std::uint64_t>(h, header_at::magic, kMagic);
  put<std::uint64_t>(h, header_at::index_location, index_location_);
  put<std::uint64_t>(h, header_at::index_entries, index_capacity_);
  put<std::uint64_t>(h, header_at::namelist_location, namelist_location_);
  put<std::uint64_t>(h, header_at::namelist_units, namelist_capacity_);
  put<std::uint32_t>(h, header_at::schema_version,
                     (static_cast<std::uint32_t>(schema_.major) << 16) | schema_.minor);
  put<std::uint32_t>(h, header_at::gsd_version, kVersion);
  std::memcpy(h + header_at::application, application_.data(), application_.size());
  std::memcpy(h + header_at::schema, schema_.name.data(), schema_.name.size());
  pwrite_all(h, kHeaderSize, 0);
}

std::uint16_t GsdFileWriter::name_id(std::string_view name) {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it != names_.end()) return static_cast<std::uint16_t>(it - names_.begin());
  if (names_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::invalid_argument("GsdFileWriter: more than 65535 chunk names");
  names_.emplace_back(name);
  return static_cast<std::uint16_t>(names_.size() - 1);
}

void GsdFileWriter::write_raw(std::string_view name, Type type, const void* data, std::uint64_t n,
                              std::uint32_t m) {
  if (!is_open()) throw std::logic_error("GsdFileWriter::write_chunk: not open");
  if (name.empty() || name.find('\0') != std::string_view::npos)
    throw std::invalid_argument("GsdFileWriter::write_chunk: a chunk name must be non-empty text");
  if (m == 0)
    throw std::invalid_argument("GsdFileWriter::write_chunk: " + std::string(name) + ": M = 0");
  const std::uint16_t id = name_id(name);
  for (const Entry& e : pending_)
    if (e.id == id)
      throw std::logic_error("GsdFileWriter::write_chunk: " + std::string(name) +
                             " written twice in one frame");
  const std::size_t bytes =
      static_cast<std::size_t>(n) * m * size_of(static_cast<std::uint8_t>(type));
  pending_.push_back(
      {frame_, n, static_cast<std::int64_t>(end_), m, id, static_cast<std::uint8_t>(type)});
  pwrite_all(data, bytes, end_);
  end_ += bytes;
}

void GsdFileWriter::grow_namelist(std::size_t needed_bytes) {
  std::uint64_t units = namelist_capacity_;
  while (units * kNameUnit < needed_bytes) units *= 2;
  std::vector<unsigned char> block(units * kNameUnit, 0);
  std::size_t at = 0;
  for (std::size_t i = 0; i < names_on_disk_; ++i) {
    std::memcpy(block.data() + at, names_[i].data(), names_[i].size());
    at += names_[i].size() + 1;
  }
  const std::uint64_t location = end_;
  pwrite_all(block.data(), block.size(), location);
  end_ += block.size();
  namelist_location_ = location;
  namelist_capacity_ = units;
  write_header();  // only now does a reader look at the new block
}

void GsdFileWriter::grow_index(std::size_t needed) {
  std::uint64_t entries = index_capacity_;
  while (entries < needed) entries *= 2;
  std::vector<unsigned char> block(entries * kEntrySize, 0);
  for (std::size_t i = 0; i < index_.size(); ++i) {
    unsigned char* e = block.data() + i * kEntrySize;
    put<std::uint64_t>(e, entry_at::frame, index_[i].frame);
    put<std::uint64_t>(e, entry_at::n, index_[i].n);
    put<std::int64_t>(e, entry_at::location, index_[i].location);
    put<std::uint32_t>(e, entry_at::m, index_[i].m);
    put<std::uint16_t>(e, entry_at::id, index_[i].id);
    put<std::uint8_t>(e, entry_at::type, index_[i].type);
  }
  const std::uint64_t location = end_;
  pwrite_all(block.data(), block.size(), location);
  end_ += block.size();
  index_location_ = location;
  index_capacity_ = entries;
  write_header();
}

void GsdFileWriter::end_frame() {
  if (!is_open()) throw std::logic_error("GsdFileWriter::end_frame: not open");
  if (pending_.empty()) throw std::logic_error("GsdFileWriter::end_frame: a frame needs a chunk");
  // The specification's order within a frame: by name id.
  std::sort(pending_.begin(), pending_.end(),
            [](const Entry& a, const Entry& b) { return a.id < b.id; });

  // New names first, so that no index entry ever refers to a name that is not on disk. One NUL
  // byte always stays free at the end: the empty name that ends the list.
  if (names_on_disk_ < names_.size()) {
    std::string added;
    for (std::size_t i = names_on_disk_; i < names_.size(); ++i)
      added.append(names_[i]).push_back('\0');
    const std::uint64_t used = namelist_bytes_ + added.size();
    names_on_disk_ = names_.size();
    if (used + 1 > namelist_capacity_ * kNameUnit) {
      grow_namelist(used + 1);
    } else {
      pwrite_all(added.data(), added.size(), namelist_location_ + namelist_bytes_);
    }
    namelist_bytes_ = used;
  }

  // The frame's entries in one write into the zeros after the last entry (or a larger index).
  // The index capacity stays above the entry count, and every frame has an entry, so
  // frame < capacity, as readers check.
  const std::size_t needed = index_.size() + pending_.size() + 1;
  if (needed > index_capacity_) {
    const std::size_t first_new = index_.size();
    index_.insert(index_.end(), pending_.begin(), pending_.end());
    try {
      grow_index(needed);
    } catch (...) {
      index_.resize(first_new);
      throw;
    }
  } else {
    std::vector<unsigned char> block(pending_.size() * kEntrySize, 0);
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      unsigned char* e = block.data() + i * kEntrySize;
      put<std::uint64_t>(e, entry_at::frame, pending_[i].frame);
      put<std::uint64_t>(e, entry_at::n, pending_[i].n);
      put<std::int64_t>(e, entry_at::location, pending_[i].location);
      put<std::uint32_t>(e, entry_at::m, pending_[i].m);
      put<std::uint16_t>(e, entry_at::id, pending_[i].id);
      put<std::uint8_t>(e, entry_at::type, pending_[i].type);
    }
    pwrite_all(block.data(), block.size(), index_location_ + index_.size() * kEntrySize);
    index_.insert(index_.end(), pending_.begin(), pending_.end());
  }
  pending_.clear();
  ++frame_;
}

void GsdFileWriter::close() {
  if (!is_open()) return;
  pending_.clear();
  const int fd = std::exchange(fd_, -1);
  if (::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    throw_errno(path_, "cannot sync to disk");
  }
  if (::close(fd) != 0) throw_errno(path_, "cannot close");
}

// ---- Reader -------------------------------------------------------------------------------------

GsdFileReader::GsdFileReader(const std::filesystem::path& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    if (errno == ENOENT) fail("file not found");
    fail(fmt::format("cannot open: {}", std::strerror(errno)));
  }
  try {
    read_layout();
  } catch (...) {
    ::close(std::exchange(fd_, -1));  // a throwing constructor runs no destructor
    throw;
  }
}

void GsdFileReader::read_layout() {
  struct stat st {};
  if (::fstat(fd_, &st) != 0) fail(fmt::format("cannot read: {}", std::strerror(errno)));
  if (!S_ISREG(st.st_mode)) fail("not a regular file");
  size_ = static_cast<std::uint64_t>(st.st_size);
  if (size_ < kHeaderSize) fail("not a GSD file (shorter than the 256-byte GSD header)");

  unsigned char h[kHeaderSize];
  read_at(h, kHeaderSize, 0, "the header");
  if (get<std::uint64_t>(h, header_at::magic) != kMagic)
    fail("not a GSD file (the GSD magic number 0x65DF65DF65DF65DF is not at its start)");
  const std::uint32_t version = get<std::uint32_t>(h, header_at::gsd_version);
  version_major_ = static_cast<std::uint16_t>(version >> 16);
  version_minor_ = static_cast<std::uint16_t>(version & 0xFFFF);
  if (version_major_ != 2)
    fail(
        fmt::format("GSD file layer version {}.{}; version 2.x is expected (gsd >= 2.0 writes "
                    "it; HOOMD-blue 3 and later use it)",
                    version_major_, version_minor_));
  const std::uint32_t schema_version = get<std::uint32_t>(h, header_at::schema_version);
  schema_.name = fixed_string(h + header_at::schema, kNameFieldSize);
  schema_.major = static_cast<std::uint16_t>(schema_version >> 16);
  schema_.minor = static_cast<std::uint16_t>(schema_version & 0xFFFF);
  application_ = fixed_string(h + header_at::application, kNameFieldSize);

  // Both blocks must lie inside the file (sizes checked before multiplying: no overflow).
  const std::uint64_t index_location = get<std::uint64_t>(h, header_at::index_location);
  const std::uint64_t index_entries = get<std::uint64_t>(h, header_at::index_entries);
  const std::uint64_t namelist_location = get<std::uint64_t>(h, header_at::namelist_location);
  const std::uint64_t name_units = get<std::uint64_t>(h, header_at::namelist_units);
  if (index_location > size_ || index_entries > (size_ - index_location) / kEntrySize)
    fail(
        fmt::format("the index ({} entries at byte {}) lies beyond the end of the file ({} "
                    "bytes): truncated or not a GSD file",
                    index_entries, index_location, size_));
  if (namelist_location > size_ || name_units > (size_ - namelist_location) / kNameUnit)
    fail(
        fmt::format("the namelist ({} bytes at byte {}) lies beyond the end of the file ({} "
                    "bytes): truncated or not a GSD file",
                    name_units * kNameUnit, namelist_location, size_));

  std::vector<unsigned char> names(name_units * kNameUnit);
  read_at(names.data(), names.size(), namelist_location, "the namelist");
  for (std::size_t at = 0; at < names.size() && names[at] != 0;) {
    const auto end = std::find(names.begin() + static_cast<std::ptrdiff_t>(at), names.end(), 0);
    if (end == names.end())
      fail("the namelist's last name is not NUL-terminated: corrupt GSD file");
    names_.emplace_back(reinterpret_cast<const char*>(names.data() + at),
                        static_cast<std::size_t>(end - names.begin()) - at);
    at = static_cast<std::size_t>(end - names.begin()) + 1;
  }

  std::vector<unsigned char> index(index_entries * kEntrySize);
  read_at(index.data(), index.size(), index_location, "the index");
  for (std::uint64_t i = 0; i < index_entries; ++i) {
    const unsigned char* e = index.data() + i * kEntrySize;
    Entry entry{get<std::uint64_t>(e, entry_at::frame),   get<std::uint64_t>(e, entry_at::n),
                get<std::int64_t>(e, entry_at::location), get<std::uint32_t>(e, entry_at::m),
                get<std::uint16_t>(e, entry_at::id),      get<std::uint8_t>(e, entry_at::type)};
    if (entry.location == 0) break;  // the end of the list
    const std::string where = entry.id < names_.size() ? fmt::format("chunk '{}' of frame {}",
                                                                     names_[entry.id], entry.frame)
                                                       : fmt::format("index entry {}", i);
    if (entry.id >= names_.size())
      fail(fmt::format("{} names chunk {} but the namelist has {} names: corrupt GSD file", where,
                       entry.id, names_.size()));
    const std::size_t element = size_of(entry.type);
    if (element == 0) fail(fmt::format("{} has the unknown type code {}", where, entry.type));
    if (entry.m == 0) fail(where + " has M = 0 columns: corrupt GSD file");
    if (get<std::uint8_t>(e, entry_at::flags) != 0)
      fail(fmt::format("{} has flags {} (0 expected): corrupt GSD file", where,
                       get<std::uint8_t>(e, entry_at::flags)));
    if (!index_.empty() && entry.frame < index_.back().frame)
      fail(
          fmt::format("{} follows an entry of frame {}: the index is not in frame order (corrupt "
                      "GSD file)",
                      where, index_.back().frame));
    const std::uint64_t location = static_cast<std::uint64_t>(entry.location);
    const bool inside = entry.location > 0 && location <= size_ &&
                        entry.n <= (size_ - location) / element / entry.m;
    if (!inside)
      fail(
          fmt::format("{} ({} x {} {} at byte {}) lies beyond the end of the file ({} bytes): "
                      "truncated?",
                      where, entry.n, entry.m, type_name(entry.type), entry.location, size_));
    index_.push_back(entry);
  }
  frames_ = index_.empty() ? 0 : index_.back().frame + 1;
  // Every frame that HOOMD-blue, the gsd package and granmd write holds at least its
  // configuration/step chunk, so there are no more frames than index entries. A frame number far
  // beyond them (a corrupt index: frame 2^40 in a file of kilobytes) would make every reader that
  // walks the frames loop 2^40 times (the fuzzer found it: > 10 s on a 2 KB file).
  if (frames_ > index_.size())
    fail(
        fmt::format("the index names frame {} but holds only {} chunk(s): frames without any "
                    "chunk are not read (corrupt GSD file?)",
                    frames_ - 1, index_.size()));
}

GsdFileReader::~GsdFileReader() {
  if (fd_ >= 0) ::close(fd_);
}

void GsdFileReader::fail(const std::string& message) const {
  throw InputError(path_.string() + ": " + message);
}

void GsdFileReader::fail(const ChunkInfo& chunk, const std::string& message) const {
  fail(fmt::format("chunk '{}' of frame {}: {}", chunk.name, chunk.frame, message));
}

void GsdFileReader::read_at(void* out, std::size_t bytes, std::uint64_t offset,
                            const std::string& what) const {
  auto* p = static_cast<unsigned char*>(out);
  while (bytes > 0) {
    const ssize_t got = ::pread(fd_, p, bytes, static_cast<off_t>(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0)
      fail(fmt::format("cannot read {}: {}", what,
                       got < 0 ? std::strerror(errno) : "unexpected end of file"));
    p += got;
    bytes -= static_cast<std::size_t>(got);
    offset += static_cast<std::uint64_t>(got);
  }
}

std::optional<ChunkInfo> GsdFileReader::find(std::uint64_t frame, std::string_view name) const {
  const auto named = std::find(names_.begin(), names_.end(), name);
  if (named == names_.end()) return std::nullopt;
  const auto id = static_cast<std::uint16_t>(named - names_.begin());
  auto it = std::lower_bound(index_.begin(), index_.end(), frame,
                             [](const Entry& e, std::uint64_t f) { return e.frame < f; });
  for (; it != index_.end() && it->frame == frame; ++it)
    if (it->id == id) return ChunkInfo{*named, it->frame, it->n, it->m, it->type, it->location};
  return std::nullopt;
}

void GsdFileReader::check_type(const ChunkInfo& chunk, std::uint8_t type) const {
  if (chunk.type != type)
    fail(chunk,
         fmt::format("holds {} values; {} is expected", type_name(chunk.type), type_name(type)));
}

void GsdFileReader::read_raw(const ChunkInfo& chunk, void* out, std::size_t bytes) const {
  read_at(out, bytes, static_cast<std::uint64_t>(chunk.location),
          fmt::format("chunk '{}' of frame {}", chunk.name, chunk.frame));
}

std::vector<double> GsdFileReader::read_real(const ChunkInfo& chunk) const {
  if (chunk.type == static_cast<std::uint8_t>(Type::float64)) return read<double>(chunk);
  if (chunk.type != static_cast<std::uint8_t>(Type::float32))
    fail(chunk,
         fmt::format("holds {} values; float32 or float64 is expected", type_name(chunk.type)));
  const std::vector<float> f = read<float>(chunk);
  return std::vector<double>(f.begin(), f.end());
}

std::vector<std::string> GsdFileReader::read_strings(const ChunkInfo& chunk) const {
  const std::uint8_t t = chunk.type;
  if (t != static_cast<std::uint8_t>(Type::int8) && t != static_cast<std::uint8_t>(Type::uint8) &&
      t != static_cast<std::uint8_t>(Type::character))
    fail(chunk,
         fmt::format("holds {} values; text (int8, uint8 or character) is expected", type_name(t)));
  std::vector<char> bytes(static_cast<std::size_t>(chunk.n * chunk.m));
  read_raw(chunk, bytes.data(), bytes.size());
  std::vector<std::string> rows;
  for (std::uint64_t r = 0; r < chunk.n; ++r) {
    const char* row = bytes.data() + r * chunk.m;
    rows.emplace_back(row, std::find(row, row + chunk.m, '\0'));
  }
  return rows;
}

}  // namespace granmd::gsd
