// A post-hoc analysis (`granmd analyze --from-trajectory RUN --out P`) replaces its frames and its
// reduction together, whenever it is killed (issue 23, item 5): P holds reduction A with its
// frames (the run's lattice), the command writes B (--set analysis.lattice=4) over it and is
// killed (SIGKILL) or asked to stop (SIGTERM) at random moments. After what the next start does
// under P's lock (an interrupted commit finished, stale temporaries removed), every frame file
// and every reduction file must be A's or B's, all of the same one, and every frame there.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_support.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/directory_lock.hpp"
#include "tiny_run.hpp"

namespace granmd::testing {
namespace {

namespace fs = std::filesystem;

// The reduction's text files, with the output directories' paths (directories of `root`, which
// the trials copy from one another) taken out: summary.json names its frames directory.
std::vector<std::string> reduction_texts(const fs::path& dir) {
  const std::regex out_dir(dir.parent_path().string() + "/[^/\"]+/");
  std::vector<std::string> out;
  for (const char* name :
       {"summary.json", "temperature.csv", "lengths.csv", "porod.csv", "velocity_stats.csv"}) {
    const std::string text =
        fs::exists(dir / name) ? read_file(dir / name) : std::string("(missing)");
    out.push_back(std::regex_replace(text, out_dir, "OUT/"));
  }
  return out;
}

// The frame files' names and each one's lattice side M (A's differs from B's: 14 against 4).
std::vector<std::pair<std::string, int>> frames_of(const fs::path& dir) {
  std::vector<std::pair<std::string, int>> out;
  for (const fs::path& f : analysis::list_frame_files(dir / "analysis"))
    out.emplace_back(f.filename().string(), analysis::read_frame_file<2>(f).frame.lattice);
  return out;
}

TEST(KillPosthoc, FromTrajectoryKilledAtRandomLeavesTheOldOrTheNewFramesAndReduction) {
  const fs::path root = fresh_dir("kill_posthoc");
  write_file(root / "tiny.toml", kTinyRunConfig);
  ASSERT_EQ(granmd_run(root / "tiny.toml", root / "run", "--threads 1").exit_code, 0);
  const std::string a_cmd = fmt::format("analyze --from-trajectory {}", quoted(root / "run"));
  const std::string b_cmd = a_cmd + " --set analysis.lattice=4";
  ASSERT_EQ(granmd(a_cmd + " --out " + quoted(root / "A")).exit_code, 0);
  const auto start = std::chrono::steady_clock::now();
  const CommandResult b = granmd(b_cmd + " --out " + quoted(root / "B"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto frames_a = frames_of(root / "A"), frames_b = frames_of(root / "B");
  ASSERT_EQ(frames_a.size(), 4u);  // the trajectory's t = 0, 1, 10, 12
  ASSERT_EQ(frames_b.size(), 4u);
  ASSERT_NE(frames_a.front().second, frames_b.front().second);
  const auto texts_a = reduction_texts(root / "A"), texts_b = reduction_texts(root / "B");
  ASSERT_NE(texts_a[0], texts_b[0]);

  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> when(0.0, 1.1 * seconds);
  int saw_old = 0, saw_new = 0;
  for (int trial = 0; trial < 14; ++trial) {
    const fs::path t = root / fmt::format("t{}", trial);
    run_command(fmt::format("rm -rf {} && cp -r {} {}", quoted(t), quoted(root / "A"), quoted(t)));
    const char* sig = trial % 3 == 2 ? "TERM" : "KILL";
    const CommandResult r =
        run_command(fmt::format("timeout --preserve-status -s {} {:.3f} {} {} --out {}", sig,
                                when(rng), GRANMD_BINARY, b_cmd, quoted(t)));
    {
      DirectoryLock lock(t, "test");
      for (const char* sub : {"", "curves"}) remove_stale_temporaries(t / sub);
    }
    ASSERT_FALSE(fs::exists(t / kCommitJournal));
    const auto frames = frames_of(t);
    const auto texts = reduction_texts(t);
    const bool old_set = frames == frames_a && texts == texts_a;
    const bool new_set = frames == frames_b && texts == texts_b;
    ASSERT_TRUE(old_set || new_set) << "trial " << trial << " (" << sig << ", rc " << r.exit_code
                                    << "): " << frames.size() << " frames, the first of lattice "
                                    << (frames.empty() ? -1 : frames.front().second) << "; summary "
                                    << (texts[0] == texts_a[0]   ? "A's"
                                        : texts[0] == texts_b[0] ? "B's"
                                                                 : "neither");
    (new_set ? saw_new : saw_old) += 1;
    if (std::string(sig) == "TERM") {
      EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 143) << r.output;
    }
  }
  EXPECT_GT(saw_old, 0);
  EXPECT_GT(saw_new, 0);
  // Killed in the middle of the switch (GRANMD_FAULT_AT_RENAME: SIGKILL after the K-th rename;
  // the frames come first): finishing the journal gives B whole.
  for (const int k : {1, 3, 6}) {
    const fs::path t = root / fmt::format("mid{}", k);
    run_command(fmt::format("rm -rf {} && cp -r {} {}", quoted(t), quoted(root / "A"), quoted(t)));
    const CommandResult r = run_command(fmt::format("GRANMD_FAULT_AT_RENAME={} {} {} --out {}", k,
                                                    GRANMD_BINARY, b_cmd, quoted(t)));
    EXPECT_NE(r.exit_code, 0) << r.output;
    ASSERT_TRUE(fs::exists(t / kCommitJournal)) << "no journal after a kill at rename " << k;
    {
      DirectoryLock lock(t, "test");
      for (const char* sub : {"", "curves"}) remove_stale_temporaries(t / sub);
    }
    EXPECT_EQ(frames_of(t), frames_b) << "after a kill at rename " << k;
    EXPECT_EQ(reduction_texts(t), texts_b) << "after a kill at rename " << k;
  }
  // and the next command succeeds where a kill left a staging directory
  const fs::path t = root / "t0";
  EXPECT_EQ(granmd(b_cmd + " --out " + quoted(t)).exit_code, 0);
  EXPECT_EQ(frames_of(t), frames_b);
  EXPECT_FALSE(fs::exists(t / ".frames.staging"));
  fs::remove_all(root);
}

}  // namespace
}  // namespace granmd::testing
