#include "granmd/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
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
void commit_with_journal(
    const std::vector<std::pair<std::filesystem::path, std::filesystem::path>>& pending);

CommitGroup::CommitGroup() : outer_(g_group) { g_group = this; }

CommitGroup::~CommitGroup() {
  g_group = outer_;
  if (done_) return;
  for (const auto& [tmp, target] : pending_) {
    std::error_code ignored;
    if (!tmp.empty()) std::filesystem::remove(tmp, ignored);
  }
}

void CommitGroup::rename_on_commit(const std::filesystem::path& from,
                                   const std::filesystem::path& to) {
  pending_.emplace_back(from, to);
}

void CommitGroup::remove_on_commit(const std::filesystem::path& path) {
  pending_.emplace_back(std::filesystem::path(), path);
}

void CommitGroup::commit() {
  if (done_) return;
  done_ = true;
  g_group = outer_;
  if (outer_) {
    outer_->pending_.insert(outer_->pending_.end(), pending_.begin(), pending_.end());
    return;
  }
  if (pending_.size() == 1 && !pending_.front().first.empty()) {
    commit_file(pending_.front().first, pending_.front().second);
    return;
  }
  if (pending_.empty()) return;
  commit_with_journal(pending_);
}

// Several files replaced as one: their data is synced, then a journal naming every
// (temporary -> final) pair is committed (the one atomic step: from here on the new set is the
// result), the renames follow, and the journal goes. A process killed before the journal's rename
// leaves the old files and temporaries that the next start removes; killed after it, the next
// start finishes the renames from the journal (finish_interrupted_commit), so no reader under the
// directory lock ever sees old and new files mixed.
void commit_with_journal(
    const std::vector<std::pair<std::filesystem::path, std::filesystem::path>>& pending) {
  namespace fs = std::filesystem;
  // The journal lives in the deepest directory holding every target (a reduction's directory).
  fs::path root = pending.front().second.parent_path();
  for (const auto& [tmp, target] : pending) {
    while (!root.empty()) {
      const auto rel = target.lexically_relative(root);
      if (!rel.empty() && *rel.begin() != "..") break;
      root = root.parent_path();
    }
  }
  if (root.empty()) root = ".";
  // Version 2: a line with an empty first field removes its target (version 1 had renames only).
  std::string text = "granmd commit journal 2\n";
  std::vector<fs::path> dirs;
  for (const auto& [tmp, target] : pending) {
    if (!tmp.empty()) fsync_path(tmp, false);
    text += (tmp.empty() ? std::string() : tmp.lexically_relative(root).string()) + "\t" +
            target.lexically_relative(root).string() + "\n";
    if (std::find(dirs.begin(), dirs.end(), target.parent_path()) == dirs.end())
      dirs.push_back(target.parent_path());
  }
  text += "end\n";
  const fs::path journal = root / kCommitJournal;
  const fs::path journal_tmp = temporary_path(journal);
  {
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(journal_tmp.c_str(), "wb"));
    if (!file) throw_errno(journal_tmp.string() + ": cannot create");
    if (std::fwrite(text.data(), 1, text.size(), file.get()) != text.size())
      throw_errno(journal_tmp.string() + ": cannot write");
    if (std::fclose(file.release()) != 0) throw_errno(journal_tmp.string() + ": cannot write");
  }
  commit_file(journal_tmp, journal);
  // Fault injection for the kill tests (tests/cli/test_kill_reduction.cpp):
  // GRANMD_FAULT_AT_RENAME=K kills the process (SIGKILL) after the K-th rename of a group.
  const char* fault = std::getenv("GRANMD_FAULT_AT_RENAME");
  const long kill_after = fault ? std::atol(fault) : 0;
  long renamed = 0;
  for (const auto& [tmp, target] : pending) {
    if (tmp.empty()) {
      if (std::remove(target.c_str()) != 0 && errno != ENOENT)
        throw_errno("cannot remove " + target.string());
    } else if (std::rename(tmp.c_str(), target.c_str()) != 0) {
      throw_errno("cannot rename " + tmp.string() + " to " + target.string());
    }
    if (++renamed == kill_after) std::raise(SIGKILL);
  }
  for (const fs::path& d : dirs) fsync_path(d.empty() ? fs::path(".") : d, true);
  if (std::remove(journal.c_str()) != 0) throw_errno(journal.string() + ": cannot remove");
  fsync_path(root, true);
}

int finish_interrupted_commit(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const fs::path journal = dir / kCommitJournal;
  std::error_code ec;
  if (!fs::is_regular_file(journal, ec)) return 0;
  std::FILE* f = std::fopen(journal.c_str(), "rb");
  if (!f) throw_errno(journal.string() + ": cannot open");
  std::string text;
  char buf[4096];
  for (std::size_t k; (k = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, k);
  std::fclose(f);
  // A journal is renamed into place whole; one without its end line is not granmd's.
  const bool known = text.rfind("granmd commit journal 1\n", 0) == 0 ||
                     text.rfind("granmd commit journal 2\n", 0) == 0;
  if (!known || text.size() < 4 || text.compare(text.size() - 4, 4, "end\n") != 0)
    throw std::runtime_error(journal.string() +
                             ": not a complete granmd commit journal; remove it by hand "
                             "after checking the directory");
  int renamed = 0;
  std::size_t at = text.find('\n') + 1;
  std::vector<fs::path> dirs;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    if (line == "end") break;
    const std::size_t tab = line.find('\t');
    if (tab == std::string::npos) continue;
    const fs::path target = dir / line.substr(tab + 1);
    if (tab == 0) {  // a removal (version 2)
      if (std::remove(target.c_str()) != 0 && errno != ENOENT)
        throw_errno("cannot remove " + target.string());
      if (std::find(dirs.begin(), dirs.end(), target.parent_path()) == dirs.end())
        dirs.push_back(target.parent_path());
      continue;
    }
    const fs::path tmp = dir / line.substr(0, tab);
    if (fs::exists(tmp, ec)) {  // not renamed yet when the writer died
      if (std::rename(tmp.c_str(), target.c_str()) != 0)
        throw_errno("cannot rename " + tmp.string() + " to " + target.string());
      ++renamed;
      if (std::find(dirs.begin(), dirs.end(), target.parent_path()) == dirs.end())
        dirs.push_back(target.parent_path());
    }
  }
  for (const fs::path& d : dirs) fsync_path(d, true);
  if (std::remove(journal.c_str()) != 0) throw_errno(journal.string() + ": cannot remove");
  fsync_path(dir, true);
  return renamed;
}

std::vector<std::filesystem::path> CommitGroup::targets() const {
  std::vector<std::filesystem::path> out;
  for (const auto& [tmp, target] : pending_)
    if (!tmp.empty()) out.push_back(target);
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
