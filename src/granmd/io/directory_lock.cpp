#include "granmd/io/directory_lock.hpp"

#include "granmd/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <csignal>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/io/run_layout.hpp"
#include "granmd/io/trajectory_formats.hpp"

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

// The partial outputs of an interrupted `granmd export` into its run directory (the default
// --out, trajectory.gsd or .xyz). A run writes the same names while it runs, and a restart
// rebuilds them from trajectory.h5's frames; so a `.partial` of a format is an export's only in a
// finished run (trajectory.h5 there, no trajectory.h5.partial) whose config.toml does not list
// that format in output.formats. An unreadable configuration keeps them.
int remove_interrupted_exports(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / run_layout::kTrajectory, ec) ||
      fs::exists(partial_path(dir / run_layout::kTrajectory), ec) ||
      !fs::is_regular_file(dir / run_layout::kConfig, ec))
    return 0;
  std::vector<std::string> formats;
  try {
    formats = load_config(dir / run_layout::kConfig).output.formats;
  } catch (const std::exception&) { return 0; }
  int removed = 0;
  // The registry's run files (trajectory.h5 is the run's own: always listed, never removed here).
  for (const TrajectoryFormatFacts& f : kTrajectoryFormatFacts) {
    if (!run_writes(f) || std::find(formats.begin(), formats.end(), f.name) != formats.end())
      continue;
    std::error_code rm;
    if (fs::remove(partial_path(dir / f.run_file), rm)) ++removed;
  }
  return removed;
}

int remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  // An interrupted group commit first (its pending files are temporaries here or below).
  finish_interrupted_commit(dir);
  if (dir.has_parent_path()) finish_interrupted_commit(dir.parent_path());
  int removed = remove_interrupted_exports(dir);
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

int remove_orphaned_temporaries(const fs::path& file) {
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const std::string name = file.filename().string();
  int removed = 0;
  std::error_code ec;
  const std::string stems[] = {name + ".tmp.", name + ".partial.tmp."};
  for (fs::directory_iterator it(dir, ec), end; it != end && !ec; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    for (const std::string& stem : stems) {
      if (entry.size() <= stem.size() || entry.compare(0, stem.size(), stem) != 0) continue;
      const std::string pid = entry.substr(stem.size());
      if (pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
      if (::kill(static_cast<pid_t>(std::stol(pid)), 0) == 0 || errno != ESRCH) continue;
      std::error_code rm;
      if (fs::remove(it->path(), rm)) ++removed;
    }
  }
  return removed;
}

bool remove_if_only_lock(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  for (fs::recursive_directory_iterator it(dir, ec), end; it != end && !ec; it.increment(ec)) {
    if (it->is_directory(ec)) continue;
    if (it.depth() == 0 && it->path().filename() == DirectoryLock::kFileName) continue;
    return false;
  }
  if (ec) return false;
  return fs::remove_all(dir, ec) > 0 && !ec;
}

}  // namespace granmd
