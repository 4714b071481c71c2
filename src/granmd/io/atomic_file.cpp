#include "granmd/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <memory>
#include <string>
#include <system_error>

namespace granmd {
namespace {

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

// Flushes a file's (or a directory's) data and metadata to the device.
void fsync_path(const std::filesystem::path& path, bool directory) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (directory ? O_DIRECTORY : 0));
  if (fd < 0) {
    if (directory) return;  // durability of the rename only; the data itself is already safe
    throw_errno(path.string() + ": cannot open to sync");
  }
  const int status = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  // Some file systems cannot fsync a directory (EINVAL); the rename has happened regardless.
  if (status != 0 && !directory) {
    errno = saved;
    throw_errno(path.string() + ": cannot sync to disk");
  }
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

std::filesystem::path temporary_path(const std::filesystem::path& path) {
  return std::filesystem::path(path.string() + ".tmp." + std::to_string(::getpid()));
}

std::filesystem::path partial_path(const std::filesystem::path& path) {
  return std::filesystem::path(path.string() + ".partial");
}

void commit_file(const std::filesystem::path& from, const std::filesystem::path& to) {
  fsync_path(from, false);
  if (std::rename(from.c_str(), to.c_str()) != 0)
    throw_errno("cannot rename " + from.string() + " to " + to.string());
  const std::filesystem::path dir = to.parent_path();
  fsync_path(dir.empty() ? std::filesystem::path(".") : dir, true);
}

namespace {
thread_local CommitGroup* g_group = nullptr;
}

CommitGroup::CommitGroup() : outer_(g_group) { g_group = this; }

CommitGroup::~CommitGroup() {
  g_group = outer_;
  if (done_) return;
  for (const auto& [tmp, target] : pending_) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
  }
}

void CommitGroup::commit() {
  if (done_) return;
  done_ = true;
  g_group = outer_;
  if (outer_) {
    outer_->pending_.insert(outer_->pending_.end(), pending_.begin(), pending_.end());
    return;
  }
  for (const auto& [tmp, target] : pending_) commit_file(tmp, target);
}

std::vector<std::filesystem::path> CommitGroup::targets() const {
  std::vector<std::filesystem::path> out;
  for (const auto& [tmp, target] : pending_) out.push_back(target);
  return out;
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& tmp)>& writer) {
  const std::filesystem::path tmp = temporary_path(path);
  try {
    writer(tmp);
    if (g_group) {
      g_group->pending_.emplace_back(tmp, path);
      return;
    }
    commit_file(tmp, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

void write_text_atomically(const std::filesystem::path& path, std::string_view content) {
  write_file_atomically(path, [&](const std::filesystem::path& tmp) {
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(tmp.c_str(), "wb"));
    if (!file) throw_errno(tmp.string() + ": cannot create");
    if (std::fwrite(content.data(), 1, content.size(), file.get()) != content.size())
      throw_errno(tmp.string() + ": cannot write");
    if (std::fclose(file.release()) != 0) throw_errno(tmp.string() + ": cannot write");
  });
}

}  // namespace granmd
