// The memory preflight (run/memory_estimate.hpp) against the peak resident memory of real `granmd
// run` processes (issue 23, item 1): the estimate must be within a factor 2 of the measured peak,
// in 2D and 3D. The full table is bench/memory_preflight.sh (docs/benchmarks.md); here a few
// cases of a few seconds, among them the dilute 3D gas, whose cell grid grew with the
// volume (5000 spheres at n = 1e-6: planned 0.013 GB, 10 GB and growing after 30 s).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <string>

#include <fmt/format.h>

#include "cli_support.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/run/memory_estimate.hpp"

namespace granmd::testing {
namespace {

namespace fs = std::filesystem;

struct Measured {
  int exit_code = -1;
  double peak_bytes = 0;  // ru_maxrss of the child
};

// `granmd run CONFIG --out OUT` as a child process, its address space capped at `cap` bytes (a
// regression that allocates the volume's cell grid fails fast instead of filling the machine);
// its peak resident memory from wait4's rusage (the kernel's high-water mark, as VmHWM and
// /usr/bin/time -v report it).
Measured run_measured(const fs::path& config, const fs::path& out, rlim_t cap) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const rlimit limit{cap, cap};
    ::setrlimit(RLIMIT_AS, &limit);
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::execl(GRANMD_BINARY, GRANMD_BINARY, "run", config.c_str(), "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  Measured m;
  int status = 0;
  rusage usage{};
  if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid) return m;
  m.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  m.peak_bytes = static_cast<double>(usage.ru_maxrss) * 1024.0;  // kB on Linux
  return m;
}

struct Case {
  const char* name;
  int dimension;
  std::int64_t n;
  double density;
  const char* analysis;  // the [analysis] section's lines
};

std::string config_text(const Case& c) {
  return fmt::format(
      "[system]\nn_particles = {}\ndimension = {}\nnumber_density = {}\n"
      "[initial]\nrelax_time = 0.0\n[run]\nduration = 1.0\nthreads = 2\n"
      "[output]\nthermo_every = 0.5\ncheckpoint_every = 0.0\nprogress = \"never\"\n"
      "[analysis]\n{}\n",
      c.n, c.dimension, c.density, c.analysis);
}

TEST(MemoryPreflight, TheEstimateIsWithinAFactorTwoOfThePeakResidentMemory) {
  const fs::path root = fresh_dir("memory_preflight");
  const Case cases[] = {
      {"2d-dense", 2, 100000, 0.3, "enabled = false"},
      {"3d-dense", 3, 100000, 0.3, "enabled = false"},
      // the case: (L / 1.4)^3 = 1.8e9 cells without the cap (14.6 GB)
      {"3d-dilute", 3, 5000, 1e-6, "enabled = false"},
      // a 3D lattice of 100^3 sites dominates (the 2D formula counted 100^2)
      {"3d-lattice", 3, 20000, 0.02, "lattice = 100\ndistribution_times = [1.0]"},
  };
  for (const Case& c : cases) {
    const fs::path config = root / (std::string(c.name) + ".toml");
    write_file(config, config_text(c));
    const Config parsed = load_config(config);
    const double estimate = static_cast<double>(estimate_run_bytes(parsed, c.n));
    const Measured m = run_measured(config, root / c.name, 3ull << 30);
    ASSERT_EQ(m.exit_code, 0) << c.name << ": the run failed under a 3 GB address-space cap";
    const double ratio = estimate / m.peak_bytes;
    RecordProperty(c.name, fmt::format("estimate {:.1f} MB, peak RSS {:.1f} MB", estimate / 1e6,
                                       m.peak_bytes / 1e6));
    EXPECT_GE(ratio, 0.5) << c.name << ": estimate " << estimate << " bytes, peak " << m.peak_bytes;
    EXPECT_LE(ratio, 2.0) << c.name << ": estimate " << estimate << " bytes, peak " << m.peak_bytes;
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace granmd::testing
