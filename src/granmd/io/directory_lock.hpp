#pragma once
// One process at a time in a run directory (or an analysis output directory).
//
// An advisory lock (flock(2), exclusive, non-blocking) on "<dir>/.granmd.lock". The operating
// system drops it when the process ends, however it ends (kill -9 included), so a stale lock
// file never blocks anybody: only a live holder does. The file holds the holder's pid and
// command, for the message of the process that is refused. Works on local file systems; on NFS
// flock is emulated with fcntl locks on Linux, which is good enough for one user's runs.
//
// The lock is taken before anything in the directory is read for writing, removed or replaced,
// and held until the process has written its last file there.
#include <filesystem>
#include <string>

namespace granmd {

class DirectoryLock {
 public:
  DirectoryLock() = default;
  // Creates `dir` (and its parents) if missing and locks it. Throws InputError naming the
  // directory and the holder ("in use by pid 1234: granmd run ...") if another process holds it;
  // std::system_error if the lock file cannot be created.
  DirectoryLock(const std::filesystem::path& dir, const std::string& what);
  DirectoryLock(DirectoryLock&& other) noexcept;
  DirectoryLock& operator=(DirectoryLock&& other) noexcept;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  ~DirectoryLock();

  bool held() const { return fd_ >= 0; }
  // The lock file's name inside a locked directory (so that "is the directory empty?" ignores it).
  static constexpr const char* kFileName = ".granmd.lock";

 private:
  int fd_ = -1;
};

// Removes "<name>.tmp.<pid>" files (write_file_atomically's temporaries) left directly in `dir`
// (not in its subdirectories: call it for each one the caller owns) by a
// process that died while writing, after finishing an interrupted group commit there
// (atomic_file.hpp), and the trajectory.{gsd,xyz}.partial of an interrupted `granmd export` into
// a finished run directory (directory_lock.cpp, remove_interrupted_exports). Call only while
// holding the directory's lock: then no other granmd is writing there and every temporary is stale.
// Returns how many were removed.
int remove_stale_temporaries(const std::filesystem::path& dir);

// Removes "<file>.tmp.<pid>" and "<file>.partial.tmp.<pid>" beside `file` whose process is gone
// (kill(pid, 0) fails with ESRCH): the temporaries of a killed writer of `file` in a directory
// that no lock guards (`granmd export --out` anywhere). A live pid's are left alone. Returns how
// many were removed.
int remove_orphaned_temporaries(const std::filesystem::path& file);

// Removes `dir` when it holds no file but the lock file (empty subdirectories aside): an output
// directory that this process created for a command that was then refused, so that the refusal
// leaves nothing behind. Call after the lock is released. Returns whether it was removed.
bool remove_if_only_lock(const std::filesystem::path& dir);

}  // namespace granmd
