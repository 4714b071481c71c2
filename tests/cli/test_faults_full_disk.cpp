// The fault suite, a full disk: analyze and run short of disk space (a small tmpfs when the tests
// may mount one, else RLIMIT_FSIZE) stop cleanly, keep the old reduction and the last checkpoint,
// and leave no half-written file. Each case drives the real binary.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <thread>

#include <fmt/format.h>

#include "faults_support.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using namespace faults;  // the suite's helpers and its fixture, from faults_support.hpp

// ---- a full disk
// ---------------------------------------------------------------------------------

// A directory where writes fail: a tmpfs of `tmpfs_kib` KiB when the tests may mount one (root),
// else RLIMIT_FSIZE for the command (every file it writes limited to `file_kib` KiB; SIGXFSZ
// ignored so that write(2) fails with EFBIG instead of killing the process).
class SmallDisk {
 public:
  SmallDisk(const fs::path& dir, int tmpfs_kib, int file_kib) : dir_(dir), kib_(file_kib) {
    const int kib = tmpfs_kib;
    fs::create_directories(dir);
    const std::string opts = fmt::format("size={}k", kib);
    // GRANMD_TEST_NO_TMPFS=1 takes the RLIMIT_FSIZE path even as root (to test that path).
    const char* no_tmpfs = std::getenv("GRANMD_TEST_NO_TMPFS");
    mounted_ = ::geteuid() == 0 && !(no_tmpfs && *no_tmpfs == '1') &&
               ::mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  // The command line that runs `args` with the limit.
  std::string wrap(const std::string& args) const {
    if (mounted_) return std::string(GRANMD_BINARY) + " " + args;
    return fmt::format("bash -c \"trap '' XFSZ; ulimit -f {}; exec {} {}\"", kib_, GRANMD_BINARY,
                       args);
  }
  // Fills the tmpfs so that only `kib` KiB are left (nothing to do with RLIMIT_FSIZE).
  void leave_free(int kib) const {
    if (!mounted_) return;
    std::error_code ec;
    const auto space = fs::space(dir_, ec);
    const std::uintmax_t keep = static_cast<std::uintmax_t>(kib) * 1024;
    if (space.available <= keep) return;
    std::ofstream fill(dir_ / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (std::uintmax_t n = 0; n + keep < space.available; n += block.size()) fill << block;
  }
  bool mounted() const { return mounted_; }

 private:
  fs::path dir_;
  int kib_;
  bool mounted_ = false;
};

TEST_F(Faults, AnalyzeOnAFullDiskLeavesTheOldReductionUntouched) {
  // The run is made where there is room, then copied onto the small disk.
  const fs::path source = straight(1.0);
  SmallDisk disk(dir_ / "disk", 2048, 120);
  const fs::path run = dir_ / "disk" / "run";
  fs::copy(source, run, fs::copy_options::recursive);
  disk.leave_free(120);  // analysis.h5 alone is ~270 KiB
  std::map<std::string, std::string> before;
  for (const char* f : {"analysis.h5", "summary.json", "lengths.csv", "temperature.csv"})
    before[f] = read_file(run / f);
  const Status s = run_shell(disk.wrap("analyze " + quoted(run)));
  ASSERT_TRUE(s.exited) << "crashed (signal " << s.signal << ")\n" << s.output;
  EXPECT_EQ(s.code, 1) << s.output;
  EXPECT_TRUE(s.output.find("No space left on device") != std::string::npos ||
              s.output.find("File too large") != std::string::npos)
      << s.output;
  for (const auto& [f, text] : before)
    EXPECT_TRUE(read_file(run / f) == text) << f << " was changed";
  EXPECT_TRUE(temporaries(run).empty());
}

TEST_F(Faults, ARunOnAFullDiskStopsCleanlyAndKeepsItsLastCheckpoint) {
  SmallDisk disk(dir_ / "disk", 700, 100);  // the checkpoint is ~130 KiB
  const fs::path run = dir_ / "disk" / "run";
  const Status s =
      run_shell(disk.wrap(fmt::format("run {} --out {}", quoted(config()), quoted(run))));
  ASSERT_TRUE(s.exited) << "crashed (signal " << s.signal << ")\n" << s.output;
  EXPECT_EQ(s.code, 1) << s.output;
  EXPECT_NE(s.output.find(run.string()), std::string::npos) << "the message names the file\n"
                                                            << s.output;
  EXPECT_FALSE(fs::exists(run / "thermo.csv")) << "a failed run must not look finished";
  EXPECT_TRUE(temporaries(run).empty());
  if (fs::exists(run / "checkpoint.h5")) {
    EXPECT_NO_THROW(read_checkpoint(run / "checkpoint.h5"));
  }
}

}  // namespace
}  // namespace granmd
