#pragma once
// Output files appear whole or not at all. A run can be killed at any moment (wall-clock limit,
// Ctrl-C, a PhysicsError); a reader must then find either the previous complete file or the new
// complete file, never a half-written one. Everything is written under a temporary name in the
// same directory (rename is atomic only within one file system), fsync'ed, then renamed over the
// target, and the directory is fsync'ed so the rename itself survives a power cut.
//
// Two temporary names are used (docs/file-formats.md):
//   <path>.tmp.<pid>  write_file_atomically: short-lived, removed if the writer throws.
//   <path>.partial    long-lived outputs that grow during a run (trajectory, thermo log); left
//                     behind after a crash on purpose, because it holds every frame/row so far.
//
// Failures of the operating system calls throw std::system_error naming the paths.
#include <filesystem>
#include <functional>
#include <string_view>
#include <utility>
#include <vector>

namespace granmd {

// Calls writer(tmp) to produce the whole file at tmp = "<path>.tmp.<pid>", then commits it over
// `path`. If the writer (or the commit) throws, the temporary is removed, `path` keeps its old
// content, and the exception propagates. Not for two threads writing the same path at once.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& tmp)>& writer);

// Files that belong together (a reduction's tables, analysis.h5 and summary.json) are replaced
// together. While a CommitGroup lives on this thread, write_file_atomically writes each file to
// its temporary but defers the rename; commit() renames them all, in the order written. A group
// destroyed without commit() (a write failed, the disk is full) removes its temporaries and
// every old file is untouched. Groups nest: an inner group commits into the outer one.
class CommitGroup {
 public:
  CommitGroup();
  ~CommitGroup();
  CommitGroup(const CommitGroup&) = delete;
  CommitGroup& operator=(const CommitGroup&) = delete;

  void commit();
  // The final names written so far (relative order kept).
  std::vector<std::filesystem::path> targets() const;
  // A file written and closed elsewhere (a staging directory: a post-hoc analysis's frames) that
  // becomes `to` with the others; same file system.
  void rename_on_commit(const std::filesystem::path& from, const std::filesystem::path& to);
  // A file of the old set that the new set has no place for (a frame or a curve of a time the new
  // reduction does not have): removed in the same switch, so no old file outlives it.
  void remove_on_commit(const std::filesystem::path& path);

 private:
  friend void write_file_atomically(const std::filesystem::path&,
                                    const std::function<void(const std::filesystem::path&)>&);
  // tmp -> final; an empty tmp: remove final.
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> pending_;
  CommitGroup* outer_ = nullptr;
  bool done_ = false;
};

// write_file_atomically for a text (or any byte) content.
void write_text_atomically(const std::filesystem::path& path, std::string_view content);

// "<path>.tmp.<pid>"
std::filesystem::path temporary_path(const std::filesystem::path& path);

// "<path>.partial": where a growing output lives until its writer closes it.
std::filesystem::path partial_path(const std::filesystem::path& path);

// fsync `from`, rename it over `to`, fsync the directory. `from` must be closed already.
void commit_file(const std::filesystem::path& from, const std::filesystem::path& to);

// The journal of a CommitGroup of several files (atomic_file.cpp, commit_with_journal), in the
// directory that holds them all, while their renames are in progress.
inline constexpr const char* kCommitJournal = ".granmd-commit";

// Finishes the renames of a CommitGroup whose process died after committing its journal in
// `dir` (a no-op without one): the files become the new set whole. Returns how many temporaries
// were renamed. Call only while holding the directory's lock (remove_stale_temporaries does,
// before it removes temporaries, which would otherwise lose the new set's pending files).
int finish_interrupted_commit(const std::filesystem::path& dir);

}  // namespace granmd
