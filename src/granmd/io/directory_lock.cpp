#include "granmd/io/directory_lock.hpp"

#include "granmd/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "granmd/core/error.hpp"

namespace granmd {
namespace fs = std::filesystem;
namespace {

std::string own_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : raw)
    if (c == '\0') c = ' ';
  while (!raw.empty() && raw.back() == ' ') raw.pop_back();
  return raw;
}

std::string holder_of(const fs::path& lock_file) {
  std::ifstream in(lock_file);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text.empty() ? std::string("another process") : text;
}

}  // namespace

DirectoryLock::DirectoryLock(const fs::path& dir, const std::string& what) {
  fs::create_directories(dir);
  const fs::path file = dir / kFileName;
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::system_error(errno, std::generic_category(),
                            file.string() + ": cannot create the lock file");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int saved = errno;
    ::close(fd);
    if (saved == EWOULDBLOCK) {
      throw InputError(fmt::format(
          "{} {}: the directory is in use by {} (one granmd process at a time per directory; "
          "wait for it to finish, or stop it: it writes a checkpoint on SIGTERM)",
          what, dir.string(), holder_of(file)));
    }
    throw std::system_error(saved, std::generic_category(), file.string() + ": cannot lock");
  }
  // Who holds it, for the message of a refused process. Not needed for correctness.
  const std::string holder = fmt::format("pid {}: {}\n", ::getpid(), own_command_line());
  if (::ftruncate(fd, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd, holder.data(), holder.size(), 0);
  }
  fd_ = fd;
}

DirectoryLock::DirectoryLock(DirectoryLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

DirectoryLock& DirectoryLock::operator=(DirectoryLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

// Closing the descriptor releases the lock. The file stays: removing it would race with a
// process that has opened it and is about to lock it.
DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);
}

int remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  // An interrupted group commit first (its pending files are temporaries here or below).
  finish_interrupted_commit(dir);
  if (dir.has_parent_path()) finish_interrupted_commit(dir.parent_path());
  int removed = 0;
  for (fs::directory_iterator it(dir, ec), end; it != end && !ec; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at + 5 >= name.size()) continue;
    if (name.find_first_not_of("0123456789", at + 5) != std::string::npos) continue;
    std::error_code rm;
    if (it->is_directory(rm)) continue;
    if (fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

}  // namespace granmd
