#pragma once
// Shared by the test executables: a stand-in for a full disk without root (no tmpfs needed).
#include <sys/resource.h>

#include <csignal>

namespace granmd::testing {

// While it lives, no file of this process grows past `bytes` (RLIMIT_FSIZE; SIGXFSZ ignored, so
// a write fails with EFBIG as it would on a full disk).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*handler_)(int) = SIG_DFL;
};

}  // namespace granmd::testing
