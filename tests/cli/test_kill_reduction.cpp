// A reduction is replaced whole or not at all, whenever `granmd analyze` is killed.
//
// A run directory holds reduction A (the defaults); `granmd analyze RUN --set
// analysis.growth_start=3` writes reduction B over it. The command is killed (SIGKILL) or asked to
// stop (SIGTERM) at random moments of its work; then, as the next granmd start in the directory
// would (under its lock), an interrupted commit is finished and stale temporaries removed. Every
// table, curve and summary.json must then be A's or B's, all of the same one: never a mix.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_support.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/directory_lock.hpp"
#include "tiny_run.hpp"

namespace granmd::testing {
namespace {

namespace fs = std::filesystem;

// The reduction's files under `dir` (relative paths), without analysis.h5 (it names the run
// directory in its attributes; its tables are those of the CSVs).
std::vector<fs::path> reduction_files(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const char* name : {"summary.json", "temperature.csv", "local_exponent.csv", "lengths.csv",
                           "porod.csv", "velocity_stats.csv", "runs.csv"})
    if (fs::exists(dir / name)) out.emplace_back(name);
  for (const auto& e : fs::directory_iterator(dir / "curves"))
    out.push_back(fs::path("curves") / e.path().filename());
  std::sort(out.begin(), out.end());
  return out;
}

// A file's text with the run directories' paths taken out (summary.json names the run it
// reduced: a copy of "a" keeps a's path in a's reduction).
std::string content(const fs::path& dir, const fs::path& rel) {
  std::string text = read_file(dir / rel);
  for (const std::string& path : {dir.string(), (dir.parent_path() / "a").string()})
    for (std::size_t at; (at = text.find(path + "\"")) != std::string::npos ||
                         (at = text.find(path + "/")) != std::string::npos;)
      text.replace(at, path.size(), "RUN");
  return text;
}

TEST(KillReduction, AnalyzeKilledAtRandomLeavesTheOldOrTheNewReductionWhole) {
  const fs::path root = fresh_dir("kill_reduction");
  write_file(root / "tiny.toml", kTinyRunConfig);
  ASSERT_EQ(granmd_run(root / "tiny.toml", root / "a").exit_code, 0);
  run_command(fmt::format("cp -r {} {}", quoted(root / "a"), quoted(root / "b")));
  const std::string new_settings = "--set analysis.growth_start=3";
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(granmd(fmt::format("analyze {} {}", quoted(root / "b"), new_settings)).exit_code, 0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<fs::path> files = reduction_files(root / "a");
  ASSERT_EQ(files, reduction_files(root / "b"));
  int differ = 0;
  for (const fs::path& f : files) differ += content(root / "a", f) != content(root / "b", f);
  ASSERT_GE(differ, 2) << "the two reductions must differ to tell them apart";

  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> when(0.0, 1.1 * seconds);
  int saw_old = 0, saw_new = 0, recovered = 0;
  for (int trial = 0; trial < 16; ++trial) {
    const fs::path t = root / fmt::format("t{}", trial);
    run_command(fmt::format("rm -rf {} && cp -r {} {}", quoted(t), quoted(root / "a"), quoted(t)));
    const char* sig = trial % 4 == 3 ? "TERM" : "KILL";
    const CommandResult r =
        run_command(fmt::format("timeout --preserve-status -s {} {:.3f} {} analyze {} {}", sig,
                                when(rng), GRANMD_BINARY, quoted(t), new_settings));
    // what the next start in the directory does first (under its lock)
    {
      DirectoryLock lock(t, "test");
      recovered += fs::exists(t / kCommitJournal);
      for (const char* sub : {"", "curves"}) remove_stale_temporaries(t / sub);
    }
    ASSERT_FALSE(fs::exists(t / kCommitJournal));
    ASSERT_EQ(reduction_files(t), files)
        << "trial " << trial << " (" << sig << ", rc " << r.exit_code << ")";
    int as_a = 0, as_b = 0;
    for (const fs::path& f : files) {
      const std::string c = content(t, f);
      const bool a = c == content(root / "a", f), b = c == content(root / "b", f);
      ASSERT_TRUE(a || b) << f << " is neither reduction's (trial " << trial << ")";
      as_a += a && !b;
      as_b += b && !a;
    }
    ASSERT_TRUE(as_a == 0 || as_b == 0)
        << "trial " << trial << " (" << sig << ", rc " << r.exit_code << "): " << as_a
        << " files of the old reduction beside " << as_b << " of the new";
    if (as_b > 0) {
      ++saw_new;
    } else {
      ++saw_old;
    }
    if (std::string(sig) == "TERM") {
      EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 143) << r.output;
    }
  }
  // the moments spread over the work: both outcomes occur
  EXPECT_GT(saw_old, 0);
  EXPECT_GT(saw_new, 0);
  // and killed in the middle of the renames, deterministically (GRANMD_FAULT_AT_RENAME: SIGKILL
  // after the K-th): the journal is there, and finishing it gives the new reduction whole
  for (const int k : {1, 2, 7, static_cast<int>(files.size()) - 1}) {
    const fs::path t = root / fmt::format("mid{}", k);
    run_command(fmt::format("rm -rf {} && cp -r {} {}", quoted(t), quoted(root / "a"), quoted(t)));
    const CommandResult r = run_command(fmt::format("GRANMD_FAULT_AT_RENAME={} {} analyze {} {}", k,
                                                    GRANMD_BINARY, quoted(t), new_settings));
    EXPECT_NE(r.exit_code, 0) << r.output;
    ASSERT_TRUE(fs::exists(t / kCommitJournal)) << "no journal after a kill at rename " << k;
    {
      DirectoryLock lock(t, "test");
      for (const char* sub : {"", "curves"}) remove_stale_temporaries(t / sub);
    }
    ASSERT_FALSE(fs::exists(t / kCommitJournal));
    for (const fs::path& f : files)
      ASSERT_EQ(content(t, f), content(root / "b", f)) << f << " after a kill at rename " << k;
  }
  RecordProperty("finished_from_journal", recovered);
  fs::remove_all(root);
}

}  // namespace
}  // namespace granmd::testing
